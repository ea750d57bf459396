#pragma once
// The built-in types, one function per type (one file each under registry/types/).
#include "armctl/registry/registry.hpp"

namespace armctl::registry::types {

RobotType two_link_planar();
RobotType urdf();
TrajectoryType cosine();
TrajectoryType quintic();
TrajectoryType waypoints();
ControllerType bounded_adaptive_ofb();
ControllerType dcal_ofb();
ControllerType slotine_li();
ControllerType pd_gravity();

}  // namespace armctl::registry::types

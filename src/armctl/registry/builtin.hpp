#pragma once
/// @file
/// The built-in types, one function per type (one file each under registry/types/).
#include "armctl/registry/registry.hpp"

namespace armctl::registry::types {

RobotType two_link_planar();  ///< The paper's 2-link planar arm (model/two_link_planar.hpp).
RobotType urdf();             ///< A serial chain read from a URDF file.
/// qd_i(t) = offset_i + amplitude_i (1 - cos(omega_i t)).
TrajectoryType cosine();
TrajectoryType quintic();    ///< A rest-to-rest quintic from q_start to q_end.
TrajectoryType waypoints();  ///< Septic (C^3) segments through waypoints, at rest at both ends.
/// The paper's bounded-torque adaptive output feedback with the nonlinear velocity filter.
ControllerType bounded_adaptive_ofb();
/// Filter-based desired-compensation adaptive output feedback (the paper's comparison family).
ControllerType dcal_ofb();
/// Slotine-Li adaptive controller with measured velocity (a reference, not output feedback).
ControllerType slotine_li();
/// PD on a dirty-derivative velocity estimate plus the model's gravity (not adaptive).
ControllerType pd_gravity();

}  // namespace armctl::registry::types

#pragma once
/// @file
/// `armctl init`: a commented, runnable scenario for a robot and a controller, written from the
/// registry (every key with its unit and meaning), and `armctl list` / `armctl describe TYPE`.
#include <string>

namespace armctl::app {

/// What `armctl init` is asked.
struct InitRequest {
  std::string robot = "two_link_planar";  ///< a robot type, or a .urdf file (robot type urdf)
  std::string controller = "bounded_adaptive_ofb";  ///< a controller type
};

/// The scenario as YAML text. InputError (exit 2) for an unknown type, or a controller with a
/// required key that has no example value here.
std::string init_scenario(const InitRequest& rq);

/// Every registered type, one line each, by section (robots, trajectories, controllers, constraints).
std::string list_types();
/// One type's keys: unit, default, meaning. InputError with a did-you-mean for an unknown name.
std::string describe_type(const std::string& name);

}  // namespace armctl::app

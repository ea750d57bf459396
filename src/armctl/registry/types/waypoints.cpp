// trajectory: {type: waypoints, waypoints, times}: C^3 septic segments through joint-space waypoints
#include "armctl/trajectory/waypoints.hpp"
#include "armctl/registry/builtin.hpp"

namespace armctl::registry::types {

TrajectoryType waypoints() {
  using trajectory::Waypoints;
  return {"waypoints",
          "septic (C^3) segments through waypoints[k] at times[k], at rest at both ends, "
          "monotone between waypoints (no overshoot); holds the last waypoint",
          {in_degrees_too(rows("waypoints", Size::per_joint, Waypoints::kMaxWaypoints, Sign::any,
                               "rad", "joint positions, one list per waypoint")),
           list("times", Size::any, Sign::non_negative, "s",
                "time of each waypoint, strictly increasing (one per waypoint)")},
          [](const ParameterSet& p, int) {
            return std::make_shared<Waypoints>(p.rows("waypoints"), p.list("times"));
          }};
}

}  // namespace armctl::registry::types

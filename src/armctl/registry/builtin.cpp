#include "armctl/registry/builtin.hpp"

#include <fmt/format.h>

namespace armctl::registry {

// The registration lines: one per built-in type, in the order `--help` lists them.
Registry<RobotType>& robots() {
  static Registry<RobotType> r = [] {
    Registry<RobotType> x("robot type");
    x.add(types::two_link_planar());
    x.add(types::urdf());
    return x;
  }();
  return r;
}

Registry<TrajectoryType>& trajectories() {
  static Registry<TrajectoryType> r = [] {
    Registry<TrajectoryType> x("trajectory type");
    x.add(types::cosine());
    x.add(types::quintic());
    x.add(types::waypoints());
    return x;
  }();
  return r;
}

Registry<ControllerType>& controllers() {
  static Registry<ControllerType> r = [] {
    Registry<ControllerType> x("controller type");
    x.add(types::bounded_adaptive_ofb());
    x.add(types::dcal_ofb());
    x.add(types::pd_gravity());
    x.add(types::slotine_li());
    return x;
  }();
  return r;
}

std::shared_ptr<const model::Manipulator> build_robot(const std::string& type,
                                                      const ParameterSet& p) {
  const auto& e = robots().find(type, "robot.type");
  return e.build(complete(p, e.keys, 0, 0, "robot"));
}

std::shared_ptr<const trajectory::Trajectory> build_trajectory(const std::string& type,
                                                               const ParameterSet& p, int dof) {
  const auto& e = trajectories().find(type, "trajectory.type");
  return e.build(complete(p, e.keys, dof, 0, "trajectory"), dof);
}

std::shared_ptr<const trajectory::Trajectory> build_trajectory(const std::string& type,
                                                               const ParameterSet& p,
                                                               const model::Manipulator& arm) {
  auto trajectory = build_trajectory(type, p, arm.dof());
  const auto limits = arm.position_limits();
  trajectory->check_position_limits(limits.lower, limits.upper);
  return trajectory;
}

std::shared_ptr<const control::Controller> build_controller(const std::string& type,
                                                            const ParameterSet& p,
                                                            const ControllerContext& ctx) {
  const auto& e = controllers().find(type, "controller.type");
  return e.build(complete(p, e.keys, ctx.model->dof(), ctx.model->num_params(), "controller"), ctx);
}

namespace {

const char* size_text(const KeySpec& k) {
  switch (k.size) {
    case Size::scalar: return "";
    case Size::per_joint: return " [per joint]";
    case Size::per_parameter: return " [per model parameter]";
    case Size::fixed:
    case Size::any: return " [list]";
  }
  return "";
}

template <typename E>
std::string describe(const char* section, const Registry<E>& reg) {
  std::string s;
  for (const auto& e : reg.entries())
    s +=
        fmt::format("{}.type: {}  -- {}\n", section, e.name, e.description) + describe_keys(e.keys);
  return s;
}

}  // namespace

std::string describe_keys(const std::vector<KeySpec>& keys) {
  std::string s;
  for (const auto& k : keys) {
    std::string unit = k.unit.empty() ? "" : " " + k.unit;
    if (k.kind == Kind::choice) unit = " one of " + join(k.choices, "|");
    if (k.kind == Kind::box) unit = " none | {theta_min, theta_max, layer}";
    const std::string size =
        k.kind == Kind::rows
            ? fmt::format(" [up to {} lists{}]", k.max_rows,
                          k.size == Size::per_joint ? ", one entry per joint each" : "")
            : size_text(k);
    s += fmt::format("    {}{}{}{}  (default: {}){}\n", k.name,
                     k.degrees ? " (or " + k.name + "_deg)" : "", size, unit, k.default_text(),
                     k.meaning.empty() ? "" : ": " + k.meaning);
  }
  return s;
}

std::string describe_types() {
  return describe("robot", robots()) + describe("trajectory", trajectories()) +
         describe("controller", controllers());
}

}  // namespace armctl::registry

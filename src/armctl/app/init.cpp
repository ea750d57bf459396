#include "armctl/app/init.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include <fmt/format.h>

#include "armctl/error.hpp"
#include "armctl/model/urdf_loader.hpp"
#include "armctl/names.hpp"
#include "armctl/registry/registry.hpp"
#include "armctl/tuning/constraints.hpp"

namespace armctl::app {
namespace {

using registry::KeySpec;
using registry::Kind;

// Values for required keys, the paper's case study (Section 6) and the comparison scenarios
// (scenarios/compare-*.yaml): a list is repeated or cut to the arm's size. A key whose KeySpec
// has degrees = true is given in degrees (written as key_deg).
const std::map<std::string, std::vector<double>>& examples() {
  static const std::map<std::string, std::vector<double>> m{
      {"cosine.offset", {-90, -90}},
      {"cosine.amplitude", {52.5, 52.5}},
      {"cosine.omega", {1.26, 1.26}},
      {"quintic.q_start", {-90, -90}},
      {"quintic.q_end", {0, 0}},
      {"quintic.duration", {5}},
      {"bounded_adaptive_ofb.Kp", {240, 240}},
      {"bounded_adaptive_ofb.Kv", {10, 10}},
      {"bounded_adaptive_ofb.A", {10, 10}},
      {"bounded_adaptive_ofb.B", {10, 10}},
      {"bounded_adaptive_ofb.Gamma", {1.2, 3.36, 7.44, 19.33, 2.42}},
      {"bounded_adaptive_ofb.sigma", {6620}},
      {"bounded_adaptive_ofb.xi", {0.04}},
      {"dcal_ofb.k", {94.8683, 38.7298}},
      {"dcal_ofb.Gamma", {1.2, 3.36, 7.44, 19.33, 2.42}},
      {"pd_gravity.Kp", {9000, 1500}},
      {"pd_gravity.Kd", {600, 100}},
      {"pd_gravity.filter", {300, 300}},
      {"slotine_li.Lambda", {30, 30}},
      {"slotine_li.Kd", {300, 50}},
      {"slotine_li.Gamma", {1.2, 3.36, 7.44, 19.33, 2.42}},
  };
  return m;
}
const std::map<std::string, std::string>& example_choices() {
  static const std::map<std::string, std::string> m{{"slotine_li.velocity", "measured"}};
  return m;
}

std::string list_text(std::vector<double> v, int size) {
  if (v.empty()) v.assign(size, 0.0);
  std::vector<std::string> s;
  for (int i = 0; i < size; ++i)
    s.push_back(fmt::format("{:g}", v[std::min<std::size_t>(i, v.size() - 1)]));
  return "[" + join(s) + "]";
}

// "key: value  # unit: meaning" for one key of a type, the example or the default.
using Examples = std::map<std::string, std::vector<double>>;

std::string key_line(const std::string& type, const KeySpec& k, int dof, int params,
                     const Examples& examples) {
  const std::string id = type + "." + k.name;
  const auto ex = examples.find(id);
  const auto exc = example_choices().find(id);
  std::string name = k.name, value;
  if (k.kind == Kind::text && !k.required)  // optional text (a link name ...): shown, commented out
    return fmt::format("  # {}:  {}\n", k.name, k.meaning);
  if (k.kind == Kind::list && k.size == registry::Size::any &&
      !k.required)  // e.g. a URDF's armature
    return fmt::format("  # {}: [...]  [{}] {}\n", k.name, k.unit, k.meaning);
  if (k.kind == Kind::choice) {
    value = exc != example_choices().end() ? exc->second : k.default_choice;
  } else if (k.kind == Kind::flag) {
    value = k.default_flag ? "true" : "false";
  } else if (k.kind == Kind::box) {
    value = "none";
  } else if (ex != examples.end()) {
    if (k.degrees) name += "_deg";
    value = k.kind == Kind::number ? fmt::format("{:g}", ex->second.at(0))
                                   : list_text(ex->second, k.entries(dof, params));
  } else if (k.kind == Kind::number && !k.default_value.empty()) {
    value = fmt::format("{:g}", k.default_value[0]);
  } else if (k.kind == Kind::list) {
    value = list_text(k.default_value, k.entries(dof, params));
  }
  if (value.empty() || (k.required && ex == examples.end() && exc == example_choices().end()))
    throw InputError("armctl init",
                     fmt::format("{} '{}' has a required key '{}' with no example value; "
                                 "write that scenario by hand (armctl describe {})",
                                 "type", type, k.name, type));
  const std::string unit = k.degrees ? "deg" : k.unit;
  const int pad = std::max(2, 26 - static_cast<int>(name.size() + value.size()));
  return fmt::format("  {}: {}{}# {}{}{}\n", name, value, std::string(pad, ' '),
                     unit.empty() || unit == "-" ? "" : "[" + unit + "] ", k.meaning,
                     k.required ? "" : " (default " + k.default_text() + ")");
}

template <typename E>
std::string section(const char* name, const E& e, int dof, int params, const Examples& ex,
                    const std::string& fixed_lines = "") {
  const int pad = std::max(2, 22 - static_cast<int>(e.name.size()));
  std::string s =
      fmt::format("{}:\n  type: {}{}# {}\n", name, e.name, std::string(pad, ' '), e.description);
  s += fixed_lines;
  for (const auto& k : e.keys)
    if (fixed_lines.find("  " + k.name + ":") == std::string::npos)
      s += key_line(e.name, k, dof, params, ex);
  return s;
}

bool is_urdf_file(const std::string& robot) {
  return robot.size() > 5 && robot.substr(robot.size() - 5) == ".urdf";
}

// A URDF arm: qd swings over [mid - amp, mid + amp] about the middle of each joint's limits, amp =
// 20 deg or less (the swing at most 40 % of a joint's range), at 1 rad/s, so the scenario stays
// inside the limits of any arm. qd = offset + amp (1 - cos): offset = mid - amp.
void urdf_trajectory(const std::string& file, Examples& ex) {
  const model::ChainDescription chain = model::load_urdf(file);
  std::vector<double> offset, amplitude, omega;
  for (const auto& j : chain.joints) {
    const double mid = j.limited() ? 0.5 * (j.lower + j.upper) : 0.0;
    const double amp =
        j.limited() ? std::min(20.0, 0.2 * (j.upper - j.lower) * 180.0 / M_PI) : 20.0;
    offset.push_back(mid * 180.0 / M_PI - amp);
    amplitude.push_back(amp);
    omega.push_back(1.0);
  }
  ex["cosine.offset"] = offset;
  ex["cosine.amplitude"] = amplitude;
  ex["cosine.omega"] = omega;
}

}  // namespace

std::string init_scenario(const InitRequest& rq) {
  const bool urdf = is_urdf_file(rq.robot);
  const auto& robot = registry::robots().find(urdf ? "urdf" : rq.robot, "--robot");
  const auto& controller = registry::controllers().find(rq.controller, "--controller");
  const auto& trajectory = registry::trajectories().find("cosine", "trajectory.type");
  Examples ex = examples();
  registry::ParameterSet robot_params;
  std::string robot_lines;
  if (urdf) {
    const std::string file = std::filesystem::absolute(rq.robot).lexically_normal().string();
    robot_params.set("file", file);
    robot_lines = fmt::format("  file: {}  # [-] relative to this file when not absolute\n", file);
    urdf_trajectory(file, ex);
  } else if (robot.name == "urdf") {
    throw InputError("--robot urdf", "give the URDF file itself: armctl init --robot FILE.urdf");
  }
  const auto arm = registry::build_robot(robot.name, robot_params);
  const int n = arm->dof(), r = arm->num_params();
  std::string s = fmt::format(
      "# Written by `armctl init --robot {} --controller {}`. Runnable as it is:\n"
      "#   armctl run this.yaml --out runs/my-scenario\n"
      "# Every key is listed with its unit and meaning (armctl describe TYPE; docs/scenario.md);\n"
      "# keys marked (default ...) may be left out. The values are {}, started on the\n"
      "# trajectory (zero initial error); they are a start for tuning, not a tuned design.\n"
      "name: my-scenario\n"
      "description: {} on the {} arm, started on the desired trajectory\n",
      rq.robot, controller.name,
      urdf ? "example gains of the paper's case study (Section 6)"
           : "the paper's case study (Section 6)",
      controller.name, urdf ? std::filesystem::path(rq.robot).stem().string() : robot.name);
  s += section("robot", robot, n, r, ex, robot_lines);
  s += section("trajectory", trajectory, n, r, ex);
  s += section("controller", controller, n, r, ex);
  const Vec efforts = arm->effort_limits();
  if (efforts.size() != n)
    s +=
        fmt::format("limits:\n  tau_max: {}        # [N m] torque bound of each joint (16)\n",
                    list_text(n == 2 ? std::vector<double>{150, 35} : std::vector<double>{100}, n));
  else
    s += "# limits: tau_max defaults to the URDF's joint efforts (the resolved scenario says so)\n";
  // cosine: qd(0) = offset (qd = offset + amplitude (1 - cos)), so q(0) = offset is zero initial error.
  const std::vector<double>& q0 = ex.at("cosine.offset");
  s += fmt::format(
      "initial:\n  q_deg: {}          # [deg] q(0); here = qd(0), zero initial error\n"
      "  qdot: {}             # [rad/s] q'(0)\n",
      list_text(q0, n), list_text({}, n));
  s += "simulation:\n"
       "  mode: continuous          # continuous | sampled (docs/simulation.md)\n"
       "  duration: 20              # [s]\n"
       "  integrator: dopri5        # dopri5 | cvode_bdf\n"
       "  rtol: 1.0e-8\n"
       "  atol: 1.0e-10\n"
       "  settle_after: 6           # [s] the claim window starts here\n"
       "  settle_band: 0.001        # [rad] claimed tracking accuracy\n";
  return s;
}

std::string list_types() {
  std::string s;
  auto block = [&](const char* title, const auto& reg) {
    s += fmt::format("{}:\n", title);
    for (const auto& e : reg.entries()) s += fmt::format("  {:<22} {}\n", e.name, e.description);
  };
  block("robot types (robot.type)", registry::robots());
  block("trajectory types (trajectory.type)", registry::trajectories());
  block("controllers (controller.type)", registry::controllers());
  block("tuning constraints (tuning.constraints)", tuning::constraints());
  s += "Keys of one: armctl describe NAME\n";
  return s;
}

std::string describe_type(const std::string& name) {
  auto one = [&](const char* section, const auto& reg) -> std::string {
    const auto* e = reg.get(name);
    if (!e) return {};
    return fmt::format("{}.type: {}\n  {}\nkeys:\n", section, e->name, e->description) +
           (e->keys.empty() ? std::string("    (none)\n") : registry::describe_keys(e->keys));
  };
  std::string s = one("robot", registry::robots()) + one("trajectory", registry::trajectories()) +
                  one("controller", registry::controllers()) +
                  one("tuning.constraints", tuning::constraints());
  if (!s.empty()) return s;
  std::vector<std::string> known;
  for (const auto& v : {registry::robots().names(), registry::trajectories().names(),
                        registry::controllers().names(), tuning::constraints().names()})
    known.insert(known.end(), v.begin(), v.end());
  throw InputError("armctl describe " + name,
                   "no such type" + did_you_mean(name, known) + "; known: " + join(known));
}

}  // namespace armctl::app

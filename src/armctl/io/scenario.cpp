#include "armctl/io/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include <fmt/format.h>

#include "armctl/error.hpp"
#include "armctl/io/builders.hpp"
#include "armctl/io/enum_names.hpp"
#include "armctl/io/files.hpp"
#include "armctl/io/limits.hpp"
#include "armctl/io/plant_section.hpp"
#include "armctl/io/yaml_reader.hpp"

namespace armctl::io {

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Node doc = load_yaml_file(path);
  if (!doc.IsMap())
    throw InputError(path, "expected a mapping at the top level (robot:, controller:, ...)");
  for (const auto& o : overrides) apply_override(doc, o);
  if (!overrides.empty()) check_yaml_tree(doc, path + " (with --set)");
  return build_scenario(doc, path);
}

namespace {

// `name:`, else the file name without .yaml.
std::string read_name(YamlReader& root, const YAML::Node& doc, const std::string& label) {
  root.skip("name");
  if (root.has("name")) {
    if (!doc["name"].IsScalar())
      root.fail("name", "expected a name (letters, digits, '.', '_', '-')");
    const std::string name = doc["name"].Scalar();
    if (const auto why = unsafe_name_reason(name)) root.fail("name", *why);
    return name;
  }
  const auto slash = label.find_last_of('/');
  std::string base = label.substr(slash == std::string::npos ? 0 : slash + 1);
  if (base.size() > 5 && base.substr(base.size() - 5) == ".yaml") base.resize(base.size() - 5);
  if (const auto why = unsafe_name_reason(base))
    throw InputError(
        label, "the file name cannot serve as the run name (" + *why + "); give name: in the file");
  return base;
}

void read_limits(YamlReader& limits, Scenario& sc) {
  const int n = sc.robot->dof(), r = sc.robot->num_params();
  const Vec efforts = sc.robot->effort_limits();  // a URDF's joint efforts, if it states them
  limits.skip("tau_max_from");                    // written below; accepted when read back
  if (!limits.has("tau_max") && efforts.size() == n) {
    sc.tau_max = limits.list("tau_max", n, Eigen::VectorXd(efforts), Sign::positive);
    limits.note("tau_max_from", "robot: the joint efforts of its description");
  } else {
    sc.tau_max = limits.list("tau_max", n, Sign::positive);
  }
  if (limits.has("theta_max"))
    sc.theta_max = limits.list("theta_max", r, Sign::positive);
  else
    limits.skip("theta_max");
  const Vec& g_sup = sc.robot->gravity_bound();  // kept by the arm for the check
  for (int i = 0; i < n; ++i)
    if (!(sc.tau_max(i) > g_sup(i)))
      limits.fail("tau_max",
                  fmt::format("joint {}: tau_max = {:.6g} N m is not above sup |G_{}(q)| = {:.6g} "
                              "N m; the arm could not even hold itself (precondition of (16))",
                              i + 1, sc.tau_max(i), i + 1, g_sup(i)));
  limits.finish();
}

void read_initial(YamlReader& init, Scenario& sc) {
  const int n = sc.robot->dof();
  sc.initial.q = init.list("q", n, Sign::any, true);
  sc.initial.qdot = init.list("qdot", n, Eigen::VectorXd::Zero(n), Sign::any, true);
  init.finish();
}

// log.csv's size from its rows: every row has at least 8 numbers (t and one joint's q, qd, e, tau,
// tau_cmd, qdot, qd_dot), each of at least one character and a separator. A run whose log cannot
// fit under max_log_bytes even so is refused before it starts (the writer enforces the limit on
// the real size as it goes, io/log_csv.hpp).
void check_log_size(YamlReader& sim, double rows) {
  constexpr double kMinRowBytes = 8 * 2;
  const double bytes = rows * kMinRowBytes;
  if (!(bytes <= limit_value(kMaxLogBytes)))
    sim.fail("log_dt", fmt::format("{:.6g} log rows, at least {} bytes each: {}", rows,
                                   kMinRowBytes, limit_message(kMaxLogBytes, bytes)));
}

// The log's size, the samples and the sampled mode's steps, known before the run: refused (exit 2)
// when over their limits, before any time is spent. (Rows kept in memory are bounded where a run
// keeps them, app/run.cpp.)
void check_simulation_size(YamlReader& sim, simulation::SimulationOptions& o) {
  // Time resolution: t0 + k * log_dt must advance (doubles near duration resolve ~1e-16 relative).
  if (o.log_dt < 1e-12 * std::max(1.0, o.duration))
    sim.fail("log_dt",
             fmt::format("{:g} s is below the time resolution of a {:g} s run (1e-12 of it)",
                         o.log_dt, o.duration));
  if (o.mode == simulation::Mode::continuous) {
    check_log_size(sim, o.duration / o.log_dt);
    return;
  }
  const double samples = o.duration * o.rate_hz;
  enforce_limit(kMaxSamples, samples, sim.where("rate_hz"));
  if (samples < 1)
    sim.fail("rate_hz",
             fmt::format("{:g} Hz gives no controller sample in {:g} s", o.rate_hz, o.duration));
  const double steps = samples * o.substeps;
  if (steps > static_cast<double>(o.max_steps))
    sim.fail("max_steps",
             fmt::format("the run needs duration x rate_hz x substeps = {:.6g} plant steps, "
                         "over the step budget simulation.max_steps = {} (raise it there)",
                         steps, o.max_steps));
  const double per = o.log_dt * o.rate_hz;
  o.log_every = per >= 2147483647.0 ? 2147483647 : std::max(1, static_cast<int>(std::lround(per)));
  check_log_size(sim, samples / o.log_every);
}

// simulation: the solver settings and the metrics' settling window.
void read_simulation(YamlReader& sim, Scenario& sc) {
  simulation::SimulationOptions& o = sc.simulation;
  o.mode = sim.choice("mode", kModeNames, simulation::Mode::continuous);
  o.duration = sim.number("duration", 20.0, Sign::positive);
  o.integrator = sim.choice("integrator", kIntegratorNames, simulation::Integrator::dopri5);
  o.rtol = sim.number("rtol", 1e-8, Sign::positive);
  o.atol = sim.number("atol", 1e-10, Sign::positive);
  o.log_dt = sim.number("log_dt", 1e-3, Sign::positive);
  o.rate_hz = sim.number("rate_hz", 1000.0, Sign::positive);
  o.substeps = static_cast<int>(sim.integer("substeps", 1, 1, 1'000'000));
  o.max_qdot = sim.number("max_qdot", 100.0, Sign::positive);
  o.max_steps = sim.integer("max_steps", 5'000'000, 1, 1'000'000'000'000L);
  sc.metrics.settle_after = sim.number("settle_after", 6.0, Sign::non_negative);
  sc.metrics.settle_band = sim.number("settle_band", 1e-3, Sign::positive);
  if (o.log_dt > o.duration) sim.fail("log_dt", "must not exceed simulation.duration");
  check_simulation_size(sim, o);
  sim.finish();
}

void read_sensor(YamlReader& sen, Scenario& sc) {
  sc.sensor.counts_per_rev = sen.number("counts_per_rev", 0.0, Sign::non_negative);
  sc.sensor.noise_std = sen.number("noise_std", 0.0, Sign::non_negative);
  sc.sensor.delay_samples = static_cast<int>(sen.integer("delay_samples", 0, 0, 1'000'000));
  sc.sensor.seed =
      static_cast<std::uint64_t>(sen.integer("seed", 1, 0, std::numeric_limits<long>::max()));
  sen.finish();
  const bool sensor_effects =
      sc.sensor.counts_per_rev > 0 || sc.sensor.noise_std > 0 || sc.sensor.delay_samples > 0;
  if (sensor_effects && sc.simulation.mode != simulation::Mode::sampled)
    throw InputError(sc.file + ": sensor", "sensor effects need simulation.mode: sampled");
}

}  // namespace

// Sections are read in the order of the resolved tree (summary.json keeps that order).
Scenario build_scenario(const YAML::Node& doc_in, const std::string& label) {
  Scenario sc;
  sc.file = label;
  sc.source = YAML::Clone(doc_in);
  sc.resolved = Json::object();
  YamlReader root(sc.source, label, "", sc.resolved);
  sc.name = read_name(root, sc.source, label);
  sc.resolved["name"] = sc.name;

  auto robot = root.child("robot");
  sc.robot = build_robot(robot);
  auto traj = root.child("trajectory");
  const model::Manipulator::PositionLimits position_limits = sc.robot->position_limits();
  sc.trajectory = build_trajectory(traj, sc.robot->dof(), &position_limits);
  auto limits = root.section("limits");  // may be absent when the robot states its efforts
  read_limits(limits, sc);
  auto ctrl = root.child("controller");
  sc.controller = build_controller(ctrl, ControllerContext{sc.robot, sc.trajectory, sc.tau_max},
                                   &sc.controller_type, &sc.controller_parameters);
  auto init = root.child("initial");
  read_initial(init, sc);
  auto sim = root.section("simulation");
  read_simulation(sim, sc);
  auto sensor = root.section("sensor");
  read_sensor(sensor, sc);
  if (auto plant = root.optional_child("plant")) sc.plant = read_plant(*plant, sc);
  // Absent unless given: a scenario without it resolves (summary.json) as before the key existed.
  if (auto output = root.optional_child("output")) {
    sc.log_format = output->choice("log_format", kLogFormatNames, LogFormat::csv);
    output->finish();
  }

  // Sections other commands read; `run` leaves them alone.
  root.skip("tuning");
  root.skip("description");
  root.finish();

  sc.metrics.tau_max = sc.tau_max;
  sc.metrics.theta = sc.robot->theta();
  return sc;
}

namespace {

// `p` (relative to `from_dir`) relative to `to_dir`; absolute when there is no relative path.
std::string rebased(const std::string& p, const std::filesystem::path& from_dir,
                    const std::filesystem::path& to_dir) {
  namespace fs = std::filesystem;
  if (p.empty() || fs::path(p).is_absolute()) return p;
  const fs::path target = fs::weakly_canonical(fs::absolute(from_dir / p));
  const fs::path rel = target.lexically_relative(fs::weakly_canonical(fs::absolute(to_dir)));
  return rel.empty() ? target.string() : rel.string();
}

}  // namespace

YAML::Node rebase_file_references(const YAML::Node& doc, const std::string& scenario_file,
                                  const std::string& new_dir) {
  YAML::Node out = YAML::Clone(doc);
  const std::filesystem::path from_dir = std::filesystem::path(scenario_file).parent_path();
  for (const auto& [section, key] : {std::pair{"robot", "file"}, std::pair{"plant", "model"}}) {
    if (!out[section] || !out[section].IsMap()) continue;
    YAML::Node v = out[section][key];
    if (v && v.IsScalar()) out[section][key] = rebased(v.Scalar(), from_dir, new_dir);
  }
  return out;
}

}  // namespace armctl::io

#include "armctl/io/run.hpp"

#include <fmt/format.h>

#include "armctl/io/files.hpp"
#include "armctl/io/log_csv.hpp"
#include "armctl/version.hpp"

namespace armctl::io {

RunResult run_scenario(const Scenario& sc) { return run_scenario(sc, *sc.robot); }

RunResult run_scenario(const Scenario& sc, const model::Manipulator& plant) {
  RunResult r;
  r.log = simulation::simulate(plant, *sc.controller, *sc.trajectory, sc.initial, sc.simulation,
                               sc.sensor, &r.stats);
  if (r.log.rows() > 0) {
    analysis::MetricsOptions mo = sc.metrics;
    mo.theta = plant.theta();
    r.metrics = analysis::compute_metrics(r.log, mo);
  }
  return r;
}

namespace {
Json optional_number(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }
}  // namespace

Json metrics_json(const analysis::Metrics& m, const std::vector<std::string>& names) {
  Json j = Json::object();
  Json joints = Json::array();
  for (const auto& jm : m.joints) {
    joints.push_back({{"max_abs_e_after", jm.max_abs_e_after},
                      {"settling_time", optional_number(jm.settling_time)},
                      {"rms_e_after", jm.rms_e_after},
                      {"peak_tau", jm.peak_tau},
                      {"peak_tau_cmd", jm.peak_tau_cmd},
                      {"saturated_fraction", jm.saturated_fraction}});
  }
  j["joints"] = joints;
  j["within_band_after"] = m.within_band_after;
  j["settled_before"] = m.settled_before;
  j["t_end"] = m.t_end;
  if (m.theta_hat_final) {
    const auto& th = *m.theta_hat_final;
    j["theta_hat_final"] = std::vector<double>(th.data(), th.data() + th.size());
    if (names.size() == static_cast<std::size_t>(th.size())) j["theta_names"] = names;
  }
  j["param_error"] = optional_number(m.param_error);
  return j;
}

Json summary_json(const Scenario& sc, const RunResult& run) {
  Json j = Json::object();
  j["status"] = simulation::to_string(run.log.status);
  if (run.log.status != simulation::Status::ok) {
    j["message"] = run.log.message;
    j["t_failure"] = run.log.t_failure;
  }
  j["metrics"] = run.log.rows() ? metrics_json(run.metrics, sc.robot->param_names()) : Json(nullptr);
  const auto& th = sc.robot->theta();
  j["theta_true"] = std::vector<double>(th.data(), th.data() + th.size());
  j["settle_after"] = sc.metrics.settle_after;
  j["settle_band"] = sc.metrics.settle_band;
  j["stats"] = {{"wall_s", run.stats.wall_s},
                {"rhs_evals", run.stats.rhs_evals},
                {"steps", run.stats.steps},
                {"rows", run.log.rows()}};
  j["scenario"] = sc.resolved;
  j["scenario_file"] = sc.file;
  j["version"] = kVersion;
  j["git_revision"] = kGitRevision;
  return j;
}

void write_run_dir(const std::string& dir, const Scenario& sc, const RunResult& run) {
  ensure_directory(dir);
  write_log_csv(run.log, dir + "/log.csv");
  const Json s = summary_json(sc, run);
  write_file_atomically(dir + "/summary.json", [&](std::ostream& out) { out << s.dump(2) << '\n'; });
}

std::string human_summary(const Scenario& sc, const RunResult& run) {
  std::string out = fmt::format("{}: {} ({} mode, {:.3g} s simulated in {:.3g} s wall)\n", sc.name,
                                simulation::to_string(run.log.status),
                                sc.simulation.mode == simulation::Mode::sampled ? "sampled" : "continuous",
                                run.log.rows() ? run.log.t(run.log.rows() - 1) - sc.simulation.t0 : 0.0,
                                run.stats.wall_s);
  if (run.log.status != simulation::Status::ok) out += "  " + run.log.message + "\n";
  if (!run.log.rows()) return out;
  const auto& m = run.metrics;
  out += fmt::format("  {:>5} {:>16} {:>12} {:>12} {:>10} {:>12} {:>9}\n", "joint",
                     fmt::format("max|e| t>={:g}s", sc.metrics.settle_after), "settling[s]",
                     "rms e", "peak tau", "peak tau_cmd", "sat.frac");
  for (std::size_t i = 0; i < m.joints.size(); ++i) {
    const auto& j = m.joints[i];
    out += fmt::format("  {:>5} {:>16.4e} {:>12} {:>12.3e} {:>10.2f} {:>12.2f} {:>9.3f}\n", i + 1,
                       j.max_abs_e_after,
                       j.settling_time ? fmt::format("{:.3f}", *j.settling_time) : "never",
                       j.rms_e_after, j.peak_tau, j.peak_tau_cmd, j.saturated_fraction);
  }
  out += fmt::format("  band {:g} rad after {:g} s: {}", sc.metrics.settle_band,
                     sc.metrics.settle_after, m.within_band_after ? "met" : "NOT met");
  if (m.param_error) out += fmt::format("; ||theta - theta_hat(T)|| = {:.4g}", *m.param_error);
  out += "\n";
  return out;
}

}  // namespace armctl::io

#include "armctl/app/run.hpp"

#include <fmt/format.h>

#include "armctl/app/check.hpp"
#include "armctl/io/enum_names.hpp"
#include "armctl/io/files.hpp"

namespace armctl::app {

RunResult run_scenario(const io::Scenario& sc) {
  if (!sc.plant) return run_scenario(sc, *sc.robot);
  RunResult r;
  r.log = simulation::simulate(*sc.plant, *sc.controller, *sc.trajectory, sc.initial, sc.simulation,
                               sc.sensor, &r.stats);
  if (r.log.rows() > 0) {
    analysis::MetricsOptions mo = sc.metrics;  // theta_hat against the plant's theta, when known
    if (const auto theta = sc.plant->final_theta()) mo.theta = *theta;
    r.metrics = analysis::compute_metrics(r.log, mo);
  }
  return r;
}

RunResult run_scenario(const io::Scenario& sc, const model::Manipulator& plant) {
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

std::string joint_table(const io::Scenario& sc, const analysis::Metrics& m) {
  std::string out = fmt::format("  {:>5} {:>16} {:>12} {:>12} {:>10} {:>12} {:>9}\n", "joint",
                                fmt::format("max|e| t>={:g}s", sc.metrics.settle_after),
                                "settling[s]", "rms e", "peak tau", "peak tau_cmd", "sat.frac");
  for (std::size_t i = 0; i < m.joints.size(); ++i) {
    const auto& j = m.joints[i];
    out += fmt::format("  {:>5} {:>16.4e} {:>12} {:>12.3e} {:>10.2f} {:>12.2f} {:>9.3f}\n", i + 1,
                       j.max_abs_e_after,
                       j.settling_time ? fmt::format("{:.3f}", *j.settling_time) : "never",
                       j.rms_e_after, j.peak_tau, j.peak_tau_cmd, j.saturated_fraction);
  }
  return out;
}

}  // namespace

std::string human_summary(const io::Scenario& sc, const RunResult& run) {
  std::string out = fmt::format(
      "{}: {} ({} mode, {:.3g} s simulated in {:.3g} s wall)\n", sc.name,
      simulation::to_string(run.log.status), io::to_string(sc.simulation.mode),
      run.log.rows() ? run.log.t(run.log.rows() - 1) - sc.simulation.t0 : 0.0, run.stats.wall_s);
  if (run.log.status != simulation::Status::ok) out += "  " + run.log.message + "\n";
  if (!run.log.rows()) return out;
  const auto& m = run.metrics;
  out += joint_table(sc, m);
  out += fmt::format("  band {:g} rad after {:g} s: {}", sc.metrics.settle_band,
                     sc.metrics.settle_after, m.within_band_after ? "met" : "NOT met");
  if (m.param_error) out += fmt::format("; ||theta - theta_hat(T)|| = {:.4g}", *m.param_error);
  out += "\n";
  return out;
}

RunOutcome run_file(const RunRequest& rq, std::ostream* warnings) {
  RunOutcome o{io::load_scenario(rq.scenario, rq.overrides), {}, {}, {}};
  // Admissibility: warn, never refuse. The model part (~40 ms on the paper's arm) is cached per
  // arm + trajectory (check_scenario_cached); `armctl check` always computes it afresh.
  o.admissibility_failures =
      analysis::failure_summary(check_scenario_cached(o.scenario, default_cache_dir()));
  if (warnings && !o.admissibility_failures.empty())
    *warnings << "armctl: warning: outside the paper's guarantees, fails "
              << o.admissibility_failures << " (see armctl check)\n";
  // name: a safe path component
  o.out_dir = rq.out_dir.empty() ? "runs/" + o.scenario.name : rq.out_dir;
  io::ensure_directory(o.out_dir);    // fail on a bad --out before spending the simulation
  const io::DirLock lock(o.out_dir);  // a second writer is refused until this run has written
  o.result = run_scenario(o.scenario);
  io::write_run_dir(o.out_dir, o.scenario, o.result);
  return o;
}

}  // namespace armctl::app

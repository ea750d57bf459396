#include "armctl/app/run.hpp"

#include <future>

#include <fmt/format.h>

#include "armctl/app/check.hpp"
#include "armctl/io/enum_names.hpp"
#include "armctl/io/files.hpp"
#include "armctl/io/limits.hpp"
#include "armctl/io/log_csv.hpp"
#include "armctl/io/run_dir.hpp"

namespace armctl::app {

namespace {

// The metrics' options of a run on `plant` (null: the nominal robot): theta_hat against the
// plant's theta, when known.
analysis::MetricsOptions metrics_options(const io::Scenario& sc, const simulation::Plant* plant) {
  analysis::MetricsOptions mo = sc.metrics;
  if (!plant)
    mo.theta = sc.robot->theta();
  else if (const auto theta = plant->final_theta())
    mo.theta = *theta;
  return mo;
}
analysis::MetricsOptions metrics_options(const io::Scenario& sc) {
  return metrics_options(sc, sc.plant.get());
}

// A run kept in memory holds every row: bounded by max_log_rows (io/limits.hpp) before it starts.
void check_rows_in_memory(const io::Scenario& sc) {
  io::enforce_limit(io::kMaxLogRows,
                    static_cast<double>(simulation::expected_log_rows(sc.simulation)),
                    sc.file + ": simulation.log_dt");
}

// Runs `sc` on `plant` (or its plant section) into `sink`.
template <class Plant>
void simulate_scenario(const io::Scenario& sc, const Plant& plant, simulation::LogSink& sink,
                       simulation::RunStats& stats, const simulation::StopFlag* stop = nullptr) {
  simulation::simulate_into(plant, *sc.controller, *sc.trajectory, sc.initial, sc.simulation,
                            sc.sensor, sink, &stats, stop);
}

// Keeps a streamed run's columns and end in the result's log, no rows.
class LogOutline final : public simulation::LogSink {
 public:
  explicit LogOutline(simulation::Log& log) : log_(log) {}
  void begin(const simulation::LogLayout& layout, std::size_t) override { log_.begin(layout, 0); }
  void row(const double*) override {}
  void end(const simulation::LogEnd& how) override { log_.end(how); }

 private:
  simulation::Log& log_;
};

}  // namespace

RunResult run_scenario(const io::Scenario& sc, const simulation::StopFlag* stop) {
  check_rows_in_memory(sc);
  RunResult r;
  if (sc.plant)
    simulate_scenario(sc, *sc.plant, r.log, r.stats, stop);
  else
    simulate_scenario(sc, *sc.robot, r.log, r.stats, stop);
  if (r.log.rows() > 0) r.metrics = analysis::compute_metrics(r.log, metrics_options(sc));
  return r;
}

RunResult run_scenario(const io::Scenario& sc, const simulation::Plant& plant) {
  check_rows_in_memory(sc);
  RunResult r;
  simulate_scenario(sc, plant, r.log, r.stats);
  if (r.log.rows() > 0) r.metrics = analysis::compute_metrics(r.log, metrics_options(sc, &plant));
  return r;
}

RunResult run_scenario(const io::Scenario& sc, const model::Manipulator& plant) {
  check_rows_in_memory(sc);
  RunResult r;
  simulate_scenario(sc, plant, r.log, r.stats);
  if (r.log.rows() > 0) {
    analysis::MetricsOptions mo = sc.metrics;
    mo.theta = plant.theta();
    r.metrics = analysis::compute_metrics(r.log, mo);
  }
  return r;
}

namespace {

// Runs `sc` with its rows going to the metrics and to `csv` (when given), none kept.
RunResult run_without_rows(const io::Scenario& sc, simulation::LogSink* csv,
                           const simulation::StopFlag* stop) {
  RunResult r;
  analysis::MetricsAccumulator metrics(metrics_options(sc));
  LogOutline outline(r.log);
  std::vector<simulation::LogSink*> sinks{&metrics, &outline};
  if (csv) sinks.insert(sinks.begin(), csv);
  simulation::TeeSink sink(sinks);
  if (sc.plant)
    simulate_scenario(sc, *sc.plant, sink, r.stats, stop);
  else
    simulate_scenario(sc, *sc.robot, sink, r.stats, stop);
  if (metrics.rows() > 0) r.metrics = metrics.metrics();
  return r;
}

}  // namespace

RunResult run_scenario_streamed(const io::Scenario& sc, simulation::LogSink& logs,
                                const simulation::StopFlag* stop) {
  return run_without_rows(sc, &logs, stop);
}

RunResult run_scenario_metrics(const io::Scenario& sc) {
  return run_without_rows(sc, nullptr, nullptr);
}

RunResult run_into_dir(const std::string& dir, const io::Scenario& sc,
                       const simulation::StopFlag* stop) {
  io::ensure_directory(dir);    // fail on a bad directory before spending the simulation
  const io::DirLock lock(dir);  // a second writer is refused until this run has written
  // The log (log.csv and/or log.npy) streams into temporary files as the loop runs (no rows kept
  // in memory); they get their names only once the run is over and summary.json follows
  // (io/run_dir.hpp).
  io::RunLogFiles logs(dir, sc.log_format);
  RunResult r = run_scenario_streamed(sc, logs, stop);  // Interrupted: temporaries removed
  io::finish_run_dir(dir, sc, r, logs);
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
  std::string out =
      fmt::format("{}: {} ({} mode, {:.3g} s simulated in {:.3g} s wall)\n", sc.name,
                  simulation::to_string(run.log.status), io::to_string(sc.simulation.mode),
                  run.stats.rows ? run.metrics.t_end - sc.simulation.t0 : 0.0, run.stats.wall_s);
  if (run.log.status != simulation::Status::ok) out += "  " + run.log.message + "\n";
  if (!run.stats.rows) return out;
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
  // Admissibility: warn, never refuse. The warning's own cheap estimate (warning_report: a few
  // percent of a run), the quick one of `armctl check --quick` when a verdict is near its edge. The
  // model part is cached per arm + trajectory + budget; `armctl check` always computes it afresh.
  // The check runs on its own thread beside the simulation (both read the scenario's const
  // objects only); its warning is printed once both are done. A run that throws waits for the
  // check (the future's destructor) and drops its result.
  analysis::AdmissibilityOptions base;
  base.constants.stop = base.trajectory.stop = rq.interrupt;
  std::future<WarningReport> check = std::async(
      std::launch::async, [&] { return warning_report(o.scenario, default_cache_dir(), base); });
  // name: a safe path component
  o.out_dir = rq.out_dir.empty() ? "runs/" + o.scenario.name : rq.out_dir;
  o.result = run_into_dir(o.out_dir, o.scenario, rq.interrupt);
  const WarningReport w = check.get();
  o.admissibility_failures = analysis::failure_summary(w.report);
  if (warnings && !o.admissibility_failures.empty())
    *warnings << "armctl: warning: outside the paper's guarantees by " << w.estimate << ", fails "
              << o.admissibility_failures << " (the full estimate: armctl check)\n";
  return o;
}

}  // namespace armctl::app

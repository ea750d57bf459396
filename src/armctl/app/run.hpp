#pragma once
/// @file
/// One scenario, run: simulate it and measure it (RunResult); the terminal summary of a run; and
/// the `armctl run` workflow (warn on failed admissibility, run, write the run directory).
/// Thread safety: the functions read the const scenario only; runs of one scenario may go on in
/// several threads at once (run_file: each into its own output directory).
#include <ostream>
#include <string>
#include <vector>

#include "armctl/io/log_csv.hpp"
#include "armctl/io/run_dir.hpp"
#include "armctl/io/scenario.hpp"

namespace armctl::app {

using io::RunResult;

/// Simulates `sc` (on its plant section when it has one) into memory and measures the log.
/// A divergence is not an exception: the result's log has status diverged and the rows so far.
/// @param sc    a loaded scenario
/// @param stop  when not null and set during the run: armctl::Interrupted (simulation::StopFlag)
/// @throws InputError when the log would exceed max_log_rows (io/limits.hpp)
/// @throws armctl::Interrupted when `stop` is set
RunResult run_scenario(const io::Scenario& sc, const simulation::StopFlag* stop = nullptr);
/// Same, but the plant may differ from the scenario's robot (robust tuning's perturbed arms). The
/// scenario's plant section, if any, is not used: pass a simulation::Plant for that.
RunResult run_scenario(const io::Scenario& sc, const model::Manipulator& plant);
/// Same on a plant in place of the scenario's own (robust tuning's perturbed copies of its plant
/// section); theta_hat is measured against the plant's final_theta() when it has one.
RunResult run_scenario(const io::Scenario& sc, const simulation::Plant& plant);

/// The same without keeping the rows: they stream into `logs` (an io::LogCsvWriter or
/// io::RunLogFiles, not committed here) and into the
/// metrics accumulator; the result's log has the columns and status only (stats.rows counts the
/// rows). Not bounded by max_log_rows.
/// @throws armctl::Interrupted when `stop` is set (`logs` is then left uncommitted)
RunResult run_scenario_streamed(const io::Scenario& sc, simulation::LogSink& logs,
                                const simulation::StopFlag* stop = nullptr);
/// The same with the rows going to the metrics only (sweep tasks): no log kept or written.
RunResult run_scenario_metrics(const io::Scenario& sc);
/// A run directory, streamed: DIR/log.csv and/or log.npy + log.columns.json (output.log_format),
/// summary.json and manifest.json (DIR made if missing,
/// locked against a second writer while this one writes; compare's runs, `armctl run`).
/// @throws InputError for an unusable DIR or a limit reached while writing (nothing is left
///         under a final name)
/// @throws armctl::Interrupted when `stop` is set (the streamed log files are removed)
RunResult run_into_dir(const std::string& dir, const io::Scenario& sc,
                       const simulation::StopFlag* stop = nullptr);

/// A few lines for the terminal.
std::string human_summary(const io::Scenario& sc, const RunResult& run);

/// What `armctl run` is asked.
struct RunRequest {
  std::string scenario;                             ///< file
  std::vector<std::string> overrides;               ///< --set key.path=value
  std::string out_dir;                              ///< default: `runs/<scenario name>`
  const simulation::StopFlag* interrupt = nullptr;  ///< set: the run ends, nothing is written
};
/// What `armctl run` did.
struct RunOutcome {
  io::Scenario scenario;  ///< as loaded, overrides applied
  RunResult result;       ///< the log's columns and status (no rows: they went to log.csv)
  std::string out_dir;    ///< where log.csv and summary.json were written
  /// failure_summary of the warning's estimate (app::warning_report: its cheap one, or near a
  /// verdict's edge that of `armctl check --quick`); empty if all hold
  std::string admissibility_failures;
  /// The run stopped early (summary.json's status is "diverged").
  bool diverged() const { return result.log.status != simulation::Status::ok; }
};
/// Loads, checks (warning written to `warnings`, never a refusal), runs and writes OUT_DIR.
/// InputError on bad input, before any simulation when the output directory cannot be made.
/// @throws InputError on bad input (exit code 2)
/// @throws armctl::Interrupted when request.interrupt is set: nothing is written (a log.csv or
///         summary.json of an earlier run in OUT_DIR stays as it was)
RunOutcome run_file(const RunRequest& request, std::ostream* warnings = nullptr);

}  // namespace armctl::app

#pragma once
// One scenario, run: simulate it and measure it (RunResult); the terminal summary of a run; and
// the `armctl run` workflow (warn on failed admissibility, run, write the run directory).
#include <ostream>
#include <string>
#include <vector>

#include "armctl/io/log_csv.hpp"
#include "armctl/io/run_dir.hpp"
#include "armctl/io/scenario.hpp"

namespace armctl::app {

using io::RunResult;

RunResult run_scenario(const io::Scenario& sc);
// Same, but the plant may differ from the scenario's robot (robust tuning's perturbed arms). The
// scenario's plant section, if any, is not used: pass a simulation::Plant for that.
RunResult run_scenario(const io::Scenario& sc, const model::Manipulator& plant);
// Same on a plant in place of the scenario's own (robust tuning's perturbed copies of its plant
// section); theta_hat is measured against the plant's final_theta() when it has one.
RunResult run_scenario(const io::Scenario& sc, const simulation::Plant& plant);

// The same without keeping the rows: they stream into `csv` (not committed here) and into the
// metrics accumulator; the result's log has the columns and status only (stats.rows counts the
// rows). Not bounded by max_log_rows.
RunResult run_scenario_streamed(const io::Scenario& sc, io::LogCsvWriter& csv);
// The same with the rows going to the metrics only (sweep tasks): no log kept or written.
RunResult run_scenario_metrics(const io::Scenario& sc);
// A run directory, streamed: DIR/log.csv, summary.json and manifest.json (DIR made if missing,
// locked against a second writer while this one writes). InputError for an unusable DIR.
RunResult run_into_dir(const std::string& dir, const io::Scenario& sc);

// A few lines for the terminal.
std::string human_summary(const io::Scenario& sc, const RunResult& run);

struct RunRequest {
  std::string scenario;                // file
  std::vector<std::string> overrides;  // --set key.path=value
  std::string out_dir;                 // default: runs/<scenario name>
};
struct RunOutcome {
  io::Scenario scenario;
  RunResult result;
  std::string out_dir;
  std::string admissibility_failures;  // failure_summary of `armctl check`; empty if all hold
  bool diverged() const { return result.log.status != simulation::Status::ok; }
};
// Loads, checks (warning written to `warnings`, never a refusal), runs and writes OUT_DIR.
// InputError on bad input, before any simulation when the output directory cannot be made.
RunOutcome run_file(const RunRequest& request, std::ostream* warnings = nullptr);

}  // namespace armctl::app

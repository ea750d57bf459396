#pragma once
/// @file
/// A run directory: the log, DIR/summary.json (status, metrics, the fully resolved scenario,
/// version) and DIR/manifest.json, written atomically by `armctl run`, read back by `armctl plot`.
/// The log is DIR/log.csv (io/log_csv.hpp), DIR/log.npy with DIR/log.columns.json (io/log_npy.hpp),
/// or both, as the scenario's output.log_format says.
#include <optional>
#include <string>
#include <vector>

#include "armctl/analysis/metrics.hpp"
#include "armctl/io/log_csv.hpp"
#include "armctl/io/log_npy.hpp"
#include "armctl/io/scenario.hpp"
#include "armctl/json.hpp"
#include "armctl/simulation/log.hpp"
#include "armctl/simulation/simulator.hpp"

namespace armctl::io {

/// What one run of a scenario gives.
struct RunResult {
  /// The rows when the run kept them (app::run_scenario); a streamed run's (`armctl run`) has its
  /// columns, status and message only. stats.rows counts the rows either way.
  simulation::Log log;
  analysis::Metrics metrics;   ///< meaningful when stats.rows > 0
  simulation::RunStats stats;  ///< rows, steps, wall time of the run
};

/// What summary.json holds for `run` of `sc`: scenario, resolved sections, status, metrics, run
/// statistics, version (docs/simulation.md).
Json summary_json(const Scenario& sc, const RunResult& run);
/// The log files of a run directory being written, as `format` asks (log.csv, log.npy, both):
/// one sink that hands each row to every writer. Nothing has its final name until
/// finish_run_dir(); destroyed before (an exception, Ctrl-C) it leaves no file behind.
class RunLogFiles final : public simulation::LogSink {
 public:
  /// Opens the temporaries in DIR (which must exist).
  /// @throws InputError naming a file that cannot be made
  RunLogFiles(const std::string& dir, LogFormat format);
  void begin(const simulation::LogLayout& layout, std::size_t expected_rows) override;
  void row(const double* values) override;
  void end(const simulation::LogEnd& how) override;
  /// Commits the logs (and writes log.columns.json beside log.npy); their names and digests.
  std::vector<FileDigest> commit();
  /// The file names of `format`'s log, in the order the manifest lists them.
  static std::vector<std::string> files(LogFormat format);

 private:
  std::string dir_;
  std::unique_ptr<LogCsvWriter> csv_;
  std::unique_ptr<LogNpyWriter> npy_;
};

/// Writes DIR's log (as sc.log_format says) and DIR/summary.json; creates DIR.
/// @throws InputError when DIR cannot be made or a file cannot be written (nothing half-written
///         under a final name)
void write_run_dir(const std::string& dir, const Scenario& sc, const RunResult& run);
/// The same for a run whose log was streamed into `logs`: marks DIR incomplete, commits the log,
/// removes a log of another format an earlier run left, writes summary.json and the manifest
/// (with the hashes the writers took while writing).
void finish_run_dir(const std::string& dir, const Scenario& sc, const RunResult& run,
                    RunLogFiles& logs);

/// A run directory as the figures see it: its log, and what summary.json says (when present).
struct RunData {
  std::string dir;                 ///< the run directory
  std::string label;               ///< scenario name from summary.json, else the directory's name
  std::string log_path;            ///< dir/log.csv, or dir/log.npy when there is no log.csv
  bool log_is_csv = true;          ///< log_path is a log.csv (gnuplot can read it)
  simulation::Log log;             ///< the log as read (log.npy when present: the same numbers)
  std::vector<double> tau_max;     ///< scenario.limits.tau_max; empty: bounds not drawn
  std::vector<double> theta_true;  ///< empty: true values not drawn
  std::vector<std::string> theta_names;  ///< names of theta_true's entries
  std::optional<double> settle_band;     ///< rad, metrics.settle_band of the scenario
  std::optional<double> settle_after;    ///< s, metrics.settle_after of the scenario
  std::optional<control::VelocitySurrogate> velocity_surrogate;  ///< when the controller has one
  bool has_summary = false;  ///< summary.json was there and read
};
/// InputError (exit 2) if the log (log.csv or log.npy) is missing or lacks a column, or the files
/// differ from what manifest.json records; summary.json is optional.
RunData load_run_dir(const std::string& dir);

}  // namespace armctl::io

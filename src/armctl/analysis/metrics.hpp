#pragma once
/// @file
/// Tracking and torque figures of one run, computed from its log alone.
/// Thread safety: the functions are pure; an accumulator or tracker belongs to one run.
#include <optional>
#include <string>
#include <vector>

#include "armctl/json.hpp"
#include "armctl/simulation/log.hpp"
#include "armctl/types.hpp"

namespace armctl::analysis {

/// What the figures are measured against (the scenario's `metrics` section and limits).
struct MetricsOptions {
  double settle_after = 6.0;  ///< s: the paper's claim window starts here
  double settle_band = 1e-3;  ///< rad: the paper's claimed tracking accuracy
  Vec tau_max;                ///< N m per joint, for the saturation fraction
  ParamVec theta;             ///< true parameters, for ||theta - theta_hat|| (may be empty)
};

/// The figures of one joint; the one per-joint record of summary.json, compare.json and tune.json.
struct JointMetrics {
  double max_abs_e_after = 0;           ///< rad, max |e_i(t)| for t >= settle_after
  std::optional<double> settling_time;  ///< settling_time() below with the settle band
  double rms_e_after = 0;               ///< rad, RMS of e_i over t >= settle_after
  /// Torque figures: from the loop when the log has them (simulation::LoopTorque: every accepted
  /// solver step / every control sample), else from the logged rows.
  double peak_tau = 0;      ///< N m, max |tau_i| applied
  double peak_tau_cmd = 0;  ///< N m, max |tau_cmd_i| commanded
  /// fraction of time with |tau_cmd_i| > tau_max_i (rows: of instants)
  double saturated_fraction = 0;
};

/// The figures of a run (summary.json's "metrics").
struct Metrics {
  std::vector<JointMetrics> joints;         ///< one per joint
  std::optional<ParamVec> theta_hat_final;  ///< when the controller logs theta_hat
  std::optional<double> param_error;        ///< ||theta - theta_hat(T)||
  double t_end = 0;                         ///< s, the last logged instant
  bool within_band_after = false;           ///< every joint's max |e| after settle_after <= band
  bool settled_before = false;              ///< every joint settles no later than settle_after
};

/// The settling time, the one definition used by run, compare, reproduce and tune: the first
/// logged instant after which |e_i| stays inside the band (|e_i| <= band) up to the end of the log;
/// the first instant if it never leaves the band; none if it is outside at the last instant (or
/// the log is empty).
std::optional<double> settling_time(const simulation::Log& log, int joint, double band);
/// The arm's settling time: the slowest joint's; none if a joint never settles (or none given).
std::optional<double> slowest_settling(const std::vector<JointMetrics>& joints);

/// The metrics of a whole log: a loop over MetricsAccumulator.
/// @throws std::invalid_argument on an empty log
Metrics compute_metrics(const simulation::Log& log, const MetricsOptions& options);

/// settling_time() fed one row at a time: the rows' times and |e_i|.
class SettlingTracker {
 public:
  /// The next row: time t (s, increasing) and |e_i| (rad) against the band (rad).
  void add(double t, double abs_e, double band) {
    if (!any_) t_first_ = t, any_ = true;
    if (pending_) t_back_ = t, pending_ = false;  // the row after one outside the band
    if (abs_e > band) outside_ = pending_ = true;
  }
  /// settling_time() of the rows so far.
  std::optional<double> result() const {
    if (!any_ || pending_) return std::nullopt;
    return outside_ ? t_back_ : t_first_;
  }

 private:
  bool any_ = false, outside_ = false, pending_ = false;
  double t_first_ = 0.0, t_back_ = 0.0;
};

/// The metrics of a run as its rows go by (a LogSink: simulate_into() feeds it), so a run need
/// not keep its rows: what it holds is a few numbers per joint and the last row's theta_hat.
class MetricsAccumulator final : public simulation::LogSink {
 public:
  /// Measures against `options`.
  explicit MetricsAccumulator(MetricsOptions options) : o_(std::move(options)) {}
  void begin(const simulation::LogLayout& layout, std::size_t expected_rows) override;
  void row(const double* values) override;
  void end(const simulation::LogEnd& how) override;
  std::size_t rows() const { return rows_; }  ///< Rows seen so far.
  /// The metrics of the rows so far (the loop's torque figures once end() has been called);
  /// std::invalid_argument when there are none.
  Metrics metrics() const;

 private:
  struct Joint {
    double max_abs_e_after = 0, sum_sq = 0, peak_tau = 0, peak_tau_cmd = 0;
    std::size_t count_after = 0, saturated = 0;
    SettlingTracker settling;
  };
  MetricsOptions o_;
  simulation::LogLayout layout_;
  simulation::LoopTorque loop_torque_;
  std::vector<Joint> joints_;
  int col_theta_hat_ = -1, n_theta_hat_ = 0;
  std::vector<double> theta_hat_last_;
  std::size_t rows_ = 0;
  double t_last_ = 0.0;
  bool limits_ = false;
};

/// JSON: {max_abs_e_after, settling_time (null: never), rms_e_after, peak_tau, peak_tau_cmd,
/// saturated_fraction}.
Json to_json(const JointMetrics& j);
/// Its inverse (a tune journal read back); std::invalid_argument naming a missing or mistyped key.
JointMetrics joint_metrics_from_json(const Json& j);
/// {joints, within_band_after, settled_before, t_end, theta_hat_final, theta_names, param_error};
/// theta_names only when `param_names` matches theta_hat_final in size.
Json to_json(const Metrics& m, const std::vector<std::string>& param_names = {});

}  // namespace armctl::analysis

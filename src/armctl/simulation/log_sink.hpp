#pragma once
/// @file
/// Where the simulator's rows go (simulation/simulator.hpp simulate_into): a LogSink is told the
/// columns once (begin), gets each row as the loop produces it (row), and how the run ended (end).
/// The in-memory Log (log.hpp) is one sink; the streaming log.csv writer (io/log_csv.hpp) and the
/// metrics accumulator (analysis/metrics.hpp) are others, so `armctl run` keeps no rows in memory.
/// The columns:
///   t, q1..qn, qd1..qdn, e1..en, tau1..taun (applied), tau_cmd1..tau_cmdn, `<controller channels>`,
///   qdot1..qdotn, qd_dot1..qd_dotn
/// The last two blocks are ground truth the controller never sees: the plant's true joint velocity
/// q' and the desired velocity qd' (so e' = qd_dot - qdot). They come last so that the columns
/// before them keep their positions; logs written before they existed read back without them.
/// Thread safety: the simulator calls a sink from the thread that runs it, in order.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "armctl/control/controller.hpp"

namespace armctl::simulation {

/// How a run ended.
enum class Status {
  ok,       ///< the whole span was simulated
  diverged  ///< stopped early: non-finite state, |q'| above max_qdot, or the solver gave up
};
/// "ok" or "diverged" (summary.json's status).
inline const char* to_string(Status s) { return s == Status::ok ? "ok" : "diverged"; }

/// Torque figures measured inside the loop rather than on logged rows, so they do not depend on
/// log_dt: continuous mode at every accepted solver step and every logged instant, sampled mode at
/// every control sample. Saturation is time-weighted: the time during which |tau_cmd_i| > tau_max_i
/// (trapezoidal over accepted steps; sampled: the hold interval of each saturated sample).
struct LoopTorque {
  bool measured = false;  ///< false for logs read back from CSV
  Vec peak_tau;           ///< max |tau_i| applied, per joint [N m]
  Vec peak_tau_cmd;       ///< max |tau_cmd_i| commanded, per joint [N m]
  Vec saturated_time;     ///< [s] per joint
  double time = 0.0;      ///< [s] the span the above cover
};

/// How a run ended, told to a sink after its last row.
struct LogEnd {
  Status status = Status::ok;  ///< ok or diverged
  std::string message;         ///< why the run stopped early
  double t_failure = 0.0;      ///< when it stopped (diverged runs)
  LoopTorque loop_torque;      ///< filled by the simulator
};

/// The columns of a log and where each block starts.
class LogLayout {
 public:
  /// Widest row: t, five joint blocks, the signals, a per-joint extra, the velocity blocks.
  static constexpr int kMaxWidth = 1 + 5 * kMaxDof + kMaxSignals + kMaxDof + 2 * kMaxDof;

  LogLayout() = default;  ///< No columns.
  /// with_velocity: the ground-truth qdot/qd_dot blocks (false only for old logs read back).
  LogLayout(int dof, std::vector<control::Channel> channels, bool with_velocity = true);

  int dof() const { return n_; }  ///< Joints n.
  /// The controller's signal blocks (and a plant's tau_ext), in column order.
  const std::vector<control::Channel>& channels() const { return channels_; }
  /// The column names: t, q1.., qd1.., e1.., tau1.., tau_cmd1.., channels, qdot1.., qd_dot1..
  const std::vector<std::string>& columns() const { return columns_; }
  int width() const { return static_cast<int>(columns_.size()); }  ///< Number of columns.
  int col_q(int i) const { return 1 + i; }             ///< Column of q_{i+1} (rad), i < dof().
  int col_qd(int i) const { return 1 + n_ + i; }       ///< Column of qd_{i+1} (rad).
  int col_e(int i) const { return 1 + 2 * n_ + i; }    ///< Column of e_{i+1} = qd - q (rad).
  int col_tau(int i) const { return 1 + 3 * n_ + i; }  ///< Column of the applied tau (N m).
  /// Column of the commanded torque tau_cmd_{i+1} before saturation (N m).
  int col_tau_cmd(int i) const { return 1 + 4 * n_ + i; }
  bool has_velocity() const { return with_velocity_; }  ///< The ground-truth blocks are there.
  /// Column of the true q'_{i+1} (rad/s, ground truth); -1 when the log has no velocity blocks.
  int col_qdot(int i) const { return with_velocity_ ? width() - 2 * n_ + i : -1; }
  /// Column of qd'_{i+1} (rad/s); -1 when the log has no velocity blocks.
  int col_qd_dot(int i) const { return with_velocity_ ? width() - n_ + i : -1; }
  /// First column of a controller channel, or -1.
  int col_channel(const std::string& name) const;
  int col(const std::string& name) const;  ///< by column name, -1 if absent

  /// Lays out one row at `out` (room for width() values; e = qd - q); the signals vector must have
  /// the channels' total size, `extra` (a plant's tau_ext, declared as the last channel) follows
  /// it. Throws std::logic_error on a width mismatch. N > 0: the joint count, known at compile
  /// time (the row's loops unroll; it must equal dof()).
  template <int N = 0>
  void gather(double* out, double t, const Vec& q, const Vec& qd, const Vec& tau,
              const Vec& tau_cmd, const SignalVec& signals, const Vec& qdot, const Vec& qd_dot,
              const Vec& extra = Vec()) const {
    check_row(signals.size() + extra.size(), qdot.size(), qd_dot.size());
    const int n = N > 0 ? N : n_;
    *out++ = t;
    for (int i = 0; i < n; ++i) {
      out[i] = q(i);
      out[n + i] = qd(i);
      out[2 * n + i] = qd(i) - q(i);
      out[3 * n + i] = tau(i);
      out[4 * n + i] = tau_cmd(i);
    }
    out += 5 * n;
    for (Eigen::Index i = 0; i < signals.size(); ++i) *out++ = signals(i);
    for (Eigen::Index i = 0; i < extra.size(); ++i) *out++ = extra(i);
    if (with_velocity_)
      for (int i = 0; i < n; ++i) {
        out[i] = qdot(i);
        out[n + i] = qd_dot(i);
      }
  }

 private:
  /// gather()'s checks: std::logic_error unless a row of `channel_values` channel values (and,
  /// with the velocity blocks, qdot and qd_dot of n values) fills width().
  void check_row(Eigen::Index channel_values, Eigen::Index qdot_size,
                 Eigen::Index qd_dot_size) const {
    if (with_velocity_ && (qdot_size != n_ || qd_dot_size != n_))
      throw std::logic_error("Log::append: this log records qdot and qd_dot");
    if (1 + 5 * n_ + channel_values + (with_velocity_ ? 2 * n_ : 0) != width())
      throw std::logic_error("Log::append: row width mismatch");
  }
  int n_ = 0;
  bool with_velocity_ = false;
  std::vector<control::Channel> channels_;
  std::vector<std::string> columns_;
};

/// Receives a run's rows as the loop produces them (see the file comment).
class LogSink {
 public:
  virtual ~LogSink() = default;  ///< Sinks are used through this interface.
  /// Before the first row: the columns, and how many rows the run will give if it does not stop
  /// early (a hint for reserving).
  virtual void begin(const LogLayout& layout, std::size_t expected_rows) = 0;
  /// One row of layout.width() values.
  virtual void row(const double* values) = 0;
  /// Where this sink keeps its rows, when all row() does is append the values there (an in-memory
  /// log): the simulator asks once, after begin(), and then appends each row there itself
  /// instead of calling row(). Null (the default): every row goes through row().
  virtual std::vector<double>* row_store() { return nullptr; }
  /// After the last row (not called when the run ends by an exception).
  virtual void end(const LogEnd& how) = 0;
};

/// Hands everything to each of several sinks, in order.
class TeeSink final : public LogSink {
 public:
  /// `sinks` must outlive the tee.
  explicit TeeSink(std::vector<LogSink*> sinks) : sinks_(std::move(sinks)) {}
  void begin(const LogLayout& layout, std::size_t expected_rows) override {
    for (auto* s : sinks_) s->begin(layout, expected_rows);
  }
  void row(const double* values) override {
    for (auto* s : sinks_) s->row(values);
  }
  void end(const LogEnd& how) override {
    for (auto* s : sinks_) s->end(how);
  }

 private:
  std::vector<LogSink*> sinks_;
};

}  // namespace armctl::simulation

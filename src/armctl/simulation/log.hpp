#pragma once
// The record of one run: one row per logged instant, columns
//   t, q1..qn, qd1..qdn, e1..en, tau1..taun (applied), tau_cmd1..tau_cmdn, <controller channels>,
//   qdot1..qdotn, qd_dot1..qd_dotn
// The last two blocks are ground truth the controller never sees: the plant's true joint velocity
// q' and the desired velocity qd' (so e' = qd_dot - qdot). They come last so that the columns
// before them keep their positions; logs written before they existed read back without them.
// A Log is plain data: metrics, CSV writers and figures all read it.
#include <cstddef>
#include <string>
#include <vector>

#include "armctl/control/controller.hpp"

namespace armctl::simulation {

enum class Status { ok, diverged };
inline const char* to_string(Status s) { return s == Status::ok ? "ok" : "diverged"; }

// Torque figures measured inside the loop rather than on logged rows, so they do not depend on
// log_dt: continuous mode at every accepted solver step and every logged instant, sampled mode at
// every control sample. Saturation is time-weighted: the time during which |tau_cmd_i| > tau_max_i
// (trapezoidal over accepted steps; sampled: the hold interval of each saturated sample).
struct LoopTorque {
  bool measured = false;  // false for logs read back from CSV
  Vec peak_tau;           // max |tau_i| applied, per joint [N m]
  Vec peak_tau_cmd;       // max |tau_cmd_i| commanded, per joint [N m]
  Vec saturated_time;     // [s] per joint
  double time = 0.0;      // [s] the span the above cover
};

class Log {
 public:
  Log() = default;
  // with_velocity: the ground-truth qdot/qd_dot blocks (false only for old logs read back).
  Log(int dof, std::vector<control::Channel> channels, bool with_velocity = true);

  int dof() const { return n_; }
  const std::vector<control::Channel>& channels() const { return channels_; }
  const std::vector<std::string>& columns() const { return columns_; }
  int width() const { return static_cast<int>(columns_.size()); }
  std::size_t rows() const { return width() ? values_.size() / width() : 0; }
  void reserve(std::size_t rows) { values_.reserve(rows * width()); }

  // Appends a row; the signals vector must have the channels' total size.
  void append(double t, const Vec& q, const Vec& qd, const Vec& tau, const Vec& tau_cmd,
              const SignalVec& signals, const Vec& qdot, const Vec& qd_dot,
              const Vec& extra = Vec());
  // `extra`: per-joint values right after the signals (a plant's tau_ext, declared as the last
  // channel of the constructor's list); qdot/qd_dot go last when the log records velocity.
  void append_raw(const std::vector<double>& row);  // for logs read back from CSV

  double at(std::size_t row, int col) const { return values_[row * width() + col]; }
  double t(std::size_t row) const { return at(row, 0); }
  int col_q(int i) const { return 1 + i; }
  int col_qd(int i) const { return 1 + n_ + i; }
  int col_e(int i) const { return 1 + 2 * n_ + i; }
  int col_tau(int i) const { return 1 + 3 * n_ + i; }
  int col_tau_cmd(int i) const { return 1 + 4 * n_ + i; }
  bool has_velocity() const { return with_velocity_; }
  // Ground truth (see above); -1 when the log has no velocity blocks.
  int col_qdot(int i) const { return with_velocity_ ? width() - 2 * n_ + i : -1; }
  int col_qd_dot(int i) const { return with_velocity_ ? width() - n_ + i : -1; }
  // First column of a controller channel, or -1.
  int col_channel(const std::string& name) const;
  int col(const std::string& name) const;  // by column name, -1 if absent

  Status status = Status::ok;
  std::string message;     // why the run stopped early
  double t_failure = 0.0;  // when it stopped (diverged runs)
  LoopTorque loop_torque;  // filled by the simulator

 private:
  int n_ = 0;
  bool with_velocity_ = false;
  std::vector<control::Channel> channels_;
  std::vector<std::string> columns_;
  std::vector<double> values_;  // row-major
};

}  // namespace armctl::simulation

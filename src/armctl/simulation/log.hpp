#pragma once
// The record of one run: one row per logged instant, columns
//   t, q1..qn, qd1..qdn, e1..en, tau1..taun (applied), tau_cmd1..tau_cmdn, <controller channels>
// A Log is plain data: metrics, CSV writers and figures all read it.
#include <cstddef>
#include <string>
#include <vector>

#include "armctl/control/controller.hpp"

namespace armctl::simulation {

enum class Status { ok, diverged };
inline const char* to_string(Status s) { return s == Status::ok ? "ok" : "diverged"; }

class Log {
 public:
  Log() = default;
  Log(int dof, std::vector<control::Channel> channels);

  int dof() const { return n_; }
  const std::vector<control::Channel>& channels() const { return channels_; }
  const std::vector<std::string>& columns() const { return columns_; }
  int width() const { return static_cast<int>(columns_.size()); }
  std::size_t rows() const { return width() ? values_.size() / width() : 0; }
  void reserve(std::size_t rows) { values_.reserve(rows * width()); }

  // Appends a row; the signals vector must have the channels' total size.
  void append(double t, const Vec& q, const Vec& qd, const Vec& tau, const Vec& tau_cmd,
              const SignalVec& signals);
  // The same with per-joint values after the signals (a plant's tau_ext, declared as the last
  // channel of the constructor's list).
  void append(double t, const Vec& q, const Vec& qd, const Vec& tau, const Vec& tau_cmd,
              const SignalVec& signals, const Vec& extra);
  void append_raw(const std::vector<double>& row);  // for logs read back from CSV

  double at(std::size_t row, int col) const { return values_[row * width() + col]; }
  double t(std::size_t row) const { return at(row, 0); }
  int col_q(int i) const { return 1 + i; }
  int col_qd(int i) const { return 1 + n_ + i; }
  int col_e(int i) const { return 1 + 2 * n_ + i; }
  int col_tau(int i) const { return 1 + 3 * n_ + i; }
  int col_tau_cmd(int i) const { return 1 + 4 * n_ + i; }
  // First column of a controller channel, or -1.
  int col_channel(const std::string& name) const;
  int col(const std::string& name) const;  // by column name, -1 if absent

  Status status = Status::ok;
  std::string message;       // why the run stopped early
  double t_failure = 0.0;    // when it stopped (diverged runs)

 private:
  int n_ = 0;
  std::vector<control::Channel> channels_;
  std::vector<std::string> columns_;
  std::vector<double> values_;  // row-major
};

}  // namespace armctl::simulation

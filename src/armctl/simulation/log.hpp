#pragma once
/// @file
/// The record of one run kept in memory: one row per logged instant, columns as
/// simulation/log_sink.hpp lists them. A Log is plain data: metrics, CSV writers and figures all
/// read it; as a LogSink it is what simulate() fills (library users, tuning trials, Python).
/// Thread safety: a Log is filled by one thread; a finished one may be read from any number.
#include <cstddef>
#include <string>
#include <vector>

#include "armctl/simulation/log_sink.hpp"

namespace armctl::simulation {

/// The rows of a run in memory, row-major, with the run's end state.
class Log : public LogLayout, public LogSink {
 public:
  Log() = default;  ///< No columns, no rows: begin() gives it a layout.
  /// with_velocity: the ground-truth qdot/qd_dot blocks (false only for old logs read back).
  Log(int dof, std::vector<control::Channel> channels, bool with_velocity = true)
      : LogLayout(dof, std::move(channels), with_velocity) {}

  const LogLayout& layout() const { return *this; }  ///< The columns.
  /// Number of rows logged.
  std::size_t rows() const { return width() ? values_.size() / width() : 0; }
  void reserve(std::size_t rows) { values_.reserve(rows * width()); }  ///< Room for `rows`.

  /// Appends a row laid out by LogLayout::gather.
  void append(double t, const Vec& q, const Vec& qd, const Vec& tau, const Vec& tau_cmd,
              const SignalVec& signals, const Vec& qdot, const Vec& qd_dot,
              const Vec& extra = Vec());
  void append_raw(const std::vector<double>& row);  ///< for logs read back from CSV

  /// The value at `row` < rows(), column `col` < width() (unchecked).
  double at(std::size_t row, int col) const { return values_[row * width() + col]; }
  /// The width() values of `row` < rows().
  const double* row_data(std::size_t row) const { return values_.data() + row * width(); }
  double t(std::size_t row) const { return at(row, 0); }  ///< s, the time of `row`.

  /// As a sink: begin() takes the layout and drops any rows, end() the status.
  void begin(const LogLayout& layout, std::size_t expected_rows) override;
  /// As a sink: appends one row of width() values.
  void row(const double* values) override {
    values_.insert(values_.end(), values, values + width());
  }
  /// As a sink: the row-major values row() appends to (LogSink::row_store).
  std::vector<double>* row_store() override { return &values_; }
  void end(const LogEnd& how) override;  ///< As a sink: keeps how the run ended.
  /// What end() was told (a log read back from CSV: ok, torque not measured).
  LogEnd end_state() const { return {status, message, t_failure, loop_torque}; }

  Status status = Status::ok;  ///< ok, or diverged (the rows stop at the divergence)
  std::string message;         ///< why the run stopped early
  double t_failure = 0.0;      ///< when it stopped (diverged runs)
  LoopTorque loop_torque;      ///< filled by the simulator

 private:
  std::vector<double> values_;  ///< row-major
};

}  // namespace armctl::simulation

#include "armctl/simulation/log.hpp"

#include <stdexcept>

namespace armctl::simulation {

LogLayout::LogLayout(int dof, std::vector<control::Channel> channels, bool with_velocity)
    : n_(dof), with_velocity_(with_velocity), channels_(std::move(channels)) {
  columns_.emplace_back("t");
  for (const char* block : {"q", "qd", "e", "tau", "tau_cmd"})
    for (int i = 0; i < n_; ++i) columns_.push_back(block + std::to_string(i + 1));
  for (const auto& c : channels_)
    for (int i = 0; i < c.size; ++i) columns_.push_back(c.name + std::to_string(i + 1));
  if (with_velocity_)
    for (const char* block : {"qdot", "qd_dot"})
      for (int i = 0; i < n_; ++i) columns_.push_back(block + std::to_string(i + 1));
}

int LogLayout::col_channel(const std::string& name) const {
  int c = 1 + 5 * n_;
  for (const auto& ch : channels_) {
    if (ch.name == name) return c;
    c += ch.size;
  }
  return -1;
}

int LogLayout::col(const std::string& name) const {
  for (int i = 0; i < width(); ++i)
    if (columns_[i] == name) return i;
  return -1;
}

void Log::append(double t, const Vec& q, const Vec& qd, const Vec& tau, const Vec& tau_cmd,
                 const SignalVec& signals, const Vec& qdot, const Vec& qd_dot, const Vec& extra) {
  // The row is gathered on the stack and appended with one copy (the logged rows are the
  // sampled loop's largest per-row cost after the dynamics).
  double buf[kMaxWidth];
  gather(buf, t, q, qd, tau, tau_cmd, signals, qdot, qd_dot, extra);
  row(buf);
}

void Log::append_raw(const std::vector<double>& row) {
  if (static_cast<int>(row.size()) != width())
    throw std::logic_error("Log::append_raw: row width mismatch");
  values_.insert(values_.end(), row.begin(), row.end());
}

void Log::begin(const LogLayout& layout, std::size_t expected_rows) {
  static_cast<LogLayout&>(*this) = layout;
  values_.clear();
  reserve(expected_rows);
}

void Log::end(const LogEnd& how) {
  status = how.status;
  message = how.message;
  t_failure = how.t_failure;
  loop_torque = how.loop_torque;
}

}  // namespace armctl::simulation

#include "armctl/simulation/log.hpp"

#include <stdexcept>

namespace armctl::simulation {

Log::Log(int dof, std::vector<control::Channel> channels, bool with_velocity)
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

void Log::append(double t, const Vec& q, const Vec& qd, const Vec& tau, const Vec& tau_cmd,
                 const SignalVec& signals, const Vec& qdot, const Vec& qd_dot,
                 const Vec& extra) {
  values_.push_back(t);
  for (int i = 0; i < n_; ++i) values_.push_back(q(i));
  for (int i = 0; i < n_; ++i) values_.push_back(qd(i));
  for (int i = 0; i < n_; ++i) values_.push_back(qd(i) - q(i));
  for (int i = 0; i < n_; ++i) values_.push_back(tau(i));
  for (int i = 0; i < n_; ++i) values_.push_back(tau_cmd(i));
  for (int i = 0; i < signals.size(); ++i) values_.push_back(signals(i));
  for (int i = 0; i < extra.size(); ++i) values_.push_back(extra(i));
  if (with_velocity_) {
    if (qdot.size() != n_ || qd_dot.size() != n_)
      throw std::logic_error("Log::append: this log records qdot and qd_dot");
    for (int i = 0; i < n_; ++i) values_.push_back(qdot(i));
    for (int i = 0; i < n_; ++i) values_.push_back(qd_dot(i));
  }
  if (values_.size() % width() != 0) throw std::logic_error("Log::append: row width mismatch");
}

void Log::append_raw(const std::vector<double>& row) {
  if (static_cast<int>(row.size()) != width())
    throw std::logic_error("Log::append_raw: row width mismatch");
  values_.insert(values_.end(), row.begin(), row.end());
}

int Log::col_channel(const std::string& name) const {
  int c = 1 + 5 * n_;
  for (const auto& ch : channels_) {
    if (ch.name == name) return c;
    c += ch.size;
  }
  return -1;
}

int Log::col(const std::string& name) const {
  for (int i = 0; i < width(); ++i)
    if (columns_[i] == name) return i;
  return -1;
}

}  // namespace armctl::simulation

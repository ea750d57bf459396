#include "armctl/analysis/metrics.hpp"

#include <cmath>
#include <stdexcept>

namespace armctl::analysis {

std::optional<double> settling_time(const simulation::Log& log, int joint, double band) {
  const std::size_t rows = log.rows();
  if (rows == 0) return std::nullopt;
  std::optional<std::size_t> last_outside;
  for (std::size_t r = 0; r < rows; ++r)
    if (std::abs(log.at(r, log.col_e(joint))) > band) last_outside = r;
  if (!last_outside) return log.t(0);
  if (*last_outside + 1 < rows) return log.t(*last_outside + 1);
  return std::nullopt;
}

std::optional<double> slowest_settling(const std::vector<JointMetrics>& joints) {
  if (joints.empty()) return std::nullopt;
  double worst = 0;
  for (const auto& j : joints) {
    if (!j.settling_time) return std::nullopt;
    worst = std::max(worst, *j.settling_time);
  }
  return worst;
}

namespace {

JointMetrics joint_metrics(const simulation::Log& log, int i, const MetricsOptions& o) {
  const std::size_t rows = log.rows();
  const bool limits = o.tau_max.size() == log.dof();
  JointMetrics j;
  double sum_sq = 0;
  std::size_t count_after = 0, saturated = 0;
  for (std::size_t r = 0; r < rows; ++r) {
    const double e = std::abs(log.at(r, log.col_e(i)));
    const double tau_cmd = std::abs(log.at(r, log.col_tau_cmd(i)));
    if (log.t(r) >= o.settle_after) {
      j.max_abs_e_after = std::max(j.max_abs_e_after, e);
      sum_sq += e * e;
      ++count_after;
    }
    j.peak_tau = std::max(j.peak_tau, std::abs(log.at(r, log.col_tau(i))));
    j.peak_tau_cmd = std::max(j.peak_tau_cmd, tau_cmd);
    if (limits && tau_cmd > o.tau_max(i)) ++saturated;
  }
  j.rms_e_after = count_after ? std::sqrt(sum_sq / count_after) : 0.0;
  j.saturated_fraction = static_cast<double>(saturated) / rows;
  // Measured in the loop (simulator), so independent of log_dt: these replace the row figures.
  const auto& lt = log.loop_torque;
  if (lt.measured && lt.peak_tau.size() == log.dof()) {
    j.peak_tau = lt.peak_tau(i);
    j.peak_tau_cmd = lt.peak_tau_cmd(i);
    if (limits) j.saturated_fraction = lt.time > 0 ? lt.saturated_time(i) / lt.time : 0.0;
  }
  j.settling_time = settling_time(log, i, o.settle_band);
  return j;
}

bool any_row_after(const simulation::Log& log, double t) {
  return log.rows() > 0 && log.t(log.rows() - 1) >= t;
}

}  // namespace

Metrics compute_metrics(const simulation::Log& log, const MetricsOptions& o) {
  const int n = log.dof();
  const std::size_t rows = log.rows();
  if (rows == 0) throw std::invalid_argument("compute_metrics: empty log");
  Metrics m;
  m.t_end = log.t(rows - 1);
  m.within_band_after = true;
  m.settled_before = true;
  for (int i = 0; i < n; ++i) {
    const JointMetrics j = joint_metrics(log, i, o);
    if (!any_row_after(log, o.settle_after) || j.max_abs_e_after > o.settle_band)
      m.within_band_after = false;
    if (!j.settling_time || *j.settling_time > o.settle_after) m.settled_before = false;
    m.joints.push_back(j);
  }
  const int c = log.col_channel("theta_hat");
  if (c >= 0) {
    int r = 0;
    for (const auto& ch : log.channels())
      if (ch.name == "theta_hat") r = ch.size;
    ParamVec th(r);
    for (int k = 0; k < r; ++k) th(k) = log.at(rows - 1, c + k);
    m.theta_hat_final = th;
    if (o.theta.size() == r) m.param_error = (o.theta - th).norm();
  }
  return m;
}

Json to_json(const JointMetrics& j) {
  return {
      {"max_abs_e_after", j.max_abs_e_after}, {"settling_time", finite_or_null(j.settling_time)},
      {"rms_e_after", j.rms_e_after},         {"peak_tau", j.peak_tau},
      {"peak_tau_cmd", j.peak_tau_cmd},       {"saturated_fraction", j.saturated_fraction}};
}

JointMetrics joint_metrics_from_json(const Json& j) {
  JointMetrics m;
  m.max_abs_e_after = json_number(j, "max_abs_e_after");
  const double ts = json_number(j, "settling_time", INFINITY);
  if (std::isfinite(ts)) m.settling_time = ts;
  m.rms_e_after = json_number(j, "rms_e_after");
  m.peak_tau = json_number(j, "peak_tau");
  m.peak_tau_cmd = json_number(j, "peak_tau_cmd");
  m.saturated_fraction = json_number(j, "saturated_fraction");
  return m;
}

Json to_json(const Metrics& m, const std::vector<std::string>& names) {
  Json j = Json::object();
  Json joints = Json::array();
  for (const auto& jm : m.joints) joints.push_back(to_json(jm));
  j["joints"] = joints;
  j["within_band_after"] = m.within_band_after;
  j["settled_before"] = m.settled_before;
  j["t_end"] = m.t_end;
  if (m.theta_hat_final) {
    const auto& th = *m.theta_hat_final;
    j["theta_hat_final"] = std::vector<double>(th.data(), th.data() + th.size());
    if (names.size() == static_cast<std::size_t>(th.size())) j["theta_names"] = names;
  }
  j["param_error"] = finite_or_null(m.param_error);
  return j;
}

}  // namespace armctl::analysis

#include "armctl/analysis/metrics.hpp"

#include <cmath>
#include <stdexcept>

namespace armctl::analysis {

std::optional<double> settling_time(const simulation::Log& log, int joint, double band) {
  SettlingTracker s;
  for (std::size_t r = 0; r < log.rows(); ++r)
    s.add(log.t(r), std::abs(log.at(r, log.col_e(joint))), band);
  return s.result();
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

void MetricsAccumulator::begin(const simulation::LogLayout& layout, std::size_t) {
  layout_ = layout;
  joints_.assign(layout.dof(), Joint{});
  limits_ = o_.tau_max.size() == layout.dof();
  col_theta_hat_ = layout.col_channel("theta_hat");
  n_theta_hat_ = 0;
  for (const auto& ch : layout.channels())
    if (ch.name == "theta_hat") n_theta_hat_ = ch.size;
  theta_hat_last_.assign(n_theta_hat_, 0.0);
  loop_torque_ = {};
  rows_ = 0;
}

void MetricsAccumulator::row(const double* v) {
  const double t = v[0];
  for (int i = 0; i < layout_.dof(); ++i) {
    Joint& j = joints_[i];
    const double e = std::abs(v[layout_.col_e(i)]);
    const double tau_cmd = std::abs(v[layout_.col_tau_cmd(i)]);
    if (t >= o_.settle_after) {
      j.max_abs_e_after = std::max(j.max_abs_e_after, e);
      j.sum_sq += e * e;
      ++j.count_after;
    }
    j.peak_tau = std::max(j.peak_tau, std::abs(v[layout_.col_tau(i)]));
    j.peak_tau_cmd = std::max(j.peak_tau_cmd, tau_cmd);
    if (limits_ && tau_cmd > o_.tau_max(i)) ++j.saturated;
    j.settling.add(t, e, o_.settle_band);
  }
  for (int k = 0; k < n_theta_hat_; ++k) theta_hat_last_[k] = v[col_theta_hat_ + k];
  t_last_ = t;
  ++rows_;
}

void MetricsAccumulator::end(const simulation::LogEnd& how) { loop_torque_ = how.loop_torque; }

Metrics MetricsAccumulator::metrics() const {
  if (rows_ == 0) throw std::invalid_argument("compute_metrics: empty log");
  const int n = layout_.dof();
  Metrics m;
  m.t_end = t_last_;
  m.within_band_after = true;
  m.settled_before = true;
  const auto& lt = loop_torque_;
  for (int i = 0; i < n; ++i) {
    const Joint& a = joints_[i];
    JointMetrics j;
    j.max_abs_e_after = a.max_abs_e_after;
    j.rms_e_after = a.count_after ? std::sqrt(a.sum_sq / a.count_after) : 0.0;
    j.peak_tau = a.peak_tau;
    j.peak_tau_cmd = a.peak_tau_cmd;
    j.saturated_fraction = static_cast<double>(a.saturated) / rows_;
    // Measured in the loop (simulator), so independent of log_dt: these replace the row figures.
    if (lt.measured && lt.peak_tau.size() == n) {
      j.peak_tau = lt.peak_tau(i);
      j.peak_tau_cmd = lt.peak_tau_cmd(i);
      if (limits_) j.saturated_fraction = lt.time > 0 ? lt.saturated_time(i) / lt.time : 0.0;
    }
    j.settling_time = a.settling.result();
    if (!(t_last_ >= o_.settle_after) || j.max_abs_e_after > o_.settle_band)
      m.within_band_after = false;
    if (!j.settling_time || *j.settling_time > o_.settle_after) m.settled_before = false;
    m.joints.push_back(j);
  }
  if (col_theta_hat_ >= 0) {
    const ParamVec th = Eigen::Map<const Eigen::VectorXd>(theta_hat_last_.data(), n_theta_hat_);
    m.theta_hat_final = th;
    if (o_.theta.size() == n_theta_hat_) m.param_error = (o_.theta - th).norm();
  }
  return m;
}

Metrics compute_metrics(const simulation::Log& log, const MetricsOptions& o) {
  if (log.rows() == 0) throw std::invalid_argument("compute_metrics: empty log");
  MetricsAccumulator acc(o);
  acc.begin(log.layout(), log.rows());
  for (std::size_t r = 0; r < log.rows(); ++r) acc.row(log.row_data(r));
  acc.end(log.end_state());
  return acc.metrics();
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

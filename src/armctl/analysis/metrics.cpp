#include "armctl/analysis/metrics.hpp"

#include <cmath>
#include <stdexcept>

namespace armctl::analysis {

Metrics compute_metrics(const simulation::Log& log, const MetricsOptions& o) {
  const int n = log.dof();
  const std::size_t rows = log.rows();
  if (rows == 0) throw std::invalid_argument("compute_metrics: empty log");
  Metrics m;
  m.joints.resize(n);
  m.t_end = log.t(rows - 1);
  m.within_band_after = true;
  m.settled_before = true;
  for (int i = 0; i < n; ++i) {
    JointMetrics& j = m.joints[i];
    double sum_sq = 0;
    std::size_t count_after = 0, saturated = 0;
    std::optional<std::size_t> last_outside;
    for (std::size_t r = 0; r < rows; ++r) {
      const double t = log.t(r), e = std::abs(log.at(r, log.col_e(i)));
      const double tau = std::abs(log.at(r, log.col_tau(i)));
      const double tau_cmd = std::abs(log.at(r, log.col_tau_cmd(i)));
      if (e > o.settle_band) last_outside = r;
      if (t >= o.settle_after) {
        j.max_abs_e_after = std::max(j.max_abs_e_after, e);
        sum_sq += e * e;
        ++count_after;
      }
      j.peak_tau = std::max(j.peak_tau, tau);
      j.peak_tau_cmd = std::max(j.peak_tau_cmd, tau_cmd);
      if (o.tau_max.size() == n && tau_cmd > o.tau_max(i)) ++saturated;
    }
    j.rms_e_after = count_after ? std::sqrt(sum_sq / count_after) : 0.0;
    j.saturated_fraction = static_cast<double>(saturated) / rows;
    if (!last_outside)
      j.settling_time = log.t(0);
    else if (*last_outside + 1 < rows)
      j.settling_time = log.t(*last_outside + 1);
    if (count_after == 0 || j.max_abs_e_after > o.settle_band) m.within_band_after = false;
    if (!j.settling_time || *j.settling_time > o.settle_after) m.settled_before = false;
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

}  // namespace armctl::analysis

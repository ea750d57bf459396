#include "armctl/app/mismatch.hpp"

#include <algorithm>
#include <cmath>

namespace armctl::app {

std::optional<double> change_time(const io::Scenario& sc) {
  if (!sc.plant || !sc.resolved.contains("plant")) return std::nullopt;
  const auto& p = sc.resolved["plant"];
  std::optional<double> t;
  auto take = [&](const char* section, const char* key) {
    if (p.contains(section) && p[section].contains(key)) {
      const double v = p[section][key].get<double>();
      t = t ? std::min(*t, v) : v;
    }
  };
  take("payload", "t_attach");
  take("friction", "t_start");
  take("disturbance", "t_start");
  return t;
}

namespace {

std::vector<double> row_values(const simulation::Log& log, std::size_t row, int col, int size) {
  std::vector<double> v;
  for (int j = 0; j < size; ++j) v.push_back(log.at(row, col + j));
  return v;
}

// Time after t_change from which |e_i| stays within `band` to the end: the last row outside it,
// scanned from the end; 0 if it never left, nullopt if it is outside at the end.
std::optional<double> back_within(const simulation::Log& log, int i, std::size_t from, double band,
                                  double t_change) {
  for (std::size_t r = log.rows(); r-- > from;)
    if (std::abs(log.at(r, log.col_e(i))) > band) {
      if (r + 1 == log.rows()) return std::nullopt;
      return log.t(r + 1) - t_change;
    }
  return 0.0;
}

}  // namespace

std::optional<MismatchResult> measure_mismatch(const io::Scenario& sc, const simulation::Log& log) {
  const auto tc = change_time(sc);
  if (!tc || log.rows() == 0 || log.t(log.rows() - 1) <= *tc) return std::nullopt;
  MismatchResult m;
  m.t_change = *tc;
  m.band = sc.metrics.settle_band;
  const int n = log.dof();
  m.joints.resize(n);
  std::size_t first_after = log.rows(), rows_before = 0;
  const bool limits = static_cast<int>(sc.tau_max.size()) == n;
  for (std::size_t r = 0; r < log.rows(); ++r) {
    const double t = log.t(r);
    if (t >= m.t_change && first_after == log.rows()) first_after = r;
    const bool before = t < m.t_change && t >= m.t_change - m.window;
    rows_before += before;
    for (int i = 0; i < n; ++i) {
      auto& j = m.joints[i];
      const double e = std::abs(log.at(r, log.col_e(i)));
      const bool sat = limits && std::abs(log.at(r, log.col_tau_cmd(i))) > sc.tau_max(i);
      if (before) j.error_before = std::max(j.error_before, e), j.saturated_before += sat;
      if (t >= m.t_change) j.peak_after = std::max(j.peak_after, e), j.saturated_after += sat;
    }
  }
  for (auto& j : m.joints) {  // counts to fractions
    j.saturated_before /= std::max<std::size_t>(rows_before, 1);
    j.saturated_after /= std::max<std::size_t>(log.rows() - first_after, 1);
  }
  const double t_end = log.t(log.rows() - 1);
  for (int i = 0; i < n; ++i) {
    m.joints[i].reconverged = back_within(log, i, first_after, m.band, m.t_change);
    m.joints[i].recovered =
        back_within(log, i, first_after, 2.0 * m.joints[i].error_before, m.t_change);
    for (std::size_t r = first_after; r < log.rows(); ++r)
      if (log.t(r) >= t_end - m.window)
        m.joints[i].error_end = std::max(m.joints[i].error_end, std::abs(log.at(r, log.col_e(i))));
  }
  for (const auto& ch : log.channels())
    if (ch.name == "theta_hat") {
      const int c = log.col_channel("theta_hat");
      if (first_after > 0) m.theta_hat_before = row_values(log, first_after - 1, c, ch.size);
      m.theta_hat_end = row_values(log, log.rows() - 1, c, ch.size);
    }
  if (const auto th = sc.plant->final_theta())
    for (int j = 0; j < th->size(); ++j) m.theta_plant.push_back((*th)(j));
  return m;
}

}  // namespace armctl::app

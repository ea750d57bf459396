// The metrics accumulator (analysis/metrics.hpp MetricsAccumulator, what `armctl run` measures
// with while its rows stream to disk) against the metrics' definitions computed plainly over a
// whole log kept in memory: equal exactly.
#include <cmath>
#include <optional>
#include <random>

#include <gtest/gtest.h>

#include "armctl/analysis/metrics.hpp"
#include "armctl/simulation/simulator.hpp"
#include "scenario_fixture.hpp"

using namespace armctl;

namespace {

// settling_time's definition read literally: scan for the last row outside the band.
std::optional<double> settling_by_scan(const std::vector<double>& t, const std::vector<double>& e,
                                       double band) {
  std::optional<std::size_t> last;
  for (std::size_t r = 0; r < e.size(); ++r)
    if (std::abs(e[r]) > band) last = r;
  if (t.empty()) return std::nullopt;
  if (!last) return t[0];
  if (*last + 1 < t.size()) return t[*last + 1];
  return std::nullopt;
}

// The per-joint figures from their definitions (metrics.hpp), one joint at a time, over the rows.
analysis::JointMetrics plain_joint(const simulation::Log& log, int i,
                                   const analysis::MetricsOptions& o) {
  analysis::JointMetrics j;
  double sum_sq = 0;
  std::size_t after = 0, saturated = 0;
  std::vector<double> t, e;
  for (std::size_t r = 0; r < log.rows(); ++r) {
    const double ei = std::abs(log.at(r, log.col_e(i)));
    if (log.t(r) >= o.settle_after) {
      j.max_abs_e_after = std::max(j.max_abs_e_after, ei);
      sum_sq += ei * ei;
      ++after;
    }
    if (std::abs(log.at(r, log.col_tau_cmd(i))) > o.tau_max(i)) ++saturated;
    t.push_back(log.t(r));
    e.push_back(ei);
  }
  j.rms_e_after = after ? std::sqrt(sum_sq / after) : 0.0;
  j.settling_time = settling_by_scan(t, e, o.settle_band);
  j.saturated_fraction = static_cast<double>(saturated) / log.rows();
  return j;
}

}  // namespace

// Bug caught: the streaming settling time missing a re-exit from the band, taking the wrong row
// after the last exit, or reporting a settling time when the last row is outside (random e
// sequences crossing the band often, with runs inside and outside).
TEST(MetricsAccumulator, SettlingTrackerMatchesTheScan) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 2e-3);
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = 1 + trial % 40;
    std::vector<double> t(n), e(n);
    analysis::SettlingTracker s;
    for (int r = 0; r < n; ++r) {
      t[r] = 0.5 + r * 0.25;
      e[r] = trial % 3 == 0 ? u(rng) * 0.4 : u(rng);  // a third stay inside the 1e-3 band
      s.add(t[r], std::abs(e[r]), 1e-3);
    }
    EXPECT_EQ(s.result(), settling_by_scan(t, e, 1e-3)) << "trial " << trial;
  }
}

// Bug caught: an accumulated figure that differs from its definition over the whole log (the
// RMS summed in another order, the saturation counted on the wrong column, theta_hat not from the
// last row), on a saturating sampled run and a continuous one.
TEST(MetricsAccumulator, EqualsTheDefinitionsOverTheWholeLog) {
  for (const char* mode : {"continuous", "sampled"}) {
    SCOPED_TRACE(mode);
    const auto sc =
        fixture::build_with(fixture::paper_doc("paper.yaml"),
                            {"simulation.duration=8", std::string("simulation.mode=") + mode});
    const auto log = simulation::simulate(*sc.robot, *sc.controller, *sc.trajectory, sc.initial,
                                          sc.simulation, sc.sensor);
    analysis::MetricsOptions o = sc.metrics;
    o.tau_max = sc.controller->tau_max();
    o.theta = sc.robot->theta();
    simulation::Log no_loop_torque = log;  // the row figures, not the loop's
    no_loop_torque.loop_torque = {};
    const auto m = analysis::compute_metrics(no_loop_torque, o);
    ASSERT_EQ(m.joints.size(), 2u);
    for (int i = 0; i < 2; ++i) {
      const auto want = plain_joint(log, i, o);
      EXPECT_EQ(m.joints[i].max_abs_e_after, want.max_abs_e_after);
      EXPECT_EQ(m.joints[i].rms_e_after, want.rms_e_after);
      EXPECT_EQ(m.joints[i].settling_time, want.settling_time);
      EXPECT_EQ(m.joints[i].saturated_fraction, want.saturated_fraction);
    }
    const int c = log.col_channel("theta_hat");
    ASSERT_GE(c, 0);
    ASSERT_TRUE(m.theta_hat_final);
    for (int k = 0; k < m.theta_hat_final->size(); ++k)
      EXPECT_EQ((*m.theta_hat_final)(k), log.at(log.rows() - 1, c + k));
    // With the loop's torque figures (told at end()), those replace the row ones.
    const auto with_loop = analysis::compute_metrics(log, o);
    EXPECT_EQ(with_loop.joints[0].peak_tau, log.loop_torque.peak_tau(0));
    EXPECT_EQ(with_loop.joints[1].peak_tau_cmd, log.loop_torque.peak_tau_cmd(1));
  }
}

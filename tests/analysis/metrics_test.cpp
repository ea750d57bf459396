// Metrics on hand-made logs whose answers are known exactly.
#include "armctl/analysis/metrics.hpp"

#include <gtest/gtest.h>

using namespace armctl;

namespace {

// e1(t) = 0.01 exp(-t) (leaves 1e-3 band at t = ln 10), e2 = 0.002 until 3 s then 0.
simulation::Log synthetic_log() {
  simulation::Log log(2, {{"theta_hat", 2}}, /*with_velocity=*/false);
  for (int k = 0; k <= 1000; ++k) {
    const double t = k * 0.01;
    Vec q(2), qd(2), tau(2), cmd(2);
    qd << 0.0, 0.0;
    q << -0.01 * std::exp(-t), t < 3.0 ? -0.002 : 0.0;  // e = qd - q
    cmd << (t < 1.0 ? 200.0 : 10.0), -5.0;
    tau << std::min(cmd(0), 150.0), cmd(1);
    SignalVec s(2);
    s << 1.0 + t, 2.0;
    log.append(t, q, qd, tau, cmd, s, Vec(), Vec());  // no velocity blocks in this log
  }
  return log;
}

}  // namespace

TEST(Metrics, KnownSettlingPeaksAndSaturation) {
  analysis::MetricsOptions o;
  o.settle_after = 6.0;
  o.settle_band = 1e-3;
  o.tau_max = Vec::Constant(2, 150.0);
  o.theta = ParamVec::Constant(2, 0.0);
  const auto m = analysis::compute_metrics(synthetic_log(), o);
  ASSERT_EQ(m.joints.size(), 2u);
  // Last sample outside the band is t = 2.30 (0.01 e^-2.30 = 1.003e-3); next sample 2.31.
  ASSERT_TRUE(m.joints[0].settling_time);
  EXPECT_NEAR(*m.joints[0].settling_time, 2.31, 1e-12);
  EXPECT_NEAR(m.joints[0].max_abs_e_after, 0.01 * std::exp(-6.0), 1e-15);
  EXPECT_NEAR(*m.joints[1].settling_time, 3.0, 1e-12);
  EXPECT_EQ(m.joints[1].max_abs_e_after, 0.0);
  EXPECT_NEAR(m.joints[0].peak_tau, 150.0, 0);
  EXPECT_NEAR(m.joints[0].peak_tau_cmd, 200.0, 0);
  EXPECT_NEAR(m.joints[0].saturated_fraction, 100.0 / 1001.0, 1e-15);  // t in [0, 0.99]
  EXPECT_EQ(m.joints[1].saturated_fraction, 0.0);
  EXPECT_TRUE(m.within_band_after);
  EXPECT_TRUE(m.settled_before);
  ASSERT_TRUE(m.theta_hat_final);
  EXPECT_NEAR((*m.theta_hat_final)(0), 11.0, 1e-12);
  EXPECT_NEAR(*m.param_error, std::sqrt(121.0 + 4.0), 1e-12);
}

TEST(Metrics, NeverSettlingJointHasNoSettlingTime) {
  analysis::MetricsOptions o;
  auto log = synthetic_log();
  o.settle_band = 1e-7;  // e1(10) = 0.01 e^-10 = 4.5e-7 > 1e-7: joint 1 never settles
  const auto m = analysis::compute_metrics(log, o);
  EXPECT_FALSE(m.joints[0].settling_time.has_value());
  EXPECT_FALSE(m.within_band_after);
  EXPECT_FALSE(m.settled_before);
}

// The one settling-time definition (run, compare, reproduce and tune use it): a joint exactly on
// the band counts as inside, a joint that starts inside settles at the first instant, and the
// arm's settling time is the slowest joint's, none as soon as one joint never settles.
TEST(Metrics, SettlingTimeEdgesAndSlowestJoint) {
  simulation::Log log(2, {}, /*with_velocity=*/false);
  for (int k = 0; k <= 10; ++k) {
    const double t = 0.5 + 0.1 * k;
    Vec q(2), qd = Vec::Zero(2), tau = Vec::Zero(2);
    q << (k < 4 ? -0.01 : -1e-3), (k == 10 ? -1.0 : 0.0);  // e = -q: joint 1 on the band from k = 4
    log.append(t, q, qd, tau, tau, SignalVec(0), Vec(), Vec());
  }
  EXPECT_DOUBLE_EQ(*analysis::settling_time(log, 0, 1e-3), 0.5 + 0.4);
  EXPECT_FALSE(analysis::settling_time(log, 1, 1e-3));            // outside at the last instant
  EXPECT_DOUBLE_EQ(*analysis::settling_time(log, 0, 0.02), 0.5);  // inside from the start
  std::vector<analysis::JointMetrics> js(2);
  js[0].settling_time = 1.0;
  js[1].settling_time = 2.0;
  EXPECT_EQ(analysis::slowest_settling(js), 2.0);
  js[1].settling_time.reset();
  EXPECT_FALSE(analysis::slowest_settling(js));
  EXPECT_FALSE(analysis::slowest_settling({}));
}

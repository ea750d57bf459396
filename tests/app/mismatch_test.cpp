// app/mismatch: the numbers the reproduction reports for a change of the plant, on a log whose
// answers are known by construction.
#include <cmath>

#include <gtest/gtest.h>

#include "armctl/app/mismatch.hpp"
#include "armctl/app/run.hpp"
#include "armctl/io/run_dir.hpp"
#include "armctl/model/two_link_planar.hpp"
#include "scenario_fixture.hpp"

namespace {

using namespace armctl;

// A 1-joint-like log of the paper's 2-dof arm: e = qd - q with qd = 0 and q = -e(t) chosen here.
simulation::Log synthetic(double (*e)(double)) {
  simulation::Log log(2, {}, /*with_velocity=*/false);
  const SignalVec none;
  for (int k = 0; k <= 2000; ++k) {  // 20 s every 10 ms
    const double t = k * 0.01;
    Vec q(2), qd = Vec::Zero(2), tau = Vec::Zero(2);
    q << -e(t), -0.5 * e(t);
    log.append(t, q, qd, tau, tau, none, Vec(), Vec());
  }
  return log;
}

// Before 8 s: 1e-4; a spike of 5e-3 at 8 s decaying to 1e-4 by 8.5 s (linear), then 1e-4.
double bump(double t) {
  if (t < 8.0) return 1e-4;
  if (t < 8.5) return 5e-3 - (5e-3 - 1e-4) * (t - 8.0) / 0.5;
  return 1e-4;
}

// Catches: the change time not taken from the plant section, windows off by a row, the
// re-convergence measured from the wrong end or against the wrong band.
TEST(Mismatch, MeasuresBeforePeakAndReconvergenceOfAKnownLog) {
  const auto sc =
      fixture::build_with(fixture::paper_doc("paper-tuned-sampled.yaml"),
                          {"plant.disturbance={type: step, amplitude: [1, 1], t_start: 8}"});
  ASSERT_EQ(app::change_time(sc), 8.0);
  const auto m = app::measure_mismatch(sc, synthetic(bump));
  ASSERT_TRUE(m);
  EXPECT_DOUBLE_EQ(m->joints[0].error_before, 1e-4);
  EXPECT_DOUBLE_EQ(m->joints[0].peak_after, 5e-3);
  EXPECT_DOUBLE_EQ(m->joints[1].peak_after, 2.5e-3);
  EXPECT_NEAR(m->joints[0].error_end, 1e-4, 1e-18);
  // |e| = 5e-3 - 9.8e-3 (t - 8) <= 1e-3 from t = 8.408..; the first row inside is 8.41 s.
  ASSERT_TRUE(m->joints[0].reconverged);
  EXPECT_NEAR(*m->joints[0].reconverged, 0.41, 1e-9);
  // 2 x before = 2e-4: from t = 8.4898..; the first row inside is 8.49 s.
  ASSERT_TRUE(m->joints[0].recovered);
  EXPECT_NEAR(*m->joints[0].recovered, 0.49, 1e-9);
  EXPECT_TRUE(m->theta_hat_end.empty());  // no theta_hat channel in this log
}

// Catches: an error still outside at the end reported as re-converged.
TEST(Mismatch, NotBackByTheEndIsNotReconverged) {
  const auto sc = fixture::build_with(fixture::paper_doc("paper-tuned-sampled.yaml"),
                                      {"plant.payload={mass: 1, com: [1, 0, 0], t_attach: 8}"});
  const auto m = app::measure_mismatch(sc, synthetic([](double t) { return t < 8 ? 1e-4 : 2e-3; }));
  ASSERT_TRUE(m);
  EXPECT_FALSE(m->joints[0].reconverged);
  EXPECT_FALSE(m->joints[0].recovered);
  // Without a plant section there is nothing to measure.
  const auto plain = io::load_scenario(fixture::scenario_path("paper-tuned-sampled.yaml"));
  EXPECT_FALSE(app::measure_mismatch(plain, synthetic(bump)));
}

// Commanded torque above tau_max (150 N m on joint 1 of the paper's arm) on every other sample
// from t = 10 s, never before; the applied torque is clipped at tau_max, as the loop does.
// Catches: saturation counted over the wrong window, from the applied torque (never above
// tau_max), or as a count instead of a fraction.
TEST(Mismatch, SaturationSharesBeforeAndAfterTheChange) {
  const auto sc =
      fixture::build_with(fixture::paper_doc("paper-tuned-sampled.yaml"),
                          {"plant.disturbance={type: step, amplitude: [1, 1], t_start: 8}"});
  simulation::Log log(2, {}, /*with_velocity=*/false);
  const SignalVec none;
  for (int k = 0; k <= 2000; ++k) {  // 20 s every 10 ms
    const double t = k * 0.01;
    Vec q = Vec::Zero(2), qd = Vec::Zero(2), tau = Vec::Zero(2), tau_cmd = Vec::Zero(2);
    if (t >= 10.0 && k % 2 == 0) tau_cmd(0) = 200, tau(0) = 150;
    log.append(t, q, qd, tau, tau_cmd, none, Vec(), Vec());
  }
  const auto m = app::measure_mismatch(sc, log);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->joints[0].saturated_before, 0.0);
  // After 8 s: rows 800..2000 (1201 rows), of which the even ones from row 1000 (501) saturate.
  EXPECT_DOUBLE_EQ(m->joints[0].saturated_after, 501.0 / 1201.0);
  EXPECT_EQ(m->joints[1].saturated_after, 0.0);
}

}  // namespace

namespace {

std::vector<double> as_vector(const armctl::ParamVec& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

}  // namespace

// summary.json's theta_true is the plant's theta after the payload attached (what param_error
// measures theta_hat against), theta_model the robot section's. The oracle is the arm with the
// payload merged by hand: 5 kg rod (lc 0.5, I 5/12) plus 1 kg at x = 1: m2 = 6, lc2 = 3.5/6,
// I2 = 5/12 + 5 (0.5 - lc2)^2 + (1 - lc2)^2; its theta differs from the reader's merge by
// round-off only (1e-12 relative allows the two orders of summation). Catches theta_true left at
// the nominal robot's while param_error uses the plant's, and a summary that stays silent about
// which theta the controller was given.
TEST(Mismatch, SummaryThetaTrueIsThePlantsAfterThePayload) {
  const auto sc = fixture::build_with(fixture::paper_doc("mismatch-payload.yaml"),
                                      {"simulation.duration=1.5", "plant.payload.t_attach=1"});
  const auto run = app::run_scenario(sc);
  const auto j = io::summary_json(sc, run);
  model::TwoLinkParams p;
  p.m2 = 6.0;
  p.lc2 = 3.5 / 6.0;
  p.I2 = 5.0 / 12.0 + 5.0 * (0.5 - p.lc2) * (0.5 - p.lc2) + (1.0 - p.lc2) * (1.0 - p.lc2);
  const auto merged = as_vector(model::TwoLinkPlanar(p).theta());
  const auto truth = j["theta_true"].get<std::vector<double>>();
  ASSERT_EQ(truth.size(), merged.size());
  for (std::size_t k = 0; k < truth.size(); ++k)
    EXPECT_NEAR(truth[k], merged[k], 1e-12 * std::abs(merged[k])) << k;
  EXPECT_EQ(j["theta_model"].get<std::vector<double>>(), as_vector(sc.robot->theta()));
  EXPECT_NE(truth, as_vector(sc.robot->theta()));
  // param_error is ||theta_true - theta_hat(T)||.
  ASSERT_TRUE(run.metrics.theta_hat_final);
  const auto hat = as_vector(*run.metrics.theta_hat_final);
  ASSERT_EQ(hat.size(), truth.size());
  double d2 = 0;
  for (std::size_t k = 0; k < truth.size(); ++k) d2 += (truth[k] - hat[k]) * (truth[k] - hat[k]);
  ASSERT_TRUE(run.metrics.param_error);
  EXPECT_NEAR(*run.metrics.param_error, std::sqrt(d2), 1e-12 * std::sqrt(d2));
  // Without a plant section: the robot's theta, and no theta_model.
  const auto nominal = fixture::build_with(fixture::paper_doc("paper-tuned-sampled.yaml"),
                                           {"simulation.duration=0.1"});
  const auto jn = io::summary_json(nominal, app::run_scenario(nominal));
  EXPECT_EQ(jn["theta_true"].get<std::vector<double>>(), as_vector(nominal.robot->theta()));
  EXPECT_FALSE(jn.contains("theta_model"));
}

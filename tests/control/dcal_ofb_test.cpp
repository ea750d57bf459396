#include "armctl/control/dcal_ofb.hpp"

#include <gtest/gtest.h>

#include "armctl/simulation/simulator.hpp"
#include "closed_loop_helper.hpp"

using namespace armctl;
using armctl::testing::deg;
using armctl::testing::paper_arm;
using armctl::testing::paper_tau_max;
using armctl::testing::paper_trajectory;
using armctl::testing::run_loop;

namespace {

control::DcalOFBGains known_parameters(const model::Manipulator& arm, double k) {
  control::DcalOFBGains g;
  g.K = Vec::Constant(2, k);
  g.Gamma = ParamVec::Zero(arm.num_params());  // adaptation off
  g.theta_hat0 = arm.theta();
  return g;
}

}  // namespace

// Known parameters, adaptation off, started on the trajectory: the feedforward Yd theta is exact
// and e stays at integration round-off (seen: ~1e-12 rad). A wrong regressor or feedforward sign
// gives errors of order 0.1 rad within a second.
TEST(DcalOFB, TracksFromZeroErrorWithKnownParameters) {
  const auto arm = paper_arm();
  const auto qd = paper_trajectory();
  const control::DcalOFB c(arm, qd, known_parameters(*arm, 20), paper_tau_max());
  const auto end = run_loop(*arm, c, *qd, qd->at(0).q, qd->at(0).qdot, 10.0, 0.0);
  EXPECT_LT(end.max_abs_e_after, 1e-8);
}

// From a 3 deg offset the feedback (not only the feedforward) must pull e to zero: with k = 20
// the slow closed-loop pole is near s = -1 (docs/controllers.md), so after 15 s e ~ 0.05 e^-15.
// A flipped feedback sign (tau = ... + k e_f - e) diverges.
TEST(DcalOFB, RecoversFromSmallOffsetWithKnownParameters) {
  const auto arm = paper_arm();
  const auto qd = paper_trajectory();
  const control::DcalOFB c(arm, qd, known_parameters(*arm, 20), paper_tau_max());
  const auto end = run_loop(*arm, c, *qd, qd->at(0).q + deg(3, -3), Vec::Zero(2), 20.0, 15.0);
  EXPECT_LT(end.max_abs_e_after, 1e-5);
}

// The velocity-free update theta_hat = theta_hat0 + Gamma [Yd^T e + z] equals the integral of
// its derivative form Gamma Yd^T (e' + e + e_f), integrated alongside with the true velocity,
// from the paper's initial state with the paper's Gamma (adaptation active, torque saturating).
TEST(DcalOFB, VelocityFreeUpdateEqualsDerivativeForm) {
  const auto arm = paper_arm();
  const auto qd = paper_trajectory();
  control::DcalOFBGains g;
  g.K = Vec::Constant(2, 30);
  g.Gamma.resize(5);
  g.Gamma << 1.2, 3.36, 7.44, 19.33, 2.42;
  g.theta_hat0 = ParamVec::Zero(5);
  const control::DcalOFB c(arm, qd, g, paper_tau_max());
  armctl::testing::ExtraState integral{
      5, [&](double t, const Vec& q, const Vec& qdot, const StateVec& s, const Vec&,
             Eigen::VectorXd& d) { d = c.theta_hat_dot(t, q, qdot, s); }};
  const Vec q0 = deg(-90, 30);
  const auto end = run_loop(*arm, c, *qd, q0, Vec::Zero(2), 5.0, 5.0, integral);
  const ParamVec velocity_free = c.theta_hat(5.0, end.q, end.s);
  const ParamVec derivative_form = g.theta_hat0 + end.extra;
  // Both are O(10); they differ only by integration error (rtol 1e-10). A wrong sign of the
  // Yd'^T e term in z' or a wrong z(0) shows up as O(1) differences.
  EXPECT_LT((velocity_free - derivative_form).norm(), 1e-6 * (1 + derivative_form.norm()))
      << velocity_free.transpose() << " vs " << derivative_form.transpose();
  EXPECT_GT((velocity_free - g.theta_hat0).norm(), 0.1);  // adaptation actually moved
}

// The filter e_f = -k e + p, p' = -(k+1) p + (k^2+1) e, e_f(0) = 0, is the transfer function
// e_f/e = (-k s + 1 - k)/(s + k + 1). Its Tustin discretisation driven by the logged e must
// reproduce the logged e_f from a simulator run (paper's initial state, per-joint k).
TEST(DcalOFB, FilterMatchesTustinDiscretisationOfTransferFunction) {
  const auto arm = paper_arm();
  const auto qd = paper_trajectory();
  control::DcalOFBGains g;
  g.K.resize(2);
  g.K << 25, 40;
  g.Gamma = ParamVec::Constant(5, 1.0);
  g.theta_hat0 = ParamVec::Zero(5);
  const control::DcalOFB c(arm, qd, g, paper_tau_max());
  simulation::SimulationOptions o;
  o.duration = 3.0;
  o.log_dt = 1e-4;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  const auto log = simulation::simulate(*arm, c, *qd, {deg(-90, 30), Vec::Zero(2)}, o);
  ASSERT_EQ(log.status, simulation::Status::ok) << log.message;
  const int cf = log.col_channel("e_f");
  ASSERT_GE(cf, 0);
  for (int i = 0; i < 2; ++i) {
    const double k = g.K(i), a0 = k + 1, b1 = -k, b0 = 1 - k;
    double y_prev = 0.0, e_prev = log.at(0, log.col_e(i)), worst = 0.0, scale = 0.0;
    EXPECT_EQ(log.at(0, cf + i), 0.0);  // p(0) = k e(0)
    for (std::size_t r = 1; r < log.rows(); ++r) {
      const double h = log.t(r) - log.t(r - 1), e = log.at(r, log.col_e(i));
      // (2/h (1 - z^-1) + a0 (1 + z^-1)) y = (b1 2/h (1 - z^-1) + b0 (1 + z^-1)) e
      const double y =
          ((2 * b1 / h + b0) * e + (b0 - 2 * b1 / h) * e_prev - (a0 - 2 / h) * y_prev) /
          (2 / h + a0);
      worst = std::max(worst, std::abs(y - log.at(r, cf + i)));
      scale = std::max(scale, std::abs(y));
      y_prev = y, e_prev = e;
    }
    // Tustin's local error is O(h^3 y'''); with h = 1e-4 and k <= 40 that is ~1e-6 of max|e_f|
    // (seen below 1e-6). A wrong filter coefficient (k^2 for k^2+1) changes e_f by ~1e-2.
    EXPECT_LT(worst, 1e-5 * scale) << "joint " << i + 1 << ", max|e_f| = " << scale;
  }
}

#include "armctl/control/slotine_li.hpp"

#include <gtest/gtest.h>

#include "closed_loop_helper.hpp"

using namespace armctl;
using armctl::testing::deg;
using armctl::testing::paper_arm;
using armctl::testing::paper_tau_max;
using armctl::testing::paper_trajectory;
using armctl::testing::run_loop;

namespace {

control::SlotineLiGains gains(const model::Manipulator& arm, bool adapt) {
  control::SlotineLiGains g;
  g.Lambda = Vec::Constant(2, 5);
  g.Kd = Vec::Constant(2, 40);
  g.Gamma.resize(5);
  if (adapt)
    g.Gamma << 1.2, 3.36, 7.44, 19.33, 2.42;
  else
    g.Gamma.setZero();
  g.theta_hat0 = adapt ? ParamVec(ParamVec::Zero(5)) : arm.theta();
  return g;
}

}  // namespace

TEST(SlotineLi, NeedsVelocity) {
  const auto arm = paper_arm();
  EXPECT_TRUE(control::SlotineLi(arm, paper_trajectory(), gains(*arm, false), paper_tau_max())
                  .needs_velocity());
}

// Known parameters, adaptation off, zero initial error: exact feedforward, e at round-off
// (seen ~1e-11 rad).
TEST(SlotineLi, TracksFromZeroErrorWithKnownParameters) {
  const auto arm = paper_arm();
  const auto qd = paper_trajectory();
  const control::SlotineLi c(arm, qd, gains(*arm, false), paper_tau_max());
  const auto end = run_loop(*arm, c, *qd, qd->at(0).q, qd->at(0).qdot, 10.0, 0.0);
  EXPECT_LT(end.max_abs_e_after, 1e-8);
}

// From a 3 deg offset, known parameters: s = e' + Lambda e -> 0 at rate >= Kd/M_max, then e
// decays as e^-5t; after 10 s e ~ 0.05 e^-50. A wrong sign in s or Kd diverges.
TEST(SlotineLi, RecoversFromSmallOffsetWithKnownParameters) {
  const auto arm = paper_arm();
  const auto qd = paper_trajectory();
  const control::SlotineLi c(arm, qd, gains(*arm, false), paper_tau_max());
  const auto end = run_loop(*arm, c, *qd, qd->at(0).q + deg(3, -3), Vec::Zero(2), 15.0, 10.0);
  EXPECT_LT(end.max_abs_e_after, 1e-6);
}

// Lyapunov identity of the adaptive loop while unsaturated:
// V = 1/2 s^T M s + 1/2 theta_tilde^T Gamma^-1 theta_tilde satisfies V(T) + int_0^T s^T Kd s = V(0).
// It needs the Christoffel Vm inside Y_sl and the update law's sign; a regressor with the wrong
// Coriolis term or theta_hat' = -Gamma Y^T s breaks it at O(1).
TEST(SlotineLi, LyapunovIdentityWithAdaptation) {
  const auto arm = paper_arm();
  const auto qd = paper_trajectory();
  const auto g = gains(*arm, true);
  const Vec no_limit = Vec::Constant(2, 1e9);  // the identity holds only without saturation
  const control::SlotineLi c(arm, qd, g, no_limit);
  auto s_of = [&](double t, const Vec& q, const Vec& qdot) {
    const auto d = qd->at(t);
    return Vec((d.qdot - qdot) + g.Lambda.cwiseProduct(d.q - q));
  };
  auto V = [&](double t, const Vec& q, const Vec& qdot, const StateVec& th) {
    const Vec s = s_of(t, q, qdot);
    const ParamVec tt = arm->theta() - th.head(5);
    return 0.5 * s.dot(arm->M(q) * s) + 0.5 * tt.dot(tt.cwiseQuotient(g.Gamma));
  };
  armctl::testing::ExtraState dissipation{1, [&](double t, const Vec& q, const Vec& qdot,
                                                 const StateVec&, const Vec&, Eigen::VectorXd& d) {
                                            const Vec s = s_of(t, q, qdot);
                                            d(0) = s.dot(g.Kd.cwiseProduct(s));
                                          }};
  const Vec q0 = qd->at(0).q + deg(10, -20);
  StateVec th0;
  c.initial_state(0, q0, th0);
  const double V0 = V(0, q0, Vec::Zero(2), th0);
  const auto end = run_loop(*arm, c, *qd, q0, Vec::Zero(2), 5.0, 5.0, dissipation);
  const double VT = V(5.0, end.q, end.qdot, end.s);
  // V0 is O(10); integration error at rtol 1e-10 is far below 1e-6 relative.
  EXPECT_NEAR(VT + end.extra(0), V0, 1e-6 * V0);
  EXPECT_LT(VT, 0.9 * V0);  // it did dissipate
}

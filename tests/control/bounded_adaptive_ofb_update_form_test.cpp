// The paper's update law (13) is implemented without velocity (integrated by parts). Along a
// simulated run it must equal the integral of its derivative form, computed with the true q':
//   theta_hat' = Gamma [ Yd^T e' + xi Yd^T (tanh(sigma e) - tanh(vartheta)) ]   closed_loop
//   theta_hat' = Gamma [ Yd^T e' + xi Yd^T  tanh(sigma e) ]                     printed
#include <gtest/gtest.h>

#include "armctl/control/bounded_adaptive_ofb.hpp"
#include "closed_loop_helper.hpp"

using namespace armctl;

namespace {

void check(control::UpdateLaw law) {
  const auto arm = armctl::testing::paper_arm();
  const auto qd = armctl::testing::paper_trajectory();
  control::BoundedAdaptiveOFBGains g;
  g.Kp = Vec::Constant(2, 240);
  g.Kv = g.A = g.B = Vec::Constant(2, 10);
  g.Gamma.resize(5);
  g.Gamma << 1.2, 3.36, 7.44, 19.33, 2.42;
  g.sigma = 20;  // smooth enough for a tight integration in a unit test
  g.xi = 0.04;
  g.update_law = law;
  g.theta_hat0 = ParamVec::Zero(5);
  const control::BoundedAdaptiveOFB c(arm, qd, g, armctl::testing::paper_tau_max());
  const int n = 2, r = 5;
  armctl::testing::ExtraState integral{
      r, [&](double t, const Vec& q, const Vec& qdot, const StateVec& s, const Vec&, Eigen::VectorXd& d) {
        const auto des = qd->at(t);
        const Vec e = des.q - q, e_dot = des.qdot - qdot;
        const Vec vartheta = s.head(n) + g.B.cwiseProduct(e);
        Vec drive = tanh_of(g.sigma * e);
        if (law == control::UpdateLaw::closed_loop) drive -= tanh_of(vartheta);
        const Regressor Yd = arm->Y(des.q, des.qdot, des.qddot);
        d = g.Gamma.cwiseProduct(Yd.transpose() * e_dot + g.xi * (Yd.transpose() * drive));
      }};
  Vec q0(2);
  q0 << -M_PI / 2, -M_PI / 2 + 0.3;
  const double T = 3.0;
  const auto end = armctl::testing::run_loop(*arm, c, *qd, q0, Vec::Zero(2), T, T, integral);
  SignalVec sig;
  c.signals(T, end.q, end.s, sig);
  const ParamVec velocity_free = sig.head(r), derivative_form = g.theta_hat0 + end.extra;
  // O(10) values, integration at rtol 1e-10: agreement to 1e-6 relative; a wrong z(0) or sign of
  // the Yd'^T e term gives O(1) differences.
  EXPECT_LT((velocity_free - derivative_form).norm(), 1e-6 * (1 + derivative_form.norm()))
      << velocity_free.transpose() << " vs " << derivative_form.transpose();
  EXPECT_GT(derivative_form.norm(), 0.1);
}

}  // namespace

TEST(BoundedAdaptiveOFBUpdate, ClosedLoopFormVelocityFreeEqualsDerivative) {
  check(control::UpdateLaw::closed_loop);
}
TEST(BoundedAdaptiveOFBUpdate, PrintedFormVelocityFreeEqualsDerivative) {
  check(control::UpdateLaw::printed);
}

#pragma once
// Oracle for the velocity-free update law (13): integrates the closed loop of `sc` with the true
// velocity and, alongside, the derivative form
//   theta_hat' = Gamma Yd^T ( e' + xi (tanh(sigma e) - [closed_loop] tanh(vartheta)) ),
// and returns theta_hat of the controller's integrated (velocity-free) form at T next to the
// derivative form's. Any arm: the state is [q(n), q'(n), s(n + r), theta_hat_derivative_form(r)].
#include <vector>

#include <boost/numeric/odeint.hpp>

#include "armctl/control/bounded_adaptive_ofb.hpp"
#include "armctl/io/scenario.hpp"

namespace armctl::test {

struct UpdateLawForms {
  Eigen::VectorXd integrated, derivative_form;
};

inline UpdateLawForms update_law_forms(const io::Scenario& sc, const control::BoundedAdaptiveOFB& c,
                                       double T) {
  namespace odeint = boost::numeric::odeint;
  const auto& arm = *sc.robot;
  const auto& k = c.gains();
  const int n = arm.dof(), r = arm.num_params(), m = n + r;
  using State = std::vector<double>;
  auto rhs = [&](const State& x, State& dx, double t) {
    const Vec q = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
    const Vec qdot = Eigen::Map<const Eigen::VectorXd>(x.data() + n, n);
    const StateVec s = Eigen::Map<const Eigen::VectorXd>(x.data() + 2 * n, m);
    Vec tau_cmd, tau;
    StateVec sdot;
    c.law(t, q, qdot, s, tau_cmd, sdot);
    c.saturate(tau_cmd, tau);
    const Vec qddot = arm.forward_dynamics(q, qdot, tau);
    const auto d = sc.trajectory->at(t);
    const Vec e = d.q - q, e_dot = d.qdot - qdot;
    const Vec vartheta = s.head(n) + k.B.cwiseProduct(e);
    Vec drive = (k.sigma * e).array().tanh().matrix();
    if (k.update_law == control::UpdateLaw::closed_loop) drive -= vartheta.array().tanh().matrix();
    const ParamVec th_dot =
        k.Gamma.cwiseProduct(arm.Y(d.q, d.qdot, d.qddot).transpose() * (e_dot + k.xi * drive));
    dx.assign(x.size(), 0.0);
    for (int i = 0; i < n; ++i) dx[i] = qdot(i), dx[n + i] = qddot(i);
    for (int i = 0; i < m; ++i) dx[2 * n + i] = sdot(i);
    for (int i = 0; i < r; ++i) dx[2 * n + m + i] = th_dot(i);
  };
  State x(2 * n + m + r, 0.0);
  StateVec s0;
  c.initial_state(0.0, sc.initial.q, s0);
  for (int i = 0; i < n; ++i) x[i] = sc.initial.q(i);
  for (int i = 0; i < m; ++i) x[2 * n + i] = s0(i);
  for (int i = 0; i < r; ++i) x[2 * n + m + i] = k.theta_hat0(i);
  odeint::integrate_adaptive(
      odeint::make_controlled(1e-11, 1e-11, odeint::runge_kutta_dopri5<State>()), rhs, x, 0.0, T,
      1e-4);
  const Vec q = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
  const StateVec s = Eigen::Map<const Eigen::VectorXd>(x.data() + 2 * n, m);
  SignalVec sig;
  c.signals(T, q, s, sig);
  UpdateLawForms out;
  out.integrated = sig.head(r);
  out.derivative_form = Eigen::Map<const Eigen::VectorXd>(x.data() + 2 * n + m, r);
  return out;
}

}  // namespace armctl::test

#pragma once
// Test helper: integrates arm + controller with odeint dopri5, and alongside them an extra
// quantity whose derivative a test computes from the full state (true velocity included), e.g.
// the derivative form of an update law or the dissipation of a Lyapunov function.
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <boost/numeric/odeint.hpp>

#include "armctl/control/controller.hpp"
#include "armctl/model/manipulator.hpp"
#include "armctl/model/two_link_planar.hpp"
#include "armctl/trajectory/cosine.hpp"

namespace armctl::testing {

// The paper's arm and trajectory (Section 7): qd_i = -90 deg + 52.5 deg (1 - cos 1.26 t).
inline std::shared_ptr<const model::TwoLinkPlanar> paper_arm() {
  return std::make_shared<model::TwoLinkPlanar>();
}
inline std::shared_ptr<const trajectory::Cosine> paper_trajectory() {
  Vec off(2), amp(2), w(2);
  off << -M_PI / 2, -M_PI / 2;
  amp << 52.5 * M_PI / 180, 52.5 * M_PI / 180;
  w << 1.26, 1.26;
  return std::make_shared<trajectory::Cosine>(off, amp, w);
}
inline Vec paper_tau_max() {
  Vec t(2);
  t << 150, 35;
  return t;
}

// A joint vector from degrees.
inline Vec deg(double a, double b) {
  Vec v(2);
  v << a * M_PI / 180, b * M_PI / 180;
  return v;
}

struct ExtraState {
  int size = 0;
  // d/dt extra, given t, q, q', controller state s and the applied torque.
  std::function<void(double, const Vec&, const Vec&, const StateVec&, const Vec&, Eigen::VectorXd&)>
      derivative;
};

struct LoopEnd {
  Vec q, qdot;
  StateVec s;
  Eigen::VectorXd extra;
  double max_abs_e_after = 0;  // max |e_i| over sampled instants t >= after
};

// Integrates from (q0, qdot0) over [0, T]; samples |e| every 1e-3 s for t >= after.
inline LoopEnd run_loop(const model::Manipulator& arm, const control::Controller& c,
                        const trajectory::Trajectory& desired, const Vec& q0, const Vec& qdot0,
                        double T, double after, const ExtraState& extra = {}, double rtol = 1e-10,
                        double atol = 1e-12) {
  namespace odeint = boost::numeric::odeint;
  const int n = arm.dof(), m = c.state_size(), x_size = extra.size;
  std::vector<double> x(2 * n + m + x_size, 0.0);
  StateVec s0;
  c.initial_state(0.0, q0, s0);
  const auto md = c.make_model_data();
  const auto plant_data = arm.make_data();
  for (int i = 0; i < n; ++i) x[i] = q0(i), x[n + i] = qdot0(i);
  for (int i = 0; i < m; ++i) x[2 * n + i] = s0(i);
  auto unpack = [&](const std::vector<double>& xs, Vec& q, Vec& qdot, StateVec& s) {
    q = Eigen::Map<const Eigen::VectorXd>(xs.data(), n);
    qdot = Eigen::Map<const Eigen::VectorXd>(xs.data() + n, n);
    s = Eigen::Map<const Eigen::VectorXd>(xs.data() + 2 * n, m);
  };
  auto rhs = [&](const std::vector<double>& xs, std::vector<double>& dx, double t) {
    Vec q, qdot, tau_cmd, tau;
    StateVec s, s_dot;
    unpack(xs, q, qdot, s);
    const Vec v = c.needs_velocity() ? qdot : Vec::Constant(n, std::nan(""));
    c.law(t, q, v, s, *md, tau_cmd, s_dot);
    c.saturate(tau_cmd, tau);
    Vec qddot;
    arm.forward_dynamics(q, qdot, tau, *plant_data, qddot);
    // A broken law diverges; fail the test instead of letting the solver crawl forever.
    if (!qddot.allFinite() || qdot.cwiseAbs().maxCoeff() > 1e3)
      throw std::runtime_error("closed loop diverged at t = " + std::to_string(t));
    for (int i = 0; i < n; ++i) dx[i] = qdot(i), dx[n + i] = qddot(i);
    for (int i = 0; i < m; ++i) dx[2 * n + i] = s_dot(i);
    if (x_size) {
      Eigen::VectorXd d(x_size);
      extra.derivative(t, q, qdot, s, tau, d);
      for (int i = 0; i < x_size; ++i) dx[2 * n + m + i] = d(i);
    }
  };
  LoopEnd end;
  auto stepper =
      odeint::make_dense_output(atol, rtol, odeint::runge_kutta_dopri5<std::vector<double>>());
  const long samples = std::lround(T / 1e-3);
  std::vector<double> times(samples + 1);
  for (long k = 0; k <= samples; ++k) times[k] = T * static_cast<double>(k) / samples;
  odeint::integrate_times(
      stepper, rhs, x, times.begin(), times.end(), 1e-4,
      [&](const std::vector<double>& xs, double t) {
        if (t < after) return;
        const Vec e = desired.at(t).q - Eigen::Map<const Eigen::VectorXd>(xs.data(), n);
        end.max_abs_e_after = std::max(end.max_abs_e_after, e.cwiseAbs().maxCoeff());
      });
  unpack(x, end.q, end.qdot, end.s);
  end.extra = Eigen::Map<const Eigen::VectorXd>(x.data() + 2 * n + m, x_size);
  return end;
}

}  // namespace armctl::testing

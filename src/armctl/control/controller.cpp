#include "armctl/control/controller.hpp"

#include <limits>
#include <stdexcept>

namespace armctl::control {

int Controller::num_signals() const {
  int n = 0;
  for (const auto& c : channels()) n += c.size;
  return n;
}

void Controller::saturate(const Vec& tau_cmd, Vec& tau) const {
  tau = tau_cmd.cwiseMax(-tau_max_).cwiseMin(tau_max_);
}

ControllerData Controller::make_data() const {
  ControllerData d;
  d.s = StateVec::Zero(state_size());
  d.s_dot = StateVec::Zero(state_size());
  d.tau_cmd = Vec::Zero(dof());
  d.tau = Vec::Zero(dof());
  return d;
}

void Controller::reset(double t0, const Vec& q0, ControllerData& d) const {
  if (d.s.size() != state_size()) d = make_data();
  initial_state(t0, q0, d.s);
  d.t = t0;
  d.started = false;
}

const Vec& Controller::update(double t, const Vec& q_measured, ControllerData& d) const {
  Vec no_velocity = Vec::Constant(dof(), std::numeric_limits<double>::quiet_NaN());
  return update(t, q_measured, no_velocity, d);
}

const Vec& Controller::update(double t, const Vec& q_measured, const Vec& qdot_measured,
                              ControllerData& d) const {
  if (d.started) {
    if (!(t > d.t)) throw std::logic_error("Controller::update: time must increase");
    d.s += (t - d.t) * d.s_dot;
  }
  law(t, q_measured, qdot_measured, d.s, d.tau_cmd, d.s_dot);
  saturate(d.tau_cmd, d.tau);
  d.t = t;
  d.started = true;
  return d.tau;
}

}  // namespace armctl::control

#include "armctl/control/controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace armctl::control {

void Controller::law(double t, const Vec& q, const Vec& qdot, const StateVec& s, Vec& tau_cmd,
                     StateVec& s_dot) const {
  law(t, q, qdot, s, *make_model_data(), tau_cmd, s_dot);
}

void Controller::signals(double t, const Vec& q, const StateVec& s, SignalVec& out) const {
  signals(t, q, s, *make_model_data(), out);
}

std::vector<Condition> Controller::gain_conditions(const Vec&) const { return {}; }

bool Controller::admissibility(const AdmissibilityContext&, AdmissibilityResult&) const {
  return false;
}

Condition make_condition(std::string name, std::string eq, std::optional<int> joint, double value,
                         std::string rel, double required, std::string meaning, std::string note) {
  Condition c;
  c.name = std::move(name);
  c.equation = std::move(eq);
  c.joint = joint;
  c.value = value;
  c.required = required;
  c.relation = rel;
  if (rel == ">" || rel == ">=")
    c.margin = value - required;
  else
    c.margin = required - value;  // "<", "<="
  c.pass = std::isfinite(c.margin) && (rel.size() == 2 ? c.margin >= 0 : c.margin > 0);
  c.meaning = std::move(meaning);
  c.note = std::move(note);
  return c;
}

int Controller::num_signals() const {
  int n = 0;
  for (const auto& c : channels()) n += c.size;
  return n;
}

void Controller::law_and_signals(double t, const Vec& q, const Vec& qdot, const StateVec& s,
                                 model::ManipulatorData& md, Vec& tau_cmd, StateVec& s_dot,
                                 SignalVec& out) const {
  law(t, q, qdot, s, md, tau_cmd, s_dot);
  signals(t, q, s, md, out);
}

void Controller::saturate(const Vec& tau_cmd, Vec& tau) const {
  // A plain loop (Eigen's dynamic-size expression cost more than the two comparisons); the same
  // max-then-min as cwiseMax(-tau_max).cwiseMin(tau_max), and a NaN stays NaN.
  const Eigen::Index n = tau_cmd.size();
  tau.resize(n);
  for (Eigen::Index i = 0; i < n; ++i)
    tau(i) = std::min(std::max(tau_cmd(i), -tau_max_(i)), tau_max_(i));
}

std::unique_ptr<model::ManipulatorData> Controller::make_model_data() const {
  return std::make_unique<model::ManipulatorData>();
}

ControllerData Controller::make_data() const {
  ControllerData d;
  d.s = StateVec::Zero(state_size());
  d.s_dot = StateVec::Zero(state_size());
  d.tau_cmd = Vec::Zero(dof());
  d.tau = Vec::Zero(dof());
  d.qd = d.qd_dot = Vec::Zero(dof());
  d.model_data = make_model_data();
  return d;
}

void Controller::reset(double t0, const Vec& q0, ControllerData& d) const {
  if (d.s.size() != state_size() || !d.model_data) d = make_data();
  initial_state(t0, q0, d.s);
  d.t = t0;
  d.started = false;
  d.desired_valid = false;
}

const Vec& Controller::update(double t, const Vec& q_measured, ControllerData& d) const {
  sample(t, q_measured, nullptr, d, nullptr);
  d.t = t;
  d.started = true;
  return d.tau;
}

void Controller::throw_time_not_increasing() {
  throw std::logic_error("Controller::update: time must increase");
}

void Controller::sample(double t, const Vec& q, const Vec* qdot, ControllerData& d,
                        SignalVec* signals) const {
  step_state(t, d);
  d.desired_valid = false;
  const Vec no_velocity =
      qdot ? Vec() : Vec::Constant(dof(), std::numeric_limits<double>::quiet_NaN());
  const Vec& v = qdot ? *qdot : no_velocity;
  if (signals)
    law_and_signals(t, q, v, d.s, *d.model_data, d.tau_cmd, d.s_dot, *signals);
  else
    law(t, q, v, d.s, *d.model_data, d.tau_cmd, d.s_dot);
  saturate(d.tau_cmd, d.tau);
}

const Vec& Controller::update_and_signals(double t, const Vec& q_measured, const Vec* qdot_measured,
                                          ControllerData& d, SignalVec& signals) const {
  sample(t, q_measured, qdot_measured, d, &signals);
  d.t = t;
  d.started = true;
  return d.tau;
}

const Vec& Controller::update(double t, const Vec& q_measured, const Vec& qdot_measured,
                              ControllerData& d) const {
  sample(t, q_measured, &qdot_measured, d, nullptr);
  d.t = t;
  d.started = true;
  return d.tau;
}

}  // namespace armctl::control

#include "armctl/rt/controller.hpp"

#include <cmath>
#include <stdexcept>

#include "armctl/app/check.hpp"
#include "armctl/io/builders.hpp"
#include "armctl/io/yaml_reader.hpp"

namespace armctl::rt {
namespace {

bool finite(const trajectory::Desired& d) {
  return d.q.allFinite() && d.qdot.allFinite() && d.qddot.allFinite() && d.qdddot.allFinite();
}

bool sized(const trajectory::Desired& d, int n) {
  return d.q.size() == n && d.qdot.size() == n && d.qddot.size() == n && d.qdddot.size() == n;
}

}  // namespace

const char* flag_name(Flag f) noexcept {
  switch (f) {
    case kSaturated: return "saturated";
    case kHeldNonFiniteInput: return "held_non_finite_input";
    case kHeldNonFiniteOutput: return "held_non_finite_output";
    case kHeldTimeNotIncreasing: return "held_time_not_increasing";
    case kHeldNotReset: return "held_not_reset";
    case kHeldBadArgument: return "held_bad_argument";
    case kHeldInternalError: return "held_internal_error";
    case kLatePeriod: return "late_period";
  }
  return "unknown";
}

Controller::Controller(std::shared_ptr<const control::Controller> law, Options options)
    : Controller(std::move(law), nullptr, options) {}

Controller::Controller(std::shared_ptr<const control::Controller> law,
                       std::shared_ptr<trajectory::Streamed> streamed, Options options)
    : law_(std::move(law)), streamed_(std::move(streamed)), options_(options) {
  if (!law_) throw std::invalid_argument("rt::Controller: no control law");
  n_ = law_->dof();
  channels_ = law_->channels();
  int offset = 0;
  for (const auto& c : channels_) {
    if (c.name == "theta_hat") theta_hat_ = {offset, c.size};
    if (c.name == "vartheta") vartheta_ = {offset, c.size};
    offset += c.size;
  }
  data_ = law_->make_data();
  s_saved_ = data_.s;
  s_dot_saved_ = data_.s_dot;
  tau_cmd_saved_ = Vec::Zero(n_);
  tau_out_ = Vec::Zero(n_);
  tau_safe_ = Vec::Zero(n_);
  q_work_ = Vec::Zero(n_);
  signals_ = SignalVec::Zero(options_.compute_signals ? offset : 0);
}

Controller Controller::from_scenario(const io::Scenario& sc, Options options, Reference reference) {
  std::shared_ptr<const control::Controller> law = sc.controller;
  std::shared_ptr<trajectory::Streamed> streamed;
  if (reference == Reference::streamed) {
    // Rebuild the law from the same controller section, around a reference the caller streams.
    streamed = std::make_shared<trajectory::Streamed>(sc.robot->dof());
    io::Json resolved;
    io::YamlReader section(sc.source["controller"], sc.file, "controller", resolved);
    law = io::build_controller(section, io::ControllerContext{sc.robot, streamed, sc.tau_max});
  }
  Controller c(std::move(law), std::move(streamed), options);
  c.admissibility_ = app::check_scenario(sc);  // the gains against the scenario's trajectory
  return c;
}

Controller Controller::bounded_adaptive_ofb(std::shared_ptr<const model::Manipulator> model,
                                            control::BoundedAdaptiveOFBGains gains, Vec tau_max,
                                            std::shared_ptr<const trajectory::Trajectory> desired,
                                            Options options) {
  if (!model) throw std::invalid_argument("rt::Controller::bounded_adaptive_ofb: no model");
  std::shared_ptr<trajectory::Streamed> streamed;
  if (!desired) desired = streamed = std::make_shared<trajectory::Streamed>(model->dof());
  auto law = std::make_shared<const control::BoundedAdaptiveOFB>(model, desired, std::move(gains),
                                                                 tau_max);
  Controller c(law, streamed, options);
  if (!streamed) {
    analysis::AdmissibilityInput in;
    in.arm = model.get();
    in.desired = desired.get();
    in.controller = law.get();
    in.tau_max = tau_max;
    const trajectory::Desired d0 = desired->at(0.0);
    in.q0 = d0.q;  // zero initial error, the premise of (17)
    in.qdot0 = d0.qdot;
    in.t0 = 0.0;
    in.duration = options.check_horizon;
    c.admissibility_ = analysis::check_admissibility(in);
  }
  return c;
}

Status Controller::reset(double t0, const Vec& q0) noexcept {
  reset_done_ = false;
  status_ = {};
  if (q0.size() != n_) return status_ = {kHeldBadArgument, 0};
  if (!std::isfinite(t0) || !q0.allFinite()) return status_ = {kHeldNonFiniteInput, 0};
  try {
    law_->reset(t0, q0, data_);
  } catch (...) {
    return status_ = {kHeldInternalError, 0};
  }
  tau_safe_.setZero();
  tau_out_.setZero();
  last_period_ = 0.0;
  steps_ = held_steps_ = 0;
  reset_done_ = true;
  return status_;
}

Status Controller::reset(double t0, const Vec& q0, const trajectory::Desired& desired) noexcept {
  if (!streamed_ || !sized(desired, n_)) {
    reset_done_ = false;
    return status_ = {kHeldBadArgument, 0};
  }
  if (!finite(desired)) {
    reset_done_ = false;
    return status_ = {kHeldNonFiniteInput, 0};
  }
  streamed_->set(desired);
  return reset(t0, q0);
}

Status Controller::hold(std::uint32_t why) noexcept {
  ++held_steps_;
  tau_out_ = tau_safe_;
  return status_ = {why, 0};
}

Status Controller::step(double t, const Vec& q, Vec& tau) noexcept {
  const Status s = advance(t, q);
  tau = tau_out_;  // same size as before after the first call: no reallocation (fixed capacity)
  return s;
}

Status Controller::step(double t, const Vec& q, const trajectory::Desired& desired,
                        Vec& tau) noexcept {
  Status s;
  if (!streamed_ || !sized(desired, n_))
    s = hold(kHeldBadArgument);
  else if (!finite(desired))
    s = hold(kHeldNonFiniteInput);
  else {
    const trajectory::Desired previous = streamed_->current();
    streamed_->set(desired);
    s = advance(t, q);
    if (s.held()) streamed_->set(previous);  // a rejected sample changes nothing
  }
  tau = tau_out_;
  return s;
}

Status Controller::step(double t, const double* q, double* tau) noexcept {
  if (q == nullptr || tau == nullptr) return hold(kHeldBadArgument);
  for (int i = 0; i < n_; ++i) q_work_(i) = q[i];
  const Status s = advance(t, q_work_);
  for (int i = 0; i < n_; ++i) tau[i] = tau_out_(i);
  return s;
}

Status Controller::advance(double t, const Vec& q) noexcept {
  if (!reset_done_) return hold(kHeldNotReset);
  if (q.size() != n_) return hold(kHeldBadArgument);
  if (!std::isfinite(t) || !q.allFinite()) return hold(kHeldNonFiniteInput);
  if (data_.started && !(t > data_.t)) return hold(kHeldTimeNotIncreasing);
  const double t_previous = data_.t;
  const bool started = data_.started;
  s_saved_ = data_.s;
  s_dot_saved_ = data_.s_dot;
  tau_cmd_saved_ = data_.tau_cmd;
  auto roll_back = [&](std::uint32_t why) {
    data_.s = s_saved_;
    data_.s_dot = s_dot_saved_;
    data_.tau_cmd = tau_cmd_saved_;
    data_.tau = tau_safe_;
    data_.t = t_previous;
    data_.started = started;
    return hold(why);
  };
  try {
    law_->update(t, q, data_);  // forward step over the measured period, then the law
    if (!data_.tau_cmd.allFinite() || !data_.s.allFinite() || !data_.s_dot.allFinite())
      return roll_back(kHeldNonFiniteOutput);
    if (options_.compute_signals) law_->signals(t, q, data_.s, *data_.model_data, signals_);
  } catch (...) {
    return roll_back(kHeldInternalError);
  }
  Status s;
  last_period_ = started ? t - t_previous : 0.0;
  if (options_.nominal_period > 0 && last_period_ > options_.late_factor * options_.nominal_period)
    s.flags |= kLatePeriod;
  const Vec& limit = law_->tau_max();
  for (int i = 0; i < n_; ++i)
    if (std::abs(data_.tau_cmd(i)) > limit(i)) s.saturated_joints |= 1u << i;
  if (s.saturated_joints) s.flags |= kSaturated;
  tau_safe_ = data_.tau;
  tau_out_ = data_.tau;
  ++steps_;
  return status_ = s;
}

std::span<const double> Controller::block(Block b) const noexcept {
  if (b.offset < 0 || signals_.size() < b.offset + b.size) return {};
  return {signals_.data() + b.offset, static_cast<std::size_t>(b.size)};
}

}  // namespace armctl::rt

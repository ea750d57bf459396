#include "armctl/control/dcal_ofb.hpp"

#include <stdexcept>

namespace armctl::control {

DcalOFB::DcalOFB(std::shared_ptr<const model::Manipulator> model,
                 std::shared_ptr<const trajectory::Trajectory> desired, DcalOFBGains gains,
                 Vec tau_max)
    : TrackingController("DcalOFB", std::move(model), std::move(desired), std::move(tau_max)),
      gains_(std::move(gains)) {
  require_per_joint({gains_.K.size()});
  require_per_parameter({gains_.Gamma.size(), gains_.theta_hat0.size()});
}

std::vector<Channel> DcalOFB::channels() const { return {{"theta_hat", r_}, {"e_f", n_}}; }

std::optional<VelocitySurrogate> DcalOFB::velocity_surrogate() const {
  return VelocitySurrogate{
      "e_f", Vec::Constant(n_, -1.0),
      "-e_f = (k e' + (k-1) e)/(s+k+1): e' + e low-passed at k+1 rad/s (D1, D4)"};
}

void DcalOFB::initial_state(double t0, const Vec& q0, StateVec& s) const {
  trajectory::Desired d;
  desired_->evaluate(t0, d);
  const Vec e = d.q - q0;
  const Regressor Yd = model_->Y(d.q, d.qdot, d.qddot);
  s.resize(n_ + r_);
  s.head(n_) = gains_.K.cwiseProduct(e);    // (D1) p(0) = K e(0): e_f(0) = 0
  s.segment(n_, r_) = -Yd.transpose() * e;  // (D3) z(0): theta_hat(0) = theta_hat0
}

void DcalOFB::law(double t, const Vec& q, const Vec& /*qdot: never used*/, const StateVec& s,
                  model::ManipulatorData& md, Vec& tau_cmd, StateVec& s_dot) const {
  trajectory::Desired d;
  desired_->evaluate(t, d);
  const Vec e = d.q - q;
  const Vec p = s.head(n_);
  const Vec ef = p - gains_.K.cwiseProduct(e);  // (D1)
  Regressor Yd, Yd_dot;
  model_->Y_and_Y_dot(d.q, d.qdot, d.qddot, d.qdddot, md, Yd, Yd_dot);
  // lazyProduct: coefficient-wise products, no GEMV dispatch for these tiny sizes.
  const ParamVec theta_raw =
      gains_.theta_hat0 +
      gains_.Gamma.cwiseProduct(Yd.transpose().lazyProduct(e) + s.segment(n_, r_));
  ParamVec theta_hat(r_);
  for (int j = 0; j < r_; ++j) theta_hat(j) = gains_.projection.clamp(j, theta_raw(j));
  tau_cmd = Yd.lazyProduct(theta_hat) - gains_.K.cwiseProduct(ef) + e;  // (D2)
  s_dot.resize(n_ + r_);
  const Vec ones = Vec::Ones(n_);
  s_dot.head(n_) = -(gains_.K + ones).cwiseProduct(p) +
                   (gains_.K.cwiseProduct(gains_.K) + ones).cwiseProduct(e);  // (D1) p'
  // (D3) z'
  s_dot.segment(n_, r_) = Yd.transpose().lazyProduct(e + ef) - Yd_dot.transpose().lazyProduct(e);
  for (int j = 0; j < r_; ++j)
    s_dot(n_ + j) = gains_.projection.rate(j, theta_raw(j), s_dot(n_ + j));
}

Vec DcalOFB::e_f(double t, const Vec& q, const StateVec& s) const {
  const Vec e = desired_->at(t).q - q;
  return s.head(n_) - gains_.K.cwiseProduct(e);
}

ParamVec DcalOFB::theta_hat(double t, const Vec& q, const StateVec& s) const {
  return theta_hat(t, q, s, *make_model_data());
}

ParamVec DcalOFB::theta_hat(double t, const Vec& q, const StateVec& s,
                            model::ManipulatorData& md) const {
  trajectory::Desired d;
  desired_->evaluate(t, d);
  Regressor Yd;
  model_->Y(d.q, d.qdot, d.qddot, md, Yd);
  ParamVec th =
      gains_.theta_hat0 + gains_.Gamma.cwiseProduct(Yd.transpose() * (d.q - q) + s.segment(n_, r_));
  for (int j = 0; j < r_; ++j) th(j) = gains_.projection.clamp(j, th(j));
  return th;
}

ParamVec DcalOFB::theta_hat_dot(double t, const Vec& q, const Vec& qdot, const StateVec& s) const {
  trajectory::Desired d;
  desired_->evaluate(t, d);
  const Vec e = d.q - q, e_dot = d.qdot - qdot;
  const Vec eta = e_dot + e + e_f(t, q, s);
  return gains_.Gamma.cwiseProduct(model_->Y(d.q, d.qdot, d.qddot).transpose() * eta);
}

void DcalOFB::signals(double t, const Vec& q, const StateVec& s, model::ManipulatorData& md,
                      SignalVec& out) const {
  out.resize(r_ + n_);
  out.head(r_) = theta_hat(t, q, s, md);
  out.segment(r_, n_) = e_f(t, q, s);
}

}  // namespace armctl::control

#include "armctl/control/bounded_adaptive_ofb.hpp"

#include <stdexcept>

namespace armctl::control {

BoundedAdaptiveOFB::BoundedAdaptiveOFB(std::shared_ptr<const model::Manipulator> model,
                                       std::shared_ptr<const trajectory::Trajectory> desired,
                                       BoundedAdaptiveOFBGains gains, Vec tau_max)
    : Controller(std::move(tau_max)),
      model_(std::move(model)),
      desired_(std::move(desired)),
      k_(std::move(gains)),
      n_(model_->dof()),
      r_(model_->num_params()) {
  if (desired_->dof() != n_ || k_.Kp.size() != n_ || k_.Kv.size() != n_ || k_.A.size() != n_ ||
      k_.B.size() != n_ || this->tau_max().size() != n_)
    throw std::invalid_argument("BoundedAdaptiveOFB: per-joint sizes differ from the arm's dof");
  if (k_.Gamma.size() != r_ || k_.theta_hat0.size() != r_)
    throw std::invalid_argument("BoundedAdaptiveOFB: Gamma/theta_hat0 size differs from r");
}

std::vector<Channel> BoundedAdaptiveOFB::channels() const {
  return {{"theta_hat", r_}, {"vartheta", n_}};
}

void BoundedAdaptiveOFB::initial_state(double t0, const Vec& q0, StateVec& s) const {
  trajectory::Desired d;
  desired_->evaluate(t0, d);
  const Vec e = d.q - q0;
  const Regressor Yd = model_->Y(d.q, d.qdot, d.qddot);
  s.resize(n_ + r_);
  s.head(n_) = -k_.B.cwiseProduct(e);   // vartheta(0) = 0
  s.segment(n_, r_) = -Yd.transpose() * e;  // theta_hat(0) = theta_hat0
}

void BoundedAdaptiveOFB::law(double t, const Vec& q, const Vec& /*qdot: never used*/,
                             const StateVec& s, Vec& tau_cmd, StateVec& s_dot) const {
  trajectory::Desired d;
  desired_->evaluate(t, d);
  const Vec e = d.q - q;
  const Vec vartheta = s.head(n_) + k_.B.cwiseProduct(e);                  // (12)
  Regressor Yd, Yd_dot;
  model_->Y_and_Y_dot(d.q, d.qdot, d.qddot, d.qdddot, Yd, Yd_dot);
  // lazyProduct: coefficient-wise products, no GEMV dispatch for these tiny sizes.
  const ParamVec theta_hat =
      k_.theta_hat0 + k_.Gamma.cwiseProduct(Yd.transpose().lazyProduct(e) + s.segment(n_, r_));  // (13)
  const Vec tanh_vartheta = tanh_of(vartheta);
  const Vec tanh_sigma_e = tanh_of(k_.sigma * e);

  tau_cmd = Yd.lazyProduct(theta_hat) + k_.Kv.cwiseProduct(tanh_vartheta) +
            k_.Kp.cwiseProduct(tanh_sigma_e);                                 // (10)

  s_dot.resize(n_ + r_);
  s_dot.head(n_) = -k_.A.cwiseProduct(tanh_vartheta);                         // (11)
  Vec drive = tanh_sigma_e;
  if (k_.update_law == UpdateLaw::closed_loop) drive -= tanh_vartheta;       // (15), (28)
  s_dot.segment(n_, r_) =
      k_.xi * Yd.transpose().lazyProduct(drive) - Yd_dot.transpose().lazyProduct(e);
}

void BoundedAdaptiveOFB::signals(double t, const Vec& q, const StateVec& s,
                                 SignalVec& out) const {
  trajectory::Desired d;
  desired_->evaluate(t, d);
  const Vec e = d.q - q;
  const Regressor Yd = model_->Y(d.q, d.qdot, d.qddot);
  out.resize(r_ + n_);
  out.head(r_) = k_.theta_hat0 + k_.Gamma.cwiseProduct(Yd.transpose() * e + s.segment(n_, r_));
  out.segment(r_, n_) = s.head(n_) + k_.B.cwiseProduct(e);
}

}  // namespace armctl::control

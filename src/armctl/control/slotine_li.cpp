#include "armctl/control/slotine_li.hpp"

#include <stdexcept>

namespace armctl::control {

SlotineLi::SlotineLi(std::shared_ptr<const model::Manipulator> model,
                     std::shared_ptr<const trajectory::Trajectory> desired, SlotineLiGains gains,
                     Vec tau_max)
    : TrackingController("SlotineLi", std::move(model), std::move(desired), std::move(tau_max)),
      gains_(std::move(gains)) {
  require_per_joint({gains_.Lambda.size(), gains_.Kd.size()});
  require_per_parameter({gains_.Gamma.size(), gains_.theta_hat0.size()});
}

std::vector<Channel> SlotineLi::channels() const { return {{"theta_hat", r_}}; }

void SlotineLi::initial_state(double, const Vec&, StateVec& s) const { s = gains_.theta_hat0; }

void SlotineLi::law(double t, const Vec& q, const Vec& qdot, const StateVec& s,
                    model::ManipulatorData& md, Vec& tau_cmd, StateVec& s_dot) const {
  trajectory::Desired d;
  desired_->evaluate(t, d);
  const Vec e = d.q - q, e_dot = d.qdot - qdot;
  const Vec qr_dot = d.qdot + gains_.Lambda.cwiseProduct(e);
  const Vec qr_ddot = d.qddot + gains_.Lambda.cwiseProduct(e_dot);
  const Vec sv = e_dot + gains_.Lambda.cwiseProduct(e);  // s = qr' - q'
  Regressor Y;
  model_->Y_sl(q, qdot, qr_dot, qr_ddot, md, Y);
  ParamVec theta_hat(r_);
  for (int j = 0; j < r_; ++j) theta_hat(j) = gains_.projection.clamp(j, s(j));
  tau_cmd = Y.lazyProduct(theta_hat) + gains_.Kd.cwiseProduct(sv);
  s_dot = gains_.Gamma.cwiseProduct(Y.transpose().lazyProduct(sv));
  for (int j = 0; j < r_; ++j)
    s_dot(j) = gains_.projection.rate(j, s(j), s_dot(j));  // Proj(theta_hat, .)
}

void SlotineLi::signals(double, const Vec&, const StateVec& s, model::ManipulatorData&,
                        SignalVec& out) const {
  out = s.head(r_);
  for (int j = 0; j < r_; ++j) out(j) = gains_.projection.clamp(j, out(j));
}

}  // namespace armctl::control

#include "armctl/control/bounded_adaptive_ofb.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "armctl/model/two_link_regressor.hpp"
#include "armctl/trajectory/cosine_form.hpp"

namespace armctl::control {

BoundedAdaptiveOFB::BoundedAdaptiveOFB(std::shared_ptr<const model::Manipulator> model,
                                       std::shared_ptr<const trajectory::Trajectory> desired,
                                       BoundedAdaptiveOFBGains gains, Vec tau_max)
    : TrackingController("BoundedAdaptiveOFB", std::move(model), std::move(desired),
                         std::move(tau_max)),
      gains_(std::move(gains)) {
  require_per_joint({gains_.Kp.size(), gains_.Kv.size(), gains_.A.size(), gains_.B.size()});
  require_per_parameter({gains_.Gamma.size(), gains_.theta_hat0.size()});
  if (n_ == 2 && r_ == 5) {  // the fixed-array evaluators, when the arm and trajectory have them
    regressor_2x5_ = model_->two_link_regressor();
    cosine_ = desired_->cosine_form();
  }
  fixed_2x5_ = regressor_2x5_ && cosine_ && cosine_->dof() == 2;
}

std::vector<Channel> BoundedAdaptiveOFB::channels() const {
  return {{"theta_hat", r_}, {"vartheta", n_}};
}

std::optional<VelocitySurrogate> BoundedAdaptiveOFB::velocity_surrogate() const {
  return VelocitySurrogate{"vartheta", gains_.A.cwiseQuotient(gains_.B),
                           "(A/B) vartheta: e' low-passed at A rad/s (linearised (11)-(12))"};
}

void BoundedAdaptiveOFB::initial_state(double t0, const Vec& q0, StateVec& s) const {
  trajectory::Desired d;
  desired_->evaluate(t0, d);
  const Vec e = d.q - q0;
  const Regressor Yd = model_->Y(d.q, d.qdot, d.qddot);
  s.resize(n_ + r_);
  s.head(n_) = -gains_.B.cwiseProduct(e);   // vartheta(0) = 0
  s.segment(n_, r_) = -Yd.transpose() * e;  // theta_hat(0) = theta_hat0
}

namespace {
struct Fixed2x5 {  // a 2 x 5 array read as Y(i, j)
  const double (&a)[2][5];
  double operator()(int i, int j) const { return a[i][j]; }
};
}  // namespace

template <int N, int R>
void BoundedAdaptiveOFB::law_sized(double t, const Vec& q, const StateVec& s,
                                   model::ManipulatorData& md, Vec& tau_cmd, StateVec& s_dot,
                                   SignalVec* out) const {
  trajectory::Desired d;
  desired_->evaluate(t, d);
  Regressor Yd, Yd_dot;
  model_->Y_and_Y_dot(d.q, d.qdot, d.qddot, d.qdddot, md, Yd, Yd_dot);
  if (n_ == 2 || !out) {
    law_core<N, R, true>(d.q.data(), Yd, Yd_dot, q, s, tau_cmd, s_dot, out);
    return;
  }
  // More than two joints: the law's sums may round differently from signals()'s Eigen product, so
  // the signals are formed as signals() forms them, from the same desired state (evaluating it
  // again at t gives the same bits) and the same Yd: an arm's Y_and_Y_dot gives Y's bits at that
  // state (Manipulator::Y_and_Y_dot), so asking Y again would only copy it.
  law_core<N, R, true>(d.q.data(), Yd, Yd_dot, q, s, tau_cmd, s_dot, nullptr);
  signals_at(d.q, Yd, q, s, *out);
}

void BoundedAdaptiveOFB::law_fixed_2x5(double t, const Vec& q, const StateVec& s, Vec& tau_cmd,
                                       StateVec& s_dot, SignalVec* out,
                                       double (&desired)[4][2]) const {
  auto& [qd, qd_dot, qd_ddot, qd_dddot] = desired;
  cosine_->evaluate_into<2>(t, qd, qd_dot, qd_ddot, qd_dddot);
  double Yd[2][5], Yd_dot[2][5];
  regressor_2x5_->Y_and_Y_dot_2x5(qd, qd_dot, qd_ddot, qd_dddot, Yd, Yd_dot);
  if (gains_.projection.active())
    law_core<2, 5, true>(qd, Fixed2x5{Yd}, Fixed2x5{Yd_dot}, q, s, tau_cmd, s_dot, out);
  else  // no box: clamp and rate are the identity
    law_core<2, 5, false>(qd, Fixed2x5{Yd}, Fixed2x5{Yd_dot}, q, s, tau_cmd, s_dot, out);
}

// The law with the joint and parameter counts fixed at compile time when N, R > 0 (the 2-link arm:
// the loops unroll, no run-time bounds), else n_ and r_. The same operations in the same order
// either way, so both give the same bits. With `out`, also the logged signals at (t, q, s), as
// signals() computes them (theta_hat clamped, vartheta), from the same Yd and e.
template <int N, int R, bool Boxed, class Y>
void BoundedAdaptiveOFB::law_core(const double* qd, const Y& Yd, const Y& Yd_dot, const Vec& q,
                                  const StateVec& s, Vec& tau_cmd, StateVec& s_dot,
                                  SignalVec* out) const {
  const int n = N > 0 ? N : n_, r = R > 0 ? R : r_;
  // Plain loops over the (tiny) joint and parameter counts: Eigen's dynamic-size expression
  // machinery costs more than the arithmetic here.
  double e[kMaxDof], tanh_vartheta[kMaxDof], tanh_sigma_e[kMaxDof], drive[kMaxDof];
  const bool closed_loop = gains_.update_law == UpdateLaw::closed_loop;
  for (int i = 0; i < n; ++i) {
    e[i] = qd[i] - q(i);
    const double vartheta = s(i) + gains_.B(i) * e[i];  // (12)
    tanh_vartheta[i] = std::tanh(vartheta);
    tanh_sigma_e[i] = std::tanh(gains_.sigma * e[i]);
    drive[i] = closed_loop ? tanh_sigma_e[i] - tanh_vartheta[i] : tanh_sigma_e[i];  // (15), (28)
    if (out) (*out)(r + i) = vartheta;
  }
  double theta_hat[kMaxParams];
  s_dot.resize(n + r);
  for (int j = 0; j < r; ++j) {
    double Yte = 0, Ydte = 0, Ytdrive = 0;
    for (int i = 0; i < n; ++i) {
      Yte += Yd(i, j) * e[i];
      Ydte += Yd_dot(i, j) * e[i];
      Ytdrive += Yd(i, j) * drive[i];
    }
    const double raw = gains_.theta_hat0(j) + gains_.Gamma(j) * (Yte + s(n + j));  // (13)
    const double z_dot = gains_.xi * Ytdrive - Ydte;
    theta_hat[j] = Boxed ? gains_.projection.clamp(j, raw) : raw;
    if (out) (*out)(j) = theta_hat[j];
    s_dot(n + j) =
        Boxed ? gains_.projection.rate(j, raw, z_dot) : z_dot;  // z', projected when boxed
  }
  tau_cmd.resize(n);
  for (int i = 0; i < n; ++i) {
    double Ytheta = 0;
    for (int j = 0; j < r; ++j) Ytheta += Yd(i, j) * theta_hat[j];
    tau_cmd(i) = Ytheta + gains_.Kv(i) * tanh_vartheta[i] + gains_.Kp(i) * tanh_sigma_e[i];  // (10)
    s_dot(i) = -gains_.A(i) * tanh_vartheta[i];                                              // (11)
  }
}

void BoundedAdaptiveOFB::sample(double t, const Vec& q, const Vec* qdot, ControllerData& d,
                                SignalVec* signals) const {
  if (!fixed_2x5_) return Controller::sample(t, q, qdot, d, signals);
  step_state(t, d);
  if (signals) signals->resize(r_ + n_);
  double desired[4][2];
  law_fixed_2x5(t, q, d.s, d.tau_cmd, d.s_dot, signals, desired);
  const Vec& tau_max = this->tau_max();
  d.tau.resize(2);
  d.qd.resize(2);
  d.qd_dot.resize(2);
  for (int i = 0; i < 2; ++i) {  // (16), as saturate()
    d.tau(i) = std::min(std::max(d.tau_cmd(i), -tau_max(i)), tau_max(i));
    d.qd(i) = desired[0][i];
    d.qd_dot(i) = desired[1][i];
  }
  d.desired_valid = true;
}

void BoundedAdaptiveOFB::law(double t, const Vec& q, const Vec& /*qdot: never used*/,
                             const StateVec& s, model::ManipulatorData& md, Vec& tau_cmd,
                             StateVec& s_dot) const {
  double desired[4][2];
  if (fixed_2x5_)  // e.g. the paper's arm and trajectory
    law_fixed_2x5(t, q, s, tau_cmd, s_dot, nullptr, desired);
  else if (n_ == 2 && r_ == 5)
    law_sized<2, 5>(t, q, s, md, tau_cmd, s_dot, nullptr);
  else
    law_sized<0, 0>(t, q, s, md, tau_cmd, s_dot, nullptr);
}

void BoundedAdaptiveOFB::law_and_signals(double t, const Vec& q, const Vec& /*qdot*/,
                                         const StateVec& s, model::ManipulatorData& md,
                                         Vec& tau_cmd, StateVec& s_dot, SignalVec& out) const {
  // For two joints Yd^T e is one rounded sum in the law's loop and in signals()'s Eigen product
  // alike, so the fused signals are the same bits; for more joints Eigen's product may sum in
  // another order, so those arms form the signals as signals() does (law_sized).
  if (n_ != 2) return law_sized<0, 0>(t, q, s, md, tau_cmd, s_dot, &out);
  out.resize(r_ + n_);
  double desired[4][2];
  if (fixed_2x5_)
    law_fixed_2x5(t, q, s, tau_cmd, s_dot, &out, desired);
  else if (r_ == 5)
    law_sized<2, 5>(t, q, s, md, tau_cmd, s_dot, &out);
  else
    law_sized<2, 0>(t, q, s, md, tau_cmd, s_dot, &out);
}

void BoundedAdaptiveOFB::signals(double t, const Vec& q, const StateVec& s,
                                 model::ManipulatorData& md, SignalVec& out) const {
  trajectory::Desired d;
  desired_->evaluate(t, d);
  Regressor Yd;
  model_->Y(d.q, d.qdot, d.qddot, md, Yd);
  signals_at(d.q, Yd, q, s, out);
}

void BoundedAdaptiveOFB::signals_at(const Vec& qd, const Regressor& Yd, const Vec& q,
                                    const StateVec& s, SignalVec& out) const {
  const Vec e = qd - q;
  out.resize(r_ + n_);
  out.head(r_) =
      gains_.theta_hat0 + gains_.Gamma.cwiseProduct(Yd.transpose() * e + s.segment(n_, r_));
  for (int j = 0; j < r_; ++j) out(j) = gains_.projection.clamp(j, out(j));
  out.segment(r_, n_) = s.head(n_) + gains_.B.cwiseProduct(e);
}

}  // namespace armctl::control

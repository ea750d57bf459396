#pragma once
// PD tracking with exact gravity compensation, from position only (the simplest non-adaptive
// baseline). The velocity error is a dirty derivative of e, bandwidth b per joint:
//
//   e    = qd - q,    v = b s/(s + b) e   i.e.   v = B (e - w),  w' = v,  w(0) = e(0) (v(0) = 0)
//   tau  = G(q) + Kp e + Kd v
// then the shared saturation (16) clips tau to +-tau_max ("saturated PD"). No feedforward of
// M qd'' + Vm qd': on a moving trajectory the error does not vanish; it is O(|M qd''| / Kp).
// With qd constant it is Takegaki-Arimoto PD + G regulation (globally asymptotically stable
// unsaturated; Kelly 1997 for the filtered-velocity version). docs/controllers.md.  State = w.
#include <memory>

#include "armctl/control/tracking_controller.hpp"
#include "armctl/model/manipulator.hpp"
#include "armctl/trajectory/trajectory.hpp"

namespace armctl::control {

struct PdGravityGains {
  Vec Kp, Kd;  // per joint, > 0
  Vec b;       // dirty-derivative bandwidth, rad/s, > 0
};

class PdGravity final : public TrackingController {
 public:
  PdGravity(std::shared_ptr<const model::Manipulator> model,
            std::shared_ptr<const trajectory::Trajectory> desired, PdGravityGains gains,
            Vec tau_max);

  std::string type() const override { return "pd_gravity"; }
  int state_size() const override { return n_; }
  std::vector<Channel> channels() const override;  // v (filtered e')

  void initial_state(double t0, const Vec& q0, StateVec& s) const override;
  using Controller::law;  // the convenience forms without a workspace
  using Controller::signals;
  void law(double t, const Vec& q, const Vec& qdot, const StateVec& s, model::ManipulatorData& md,
           Vec& tau_cmd, StateVec& s_dot) const override;
  void signals(double t, const Vec& q, const StateVec& s, model::ManipulatorData& md,
               SignalVec& out) const override;

  const PdGravityGains& gains() const { return gains_; }

 private:
  PdGravityGains gains_;
};

}  // namespace armctl::control

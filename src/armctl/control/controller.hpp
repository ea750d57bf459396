#pragma once
// A digital tracking controller that measures joint positions only.
//
// What a controller *is* (its gains, its model structure, its desired trajectory, the torque
// limits) lives in a const Controller; what it *holds while running* (its internal state, the
// last torque) lives in a ControllerData, as Pinocchio separates Model and Data.
//
// Every controller is written once, in continuous time, as
//     tau_cmd = law(t, q, s)      and      s' = f(t, q, s),
// with s its internal state (filters, integrals). The simulator integrates s together with the
// plant in `continuous` mode; `update()` discretises it for a real sampled loop.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "armctl/control/admissibility.hpp"
#include "armctl/model/manipulator.hpp"
#include "armctl/types.hpp"

namespace armctl::control {

// A block of logged signals, e.g. {"theta_hat", 5} gives columns theta_hat1..theta_hat5.
struct Channel {
  std::string name;
  int size;
};

// What a velocity-free controller uses in place of the error rate e' = qd' - q': one of its
// logged channels times a per-joint scale that puts it in rad/s, so that it can be drawn against
// the true e' (which only the simulation knows).
struct VelocitySurrogate {
  std::string channel;  // a name from channels(), one component per joint
  Vec scale;            // per joint: e'_i ~ scale_i * channel_i
  std::string meaning;  // how it stands in for e', for captions
};

struct ControllerData {
  double t = 0.0;  // time of the last update
  StateVec s;      // internal state at t
  StateVec s_dot;  // its derivative at t (for the forward step to the next sample)
  Vec tau_cmd;     // commanded torque, before saturation
  Vec tau;         // applied torque, after saturation (16)
  bool started = false;
  // The model workspace the controller's law computes in: this data's own, so two threads
  // running the same controller never share scratch memory.
  std::unique_ptr<model::ManipulatorData> model_data;
};

class Controller {
 public:
  explicit Controller(Vec tau_max) : tau_max_(std::move(tau_max)) {}
  virtual ~Controller() = default;

  virtual std::string type() const = 0;
  virtual int dof() const = 0;
  virtual int state_size() const = 0;
  // Only controllers that declare it receive a measured velocity; others are handed NaN.
  virtual bool needs_velocity() const { return false; }
  virtual std::vector<Channel> channels() const = 0;
  // The signal standing in for e' (see VelocitySurrogate); none by default.
  virtual std::optional<VelocitySurrogate> velocity_surrogate() const { return std::nullopt; }

  // The model workspace law() and signals() compute in (ControllerData::model_data); the
  // default is an empty one, for controllers without a model.
  virtual std::unique_ptr<model::ManipulatorData> make_model_data() const;

  // Internal state at the first sample, from the first measurement.
  virtual void initial_state(double t0, const Vec& q0, StateVec& s) const = 0;
  // Continuous-time law: commanded torque and internal-state derivative. `md` comes from
  // make_model_data() (one per thread); no heap allocation.
  virtual void law(double t, const Vec& q, const Vec& qdot, const StateVec& s,
                   model::ManipulatorData& md, Vec& tau_cmd, StateVec& s_dot) const = 0;
  // Logged signals (sizes as channels()) at a state; `md` as for law().
  virtual void signals(double t, const Vec& q, const StateVec& s, model::ManipulatorData& md,
                       SignalVec& out) const = 0;
  // Convenience forms with a temporary workspace: for tests and set-up, never in a loop.
  void law(double t, const Vec& q, const Vec& qdot, const StateVec& s, Vec& tau_cmd,
           StateVec& s_dot) const;
  void signals(double t, const Vec& q, const StateVec& s, SignalVec& out) const;
  int num_signals() const;

  // Admissibility hooks (control/admissibility.hpp). Conditions on the gains and torque limits
  // alone (cheap: the tuner checks them before each trial); none by default.
  virtual std::vector<Condition> gain_conditions(const Vec& tau_max) const;
  // The controller's own conditions given what is known before a run; false (the default) when
  // it states none beyond the controller-independent (16).
  virtual bool admissibility(const AdmissibilityContext& ctx, AdmissibilityResult& out) const;

  // Saturation (16): tau_i = tau_max_i sat(tau_cmd_i / tau_max_i).
  void saturate(const Vec& tau_cmd, Vec& tau) const;
  const Vec& tau_max() const { return tau_max_; }

  // Digital use: reset at the first sample, then one update per sample. The internal state is
  // advanced from the previous sample by a forward (explicit Euler) step, so tau_k depends on
  // measurements up to k only. No heap allocation.
  ControllerData make_data() const;
  void reset(double t0, const Vec& q0, ControllerData& d) const;
  const Vec& update(double t, const Vec& q_measured, ControllerData& d) const;
  const Vec& update(double t, const Vec& q_measured, const Vec& qdot_measured,
                    ControllerData& d) const;

 private:
  Vec tau_max_;
};

}  // namespace armctl::control

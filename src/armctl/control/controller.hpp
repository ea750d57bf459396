#pragma once
/// @file
/// A digital tracking controller that measures joint positions only.
///
/// What a controller *is* (its gains, its model structure, its desired trajectory, the torque
/// limits) lives in a const Controller; what it *holds while running* (its internal state, the
/// last torque) lives in a ControllerData, as Pinocchio separates Model and Data.
///
/// Every controller is written once, in continuous time, as
///     tau_cmd = law(t, q, s)      and      s' = f(t, q, s),
/// with s its internal state (filters, integrals). The simulator integrates s together with the
/// plant in `continuous` mode; `update()` discretises it for a real sampled loop.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "armctl/control/admissibility.hpp"
#include "armctl/model/manipulator.hpp"
#include "armctl/types.hpp"

namespace armctl::trajectory {
class Trajectory;
}  // namespace armctl::trajectory

namespace armctl::control {

/// A block of logged signals, e.g. {"theta_hat", 5} gives columns theta_hat1..theta_hat5.
struct Channel {
  std::string name;  ///< column prefix
  int size;          ///< number of columns
};

/// What a velocity-free controller uses in place of the error rate e' = qd' - q': one of its
/// logged channels times a per-joint scale that puts it in rad/s, so that it can be drawn against
/// the true e' (which only the simulation knows).
struct VelocitySurrogate {
  std::string channel;  ///< a name from channels(), one component per joint
  Vec scale;            ///< per joint: e'_i ~ scale_i * channel_i
  std::string meaning;  ///< how it stands in for e', for captions
};

/// What a controller holds while running (one per loop or thread; made by make_data()).
struct ControllerData {
  double t = 0.0;        ///< time of the last update
  StateVec s;            ///< internal state at t
  StateVec s_dot;        ///< its derivative at t (for the forward step to the next sample)
  Vec tau_cmd;           ///< commanded torque, before saturation
  Vec tau;               ///< applied torque, after saturation (16)
  bool started = false;  ///< reset() was called
  /// The desired position qd(t) the last update evaluated, when `desired_valid` (a tracking
  /// controller's fixed-size path sets it): a caller that logs it with the same trajectory
  /// (Controller::desired_trajectory()) takes it from here instead of evaluating the trajectory
  /// again at t, which gives the same bits.
  Vec qd;
  Vec qd_dot;                  ///< the desired velocity qd'(t) of the last update, as qd
  bool desired_valid = false;  ///< qd and qd_dot hold qd(t), qd'(t) of the last update
  /// The model workspace the controller's law computes in: this data's own, so two threads
  /// running the same controller never share scratch memory.
  std::unique_ptr<model::ManipulatorData> model_data;
};

/// The controller interface: a continuous-time law plus its digital use. Concrete laws
/// (`bounded_adaptive_ofb`, `dcal_ofb`, `slotine_li`, `pd_gravity`) are found through the registry.
class Controller {
 public:
  /// `tau_max`: the per-joint torque bound of (16).
  explicit Controller(Vec tau_max) : tau_max_(std::move(tau_max)) {}
  virtual ~Controller() = default;

  /// The registry name of the law, e.g. "bounded_adaptive_ofb".
  virtual std::string type() const = 0;
  /// Number of joints n.
  virtual int dof() const = 0;
  /// Size of the internal state s.
  virtual int state_size() const = 0;
  /// Only controllers that declare it receive a measured velocity; others are handed NaN.
  virtual bool needs_velocity() const { return false; }
  /// The logged signal blocks, in the order signals() writes them.
  virtual std::vector<Channel> channels() const = 0;
  /// The signal standing in for e' (see VelocitySurrogate); none by default.
  virtual std::optional<VelocitySurrogate> velocity_surrogate() const { return std::nullopt; }

  /// The model workspace law() and signals() compute in (ControllerData::model_data); the
  /// default is an empty one, for controllers without a model.
  virtual std::unique_ptr<model::ManipulatorData> make_model_data() const;

  /// Internal state at the first sample, from the first measurement.
  virtual void initial_state(double t0, const Vec& q0, StateVec& s) const = 0;
  /// Continuous-time law: commanded torque and internal-state derivative. `md` comes from
  /// make_model_data() (one per thread); no heap allocation.
  virtual void law(double t, const Vec& q, const Vec& qdot, const StateVec& s,
                   model::ManipulatorData& md, Vec& tau_cmd, StateVec& s_dot) const = 0;
  /// Logged signals (sizes as channels()) at a state; `md` as for law().
  virtual void signals(double t, const Vec& q, const StateVec& s, model::ManipulatorData& md,
                       SignalVec& out) const = 0;
  /// law() and signals() at the same (t, q, s) in one pass, for a logged sample: what the two
  /// give separately, bit for bit. The default calls them in turn; a law that can share its
  /// trajectory and regressor evaluation with the signals overrides it.
  virtual void law_and_signals(double t, const Vec& q, const Vec& qdot, const StateVec& s,
                               model::ManipulatorData& md, Vec& tau_cmd, StateVec& s_dot,
                               SignalVec& out) const;
  /// law() with a temporary workspace: for tests and set-up, never in a loop.
  void law(double t, const Vec& q, const Vec& qdot, const StateVec& s, Vec& tau_cmd,
           StateVec& s_dot) const;
  /// signals() with a temporary workspace: for tests and set-up, never in a loop.
  void signals(double t, const Vec& q, const StateVec& s, SignalVec& out) const;
  /// Total size of the channels.
  int num_signals() const;

  /// The desired trajectory the law tracks (the one whose qd(t), qd'(t) an update may leave in
  /// ControllerData::qd, qd_dot); none by default.
  virtual const trajectory::Trajectory* desired_trajectory() const { return nullptr; }

  /// Admissibility hook (control/admissibility.hpp): conditions on the gains and torque limits
  /// alone (cheap: the tuner checks them before each trial); none by default.
  virtual std::vector<Condition> gain_conditions(const Vec& tau_max) const;
  /// The controller's own conditions given what is known before a run; false (the default) when
  /// it states none beyond the controller-independent (16).
  virtual bool admissibility(const AdmissibilityContext& ctx, AdmissibilityResult& out) const;

  /// Saturation (16): tau_i = tau_max_i sat(tau_cmd_i / tau_max_i).
  void saturate(const Vec& tau_cmd, Vec& tau) const;
  /// The per-joint torque bound of (16).
  const Vec& tau_max() const { return tau_max_; }

  /// @name Digital use
  /// Reset at the first sample, then one update per sample. The internal state is advanced from
  /// the previous sample by a forward (explicit Euler) step, so tau_k depends on measurements up
  /// to k only. No heap allocation in update().
  ///@{

  ControllerData make_data() const;                               ///< a fresh running state
  void reset(double t0, const Vec& q0, ControllerData& d) const;  ///< first sample at t0
  /// One sample: returns the applied (saturated) torque, also in d.tau.
  const Vec& update(double t, const Vec& q_measured, ControllerData& d) const;
  /// The same for a controller that needs_velocity().
  const Vec& update(double t, const Vec& q_measured, const Vec& qdot_measured,
                    ControllerData& d) const;
  /// update() of a logged sample: also writes signals(t, q_measured, d.s) (after the update) into
  /// `signals`, through law_and_signals(). `qdot_measured` may be null (NaN handed to the law).
  const Vec& update_and_signals(double t, const Vec& q_measured, const Vec* qdot_measured,
                                ControllerData& d, SignalVec& signals) const;
  ///@}

 protected:
  /// One sample of update() and update_and_signals(): the forward step of the state to t
  /// (step_state()), the law at (t, q, d.s) into d.tau_cmd and d.s_dot (with the signals into
  /// `signals` when it is not null, as law_and_signals()), the saturation (16) into d.tau.
  /// `qdot` may be null (NaN handed to the law). A law may override it with a fused form of the
  /// same arithmetic (the same bits); update() sets d.t and d.started after it.
  virtual void sample(double t, const Vec& q, const Vec* qdot, ControllerData& d,
                      SignalVec* signals) const;
  /// The forward (explicit Euler) step of the internal state to t, from the second sample on;
  /// throws std::logic_error unless t is after the previous sample's time. Inline: it is part of
  /// every sample.
  void step_state(double t, ControllerData& d) const {
    if (!d.started) return;
    if (!(t > d.t)) throw_time_not_increasing();
    const double h = t - d.t;
    for (Eigen::Index i = 0; i < d.s.size(); ++i) d.s(i) += h * d.s_dot(i);
  }

 private:
  [[noreturn]] static void throw_time_not_increasing();  // the std::logic_error of step_state()
  Vec tau_max_;
};

}  // namespace armctl::control

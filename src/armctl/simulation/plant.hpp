#pragma once
/// @file
/// The plant: the robot that is simulated, as distinct from the controller's model (the
/// scenario's `robot`). A Plant is what the simulated robot *is* (const, shareable); a PlantData
/// is what one run of it *holds* (its state, its scratch), made once by make_data().
///
/// Two engines: ArmctlPlant (our dynamics, a Manipulator, here) and MujocoPlant
/// (plant_mujoco.hpp). Effects common to both (the torque-rate limit, external torques) are in
/// PlantEffects; how the applied torque is formed is in the simulator's sampled loop.
/// Thread safety: a Plant's const members may be called from any number of threads at once, each
/// with its own PlantData.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "armctl/model/manipulator.hpp"
#include "armctl/model/payload.hpp"
#include "armctl/types.hpp"

namespace armctl::simulation {

/// An external joint torque (N m) acting from `t_start` on: a constant step, a sine
/// amplitude sin(2 pi frequency (t - t_start)), or Gaussian noise of standard deviation
/// `amplitude`, drawn anew each `hold` seconds from `seed` (so a run is repeatable).
struct Disturbance {
  /// Its time course.
  enum class Type {
    none,  ///< no disturbance
    step,  ///< `amplitude` from t_start on
    sine,  ///< amplitude sin(2 pi frequency (t - t_start))
    noise  ///< Gaussian, standard deviation `amplitude`, held for `hold` s
  };
  Type type = Type::none;  ///< which of the above
  Vec amplitude;           ///< N m per joint
  double t_start = 0.0;    ///< s
  double frequency = 1.0;  ///< Hz (sine)
  double hold = 1e-3;      ///< s (noise)
  std::uint64_t seed = 1;  ///< noise
  /// The torque at time t (no allocation: a stateless hash of (seed, t / hold) for noise).
  void evaluate(double t, Vec& out) const;
};

/// Unmodelled joint friction from `t_start` on: tau_f = -viscous qdot - coulomb tanh(qdot / v_c).
/// The Coulomb part is smoothed over v_c = coulomb_velocity so that RK4 sees a Lipschitz force.
struct Friction {
  Vec viscous;                     ///< N m s/rad per joint; empty = none
  Vec coulomb;                     ///< N m per joint; empty = none
  double coulomb_velocity = 0.01;  ///< rad/s
  double t_start = 0.0;            ///< s
  /// No friction at all.
  bool empty() const { return viscous.size() == 0 && coulomb.size() == 0; }
  void evaluate(double t, const Vec& qdot, Vec& out) const;  ///< adds into out
};

/// What the plant adds to the nominal arm, in either engine.
struct PlantEffects {
  Friction friction;        ///< unmodelled joint friction
  Disturbance disturbance;  ///< external joint torque
  Vec torque_rate_max;      ///< N m/s per joint; empty = no rate limit
};

/// The state of one run of a plant. q and qdot are kept current by reset() and step().
struct PlantData {
  virtual ~PlantData() = default;  ///< Each engine extends it.
  Vec q;                           ///< rad, joint positions
  Vec qdot;                        ///< rad/s, joint velocities
  Vec tau_ext;                     ///< friction + disturbance at the last substep's start (logged)
  long rhs_evals = 0;              ///< dynamics evaluations so far
};

/// The simulated robot (see the file comment): the interface of both engines.
class Plant {
 public:
  virtual ~Plant() = default;              ///< Plants are used through this interface.
  virtual std::string engine() const = 0;  ///< "armctl" or "mujoco"
  virtual int dof() const = 0;             ///< Joints n.
  /// Joint names in order, as the plant names them (matched to the robot's by the reader).
  virtual std::vector<std::string> joint_names() const = 0;
  /// A new run's state and scratch (allocates; once per run, before the loop).
  virtual std::unique_ptr<PlantData> make_data() const = 0;
  /// Sets the state at t0 (q, qdot).
  virtual void reset(double t0, const Vec& q, const Vec& qdot, PlantData& d) const = 0;
  /// Advances the state over one control period [t, t + h] with the motor torque `tau` held
  /// (zero-order hold), in substeps(). Returns empty on success, else why the plant failed
  /// (a MuJoCo warning); no allocation on success.
  virtual std::string step(double t, double h, const Vec& tau, PlantData& d) const = 0;
  /// Integration steps per control period.
  virtual int substeps() const = 0;
  /// The plant's parameters in the controller model's theta at the end of the run, when known
  /// (armctl engine: the arm with its payload); the metrics compare theta_hat with it.
  virtual std::optional<ParamVec> final_theta() const { return std::nullopt; }
  /// True when the plant is the nominal robot with nothing added (no plant section): the log
  /// then has exactly today's columns.
  virtual bool nominal() const { return false; }
  /// The same plant (substeps, effects, a payload attaching at the same time) on another arm of
  /// the same structure: robust tuning's perturbed copies of a scenario's plant. Null when the
  /// plant cannot be rebuilt on an arm (MuJoCo simulates its model file, which the arm's named
  /// parameters do not reach).
  virtual std::shared_ptr<const Plant> with_arm(
      std::shared_ptr<const model::Manipulator> arm) const {
    (void)arm;
    return nullptr;
  }
  const PlantEffects& effects() const { return effects_; }  ///< What is added to the arm.

 protected:
  /// For the engines.
  explicit Plant(PlantEffects effects) : effects_(std::move(effects)) {}
  PlantEffects effects_;  ///< What is added to the arm.
};

/// Our own dynamics as the plant: `arm` until `t_attach`, `loaded` (the arm with its payload) from
/// then on, plus the effects; RK4 (odeint runge_kutta4) with `substeps` steps per period.
/// `payload`, when given, is the payload that made `loaded` (`arm->with_payload(*payload)`): with
/// it the plant can be rebuilt on another arm (with_arm).
class ArmctlPlant final : public Plant {
 public:
  /// @param arm       the nominal arm (not null)
  /// @param substeps  RK4 steps per control period (>= 1)
  /// @param effects   friction, disturbance, torque-rate limit
  /// @param loaded    the arm with its payload, from t_attach on; null: none
  /// @param t_attach  s, when the payload is attached
  /// @param payload   the payload that made `loaded`, when known (needed by with_arm)
  ArmctlPlant(std::shared_ptr<const model::Manipulator> arm, int substeps,
              PlantEffects effects = {}, std::shared_ptr<const model::Manipulator> loaded = nullptr,
              double t_attach = 0.0, std::optional<model::Payload> payload = std::nullopt);
  /// See Plant::with_arm: never null here.
  /// @throws std::logic_error when this plant has a loaded arm but was not given its payload
  std::shared_ptr<const Plant> with_arm(
      std::shared_ptr<const model::Manipulator> arm) const override;
  /// The arm before any payload attaches.
  const std::shared_ptr<const model::Manipulator>& arm() const { return arm_; }
  std::string engine() const override { return "armctl"; }
  int dof() const override { return arm_->dof(); }  ///< The arm's joints.
  std::vector<std::string> joint_names() const override { return arm_->joint_names(); }
  /// A PlantData with the RK4 scratch (allocates).
  std::unique_ptr<PlantData> make_data() const override;
  void reset(double t0, const Vec& q, const Vec& qdot, PlantData& d) const override;
  std::string step(double t, double h, const Vec& tau, PlantData& d) const override;
  int substeps() const override { return substeps_; }
  std::optional<ParamVec> final_theta() const override;
  bool nominal() const override { return nominal_; }

 private:
  const model::Manipulator& at(double t) const;
  void step_two_link(double h, const Vec& tau, PlantData& d) const;  ///< step() via two_link_
  std::shared_ptr<const model::Manipulator> arm_, loaded_;
  /// No payload, friction, disturbance or rate limit: decided once, at construction.
  bool nominal_ = false;
  /// The arm's closed form when the plant is nominal and the arm has one (else null).
  const model::TwoLinkDynamics* two_link_ = nullptr;
  double t_attach_;
  int substeps_;
  std::optional<model::Payload> payload_;
};

}  // namespace armctl::simulation

#pragma once
/// @file
/// An n-link rigid arm, eq. (1):  M(q) qddot + Vm(q,qdot) qdot + G(q) + Fd qdot = tau,
/// linear in its parameters (Property 2):  ... = Y(q,qdot,qddot) theta.
///
/// What an arm *is* (its parameters) is a const Manipulator, shared freely between threads; what
/// it *holds while computing* (scratch of a recursion, cached trigonometry) is a ManipulatorData,
/// one per thread, made once by make_data() and passed to the workspace forms below, which then
/// touch no heap. The convenience forms without a workspace make a temporary one: for tests,
/// set-up and reports, never inside a loop.
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "armctl/model/payload.hpp"
#include "armctl/model/two_link_dynamics.hpp"
#include "armctl/model/two_link_regressor.hpp"
#include "armctl/types.hpp"

namespace armctl::model {

/// Scratch of one arm for one thread. Arms that need none use this empty base.
struct ManipulatorData {
  virtual ~ManipulatorData() = default;
};

/// The model-structure interface of an arm: dynamics, regressor, limits, perturbation hooks.
/// Concrete arms (`two_link_planar`, `urdf`) are found through the registry.
class Manipulator {
 public:
  virtual ~Manipulator() = default;

  /// The registry name of the arm type, e.g. "two_link_planar", "urdf".
  virtual std::string type() const = 0;
  /// Number of joints n.
  virtual int dof() const = 0;
  /// Number of parameters r (columns of Y).
  virtual int num_params() const = 0;
  /// Names of the r parameters, in the order of theta() and of Y's columns.
  virtual std::vector<std::string> param_names() const = 0;
  virtual const Vec& Fd() const = 0;          ///< diagonal of viscous friction
  virtual const ParamVec& theta() const = 0;  ///< true parameters
  /// Joint names in order, as a plant or a robot driver names them; the default is joint1..jointN.
  virtual std::vector<std::string> joint_names() const;
  /// Torque (force) limit of each joint as the arm's description states it (a URDF's efforts),
  /// the default of `limits.tau_max`; empty (the default) when the arm type states none.
  virtual Vec effort_limits() const;
  /// Position range of each joint (rad; m for a prismatic joint), the box the model constants'
  /// suprema run over (analysis/model_constants). The default: no limits, a full turn [-pi, pi]
  /// per joint (the torus). A revolute range of 2 pi or more is a full turn.
  struct PositionLimits {
    Vec lower;  ///< per joint
    Vec upper;  ///< per joint
  };
  /// See PositionLimits.
  virtual PositionLimits position_limits() const;

  /// A workspace for the forms below; the default is an empty ManipulatorData.
  virtual std::unique_ptr<ManipulatorData> make_data() const;

  /// @name Workspace forms
  /// No heap allocation once `d` exists (outputs are resized only when their size differs, and
  /// every type here has a fixed capacity). `d` must come from this arm's make_data().
  ///@{

  /// Inertia matrix M(q), Property 1.
  virtual void M(const Vec& q, ManipulatorData& d, Mat& M_out) const = 0;
  /// Centripetal-Coriolis matrix Vm(q, qdot), Property 3.
  virtual void Vm(const Vec& q, const Vec& qdot, ManipulatorData& d, Mat& Vm_out) const = 0;
  /// Gravity torque G(q).
  virtual void G(const Vec& q, ManipulatorData& d, Vec& G_out) const = 0;
  /// Y(q,qdot,qddot) theta = M qddot + Vm qdot + G + Fd qdot      (Property 2)
  virtual void Y(const Vec& q, const Vec& qdot, const Vec& qddot, ManipulatorData& d,
                 Regressor& Y_out) const = 0;
  /// d/dt Y(q(t),qdot(t),qddot(t)) given qdddot; the update law (13) needs Yd'.
  virtual void Y_dot(const Vec& q, const Vec& qdot, const Vec& qddot, const Vec& qdddot,
                     ManipulatorData& d, Regressor& Y_dot_out) const = 0;
  /// Both at once (the controller needs both each step); arms may share the trigonometry.
  /// Y_out has the bits Y(q, qdot, qddot, d, .) gives right after on the same workspace (a
  /// controller's logged signals reuse it instead of asking Y again).
  virtual void Y_and_Y_dot(const Vec& q, const Vec& qdot, const Vec& qddot, const Vec& qdddot,
                           ManipulatorData& d, Regressor& Y_out, Regressor& Y_dot_out) const;
  /// Hook for a controller's fixed-size hot path, taken once at set-up: the closed-form 2-link
  /// regressor (TwoLinkRegressor: Y and Y' on 2 x 5 arrays, inline, the bits of Y_and_Y_dot) when
  /// the arm is the paper's 2-link arm with 5 parameters; null (the default) otherwise, and the
  /// caller uses Y_and_Y_dot.
  virtual const TwoLinkRegressor* two_link_regressor() const { return nullptr; }
  /// The closed-form forward dynamics on plain arrays (TwoLinkDynamics: inline, the bits of
  /// forward_dynamics) when the arm is the paper's 2-link arm; null (the default) otherwise, and
  /// the caller uses forward_dynamics_arrays.
  virtual const TwoLinkDynamics* two_link_dynamics() const { return nullptr; }
  /// Slotine-Li regressor: Y_sl(q,qdot,qr_dot,qr_ddot) theta = M(q) qr_ddot + Vm(q,qdot) qr_dot
  /// + G(q) + Fd qr_dot. (Y above is the special case qr = q.) The default builds it from Y alone,
  /// which is exact when Vm is Christoffel-consistent (Vm(q,x) y = Vm(q,y) x): the Coriolis part
  /// is the polarisation of c(v) = Y(q,v,0) - Y(q,0,0), whose even part is quadratic (Vm) and odd
  /// part linear (Fd).
  virtual void Y_sl(const Vec& q, const Vec& qdot, const Vec& qr_dot, const Vec& qr_ddot,
                    ManipulatorData& d, Regressor& out) const;
  /// qddot = M^-1 (tau - Vm qdot - G - Fd qdot); arms may override with a closed form.
  virtual void forward_dynamics(const Vec& q, const Vec& qdot, const Vec& tau, ManipulatorData& d,
                                Vec& qddot_out) const;
  /// forward_dynamics on plain arrays of dof() values each (the plant's RK4 stages): q, qdot,
  /// tau in, qddot out (which may not alias the inputs). The default copies them into Vecs and
  /// calls the form above; a closed form overrides it to skip the copies, with the same bits.
  virtual void forward_dynamics_arrays(const double* q, const double* qdot, const double* tau,
                                       ManipulatorData& d, double* qddot_out) const;
  ///@}

  /// @name Convenience forms
  /// Each makes a temporary workspace: for tests, set-up and reports, never in a loop.
  ///@{

  Mat M(const Vec& q) const;                    ///< M(q)
  Mat Vm(const Vec& q, const Vec& qdot) const;  ///< Vm(q, qdot)
  Vec G(const Vec& q) const;                    ///< G(q)
  /// Y(q, qdot, qddot)
  Regressor Y(const Vec& q, const Vec& qdot, const Vec& qddot) const;
  /// d/dt Y given qdddot
  Regressor Y_dot(const Vec& q, const Vec& qdot, const Vec& qddot, const Vec& qdddot) const;
  /// Y and its time derivative
  void Y_and_Y_dot(const Vec& q, const Vec& qdot, const Vec& qddot, const Vec& qdddot,
                   Regressor& Y_out, Regressor& Y_dot_out) const;
  /// The Slotine-Li regressor
  Regressor Y_sl(const Vec& q, const Vec& qdot, const Vec& qr_dot, const Vec& qr_ddot) const;
  /// qddot from tau
  Vec forward_dynamics(const Vec& q, const Vec& qdot, const Vec& tau) const;
  /// tau = M qddot + Vm qdot + G + Fd qdot
  Vec inverse_dynamics(const Vec& q, const Vec& qdot, const Vec& qddot) const;
  ///@}
  /// Kinetic energy 1/2 qdot^T M qdot, for energy checks.
  double kinetic_energy(const Vec& q, const Vec& qdot) const;
  /// Potential energy (up to a constant), for energy checks.
  virtual double potential_energy(const Vec& q) const = 0;

  /// sup over q of |G_i(q)| per joint, the precondition of (16), as the arm type computes it
  /// (compute_gravity_bound()), on the first call, then kept: a constant of the arm (of what it
  /// is), so the scenario's loader, the check and the tuner share one computation per arm. Thread
  /// safe: concurrent first callers wait for the one computation. A copy of an arm, and every arm
  /// the hooks below make (with_physical_parameters, with_payload, with_link_bodies), starts
  /// without the value and computes its own.
  const Vec& gravity_bound() const;
  /// max |G_i(q)| per joint over a grid on the box of position_limits(): a lower estimate of the
  /// supremum (256 points an axis up to 2 joints, 48 for 3, 8 beyond). Computes on every call.
  Vec sampled_gravity_bound() const;

  /// A named physical parameter: the perturbation hook for robust tuning and payloads.
  struct PhysicalParameter {
    std::string name;             ///< e.g. "m1", "lc2"
    double value;                 ///< SI units
    std::string unit;             ///< e.g. "kg", "m", "kg m^2"
    bool robust_default = false;  ///< perturbed by robust tuning when the scenario names none
  };
  /// Named physical parameters; empty (the default) when the arm cannot be perturbed.
  virtual std::vector<PhysicalParameter> physical_parameters() const;
  /// The same arm type with these values, in the order of physical_parameters(); throws
  /// InputError if they are invalid (wrong count, not finite, a mass not positive ...).
  virtual std::shared_ptr<const Manipulator> with_physical_parameters(
      const std::vector<double>& values) const;
  /// The same arm carrying `payload` rigidly on link `payload.link` (the plant's payload change);
  /// throws InputError when this arm type cannot carry one or the payload is not physical.
  virtual std::shared_ptr<const Manipulator> with_payload(const Payload& payload) const;
  /// The same arm with the rigid body of each moving link (in joint order) replaced by bodies[k]:
  /// mass, centre of mass and inertia about it, in the frame this arm uses for that link (a
  /// Payload's convention; its `link` is unused). How another engine's model of the same arm (the
  /// MuJoCo plant) is expressed in this arm's theta; joint friction and armature stay this arm's.
  /// nullptr (the default) when this arm type's links cannot be given so; throws InputError when a
  /// body does not fit the arm type (e.g. off a planar link's axis) or is not physical.
  virtual std::shared_ptr<const Manipulator> with_link_bodies(
      const std::vector<Payload>& bodies) const;

 protected:
  /// What gravity_bound() keeps, computed afresh. The default is sampled_gravity_bound(); arms
  /// with a closed form or a better estimate override it.
  virtual Vec compute_gravity_bound() const;

 private:
  /// The kept value of gravity_bound(). A copy (and a copy-assigned one) starts empty:
  /// the value is of the arm it was computed for.
  struct GravityBoundCache {
    GravityBoundCache() = default;
    /// Empty, whatever `other` holds.
    GravityBoundCache(const GravityBoundCache& /*other*/) {}
    /// Empty again, whatever `other` holds.
    GravityBoundCache& operator=(const GravityBoundCache& /*other*/);
    std::mutex mutex;   ///< guards done and value
    bool done = false;  ///< value computed
    Vec value;          ///< compute_gravity_bound() once done
  };
  mutable GravityBoundCache gravity_bound_cache_;
};

}  // namespace armctl::model

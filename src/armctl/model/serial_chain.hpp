#pragma once
/// @file
/// Any serial arm of revolute and prismatic joints (usually read from a URDF: model/urdf_loader):
/// the Newton-Euler regressor with ten inertial parameters per link plus optional armature,
/// viscous and Coulomb columns, its time derivative from one pass on dual numbers, M, a
/// Christoffel-consistent Vm, G and forward dynamics. The controllers adapt the base parameters
/// (default) or the full set. docs/model.md, "Serial chains".
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "armctl/model/base_parameters.hpp"
#include "armctl/model/manipulator.hpp"
#include "armctl/model/serial_chain_description.hpp"
#include "armctl/model/serial_chain_planar.hpp"

namespace armctl::model {

/// Which parameters the controllers adapt (the arm's theta): the identifiable combinations or all.
enum class ParameterSetKind {
  base,  ///< base parameters (model/base_parameters.hpp): the regressor Y_b has full rank
  full   ///< the 10 per link plus the extra columns, regressor rank-deficient
};

/// Whether SerialChain looks for a planar chain (model/serial_chain_planar.hpp) at construction.
enum class PlanarDetection {
  on,  ///< take the planar path when every joint turns about one fixed axis (the default)
  off  ///< always the generic 3-D pass (to compare the two)
};

/// A serial chain as a Manipulator (Newton-Euler on the description; docs/model.md). Thread
/// safety: const after construction, shared freely; per-thread state lives in make_data().
class SerialChain final : public Manipulator {
 public:
  /// Computes the base parameters (QR of the stacked full regressor) once, so construction costs
  /// up to a second on a 7-joint arm.
  /// @param c     the chain; its `source` names it in errors
  /// @param kind  which parameter set theta() and Y() use
  /// @param planar  whether to detect a planar chain and take its path (same results to round-off)
  /// @throws InputError when the chain has no joint, more than kMaxDof joints, or more than
  ///         kMaxParams parameters
  SerialChain(ChainDescription c, ParameterSetKind kind = ParameterSetKind::base,
              PlanarDetection planar = PlanarDetection::on);

  std::string type() const override { return "urdf"; }
  int dof() const override { return c_.dof(); }
  int num_params() const override { return static_cast<int>(theta_.size()); }
  std::vector<std::string> param_names() const override { return names_; }
  const Vec& Fd() const override { return Fd_; }
  const ParamVec& theta() const override { return theta_; }
  std::vector<std::string> joint_names() const override;
  Vec effort_limits() const override;
  // The description's limits; continuous joints (and revolute ranges of 2 pi or more): a full turn.
  PositionLimits position_limits() const override;
  std::unique_ptr<ManipulatorData> make_data() const override;

  using Manipulator::forward_dynamics;
  using Manipulator::G;
  using Manipulator::M;
  using Manipulator::Vm;
  using Manipulator::Y;
  using Manipulator::Y_and_Y_dot;
  using Manipulator::Y_dot;
  using Manipulator::Y_sl;

  void M(const Vec& q, ManipulatorData& d, Mat& M_out) const override;
  // Vm = (M' + D - D^T) / 2 with D = d(M qdot)/dq: the Christoffel symbols of the first kind.
  void Vm(const Vec& q, const Vec& qdot, ManipulatorData& d, Mat& Vm_out) const override;
  void G(const Vec& q, ManipulatorData& d, Vec& G_out) const override;
  void Y(const Vec& q, const Vec& qdot, const Vec& qddot, ManipulatorData& d,
         Regressor& Y_out) const override;
  void Y_dot(const Vec& q, const Vec& qdot, const Vec& qddot, const Vec& qdddot, ManipulatorData& d,
             Regressor& Y_dot_out) const override;
  void Y_and_Y_dot(const Vec& q, const Vec& qdot, const Vec& qddot, const Vec& qdddot,
                   ManipulatorData& d, Regressor& Y_out, Regressor& Y_dot_out) const override;
  // qddot = M^-1 (tau - rnea(q, qdot, 0) - friction); Coulomb friction included when modelled.
  void forward_dynamics(const Vec& q, const Vec& qdot, const Vec& tau, ManipulatorData& d,
                        Vec& qddot_out) const override;
  /// The same on the plant's arrays, read in place (the planar path copies them into Vecs).
  void forward_dynamics_arrays(const double* q, const double* qdot, const double* tau,
                               ManipulatorData& d, double* qddot_out) const override;
  double potential_energy(const Vec& q) const override;
  std::shared_ptr<const Manipulator> with_payload(const Payload& payload) const override;
  /// pi_k = inertial_parameters(bodies[k]) in the link frame of the description; InputError when
  /// a body is not rigid (physical_validity).
  std::shared_ptr<const Manipulator> with_link_bodies(
      const std::vector<Payload>& bodies) const override;
  /// Per link m, cx cy cz, Ixx Iyy Izz Ixy Ixz Iyz (about the centre of mass, link frame), then
  /// per joint fv (viscous friction): model/serial_chain_physical.cpp.
  std::vector<PhysicalParameter> physical_parameters() const override;
  /// Throws InputError when a link would not be a rigid body (physical_validity).
  std::shared_ptr<const Manipulator> with_physical_parameters(
      const std::vector<double>& values) const override;

  /// Full regressor (10 n inertial columns, then the extra groups), whatever param set is adapted.
  void Y_full(const Vec& q, const Vec& qdot, const Vec& qddot, ManipulatorData& d,
              Regressor& Y_out) const;
  /// The chain it was built from.
  const ChainDescription& description() const { return c_; }
  /// The parameter set theta() and Y() refer to.
  ParameterSetKind parameter_kind() const { return kind_; }
  /// The base-parameter map (always computed, also for ParameterSetKind::full).
  const BaseParameters& base() const { return base_; }
  /// The full parameter vector (10 per link, then the extra groups), the columns of Y_full.
  const Eigen::VectorXd& pi_full() const { return pi_full_; }
  /// Names of pi_full's entries, e.g. "m1", "Izz3", "fv2".
  std::vector<std::string> full_param_names() const;
  /// True when the dynamics take the planar path (every joint revolute about one fixed axis).
  bool planar() const { return planar_.has_value(); }

 protected:
  /// Sampled at random over the joint limits (a full turn for unlimited joints): a lower
  /// estimate (65536 points up to 2 joints, 20000 beyond).
  Vec compute_gravity_bound() const override;

 private:
  ChainDescription c_;
  ParameterSetKind kind_;
  BaseParameters base_;
  Eigen::VectorXd pi_full_;
  ParamVec theta_;
  Vec Fd_;
  std::vector<std::string> names_;
  PlanarDetection detection_;
  std::optional<planar::PlanarChain> planar_;
};

}  // namespace armctl::model

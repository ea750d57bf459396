#pragma once
/// @file
/// The paper's case-study arm (Section 6, eq. 26, Table I): two revolute links in a vertical plane,
/// angles from the horizontal, q2 relative to link 1. Derivation and misprints: docs/model.md.
#include "armctl/model/manipulator.hpp"
#include "armctl/model/two_link_dynamics.hpp"
#include "armctl/model/two_link_regressor.hpp"

namespace armctl::model {

/// The physical parameters of the arm (defaults: Table I of the paper).
struct TwoLinkParams {
  double m1 = 10.0;                    ///< kg, mass of link 1
  double m2 = 5.0;                     ///< kg, mass of link 2
  double l1 = 1.0;                     ///< m, length of link 1
  double l2 = 1.0;                     ///< m, length of link 2 (does not enter the dynamics)
  double lc1 = 0.5;                    ///< m, joint 1 to the centre of mass of link 1
  double lc2 = 0.5;                    ///< m, joint 2 to the centre of mass of link 2
  double I1 = 10.0 / 12.0;             ///< kg m^2, inertia of link 1 about its centre of mass
  double I2 = 5.0 / 12.0;              ///< kg m^2, inertia of link 2 about its centre of mass
  double g = 9.81;                     ///< m/s^2
  double fd1 = 0.0;                    ///< N m s/rad, viscous friction of joint 1
  double fd2 = 0.0;                    ///< N m s/rad, viscous friction of joint 2
  bool friction_in_regressor = false;  ///< append Fd as parameters theta6, theta7
};

/// The paper's arm (26) in closed form; theta = the five parameters of (26) (seven with
/// friction_in_regressor). Thread safety: const, shared freely; the workspace is empty.
class TwoLinkPlanar final : public Manipulator {
 public:
  /// Takes the numbers as given (the scenario reader checks their signs, registry/).
  explicit TwoLinkPlanar(const TwoLinkParams& p = {});

  std::string type() const override { return "two_link_planar"; }
  int dof() const override { return 2; }
  int num_params() const override { return p_.friction_in_regressor ? 7 : 5; }
  std::vector<std::string> param_names() const override;

  using Manipulator::forward_dynamics;  // the convenience forms without a workspace
  using Manipulator::G;
  using Manipulator::M;
  using Manipulator::Vm;
  using Manipulator::Y;
  using Manipulator::Y_and_Y_dot;
  using Manipulator::Y_dot;
  using Manipulator::Y_sl;

  /// Closed forms; the workspace is the empty base (nothing to cache between calls).
  void M(const Vec& q, ManipulatorData& d, Mat& M_out) const override;
  void Vm(const Vec& q, const Vec& qdot, ManipulatorData& d, Mat& Vm_out) const override;
  void G(const Vec& q, ManipulatorData& d, Vec& G_out) const override;
  const Vec& Fd() const override { return Fd_; }
  const ParamVec& theta() const override { return theta_; }
  void Y(const Vec& q, const Vec& qdot, const Vec& qddot, ManipulatorData& d,
         Regressor& Y_out) const override;
  void Y_dot(const Vec& q, const Vec& qdot, const Vec& qddot, const Vec& qdddot, ManipulatorData& d,
             Regressor& Y_dot_out) const override;
  /// Closed form of M qr_ddot + Vm(q,qdot) qr_dot + G (+ Fd qr_dot), with the Christoffel Vm below.
  void Y_sl(const Vec& q, const Vec& qdot, const Vec& qr_dot, const Vec& qr_ddot,
            ManipulatorData& d, Regressor& out) const override;
  void Y_and_Y_dot(const Vec& q, const Vec& qdot, const Vec& qddot, const Vec& qdddot,
                   ManipulatorData& d, Regressor& Y_out, Regressor& Y_dot_out) const override;
  /// Closed-form 2x2 solve sharing one evaluation of the trigonometry.
  void forward_dynamics(const Vec& q, const Vec& qdot, const Vec& tau, ManipulatorData& d,
                        Vec& qddot_out) const override;
  /// The same closed form on plain arrays (the plant's stages skip the Vec copies).
  void forward_dynamics_arrays(const double* q, const double* qdot, const double* tau,
                               ManipulatorData& d, double* qddot_out) const override;
  double potential_energy(const Vec& q) const override;

  /// m1, m2, l1, l2, lc1, lc2, I1, I2, g, fd1, fd2 (the fields of TwoLinkParams).
  std::vector<PhysicalParameter> physical_parameters() const override;
  std::shared_ptr<const Manipulator> with_physical_parameters(
      const std::vector<double>& values) const override;
  /// The payload merged into link 1 or 2 (payload.link 0, 1 or -1 = the last). The link frame is
  /// the one of models/two_link_planar.xml: x along the link from its joint, z in the plane of
  /// motion, y along the joint axis (normal to the plane); the in-plane moment is inertia(1,1).
  /// The model keeps each centre of mass on its link's axis, so a payload off the axis (com y or
  /// z not zero) is an InputError, with the numbers.
  std::shared_ptr<const Manipulator> with_payload(const Payload& payload) const override;
  /// m_k, lc_k = com x and I_k = inertia(1,1) (the in-plane moment) of each body, in the frame
  /// above; l_k, g and friction stay this arm's. InputError when a body is off its link's axis.
  std::shared_ptr<const Manipulator> with_link_bodies(
      const std::vector<Payload>& bodies) const override;

  /// The parameters it was built with.
  const TwoLinkParams& params() const { return p_; }

  /// The closed-form regressor (fill_Y, fill_Y_dot on plain arrays); none (null) with friction in
  /// the regressor (7 parameters).
  const TwoLinkRegressor* two_link_regressor() const override {
    return p_.friction_in_regressor ? nullptr : &regressor_;
  }
  /// Its closed-form forward dynamics (always: friction enters as Fd, wherever it is listed).
  const TwoLinkDynamics* two_link_dynamics() const override { return &dynamics_; }

 protected:
  /// Exact: |G_1| <= g (theta4 + theta5) and |G_2| <= g theta5, both reached at q = 0.
  Vec compute_gravity_bound() const override;

 private:
  using Trig = TwoLinkRegressor::Trig;

  TwoLinkParams p_;
  ParamVec theta_;
  Vec Fd_;
  TwoLinkRegressor regressor_;  // p_.g
  TwoLinkDynamics dynamics_;    // theta1..5, p_.g, Fd
};

}  // namespace armctl::model

#pragma once
/// @file
/// A serial chain whose joints are all revolute about one fixed direction (a planar chain: every
/// joint axis, at every q, is the same vector in the base frame), so every link moves in the plane
/// normal to it. Its joint torques then depend only on each link's mass, first moment in the plane
/// and moment of inertia about the axis, and the dynamics reduce to scalar angles and 2-D vectors:
/// Newton-Euler, the regressor (templated on the scalar, so Y_dot is one pass on dual numbers), M
/// by composite bodies, G, Vm and forward dynamics by an L D L^T solve. SerialChain takes this path
/// when detect() finds one (docs/model.md, "Planar chains"); it rounds differently from the
/// generic 3-D pass.
#include <array>
#include <optional>

#include "armctl/model/dual.hpp"
#include "armctl/model/serial_chain_description.hpp"
#include "armctl/types.hpp"

namespace armctl::model::planar {

/// One full regressor column of a link as a combination of the four planar coefficients
/// (m, hx, hy, J): sum_k weight[k] * coefficient[which[k]].
struct ColumnTerms {
  int col = 0;                     ///< 0..9: the column among the link's ten
  int count = 0;                   ///< how many terms (1..4)
  std::array<int, 4> which{};      ///< 0 m, 1 hx, 2 hy, 3 J
  std::array<double, 4> weight{};  ///< the weights
};

/// One link in its plane: the joint's placement in the parent's plane and the link's planar
/// inertial parameters, in the 2-D frame (e1, e2) of the link normal to the axis (e1 x e2 = axis).
struct Link {
  double cphi = 1.0;    ///< cos of the joint frame's turn about the axis at q = 0
  double sphi = 0.0;    ///< sin of that turn
  bool turned = false;  ///< the turn is not exactly zero
  double px = 0.0;      ///< the joint's origin in the parent's plane, e1 (m)
  double py = 0.0;      ///< the same, e2 (m)
  double m = 0.0;       ///< mass (kg)
  double hx = 0.0;      ///< first moment m c . e1 (kg m)
  double hy = 0.0;      ///< first moment m c . e2 (kg m)
  double J = 0.0;       ///< moment of inertia about the joint axis through the origin (kg m^2)
  int num_columns = 0;  ///< entries of `columns` in use
  std::array<ColumnTerms, 10> columns;  ///< the link's non-zero full regressor columns
};

/// Kinematics of every link in its own plane frame, scalar S (double or Dual).
template <typename S>
struct Kinematics {
  std::array<S, kMaxDof> c;   ///< cos of the joint's angle (parent-from-link rotation)
  std::array<S, kMaxDof> s;   ///< sin of it
  std::array<S, kMaxDof> w;   ///< angular velocity about the axis (rad/s)
  std::array<S, kMaxDof> wd;  ///< angular acceleration (rad/s^2)
  std::array<S, kMaxDof> ax;  ///< acceleration of the origin, e1 (m/s^2), gravity included
  std::array<S, kMaxDof> ay;  ///< the same, e2
};

/// The planar passes' scratch (in the arm's ManipulatorData: nothing allocated per call).
struct Workspace {
  Kinematics<double> k;                     ///< double passes
  Kinematics<Dual> kd;                      ///< dual passes
  std::array<Dual, kMaxDof> q;              ///< dual q + eps qdot
  std::array<Dual, kMaxDof> qdot;           ///< dual qdot + eps qddot
  std::array<Dual, kMaxDof> qddot;          ///< dual qddot + eps qdddot
  std::array<Dual, kMaxDof> tau;            ///< dual torques
  std::array<double, kMaxDof> rqdot;        ///< double qdot
  std::array<double, kMaxDof> rqddot;       ///< double qddot
  std::array<double, kMaxDof> rtau;         ///< double torques
  std::array<double, kMaxDof * kMaxDof> L;  ///< forward dynamics: M, then its factor
  /// The q of the last double placements in `k` (M then G at one q place it once), valid when
  /// `placed`.
  std::array<double, kMaxDof> placed_q;
  bool placed = false;  ///< `k.c`, `k.s` hold the placements at `placed_q`
};

/// The chain reduced to its plane (detect() builds it).
struct PlanarChain {
  int n = 0;                               ///< degrees of freedom
  std::array<Link, kMaxDof> links;         ///< from the base outwards
  double gx = 0.0;                         ///< gravity in the base's plane, e1 (m/s^2)
  double gy = 0.0;                         ///< the same, e2
  ExtraColumns extra;                      ///< the description's extra regressor columns
  std::array<double, kMaxDof> armature{};  ///< per joint (kg m^2)
  std::array<double, kMaxDof> damping{};   ///< viscous friction per joint (N m s/rad)
  std::array<double, kMaxDof> friction{};  ///< Coulomb friction per joint (N m)

  /// The planar form of `c`, or nothing when a joint is prismatic or its axis, carried to the
  /// parent by the joint's fixed rotation, differs from the parent joint's axis by more than
  /// 1e-12 in any component (then the generic pass is used).
  /// @param c  the chain (its pi and joints; set-up only, allocates nothing afterwards)
  static std::optional<PlanarChain> detect(const ChainDescription& c);

  /// Y (n x r) at (q, qdot, qddot): every full column f with out = col_map[f] >= 0 goes to column
  /// out of Y; Y is zeroed and sized n x r first.
  /// @param q, qdot, qddot  the state
  /// @param col_map         full column -> output column or -1
  /// @param r               the output's columns
  /// @param ws              scratch
  /// @param Y               the regressor
  void regressor(const Vec& q, const Vec& qdot, const Vec& qddot, const int* col_map, int r,
                 Workspace& ws, Regressor& Y) const;
  /// Y and dY/dt in one pass on dual numbers (q + eps qdot, ...), as regressor().
  /// @param q, qdot, qddot, qdddot  the state and the jerk
  /// @param col_map, r              as regressor()
  /// @param ws                      scratch
  /// @param Y, Y_dot                the regressor and its time derivative
  void regressor_and_derivative(const Vec& q, const Vec& qdot, const Vec& qddot, const Vec& qdddot,
                                const int* col_map, int r, Workspace& ws, Regressor& Y,
                                Regressor& Y_dot) const;
  /// M(q), armature on the diagonal.
  /// @param q   joint angles
  /// @param ws  scratch
  /// @param M   the mass matrix
  void mass_matrix(const Vec& q, Workspace& ws, Mat& M) const;
  /// G(q).
  /// @param q   joint angles
  /// @param ws  scratch
  /// @param G   the gravity torques
  void gravity(const Vec& q, Workspace& ws, Vec& G) const;
  /// Vm = (M' + D - D^T) / 2 with D = d(M qdot)/dq (the generic pass' convention).
  /// @param q, qdot  the state
  /// @param ws       scratch
  /// @param V        the Coriolis/centripetal matrix
  void coriolis(const Vec& q, const Vec& qdot, Workspace& ws, Mat& V) const;
  /// The rigid bodies' inverse dynamics M qddot + c + G (no armature, no friction).
  /// @param q, qdot, qddot  the state
  /// @param ws              scratch
  /// @param tau             joint torques
  void inverse_dynamics(const Vec& q, const Vec& qdot, const Vec& qddot, Workspace& ws,
                        Vec& tau) const;
  /// qddot = M^-1 (tau - c - G - friction), M with armature, by L D L^T.
  /// @param q, qdot  the state
  /// @param tau      joint torques
  /// @param ws       scratch
  /// @param qddot    the joint accelerations
  void forward_dynamics(const Vec& q, const Vec& qdot, const Vec& tau, Workspace& ws,
                        Vec& qddot) const;
};

}  // namespace armctl::model::planar

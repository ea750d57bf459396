#pragma once
/// @file
/// What a serial chain *is*: its joints (kind, fixed placement, axis, limits, friction) and the ten
/// inertial parameters of each moving link, in the order and convention of docs/model.md
/// (Atkeson, An & Hollerbach 1986): pi = [m, m cx, m cy, m cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz], the
/// inertia about the link frame's origin, everything in the link frame.
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace armctl::model {

/// The ten inertial parameters pi of one link (order above).
using Vector10d = Eigen::Matrix<double, 10, 1>;

/// What a joint moves: a rotation about its axis (q in rad) or a translation along it (q in m).
enum class JointKind {
  revolute,  ///< q in rad, effort in N m
  prismatic  ///< q in m, effort in N
};

/// One moving joint and its placement. Plain data.
struct ChainJoint {
  std::string name;                      ///< the joint's name (URDF)
  std::string link;                      ///< the moving link it carries
  JointKind kind = JointKind::revolute;  ///< revolute or prismatic
  Eigen::Matrix3d R0 =
      Eigen::Matrix3d::Identity();               ///< joint frame in the parent link frame, at q = 0
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero();  ///< joint origin in the parent link frame (m)
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit axis, in the joint (= link) frame
  double lower = -std::numeric_limits<double>::infinity();  ///< rad or m; -inf: none
  double upper = std::numeric_limits<double>::infinity();   ///< rad or m; +inf: none
  double effort = 0.0;                                      ///< N m or N; 0 = not given
  double velocity = 0.0;                                    ///< rad/s or m/s; 0 = not given
  double damping = 0.0;                                     ///< viscous friction (N m s/rad)
  double friction = 0.0;                                    ///< Coulomb friction (N m)
  double armature = 0.0;  ///< reflected rotor inertia (kg m^2), diagonal
  /// Both position limits are finite.
  bool limited() const { return std::isfinite(lower) && std::isfinite(upper); }
};

/// Which per-joint columns follow the 10 n inertial ones (each a group of n): armature diag(qddot),
/// viscous diag(qdot), Coulomb diag(tanh(qdot / coulomb_eps)).
struct ExtraColumns {
  bool armature = false;      ///< columns diag(qddot): rotor inertia per joint
  bool viscous = false;       ///< columns diag(qdot): viscous friction per joint
  bool coulomb = false;       ///< columns diag(tanh(qdot / coulomb_eps)): Coulomb friction
  double coulomb_eps = 0.01;  ///< rad/s: the smooth sign's width
  /// How many groups of n columns follow the inertial ones (0 to 3).
  int groups() const { return int(armature) + int(viscous) + int(coulomb); }
};

/// The extra columns of a regressor pass (full columns 10 n onwards, in the order above) through
/// emit(row, out_col, value) for each full column f with out_col = col_map[f] >= 0, as the
/// inertial columns are emitted. S is the scalar (double or a dual number); qdot and qddot are
/// indexable by joint.
template <typename S, typename Joints, typename Emit>
void extra_columns_to(const ExtraColumns& extra, int n, const Joints& qdot, const Joints& qddot,
                      const int* col_map, Emit&& emit) {
  int col = 10 * n;
  using std::tanh;
  auto group = [&](auto value) {
    for (int j = 0; j < n; ++j)
      if (const int oc = col_map[col + j]; oc >= 0) emit(j, oc, value(j));
    col += n;
  };
  if (extra.armature) group([&](int j) { return qddot[j]; });
  if (extra.viscous) group([&](int j) { return qdot[j]; });
  if (extra.coulomb) group([&](int j) { return tanh(qdot[j] / S(extra.coulomb_eps)); });
}

/// A whole chain from base to tip: its joints, the inertial parameters of the links they move,
/// gravity and the extra columns. Plain data (model::load_urdf fills it; SerialChain uses it).
struct ChainDescription {
  std::string source;                        ///< file it was read from, for messages
  std::string base_link;                     ///< the fixed link the chain starts from
  std::string tip_link;                      ///< the last moving link
  std::vector<ChainJoint> joints;            ///< from the base outwards, one per degree of freedom
  std::vector<Vector10d> pi;                 ///< per moving link, as above
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};  ///< in the base frame (m/s^2)
  ExtraColumns extra;  ///< armature / friction columns after the inertial ones
  /// Degrees of freedom: the number of joints.
  int dof() const { return static_cast<int>(joints.size()); }
  /// Columns of the full regressor: 10 per link plus n per extra group.
  int num_full_params() const { return 10 * dof() + extra.groups() * dof(); }
};

/// Adds each joint's reflected rotor inertia (link side, G^2 Jm) to the chain: diag(armature) joins
/// M, and the regressor gains its armature columns. Throws InputError (at `where`) unless there is
/// one finite, non-negative entry per joint.
void set_armature(ChainDescription& c, const Eigen::VectorXd& armature, const std::string& where);

/// pi of a body with mass m, centre of mass c and inertia Ic about c (all in the link frame):
/// I_o = Ic + m (|c|^2 E - c c^T) (parallel-axis theorem).
inline Vector10d inertial_parameters(double m, const Eigen::Vector3d& c,
                                     const Eigen::Matrix3d& Ic) {
  const Eigen::Matrix3d Io =
      Ic + m * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  Vector10d pi;
  pi << m, m * c.x(), m * c.y(), m * c.z(), Io(0, 0), Io(0, 1), Io(1, 1), Io(0, 2), Io(1, 2),
      Io(2, 2);
  return pi;
}

/// The inverse: mass, centre of mass and inertia about the centre of mass (m > 0).
inline void body_of(const Vector10d& pi, double& m, Eigen::Vector3d& c, Eigen::Matrix3d& Ic) {
  m = pi(0);
  c = pi.segment<3>(1) / m;
  Eigen::Matrix3d Io;
  Io << pi(4), pi(5), pi(7), pi(5), pi(6), pi(8), pi(7), pi(8), pi(9);
  Ic = Io - m * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
}

}  // namespace armctl::model

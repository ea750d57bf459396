#pragma once
/// @file
/// The two-pass Newton-Euler recursions of a serial chain, templated on the scalar S (double, or
/// Dual for one-pass time derivatives). Body-frame quantities; gravity enters as the base's
/// acceleration a_0 = -g. Algorithm and conventions: docs/model.md, "Serial chains".
#include <array>
#include <cmath>
#include <type_traits>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "armctl/model/dual.hpp"
#include "armctl/model/serial_chain_description.hpp"
#include "armctl/types.hpp"

namespace Eigen {
/// Mixed Dual x double products in fixed-size expressions (a constant axis times a dual angle).
template <typename Op>
struct ScalarBinaryOpTraits<armctl::model::Dual, double, Op> {
  using ReturnType = armctl::model::Dual;  ///< the product is a Dual
};
/// Mixed double x Dual products.
template <typename Op>
struct ScalarBinaryOpTraits<double, armctl::model::Dual, Op> {
  using ReturnType = armctl::model::Dual;  ///< the product is a Dual
};
}  // namespace Eigen

namespace armctl::model::recursion {

/// A 3-vector of scalar S.
template <typename S>
using V3 = Eigen::Matrix<S, 3, 1>;
/// A 3x3 matrix of scalar S.
template <typename S>
using M3 = Eigen::Matrix<S, 3, 3>;
/// One S per joint (fixed capacity kMaxDof).
template <typename S>
using JointArray = std::array<S, kMaxDof>;
/// A regressor of scalar S (capacity kMaxDof x kMaxParams, no heap).
template <typename S>
using RegressorOf =
    Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxDof, kMaxParams>;

/// How a joint's rotation R = R0 Rz(q) is applied: as the 3x3 product, or (a revolute joint about
/// z whose R0 is the identity or a quarter turn about x, URDF's rpy = (+-pi/2, 0, 0)) as Rz by
/// cos q, sin q and then R0 as the signed permutation it is.
enum class Turn : unsigned char {
  product,    ///< R as stored
  z,          ///< R0 = E
  x_plus_z,   ///< R0 = Rx(+pi/2): R0 x = (x0, -x2, x1)
  x_minus_z,  ///< R0 = Rx(-pi/2): R0 x = (x0, x2, -x1)
};

/// Per moving link, in its own frame: placement in the parent frame and the motion of the origin.
/// Joints that prepare() marks are rotated in two steps (Turn) by the passes that can: motion_dual,
/// the selector's carry and the articulated-body passes.
template <typename S>
struct Kinematics {
  std::array<M3<S>, kMaxDof> R;      ///< parent-from-link rotation
  std::array<V3<S>, kMaxDof> p;      ///< link origin in the parent frame
  std::array<V3<S>, kMaxDof> w;      ///< angular velocity (rad/s)
  std::array<V3<S>, kMaxDof> wd;     ///< angular acceleration (rad/s^2)
  std::array<V3<S>, kMaxDof> a;      ///< acceleration of the origin (m/s^2), gravity included
  std::array<S, kMaxDof> cos_q;      ///< cos q_i of a revolute joint about z (set by placements)
  std::array<S, kMaxDof> sin_q;      ///< sin q_i of a revolute joint about z (set by placements)
  std::array<Turn, kMaxDof> turn{};  ///< how R_i is applied (set by prepare; product by default)
};

/// R0's Turn for a revolute joint about z: z, x_plus_z or x_minus_z when every entry of R0 is within
/// 1e-12 of theirs (rpy = +-pi/2 gives cos(pi/2) = 6.1e-17 for a 0: the two-step rotation leaves
/// out the products with such entries, a change below the rounding of the sums they enter).
inline Turn turn_of(const ChainJoint& j) {
  if (j.kind != JointKind::revolute || j.axis != Eigen::Vector3d::UnitZ()) return Turn::product;
  Eigen::Matrix3d x_plus;
  x_plus << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  auto near = [&](const Eigen::Matrix3d& P) { return (j.R0 - P).cwiseAbs().maxCoeff() < 1e-12; };
  if (near(Eigen::Matrix3d::Identity())) return Turn::z;
  if (near(x_plus)) return Turn::x_plus_z;
  if (near(x_plus.transpose())) return Turn::x_minus_z;
  return Turn::product;
}

/// Sets each joint's Turn; once, at set-up.
template <typename S>
void prepare(const ChainDescription& c, Kinematics<S>& k) {
  for (int i = 0; i < c.dof(); ++i) k.turn[i] = turn_of(c.joints[i]);
}

/// R x for R = R0 Rz(q), R0 of Turn T (not product): (c x0 - s x1, s x0 + c x1, x2), then R0.
template <Turn T, typename S>
[[gnu::always_inline]] inline V3<S> turn(const S& c, const S& s, const V3<S>& x) {
  const S y0 = c * x[0] - s * x[1], y1 = s * x[0] + c * x[1];
  V3<S> r;
  if constexpr (T == Turn::z)
    r[0] = y0, r[1] = y1, r[2] = x[2];
  else if constexpr (T == Turn::x_plus_z)
    r[0] = y0, r[1] = -x[2], r[2] = y1;
  else
    r[0] = y0, r[1] = x[2], r[2] = -y1;
  return r;
}
/// R^T x = Rz(q)^T R0^T x, R0 of Turn T (not product).
template <Turn T, typename S>
[[gnu::always_inline]] inline V3<S> turn_t(const S& c, const S& s, const V3<S>& x) {
  S y1, y2;  // R0^T x = (x0, y1, y2)
  if constexpr (T == Turn::z)
    y1 = x[1], y2 = x[2];
  else if constexpr (T == Turn::x_plus_z)
    y1 = x[2], y2 = -x[1];
  else
    y1 = -x[2], y2 = x[1];
  V3<S> r;
  r[0] = c * x[0] + s * y1, r[1] = c * y1 - s * x[0], r[2] = y2;
  return r;
}
/// R_i^T x by Turn (the 3x3 product `product` gives for Turn::product).
template <typename S, typename Product>
[[gnu::always_inline]] inline V3<S> rotate_t(const Kinematics<S>& k, int i, const V3<S>& x,
                                             Product&& product) {
  switch (k.turn[i]) {
    case Turn::z: return turn_t<Turn::z>(k.cos_q[i], k.sin_q[i], x);
    case Turn::x_plus_z: return turn_t<Turn::x_plus_z>(k.cos_q[i], k.sin_q[i], x);
    case Turn::x_minus_z: return turn_t<Turn::x_minus_z>(k.cos_q[i], k.sin_q[i], x);
    default: return product(k.R[i], x);
  }
}

/// Small products on 3-vectors of Dual written out, in the order Eigen 3.4 evaluates them on a
/// scalar without SIMD: a cross product as MatrixBase::cross, a 3-term dot product or matrix-vector
/// row as its unrolled sum x0 + (x1 + x2). Eigen's own versions on Dual are out-of-line calls;
/// these inline and give the same bits (tests/model/serial_chain_dual_products_test.cpp). The
/// double recursions keep Eigen's (vectorised, summed in another order).
namespace dual_ops {
/// a x b (MatrixBase::cross's order).
inline V3<Dual> cross(const V3<Dual>& a, const V3<Dual>& b) {
  V3<Dual> r;
  r(0) = a(1) * b(2) - a(2) * b(1);
  r(1) = a(2) * b(0) - a(0) * b(2);
  r(2) = a(0) * b(1) - a(1) * b(0);
  return r;
}
/// a . b as a(0) b(0) + (a(1) b(1) + a(2) b(2)).
inline Dual dot(const V3<Dual>& a, const V3<Dual>& b) {
  return a(0) * b(0) + (a(1) * b(1) + a(2) * b(2));
}
/// R^T x (as Eigen's product of the materialised transpose).
inline V3<Dual> mul_t(const M3<Dual>& R, const V3<Dual>& x) {
  V3<Dual> r;
  for (int c = 0; c < 3; ++c) r(c) = R(0, c) * x(0) + (R(1, c) * x(1) + R(2, c) * x(2));
  return r;
}
/// a + b, entry by entry.
inline V3<Dual> add(const V3<Dual>& a, const V3<Dual>& b) {
  V3<Dual> r;
  for (int c = 0; c < 3; ++c) r(c) = a(c) + b(c);
  return r;
}
/// s * x for a constant axis s (as the cast axis times a dual: Dual(s_c) * x).
inline V3<Dual> scale(const Eigen::Vector3d& s, const Dual& x) {
  V3<Dual> r;
  for (int c = 0; c < 3; ++c) r(c) = Dual(s(c)) * x;
  return r;
}
}  // namespace dual_ops

/// Rotation by angle q about the unit axis k (Rodrigues).
template <typename S>
M3<S> axis_rotation(const Eigen::Vector3d& k, const S& q) {
  using std::cos;
  using std::sin;
  const S s = sin(q), c = cos(q), v = S(1.0) - c;
  M3<S> R;
  R(0, 0) = c + v * k.x() * k.x();
  R(0, 1) = v * k.x() * k.y() - s * k.z();
  R(0, 2) = v * k.x() * k.z() + s * k.y();
  R(1, 0) = v * k.x() * k.y() + s * k.z();
  R(1, 1) = c + v * k.y() * k.y();
  R(1, 2) = v * k.y() * k.z() - s * k.x();
  R(2, 0) = v * k.x() * k.z() - s * k.y();
  R(2, 1) = v * k.y() * k.z() + s * k.x();
  R(2, 2) = c + v * k.z() * k.z();
  return R;
}

/// Placements of every link in its parent's frame at q (the trigonometry of a forward pass); q is
/// a `JointArray<S>`, or any vector of S read by q[i] (a Vec in place: no copy to load first).
template <typename S, typename Q = JointArray<S>>
void placements(const ChainDescription& c, const Q& q, Kinematics<S>& k) {
  for (int i = 0; i < c.dof(); ++i) {
    const ChainJoint& j = c.joints[i];
    if (j.kind == JointKind::revolute && j.axis == Eigen::Vector3d::UnitZ()) {
      // R0 Rz(q) by columns (the usual URDF axis): 12 products instead of a 3x3 by 3x3.
      using std::cos;
      using std::sin;
      const S s = sin(q[i]), co = cos(q[i]);
      k.cos_q[i] = co, k.sin_q[i] = s;
      for (int r = 0; r < 3; ++r) {
        k.R[i](r, 0) = j.R0(r, 0) * co + j.R0(r, 1) * s;
        k.R[i](r, 1) = j.R0(r, 1) * co - j.R0(r, 0) * s;
        k.R[i](r, 2) = S(j.R0(r, 2));
      }
      k.p[i] = j.p0.template cast<S>();
    } else if (j.kind == JointKind::revolute && j.R0 == Eigen::Matrix3d::Identity()) {
      // An unturned joint frame (planar arms): the product with the identity left out, which
      // changes no bit of a finite non-zero entry.
      k.R[i] = axis_rotation(j.axis, q[i]);
      k.p[i] = j.p0.template cast<S>();
    } else if (j.kind == JointKind::revolute) {
      k.R[i] = j.R0.template cast<S>() * axis_rotation(j.axis, q[i]);
      k.p[i] = j.p0.template cast<S>();
    } else {
      k.R[i] = j.R0.template cast<S>();
      k.p[i] = j.p0.template cast<S>() + k.R[i] * (j.axis.template cast<S>() * q[i]);
    }
  }
}

namespace dual_ops {
/// R_i^T x on Dual: two-step for a prepared joint, else as mul_t.
[[gnu::always_inline]] inline V3<Dual> rotate_t(const Kinematics<Dual>& k, int i,
                                                const V3<Dual>& x) {
  return recursion::rotate_t(k, i, x,
                             [](const M3<Dual>& R, const V3<Dual>& y) { return mul_t(R, y); });
}
}  // namespace dual_ops

/// Velocities and accelerations of every link from its placements (research note section 1,
/// Atkeson et al. 1986). With `gravity` false the base does not accelerate.
[[gnu::flatten]] inline void motion_dual(const ChainDescription& c, const JointArray<Dual>& qdot,
                                         const JointArray<Dual>& qddot, bool gravity,
                                         Kinematics<Dual>& k) {
  using namespace dual_ops;
  V3<Dual> w_par = V3<Dual>::Zero(), wd_par = V3<Dual>::Zero(), a_par = V3<Dual>::Zero();
  if (gravity) a_par = (-c.gravity).template cast<Dual>();
  for (int i = 0; i < c.dof(); ++i) {
    const ChainJoint& j = c.joints[i];
    const V3<Dual>& p = k.p[i];
    auto rt = [&](const V3<Dual>& x) { return rotate_t(k, i, x); };
    const V3<Dual> wi = rt(w_par);
    V3<Dual> acc = add(add(a_par, cross(wd_par, p)), cross(w_par, cross(w_par, p)));
    k.a[i] = rt(acc);
    k.wd[i] = rt(wd_par);
    k.w[i] = wi;
    const V3<Dual> sq = scale(j.axis, qdot[i]), sqdd = scale(j.axis, qddot[i]);
    if (j.kind == JointKind::revolute) {
      k.w[i] = add(k.w[i], sq);
      k.wd[i] = add(k.wd[i], add(sqdd, cross(wi, sq)));
    } else {
      const V3<Dual> cor = cross(wi, sq);
      for (int r = 0; r < 3; ++r) k.a[i](r) += Dual(2.0) * cor(r) + sqdd(r);
    }
    w_par = k.w[i], wd_par = k.wd[i], a_par = k.a[i];
  }
}

/// The same with Eigen's products (on double: its vectorised kernels).
template <typename S>
void motion_eigen(const ChainDescription& c, const JointArray<S>& qdot, const JointArray<S>& qddot,
                  bool gravity, Kinematics<S>& k) {
  V3<S> w_par = V3<S>::Zero(), wd_par = V3<S>::Zero(), a_par = V3<S>::Zero();
  if (gravity) a_par = (-c.gravity).template cast<S>();
  for (int i = 0; i < c.dof(); ++i) {
    const ChainJoint& j = c.joints[i];
    const V3<S> s = j.axis.template cast<S>();
    const M3<S> Rt = k.R[i].transpose();
    const V3<S>& p = k.p[i];
    const V3<S> wi = Rt * w_par;
    k.a[i] = Rt * (a_par + wd_par.cross(p) + w_par.cross(w_par.cross(p)));
    k.wd[i] = Rt * wd_par;
    k.w[i] = wi;
    if (j.kind == JointKind::revolute) {
      k.w[i] += s * qdot[i];
      k.wd[i] += s * qddot[i] + wi.cross(s * qdot[i]);
    } else {
      k.a[i] += S(2.0) * wi.cross(s * qdot[i]) + s * qddot[i];
    }
    w_par = k.w[i], wd_par = k.wd[i], a_par = k.a[i];
  }
}

/// Velocities and accelerations of every link: motion_dual on Dual, motion_eigen on double.
template <typename S>
void motion(const ChainDescription& c, const JointArray<S>& qdot, const JointArray<S>& qddot,
            bool gravity, Kinematics<S>& k) {
  if constexpr (std::is_same_v<S, Dual>)
    motion_dual(c, qdot, qddot, gravity, k);
  else
    motion_eigen(c, qdot, qddot, gravity, k);
}

/// Forward pass: placements, velocities and accelerations of every link.
template <typename S>
void forward_pass(const ChainDescription& c, const JointArray<S>& q, const JointArray<S>& qdot,
                  const JointArray<S>& qddot, bool gravity, Kinematics<S>& k) {
  placements(c, q, k);
  motion(c, qdot, qddot, gravity, k);
}

/// Row of the body regressor seen through the dual wrench selector (u, v) in the body's frame:
/// u.F + v.N_o with F = m a + wd x h + w x (w x h), N_o = I_o wd + w x (I_o w) + h x a, as a
/// 1 x 10 row in pi = [m, h, Ixx, Ixy, Iyy, Ixz, Iyz, Izz].
template <typename S, typename Row>
void body_row(const V3<S>& u, const V3<S>& v, const V3<S>& w, const V3<S>& wd, const V3<S>& a,
              Row&& row) {
  row(0) = u.dot(a);
  row.template segment<3>(1) = u.cross(wd) + u.cross(w).cross(w) + a.cross(v);
  const V3<S> x = v.cross(w);  // (skew(w)^T v)
  // v^T L(wd) + x^T L(w), with I y = L(y) [Ixx, Ixy, Iyy, Ixz, Iyz, Izz]
  row(4) = v(0) * wd(0) + x(0) * w(0);
  row(5) = v(0) * wd(1) + v(1) * wd(0) + x(0) * w(1) + x(1) * w(0);
  row(6) = v(1) * wd(1) + x(1) * w(1);
  row(7) = v(0) * wd(2) + v(2) * wd(0) + x(0) * w(2) + x(2) * w(0);
  row(8) = v(1) * wd(2) + v(2) * wd(1) + x(1) * w(2) + x(2) * w(1);
  row(9) = v(2) * wd(2) + x(2) * w(2);
}

/// body_row on Dual with its products written out (dual_ops; the same operations in the same
/// order as the Eigen form above), forming only the columns whose bit is set in `mask` (bit t for
/// column t; each column is its own expression, so the others' bits do not change). The row per
/// joint-body pair: regressor_to forms it from each body's terms (body_row_terms) instead; this
/// form is the reference the tests compare those with.
[[gnu::always_inline]] inline void body_row_dual(const V3<Dual>& u, const V3<Dual>& v,
                                                 const V3<Dual>& w, const V3<Dual>& wd,
                                                 const V3<Dual>& a, unsigned mask, Dual* row) {
  using namespace dual_ops;
  if (mask & 1u) row[0] = dot(u, a);
  if (mask & 0xEu) {
    const V3<Dual> f = add(add(cross(u, wd), cross(cross(u, w), w)), cross(a, v));
    row[1] = f(0), row[2] = f(1), row[3] = f(2);
  }
  if (!(mask & 0x3F0u)) return;
  const V3<Dual> x = cross(v, w);
  if (mask & (1u << 4)) row[4] = v(0) * wd(0) + x(0) * w(0);
  if (mask & (1u << 5)) row[5] = v(0) * wd(1) + v(1) * wd(0) + x(0) * w(1) + x(1) * w(0);
  if (mask & (1u << 6)) row[6] = v(1) * wd(1) + x(1) * w(1);
  if (mask & (1u << 7)) row[7] = v(0) * wd(2) + v(2) * wd(0) + x(0) * w(2) + x(2) * w(0);
  if (mask & (1u << 8)) row[8] = v(1) * wd(2) + v(2) * wd(1) + x(1) * w(2) + x(2) * w(1);
  if (mask & (1u << 9)) row[9] = v(2) * wd(2) + x(2) * w(2);
}

/// A body's regressor row as linear forms in the selector, formed once per body (body_terms) and
/// used for every joint that sees the body (body_row_terms): row(0) = u.a; columns 1-3 are
/// F_u = u x wd + (u x w) x w + a x v = Mf u + a x v with Mf = w w^T - |w|^2 E - [wd]x; columns
/// 4-9 are v^T L(wd) + (v x w)^T L(w) = In[t] . v (the selector's v times each column's
/// coefficients). 36 dual products per joint-body pair instead of body_row_dual's 51.
/// The terms are kept as plain doubles (value, derivative), so that an array of them is not
/// zero-filled on every call as an array of Dual would be.
struct BodyTerms {
  double Mf[3][3][2];  ///< rows of Mf
  double In[6][3][2];  ///< the inertia columns' coefficients of v (Ixx, Ixy, Iyy, Ixz, Iyz, Izz)
};

/// Stores the dual 3-vector (x, y, z) of a body's terms as (value, derivative) pairs.
[[gnu::always_inline]] inline void store_dual3_as_pairs(double (&to)[3][2], const Dual& x,
                                                        const Dual& y, const Dual& z) {
  to[0][0] = x.v, to[0][1] = x.d, to[1][0] = y.v, to[1][1] = y.d, to[2][0] = z.v, to[2][1] = z.d;
}
/// The dual 3-vector stored as pairs by store_dual3_as_pairs().
[[gnu::always_inline]] inline V3<Dual> load_dual3_from_pairs(const double (&from)[3][2]) {
  V3<Dual> r;
  for (int c = 0; c < 3; ++c) r(c) = Dual(from[c][0], from[c][1]);
  return r;
}

/// The terms of the body with motion (w, wd): the products w_r w_c once.
[[gnu::always_inline]] inline void body_terms(const V3<Dual>& w, const V3<Dual>& wd, BodyTerms& t) {
  const Dual w00 = w(0) * w(0), w01 = w(0) * w(1), w02 = w(0) * w(2);
  const Dual w11 = w(1) * w(1), w12 = w(1) * w(2), w22 = w(2) * w(2);
  store_dual3_as_pairs(t.Mf[0], -(w11 + w22), w01 + wd(2), w02 - wd(1));
  store_dual3_as_pairs(t.Mf[1], w01 - wd(2), -(w00 + w22), w12 + wd(0));
  store_dual3_as_pairs(t.Mf[2], w02 + wd(1), w12 - wd(0), -(w00 + w11));
  store_dual3_as_pairs(t.In[0], wd(0), w02, -w01);
  store_dual3_as_pairs(t.In[1], wd(1) - w02, wd(0) + w12, w00 - w11);
  store_dual3_as_pairs(t.In[2], -w12, wd(1), w01);
  store_dual3_as_pairs(t.In[3], wd(2) + w01, w22 - w00, wd(0) - w12);
  store_dual3_as_pairs(t.In[4], w11 - w22, wd(2) - w01, wd(1) + w02);
  store_dual3_as_pairs(t.In[5], w12, -w02, wd(2));
}

/// body_row_dual's columns (those whose bit is set in `mask`) from the body's terms.
[[gnu::always_inline]] inline void body_row_terms(const V3<Dual>& u, const V3<Dual>& v,
                                                  const V3<Dual>& a, const BodyTerms& t,
                                                  unsigned mask, Dual* row) {
  using namespace dual_ops;
  if (mask & 1u) row[0] = dot(u, a);
  for (int r = 0; r < 3; ++r) {  // F_u(r) + (a x v)(r), only for a mapped column (as cross())
    if (!(mask & (2u << r))) continue;
    const int r1 = (r + 1) % 3, r2 = (r + 2) % 3;
    row[1 + r] = dot(load_dual3_from_pairs(t.Mf[r]), u) + (a(r1) * v(r2) - a(r2) * v(r1));
  }
  for (int c = 0; c < 6; ++c)
    if (mask & (1u << (4 + c))) row[4 + c] = dot(load_dual3_from_pairs(t.In[c]), v);
}

/// Carries joint j's selector (u, v) out to body b's frame: u' = R^T (u + v x p), v' = R^T v.
template <typename S>
[[gnu::always_inline]] inline void carry_selector(const Kinematics<S>& k, int b, V3<S>& u,
                                                  V3<S>& v) {
  if constexpr (std::is_same_v<S, Dual>) {
    using namespace dual_ops;
    const V3<Dual> u_new = rotate_t(k, b, add(u, cross(v, k.p[b])));
    v = rotate_t(k, b, v);
    u = u_new;
  } else if (k.turn[b] != Turn::product) {
    auto unused = [](const M3<S>& R, const V3<S>& x) { return V3<S>(R.transpose() * x); };
    const V3<S> u_new = rotate_t(k, b, V3<S>(u + v.cross(k.p[b])), unused);
    v = rotate_t(k, b, v, unused);
    u = u_new;
  } else {
    const M3<S> Rt = k.R[b].transpose();
    const V3<S> u_new = Rt * (u + v.cross(k.p[b]));
    v = Rt * v;
    u = u_new;
  }
}

/// regressor_to on Dual: each used body's terms formed once (body_terms), then joint by joint every
/// body's row from them (body_row_terms), the selector carried out as before (its bits unchanged).
/// Joint by joint, the selector stays in registers; carrying every joint's selector body by body
/// from memory was slower (1.06x of the row per pair against 0.88x, Panda Y_and_Y_dot).
template <typename Emit>
[[gnu::flatten]] void regressor_terms_to(const ChainDescription& c, const Kinematics<Dual>& k,
                                         const unsigned* used, const int* col_map, Emit&& emit) {
  const int n = c.dof();
  std::array<BodyTerms, kMaxDof> t;
  for (int b = 0; b < n; ++b)
    if (used[b]) body_terms(k.w[b], k.wd[b], t[b]);
  Dual row[10];
  for (int j = 0; j < n; ++j) {
    V3<Dual> u = V3<Dual>::Zero(), v = V3<Dual>::Zero();
    (c.joints[j].kind == JointKind::revolute ? v : u) = c.joints[j].axis.template cast<Dual>();
    for (int b = j; b < n; ++b) {
      if (b > j) carry_selector(k, b, u, v);
      if (!used[b]) continue;
      body_row_terms(u, v, k.a[b], t[b], used[b], row);
      for (int e = 0; e < 10; ++e)
        if (const int oc = col_map[10 * b + e]; oc >= 0) emit(j, oc, row[e]);
    }
  }
}

/// The joint-torque regressor Y (n x (10 n + extra columns)) from a forward pass (Y theta = tau),
/// entry by entry: emit(row, out_col, value) for every full column f with out_col = col_map[f] >= 0
/// (the base-parameter selection Y P_b as a column map; the caller zeroes its output first).
/// Joint j's torque is its axis' component of the wrench of every body k >= j about its origin;
/// the selector (u, v) of joint j is carried out to body k's frame:
/// u' = R^T (u + v x p), v' = R^T v. Bodies none of whose ten columns are mapped are skipped (their
/// selector is still carried). On Dual: regressor_terms_to.
template <typename S, typename Emit>
void regressor_to(const ChainDescription& c, const Kinematics<S>& k, const JointArray<S>& qdot,
                  const JointArray<S>& qddot, const int* col_map, Emit&& emit) {
  const int n = c.dof();
  std::array<unsigned, kMaxDof> used{};  // per body: bit t when its column t is mapped
  for (int b = 0; b < n; ++b)
    for (int t = 0; t < 10; ++t)
      if (col_map[10 * b + t] >= 0) used[b] |= 1u << t;
  if constexpr (std::is_same_v<S, Dual>) {
    regressor_terms_to(c, k, used.data(), col_map, emit);
  } else {
    Eigen::Matrix<S, 1, 10> row;
    for (int j = 0; j < n; ++j) {
      const V3<S> s = c.joints[j].axis.template cast<S>();
      V3<S> u = V3<S>::Zero(), v = V3<S>::Zero();
      (c.joints[j].kind == JointKind::revolute ? v : u) = s;
      for (int b = j; b < n; ++b) {
        if (b > j) carry_selector(k, b, u, v);
        if (!used[b]) continue;
        body_row(u, v, k.w[b], k.wd[b], k.a[b], row);
        for (int t = 0; t < 10; ++t)
          if (const int oc = col_map[10 * b + t]; oc >= 0) emit(j, oc, row(t));
      }
    }
  }
  extra_columns_to<S>(c.extra, n, qdot, qddot, col_map, emit);
}

/// The full regressor (every column, in order) into Y.
template <typename S>
void regressor(const ChainDescription& c, const Kinematics<S>& k, const JointArray<S>& qdot,
               const JointArray<S>& qddot, RegressorOf<S>& Y) {
  const int p = c.num_full_params();
  std::array<int, kMaxParams> identity;
  for (int f = 0; f < p; ++f) identity[f] = f;
  Y.setZero(c.dof(), p);
  regressor_to(c, k, qdot, qddot, identity.data(),
               [&](int i, int oc, const S& x) { Y(i, oc) = x; });
}

/// Inverse dynamics of the rigid bodies (no joint friction or armature) on placements already in
/// `k`: tau = M qddot + c(q, qdot) + G(q) (G only when `gravity`), recursive Newton-Euler with the
/// links' own pi.
template <typename S>
void rnea_placed(const ChainDescription& c, const JointArray<S>& qdot, const JointArray<S>& qddot,
                 bool gravity, Kinematics<S>& k, JointArray<S>& tau) {
  motion(c, qdot, qddot, gravity, k);
  const int n = c.dof();
  V3<S> f = V3<S>::Zero(), nn = V3<S>::Zero();  // wrench of bodies > i on body i, in frame i
  for (int i = n - 1; i >= 0; --i) {
    const Vector10d& pi = c.pi[i];
    const V3<S> h = pi.segment<3>(1).template cast<S>();
    M3<S> Io;
    Io << S(pi(4)), S(pi(5)), S(pi(7)), S(pi(5)), S(pi(6)), S(pi(8)), S(pi(7)), S(pi(8)), S(pi(9));
    const V3<S>&w = k.w[i], &wd = k.wd[i], &a = k.a[i];
    if (i < n - 1) {  // the child's wrench, into this frame
      const V3<S> fc = k.R[i + 1] * f;
      nn = k.R[i + 1] * nn + k.p[i + 1].cross(fc);
      f = fc;
    }
    f += S(pi(0)) * a + wd.cross(h) + w.cross(w.cross(h));
    nn += Io * wd + w.cross(Io * w) + h.cross(a);
    const V3<S> s = c.joints[i].axis.template cast<S>();
    tau[i] = c.joints[i].kind == JointKind::revolute ? s.dot(nn) : s.dot(f);
  }
}

/// The rigid-body mass matrix on placements already in `k` by composite rigid bodies (Featherstone
/// 2008, ch. 6; Walker & Orin 1982): each link's inertia plus everything beyond it, moved into its
/// frame; column i is the wrench that composite needs for a unit acceleration of joint i, carried
/// to the base (as rnea_placed with qdot = 0, qddot = e_i, no gravity, in O(n) per column).
/// set(i, j, value) receives M_ij for i <= j (M is symmetric); no armature.
template <typename S, typename Set>
void mass_matrix_crba(const ChainDescription& c, const Kinematics<S>& k, Set&& set) {
  const int n = c.dof();
  std::array<S, kMaxDof> m;
  std::array<V3<S>, kMaxDof> h;
  std::array<M3<S>, kMaxDof> I;  // about the link origin, in the link frame
  for (int i = 0; i < n; ++i) {
    const Vector10d& pi = c.pi[i];
    m[i] = S(pi(0));
    h[i] = pi.segment<3>(1).template cast<S>();
    I[i] << S(pi(4)), S(pi(5)), S(pi(7)), S(pi(5)), S(pi(6)), S(pi(8)), S(pi(7)), S(pi(8)),
        S(pi(9));
  }
  for (int i = n - 1; i > 0; --i) {  // composite i into frame i-1: x' = p + R x
    const M3<S>& R = k.R[i];
    const V3<S>& p = k.p[i];
    const V3<S> hR = R * h[i];
    // sum m_k (|x'|^2 E - x' x'^T) = R I R^T + m (|p|^2 E - p p^T) + 2 (p.hR) E - p hR^T - hR p^T
    M3<S> add = R * I[i] * R.transpose() - m[i] * (p * p.transpose()) - p * hR.transpose() -
                hR * p.transpose();
    const S diag = m[i] * p.squaredNorm() + S(2.0) * p.dot(hR);
    for (int r = 0; r < 3; ++r) add(r, r) += diag;
    I[i - 1] += add;
    h[i - 1] += hR + m[i] * p;
    m[i - 1] += m[i];
  }
  for (int i = 0; i < n; ++i) {
    const V3<S> s = c.joints[i].axis.template cast<S>();
    const bool rev_i = c.joints[i].kind == JointKind::revolute;
    V3<S> f = rev_i ? V3<S>(s.cross(h[i])) : V3<S>(m[i] * s);
    V3<S> nn = rev_i ? V3<S>(I[i] * s) : V3<S>(h[i].cross(s));
    set(i, i, rev_i ? s.dot(nn) : s.dot(f));
    for (int j = i - 1; j >= 0; --j) {
      const V3<S> fc = k.R[j + 1] * f;
      nn = k.R[j + 1] * nn + k.p[j + 1].cross(fc);
      f = fc;
      const V3<S> sj = c.joints[j].axis.template cast<S>();
      set(j, i, c.joints[j].kind == JointKind::revolute ? sj.dot(nn) : sj.dot(f));
    }
  }
}

/// The same at q.
template <typename S>
void rnea(const ChainDescription& c, const JointArray<S>& q, const JointArray<S>& qdot,
          const JointArray<S>& qddot, bool gravity, Kinematics<S>& k, JointArray<S>& tau) {
  placements(c, q, k);
  rnea_placed(c, qdot, qddot, gravity, k, tau);
}

}  // namespace armctl::model::recursion

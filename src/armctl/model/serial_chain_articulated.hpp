#pragma once
/// @file
/// Forward dynamics of a serial chain by the articulated-body algorithm (Featherstone, Rigid Body
/// Dynamics Algorithms, Springer 2008, ch. 7, Table 7.1): O(n), no mass matrix, no factorisation.
/// Spatial vectors are (angular; linear) pairs of 3-vectors in each link's frame about its origin
/// (motion: w, and v the velocity of the origin; force: moment n about the origin, force f); a
/// spatial inertia is [A B; B^T C] in 3x3 blocks (A, C symmetric; a rigid body's is
/// [I_o, h x; (h x)^T, m E] with h = m c). Joint armature adds to D_i = S_i^T I^A_i S_i (it is
/// diag(armature) in M). Runs on placements from recursion::placements; docs/model.md.
#include <array>

#include <Eigen/Core>

#include "armctl/model/serial_chain_recursion.hpp"

namespace armctl::model::articulated {

using Eigen::Matrix3d;
using Eigen::Vector3d;

/// A symmetric 3x3 block by its upper triangle: xx, xy, xz, yy, yz, zz.
struct Sym3 {
  double v[6];  ///< xx, xy, xz, yy, yz, zz
  /// Entry (i, j), i, j in 0..2.
  double operator()(int i, int j) const {
    static constexpr int kIndex[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
    return v[kIndex[i][j]];
  }
};

/// The passes' scratch (in the arm's ManipulatorData: nothing allocated per call).
struct Workspace {
  std::array<Sym3, kMaxDof> A;        ///< block A of the articulated-body inertia [A B; B^T C]
  std::array<Sym3, kMaxDof> C;        ///< block C of I^A_i
  std::array<Matrix3d, kMaxDof> B;    ///< block B of I^A_i
  std::array<Vector3d, kMaxDof> cw;   ///< angular part of c_i = v_i x S_i qdot_i
  std::array<Vector3d, kMaxDof> cv;   ///< linear part of c_i
  std::array<Vector3d, kMaxDof> pn;   ///< moment of the articulated bias force p^A_i
  std::array<Vector3d, kMaxDof> pf;   ///< force of p^A_i
  std::array<Vector3d, kMaxDof> Uw;   ///< angular part of U_i = I^A_i S_i
  std::array<Vector3d, kMaxDof> Uv;   ///< linear part of U_i
  std::array<double, kMaxDof> D_inv;  ///< 1 / D_i
  std::array<double, kMaxDof> u;      ///< u_i = tau_i - S_i^T p^A_i
};

// Small products written out: Eigen's fixed-size product kernels are not always inlined here, and
// these run 50-odd times per call. Sums and scalings of 3-vectors are written out too: Eigen's
// operator+ on a Vector3d adds its first two entries as one SIMD pair loaded from memory, and
// where those entries were just stored one by one (every product below) the load waits for the
// two stores (a failed store-to-load forward, the largest cost of these passes in a profile). The
// entry-wise sums are the same operations, so every result keeps its bits.
/// a + b.
inline Vector3d add(const Vector3d& a, const Vector3d& b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
/// s x (the product of each entry, as Eigen's s * x).
inline Vector3d scale(double s, const Vector3d& x) { return {s * x[0], s * x[1], s * x[2]}; }
/// x += y.
inline void add_to(Vector3d& x, const Vector3d& y) { x[0] += y[0], x[1] += y[1], x[2] += y[2]; }
/// M x.
inline Vector3d mul(const Matrix3d& M, const Vector3d& x) {
  return {M(0, 0) * x[0] + M(0, 1) * x[1] + M(0, 2) * x[2],
          M(1, 0) * x[0] + M(1, 1) * x[1] + M(1, 2) * x[2],
          M(2, 0) * x[0] + M(2, 1) * x[1] + M(2, 2) * x[2]};
}
/// M^T x.
inline Vector3d mul_t(const Matrix3d& M, const Vector3d& x) {
  return {M(0, 0) * x[0] + M(1, 0) * x[1] + M(2, 0) * x[2],
          M(0, 1) * x[0] + M(1, 1) * x[1] + M(2, 1) * x[2],
          M(0, 2) * x[0] + M(1, 2) * x[1] + M(2, 2) * x[2]};
}
/// S x.
inline Vector3d mul(const Sym3& S, const Vector3d& x) {
  const double* e = S.v;
  return {e[0] * x[0] + e[1] * x[1] + e[2] * x[2], e[1] * x[0] + e[3] * x[1] + e[4] * x[2],
          e[2] * x[0] + e[4] * x[1] + e[5] * x[2]};
}
/// a x b.
inline Vector3d cross(const Vector3d& a, const Vector3d& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
/// a . b.
inline double dot(const Vector3d& a, const Vector3d& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
/// S - d x x^T.
inline Sym3 minus_outer(const Sym3& S, double d, const Vector3d& x) {
  const Vector3d dx = scale(d, x);  // not Eigen's d * x: its paired load waited on x's stores
  const double* e = S.v;
  return {{e[0] - dx[0] * x[0], e[1] - dx[0] * x[1], e[2] - dx[0] * x[2], e[3] - dx[1] * x[1],
           e[4] - dx[1] * x[2], e[5] - dx[2] * x[2]}};
}
/// R S R^T (symmetric S).
inline Sym3 congruence(const Matrix3d& R, const Sym3& S) {
  Matrix3d RS;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k)
      RS(i, k) = R(i, 0) * S(0, k) + R(i, 1) * S(1, k) + R(i, 2) * S(2, k);
  auto e = [&](int i, int j) {
    return RS(i, 0) * R(j, 0) + RS(i, 1) * R(j, 1) + RS(i, 2) * R(j, 2);
  };
  return {{e(0, 0), e(0, 1), e(0, 2), e(1, 1), e(1, 2), e(2, 2)}};
}
/// R B R^T.
inline Matrix3d congruence(const Matrix3d& R, const Matrix3d& B) {
  Matrix3d RB, out;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k)
      RB(i, k) = R(i, 0) * B(0, k) + R(i, 1) * B(1, k) + R(i, 2) * B(2, k);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      out(i, j) = RB(i, 0) * R(j, 0) + RB(i, 1) * R(j, 1) + RB(i, 2) * R(j, 2);
  return out;
}

/// A revolute joint about its frame's z axis (the usual URDF axis): the passes leave out the
/// products with the axis' zero components, which changes no bit of a finite non-zero result.
inline bool z_revolute(const ChainJoint& j) {
  return j.kind == JointKind::revolute && j.axis == Vector3d::UnitZ();
}

/// z_revolute(c.joints[i]) for link i, by its Turn first: every two-step joint is one (turn_of).
[[gnu::always_inline]] inline bool z_revolute(const ChainDescription& c,
                                              const recursion::Kinematics<double>& k, int i) {
  return k.turn[i] != recursion::Turn::product || z_revolute(c.joints[i]);
}

/// Link i's rotation to its parent, transposed, on x: R_i^T x.
[[gnu::always_inline]] inline Vector3d rotate_t(const recursion::Kinematics<double>& k, int i,
                                                const Vector3d& x) {
  return recursion::rotate_t(k, i, x,
                             [](const Matrix3d& R, const Vector3d& y) { return mul_t(R, y); });
}
/// Link i's rotation to its parent on x: R_i x.
[[gnu::always_inline]] inline Vector3d rotate(const recursion::Kinematics<double>& k, int i,
                                              const Vector3d& x) {
  using recursion::Turn;
  const double c = k.cos_q[i], s = k.sin_q[i];
  switch (k.turn[i]) {
    case Turn::z: return recursion::turn<Turn::z>(c, s, x);
    case Turn::x_plus_z: return recursion::turn<Turn::x_plus_z>(c, s, x);
    case Turn::x_minus_z: return recursion::turn<Turn::x_minus_z>(c, s, x);
    default: return mul(k.R[i], x);
  }
}

/// Entry (r, q) of R0 X R0^T from X's for R0 of Turn T (a signed permutation: X(col r, col q)
/// times the two signs).
template <recursion::Turn T, typename Get>
[[gnu::always_inline]] inline double permuted(int r, int q, Get&& X) {
  using recursion::Turn;
  if constexpr (T == Turn::z) {
    return X(r, q);
  } else {
    constexpr int kCol[3] = {0, 2, 1};
    constexpr double kPlus[3] = {1.0, -1.0, 1.0}, kMinus[3] = {1.0, 1.0, -1.0};
    const double* sign = T == Turn::x_plus_z ? kPlus : kMinus;
    const double x = X(kCol[r], kCol[q]);
    return sign[r] * sign[q] > 0 ? x : -x;
  }
}

/// Rz(q) S Rz(q)^T by the double angle (c2 = cos 2q, s2 = sin 2q), then R0 (.) R0^T. With
/// S = [a b d; b e f; d f g]: the xy block turns as (a + e) / 2 + (a - e) / 2 (c2, -c2) -+ b s2
/// and its off-diagonal as (a - e) / 2 s2 + b c2; (d, f) turns by q; g stays.
template <recursion::Turn T>
[[gnu::always_inline]] inline Sym3 turn(double c, double s, double c2, double s2, const Sym3& S) {
  const double* e = S.v;
  const double m = 0.5 * (e[0] + e[3]), h = 0.5 * (e[0] - e[3]), t = h * c2 - e[1] * s2;
  const Sym3 Z = {
      {m + t, h * s2 + e[1] * c2, c * e[2] - s * e[4], m - t, s * e[2] + c * e[4], e[5]}};
  auto z = [&](int r, int q) { return Z(r, q); };
  return {{permuted<T>(0, 0, z), permuted<T>(0, 1, z), permuted<T>(0, 2, z), permuted<T>(1, 1, z),
           permuted<T>(1, 2, z), permuted<T>(2, 2, z)}};
}
/// Rz(q) B Rz(q)^T, then R0 (.) R0^T: the xy block's symmetric part turns as a Sym3's, its
/// antisymmetric part (b01 - b10) / 2 is unchanged by a plane rotation; column and row 2 turn by q.
template <recursion::Turn T>
[[gnu::always_inline]] inline Matrix3d turn(double c, double s, double c2, double s2,
                                            const Matrix3d& B) {
  const double m = 0.5 * (B(0, 0) + B(1, 1)), h = 0.5 * (B(0, 0) - B(1, 1));
  const double b = 0.5 * (B(0, 1) + B(1, 0)), k = 0.5 * (B(0, 1) - B(1, 0));
  const double t = h * c2 - b * s2, o = h * s2 + b * c2;
  Matrix3d Z;
  Z << m + t, o + k, c * B(0, 2) - s * B(1, 2), o - k, m - t, s * B(0, 2) + c * B(1, 2),
      c * B(2, 0) - s * B(2, 1), s * B(2, 0) + c * B(2, 1), B(2, 2);
  Matrix3d out;
  auto z = [&](int r, int q) { return Z(r, q); };
  for (int r = 0; r < 3; ++r)
    for (int q = 0; q < 3; ++q) out(r, q) = permuted<T>(r, q, z);
  return out;
}

/// R A R^T, R C R^T, R B R^T by Turn T (R = R0 Rz(q)).
template <recursion::Turn T>
[[gnu::always_inline]] inline void turn_all(const recursion::Kinematics<double>& k, int i,
                                            const Sym3& A, const Sym3& C, const Matrix3d& B,
                                            Sym3& Ar, Sym3& Cr, Matrix3d& Br) {
  const double c = k.cos_q[i], s = k.sin_q[i], c2 = c * c - s * s, s2 = 2.0 * c * s;
  Ar = turn<T>(c, s, c2, s2, A), Cr = turn<T>(c, s, c2, s2, C), Br = turn<T>(c, s, c2, s2, B);
}

/// Pass 1 (Table 7.1, first loop): velocities v_i = X_i v_parent + S_i qdot_i, c_i, and each link's
/// rigid-body inertia and bias force v_i x* I_i v_i as the start of its articulated ones. qdot: a
/// `JointArray<double>` or any vector read by qdot[i].
template <typename Qdot>
void velocities(const ChainDescription& c, const recursion::Kinematics<double>& k, const Qdot& qdot,
                Workspace& ws) {
  Vector3d w_par = Vector3d::Zero(), v_par = Vector3d::Zero();
  for (int i = 0; i < c.dof(); ++i) {
    const ChainJoint& j = c.joints[i];
    Vector3d w = rotate_t(k, i, w_par), v = rotate_t(k, i, add(v_par, cross(w_par, k.p[i])));
    if (z_revolute(c, k, i)) {  // the same with the zero products left out: S qdot = (0, 0, qdot)
      w[2] += qdot[i];
      ws.cw[i] = {w[1] * qdot[i], -(w[0] * qdot[i]), 0.0};
      ws.cv[i] = {v[1] * qdot[i], -(v[0] * qdot[i]), 0.0};
    } else if (j.kind == JointKind::revolute) {
      const Vector3d sq = scale(qdot[i], j.axis);
      add_to(w, sq);
      ws.cw[i] = cross(w, sq), ws.cv[i] = cross(v, sq);
    } else {
      const Vector3d sq = scale(qdot[i], j.axis);
      add_to(v, sq);
      ws.cw[i].setZero(), ws.cv[i] = cross(w, sq);
    }
    const Vector10d& pi = c.pi[i];
    const Vector3d h(pi(1), pi(2), pi(3));
    const Sym3 A = {{pi(4), pi(5), pi(7), pi(6), pi(8), pi(9)}};
    ws.A[i] = A;
    ws.B[i] << 0.0, -h.z(), h.y(), h.z(), 0.0, -h.x(), -h.y(), h.x(), 0.0;  // h x
    ws.C[i] = {{pi(0), 0.0, 0.0, pi(0), 0.0, pi(0)}};
    const Vector3d L = add(mul(A, w), cross(h, v)),
                   P = add(scale(pi(0), v), cross(w, h));  // I_i v_i
    ws.pn[i] = add(cross(w, L), cross(v, P)), ws.pf[i] = cross(w, P);
    w_par = w, v_par = v;
  }
}

/// Shifts the rotated blocks (Ar, Br, Cr, about link i's origin) to the parent's origin and adds
/// them to the parent's (P = p x; X^T [A B; B^T C] X = [A - B P + P B^T - P C P, B + P C; ., C]):
/// T = Br P by rows, Q = P Cr by columns, P C P on the upper triangle. The form of the 3x3-product
/// joints (Turn::product).
[[gnu::always_inline]] inline void shift_products(const Vector3d& p, const Sym3& Ar, const Sym3& Cr,
                                                  const Matrix3d& Br, int parent, Workspace& ws) {
  Matrix3d T;  // T = Br P (rows: Br_r x p)
  for (int r = 0; r < 3; ++r) T.row(r) = cross(Br.row(r).transpose(), p).transpose();
  const Vector3d Q0 = cross(p, Vector3d(Cr(0, 0), Cr(1, 0), Cr(2, 0)));  // Q = P Cr by columns
  const Vector3d Q1 = cross(p, Vector3d(Cr(0, 1), Cr(1, 1), Cr(2, 1)));
  const Vector3d Q2 = cross(p, Vector3d(Cr(0, 2), Cr(1, 2), Cr(2, 2)));
  auto Q = [&](int r, int c) { return (c == 0 ? Q0 : c == 1 ? Q1 : Q2)[r]; };
  // (Q P)(r, s) = component s of Q_r x p, on the upper triangle only (it is symmetric)
  auto QP = [&](int r, int s) {
    const int s1 = (s + 1) % 3, s2 = (s + 2) % 3;
    return Q(r, s1) * p[s2] - Q(r, s2) * p[s1];
  };
  static constexpr int kRow[6] = {0, 0, 0, 1, 1, 2}, kCol[6] = {0, 1, 2, 1, 2, 2};
  for (int e = 0; e < 6; ++e) {
    const int r = kRow[e], s = kCol[e];
    ws.A[parent].v[e] += Ar.v[e] - T(r, s) - T(s, r) - QP(r, s);
    ws.C[parent].v[e] += Cr.v[e];
  }
  for (int r = 0; r < 3; ++r)
    for (int s = 0; s < 3; ++s) ws.B[parent](r, s) += Br(r, s) + Q(r, s);  // B += (Br + Q)
}

/// The same shift, symmetric: with H = P Cr / 2 = (p / 2) x Cr (exact halving) and Y = Br + H,
/// -B P + P B^T - P C P = -(Y P + (Y P)^T) (P C P is symmetric), so each pair (r, s) of the
/// upper triangle takes (Y P)(r, s) + (Y P)(s, r) once: 36 products instead of 48, and no 3x3
/// temporary; B + P C = Y + H.
[[gnu::always_inline]] inline void shift_symmetric(const Vector3d& p, const Sym3& Ar,
                                                   const Sym3& Cr, const Matrix3d& Br, int parent,
                                                   Workspace& ws) {
  const Vector3d ph = scale(0.5, p);
  const Vector3d H0 = cross(ph, Vector3d(Cr(0, 0), Cr(1, 0), Cr(2, 0)));  // H by columns
  const Vector3d H1 = cross(ph, Vector3d(Cr(0, 1), Cr(1, 1), Cr(2, 1)));
  const Vector3d H2 = cross(ph, Vector3d(Cr(0, 2), Cr(1, 2), Cr(2, 2)));
  const Vector3d Y0(Br(0, 0) + H0[0], Br(0, 1) + H1[0], Br(0, 2) + H2[0]);  // Y by rows
  const Vector3d Y1(Br(1, 0) + H0[1], Br(1, 1) + H1[1], Br(1, 2) + H2[1]);
  const Vector3d Y2(Br(2, 0) + H0[2], Br(2, 1) + H1[2], Br(2, 2) + H2[2]);
  const Vector3d Z0 = cross(Y0, p), Z1 = cross(Y1, p), Z2 = cross(Y2, p);  // Y P by rows
  double* A = ws.A[parent].v;
  A[0] += Ar.v[0] - 2.0 * Z0[0], A[1] += Ar.v[1] - (Z0[1] + Z1[0]);
  A[2] += Ar.v[2] - (Z0[2] + Z2[0]), A[3] += Ar.v[3] - 2.0 * Z1[1];
  A[4] += Ar.v[4] - (Z1[2] + Z2[1]), A[5] += Ar.v[5] - 2.0 * Z2[2];
  for (int e = 0; e < 6; ++e) ws.C[parent].v[e] += Cr.v[e];
  Matrix3d& B = ws.B[parent];
  for (int c = 0; c < 3; ++c) {
    const Vector3d& Hc = c == 0 ? H0 : c == 1 ? H1 : H2;
    B(0, c) += Y0[c] + Hc[0], B(1, c) += Y1[c] + Hc[1], B(2, c) += Y2[c] + Hc[2];
  }
}

/// Adds link i's articulated inertia and bias, less what its joint absorbs, to its parent's
/// (Table 7.1, second loop): I^a = I^A - U D^-1 U^T, p^a = p^A + I^a c + U D^-1 u, moved by
/// X_i^T: rotated by R, then shifted to the parent's origin (shift_products, or shift_symmetric
/// for the two-step joints).
[[gnu::always_inline]] inline void add_to_parent(const recursion::Kinematics<double>& k, int i,
                                                 Workspace& ws) {
  const Vector3d &Uw = ws.Uw[i], &Uv = ws.Uv[i];
  const double Di = ws.D_inv[i];
  const Sym3 A = minus_outer(ws.A[i], Di, Uw), C = minus_outer(ws.C[i], Di, Uv);
  Matrix3d B;  // B_i - Di Uw Uv^T (copying B_i first made the subtraction's loads wait for it)
  for (int r = 0; r < 3; ++r)
    for (int s = 0; s < 3; ++s) B(r, s) = ws.B[i](r, s) - Di * Uw[r] * Uv[s];
  const double Du = Di * ws.u[i];
  Vector3d n, f;                                // p^A + I^a c + U D^-1 u
  if (k.turn[i] != recursion::Turn::product) {  // z revolute: c = (cw0, cw1, 0; cv0, cv1, 0)
    const Vector3d &cw = ws.cw[i], &cv = ws.cv[i];
    auto A2 = [&](int r) { return A(r, 0) * cw[0] + A(r, 1) * cw[1]; };
    auto C2 = [&](int r) { return C(r, 0) * cv[0] + C(r, 1) * cv[1]; };
    const Vector3d Ac(A2(0), A2(1), A2(2)), Cc(C2(0), C2(1), C2(2));
    const Vector3d Bc(B(0, 0) * cv[0] + B(0, 1) * cv[1], B(1, 0) * cv[0] + B(1, 1) * cv[1],
                      B(2, 0) * cv[0] + B(2, 1) * cv[1]);
    const Vector3d Btc(B(0, 0) * cw[0] + B(1, 0) * cw[1], B(0, 1) * cw[0] + B(1, 1) * cw[1],
                       B(0, 2) * cw[0] + B(1, 2) * cw[1]);
    n = add(add(add(ws.pn[i], Ac), Bc), scale(Du, Uw));
    f = add(add(add(ws.pf[i], Btc), Cc), scale(Du, Uv));
  } else {
    n = add(add(add(ws.pn[i], mul(A, ws.cw[i])), mul(B, ws.cv[i])), scale(Du, Uw));
    f = add(add(add(ws.pf[i], mul_t(B, ws.cw[i])), mul(C, ws.cv[i])), scale(Du, Uv));
  }
  const Vector3d& p = k.p[i];
  Sym3 Ar, Cr;
  Matrix3d Br;
  using recursion::Turn;
  switch (k.turn[i]) {
    case Turn::z: turn_all<Turn::z>(k, i, A, C, B, Ar, Cr, Br); break;
    case Turn::x_plus_z: turn_all<Turn::x_plus_z>(k, i, A, C, B, Ar, Cr, Br); break;
    case Turn::x_minus_z: turn_all<Turn::x_minus_z>(k, i, A, C, B, Ar, Cr, Br); break;
    default: Ar = congruence(k.R[i], A), Cr = congruence(k.R[i], C), Br = congruence(k.R[i], B);
  }
  if (k.turn[i] == Turn::product)
    shift_products(p, Ar, Cr, Br, i - 1, ws);
  else
    shift_symmetric(p, Ar, Cr, Br, i - 1, ws);
  const Vector3d fr = rotate(k, i, f);
  add_to(ws.pn[i - 1], add(rotate(k, i, n), cross(p, fr)));
  add_to(ws.pf[i - 1], fr);
}

/// Pass 2 (Table 7.1, second loop), tip to base: U_i, D_i (+ armature), u_i from the joint force
/// tau_i (friction already subtracted), and the articulated inertias.
inline void articulated_inertias(const ChainDescription& c, const recursion::Kinematics<double>& k,
                                 const recursion::JointArray<double>& tau, Workspace& ws) {
  for (int i = c.dof() - 1; i >= 0; --i) {
    const ChainJoint& j = c.joints[i];
    const Vector3d& s = j.axis;
    double D;
    if (z_revolute(c, k, i)) {  // s = e_z: U is a column of I^A, D its last entry
      const Sym3& A = ws.A[i];
      ws.Uw[i] = {A.v[2], A.v[4], A.v[5]}, ws.Uv[i] = ws.B[i].row(2).transpose();
      D = A.v[5], ws.u[i] = tau[i] - ws.pn[i][2];
    } else if (j.kind == JointKind::revolute) {  // S = (s; 0)
      ws.Uw[i] = mul(ws.A[i], s), ws.Uv[i] = mul_t(ws.B[i], s);
      D = dot(s, ws.Uw[i]), ws.u[i] = tau[i] - dot(s, ws.pn[i]);
    } else {  // S = (0; s)
      ws.Uw[i] = mul(ws.B[i], s), ws.Uv[i] = mul(ws.C[i], s);
      D = dot(s, ws.Uv[i]), ws.u[i] = tau[i] - dot(s, ws.pf[i]);
    }
    ws.D_inv[i] = 1.0 / (D + j.armature);
    if (i > 0) add_to_parent(k, i, ws);
  }
}

/// Pass 3 (Table 7.1, third loop), base to tip, gravity as the base's acceleration a_0 = -g:
/// a'_i = X_i a_parent + c_i, qddot_i = D_i^-1 (u_i - U_i^T a'_i), a_i = a'_i + S_i qddot_i.
template <typename Out>
void accelerations(const ChainDescription& c, const recursion::Kinematics<double>& k,
                   const Workspace& ws, Out& qddot) {
  Vector3d aw = Vector3d::Zero(), av = -c.gravity;
  for (int i = 0; i < c.dof(); ++i) {
    const ChainJoint& j = c.joints[i];
    const Vector3d aw_i = add(rotate_t(k, i, aw), ws.cw[i]);
    const Vector3d av_i = add(rotate_t(k, i, add(av, cross(aw, k.p[i]))), ws.cv[i]);
    const double qdd = ws.D_inv[i] * (ws.u[i] - dot(ws.Uw[i], aw_i) - dot(ws.Uv[i], av_i));
    qddot(i) = qdd;
    for (int r = 0; r < 3; ++r) aw[r] = aw_i[r], av[r] = av_i[r];  // not Eigen's paired copy
    if (z_revolute(c, k, i))
      aw[2] += qdd;
    else if (j.kind == JointKind::revolute)  // not a reference chosen at run time: aw, av in
      add_to(aw, scale(qdd, j.axis));        // registers
    else
      add_to(av, scale(qdd, j.axis));
  }
}

/// qddot of the chain at the placements in `k`, velocities qdot (as velocities() takes them) and
/// joint forces tau (friction already subtracted): the three passes.
template <typename Qdot, typename Out>
void forward_dynamics(const ChainDescription& c, const recursion::Kinematics<double>& k,
                      const Qdot& qdot, const recursion::JointArray<double>& tau, Workspace& ws,
                      Out& qddot) {
  velocities(c, k, qdot, ws);
  articulated_inertias(c, k, tau, ws);
  accelerations(c, k, ws, qddot);
}

}  // namespace armctl::model::articulated

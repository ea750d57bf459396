// The articulated-body passes (model/serial_chain_articulated.hpp) against their previous form
// with Eigen's 3-vector sums: bit for bit with the rotations as 3x3 products (a workspace not
// prepared), and within a few ulps with the two-step rotations prepare() sets (R0 Rz(q) as Rz by
// the double angle, then a signed permutation). The passes write those sums entry by entry (Eigen adds
// the first two entries of a Vector3d as a SIMD pair read from memory, which waited on the entries'
// single stores) and build the parent's terms without copies; every committed run on a `urdf`
// plant depends on the last bits of forward_dynamics. Catches a sum regrouped (a + (b + c) for
// (a + b) + c, or B + Br + Q for B + (Br + Q)), a cross product's terms swapped, or a term dropped.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "armctl/model/serial_chain_articulated.hpp"
#include "urdf_models.hpp"

using namespace armctl;
using namespace armctl::model;
using namespace armctl::model::articulated;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace previous {
// The passes as they were before the sums were written out (verbatim but for the namespace).
// clang-format off
inline void velocities(const ChainDescription& c, const recursion::Kinematics<double>& k,
                       const recursion::JointArray<double>& qdot, Workspace& ws) {
  Vector3d w_par = Vector3d::Zero(), v_par = Vector3d::Zero();
  for (int i = 0; i < c.dof(); ++i) {
    const ChainJoint& j = c.joints[i];
    Vector3d w = mul_t(k.R[i], w_par), v = mul_t(k.R[i], v_par + cross(w_par, k.p[i]));
    const Vector3d sq = j.axis * qdot[i];
    if (z_revolute(j)) {  // the same with the zero products left out: S qdot = (0, 0, qdot)
      w[2] += qdot[i];
      ws.cw[i] = {w[1] * qdot[i], -(w[0] * qdot[i]), 0.0};
      ws.cv[i] = {v[1] * qdot[i], -(v[0] * qdot[i]), 0.0};
    } else if (j.kind == JointKind::revolute) {
      w += sq;
      ws.cw[i] = cross(w, sq), ws.cv[i] = cross(v, sq);
    } else {
      v += sq;
      ws.cw[i].setZero(), ws.cv[i] = cross(w, sq);
    }
    const Vector10d& pi = c.pi[i];
    const Vector3d h = pi.segment<3>(1);
    ws.A[i] = {{pi(4), pi(5), pi(7), pi(6), pi(8), pi(9)}};
    ws.B[i] << 0.0, -h.z(), h.y(), h.z(), 0.0, -h.x(), -h.y(), h.x(), 0.0;  // h x
    ws.C[i] = {{pi(0), 0.0, 0.0, pi(0), 0.0, pi(0)}};
    const Vector3d L = mul(ws.A[i], w) + cross(h, v), P = pi(0) * v + cross(w, h);  // I_i v_i
    ws.pn[i] = cross(w, L) + cross(v, P), ws.pf[i] = cross(w, P);
    w_par = w, v_par = v;
  }
}

inline void add_to_parent(const recursion::Kinematics<double>& k, int i, Workspace& ws) {
  const Vector3d &Uw = ws.Uw[i], &Uv = ws.Uv[i];
  const double Di = ws.D_inv[i];
  const Sym3 A = minus_outer(ws.A[i], Di, Uw), C = minus_outer(ws.C[i], Di, Uv);
  Matrix3d B = ws.B[i];
  for (int r = 0; r < 3; ++r)
    for (int s = 0; s < 3; ++s) B(r, s) -= Di * Uw[r] * Uv[s];
  const double Du = Di * ws.u[i];
  const Vector3d n = ws.pn[i] + mul(A, ws.cw[i]) + mul(B, ws.cv[i]) + Du * Uw;
  const Vector3d f = ws.pf[i] + mul_t(B, ws.cw[i]) + mul(C, ws.cv[i]) + Du * Uv;
  const Matrix3d& R = k.R[i];
  const Vector3d& p = k.p[i];
  const Sym3 Ar = congruence(R, A), Cr = congruence(R, C);
  const Matrix3d Br = congruence(R, B);
  Matrix3d T, Q;  // T = Br P (rows: Br_r x p), Q = P Cr (columns: p x Cr_k)
  for (int r = 0; r < 3; ++r) {
    T.row(r) = cross(Br.row(r).transpose(), p).transpose();
    Q.col(r) = cross(p, Vector3d(Cr(0, r), Cr(1, r), Cr(2, r)));
  }
  // (Q P)(r, s) = component s of Q_r x p, on the upper triangle only (it is symmetric)
  auto QP = [&](int r, int s) {
    const int s1 = (s + 1) % 3, s2 = (s + 2) % 3;
    return Q(r, s1) * p[s2] - Q(r, s2) * p[s1];
  };
  static constexpr int kRow[6] = {0, 0, 0, 1, 1, 2}, kCol[6] = {0, 1, 2, 1, 2, 2};
  for (int e = 0; e < 6; ++e) {
    const int r = kRow[e], s = kCol[e];
    ws.A[i - 1].v[e] += Ar.v[e] - T(r, s) - T(s, r) - QP(r, s);
    ws.C[i - 1].v[e] += Cr.v[e];
  }
  ws.B[i - 1] += Br + Q;
  const Vector3d fr = mul(R, f);
  ws.pn[i - 1] += mul(R, n) + cross(p, fr);
  ws.pf[i - 1] += fr;
}

inline void articulated_inertias(const ChainDescription& c, const recursion::Kinematics<double>& k,
                                 const recursion::JointArray<double>& tau, Workspace& ws) {
  for (int i = c.dof() - 1; i >= 0; --i) {
    const ChainJoint& j = c.joints[i];
    const Vector3d& s = j.axis;
    double D;
    if (z_revolute(j)) {  // s = e_z: U is a column of I^A, D its last entry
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
    if (i > 0) previous::add_to_parent(k, i, ws);
  }
}

template <typename Out>
void accelerations(const ChainDescription& c, const recursion::Kinematics<double>& k,
                   const Workspace& ws, Out& qddot) {
  Vector3d aw = Vector3d::Zero(), av = -c.gravity;
  for (int i = 0; i < c.dof(); ++i) {
    const ChainJoint& j = c.joints[i];
    const Vector3d aw_i = mul_t(k.R[i], aw) + ws.cw[i];
    const Vector3d av_i = mul_t(k.R[i], av + cross(aw, k.p[i])) + ws.cv[i];
    const double qdd = ws.D_inv[i] * (ws.u[i] - dot(ws.Uw[i], aw_i) - dot(ws.Uv[i], av_i));
    qddot(i) = qdd;
    aw = aw_i, av = av_i;
    if (z_revolute(j))
      aw[2] += qdd;
    else
      (j.kind == JointKind::revolute ? aw : av) += j.axis * qdd;
  }
}
// clang-format on
}  // namespace previous

namespace {

constexpr int kSamples = 2000;

double max_abs(const double* x, int n) {
  double m = 0.0;
  for (int i = 0; i < n; ++i) m = std::max(m, std::abs(x[i]));
  return m;
}

// max |x - y| / (eps max(|y|)) over n entries: the difference in ulps of the largest entry.
double ulps(const double* x, const double* y, int n) {
  double d = 0.0;
  for (int i = 0; i < n; ++i) d = std::max(d, std::abs(x[i] - y[i]));
  const double scale = max_abs(y, n);
  return scale > 0 ? d / (std::numeric_limits<double>::epsilon() * scale) : d;
}

// One random state (q, q', tau) through the passes under test (into `now`) and the previous form
// (into `before`).
void both_passes(const ChainDescription& c, std::mt19937_64& rng, recursion::Kinematics<double>& k,
                 Workspace& now, Vec& qddot_now, Workspace& before, Vec& qddot_before) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  recursion::JointArray<double> q{}, qdot{}, tau{};
  for (int i = 0; i < c.dof(); ++i)
    q[i] = 2.5 * u(rng), qdot[i] = 3.0 * u(rng), tau[i] = 20.0 * u(rng);
  recursion::placements(c, q, k);
  forward_dynamics(c, k, qdot, tau, now, qddot_now);
  previous::velocities(c, k, qdot, before);
  previous::articulated_inertias(c, k, tau, before);
  previous::accelerations(c, k, before, qddot_before);
}

// The passes on a workspace not prepared (every rotation a 3x3 product) against the previous
// form, bit for bit.
void check_arm(const SerialChain& arm, std::mt19937_64& rng) {
  const ChainDescription& c = arm.description();
  const int n = c.dof();
  recursion::Kinematics<double> k;
  Workspace now, before;
  Vec qddot_now(n), qddot_before(n);
  for (int s = 0; s < kSamples; ++s) {
    both_passes(c, rng, k, now, qddot_now, before, qddot_before);
    for (int i = 0; i < n; ++i)
      ASSERT_EQ(std::memcmp(&qddot_now(i), &qddot_before(i), sizeof(double)), 0)
          << "joint " << i + 1 << ": " << qddot_now(i) << " vs " << qddot_before(i);
    // The base's articulated inertia and bias: every link's hand-over summed into them.
    ASSERT_EQ(std::memcmp(now.A[0].v, before.A[0].v, sizeof now.A[0].v), 0);
    ASSERT_EQ(std::memcmp(now.B[0].data(), before.B[0].data(), 9 * sizeof(double)), 0);
    ASSERT_EQ(std::memcmp(now.C[0].v, before.C[0].v, sizeof now.C[0].v), 0);
    ASSERT_EQ(std::memcmp(now.pn[0].data(), before.pn[0].data(), 3 * sizeof(double)), 0);
    ASSERT_EQ(std::memcmp(now.pf[0].data(), before.pf[0].data(), 3 * sizeof(double)), 0);
  }
}

// The prepared passes (two-step rotations) against the previous form at random states: the
// largest difference of the base's articulated inertia (each block in ulps of its largest entry),
// of its bias (in ulps of the largest entry of any link's bias, the terms the base's sums; the sum
// itself may cancel) and of qddot (in ulps of its largest entry).
struct Worst {
  double inertia = 0.0, bias = 0.0, qddot = 0.0;
};
Worst two_step_difference(const SerialChain& arm, std::mt19937_64& rng) {
  const ChainDescription& c = arm.description();
  const int n = c.dof();
  recursion::Kinematics<double> k;
  recursion::prepare(c, k);
  Workspace now, before;
  Vec qddot_now(n), qddot_before(n);
  const double eps = std::numeric_limits<double>::epsilon();
  Worst w;
  for (int s = 0; s < kSamples; ++s) {
    both_passes(c, rng, k, now, qddot_now, before, qddot_before);
    w.inertia = std::max({w.inertia, ulps(now.A[0].v, before.A[0].v, 6),
                          ulps(now.B[0].data(), before.B[0].data(), 9),
                          ulps(now.C[0].v, before.C[0].v, 6)});
    double bias_scale = 0.0, bias_diff = 0.0;
    for (int i = 0; i < n; ++i)
      bias_scale =
          std::max({bias_scale, max_abs(before.pn[i].data(), 3), max_abs(before.pf[i].data(), 3)});
    for (int r = 0; r < 3; ++r)
      bias_diff = std::max({bias_diff, std::abs(now.pn[0][r] - before.pn[0][r]),
                            std::abs(now.pf[0][r] - before.pf[0][r])});
    w.bias = std::max(w.bias, bias_diff / (eps * bias_scale));
    w.qddot = std::max(w.qddot, ulps(qddot_now.data(), qddot_before.data(), n));
  }
  return w;
}

}  // namespace

TEST(SerialChainArticulated, PassesAreTheirEigenFormBitForBit) {
  std::mt19937_64 rng(7);
  for (const auto& file : test::model_files()) {
    SCOPED_TRACE(file);
    check_arm(*test::load_model(file), rng);
  }
  SCOPED_TRACE("prismatic test arm");  // the general revolute and the prismatic branches
  check_arm(*test::load_prismatic_arm(), rng);
}

TEST(SerialChainArticulated, WrittenOutSumsAreEigensBitForBit) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  auto v = [&] { return Vector3d(u(rng), u(rng), u(rng)); };
  for (int s = 0; s < 20000; ++s) {
    const Vector3d a = v(), b = v(), c = v();
    const double x = u(rng);
    const Vector3d sum = add(add(a, b), c), eigen_sum = a + b + c;
    ASSERT_EQ(std::memcmp(sum.data(), eigen_sum.data(), sizeof sum), 0);
    const Vector3d scaled = scale(x, a), eigen_scaled = x * a;
    ASSERT_EQ(std::memcmp(scaled.data(), eigen_scaled.data(), sizeof scaled), 0);
    Vector3d acc = a, eigen_acc = a;
    add_to(acc, add(b, c));
    eigen_acc += b + c;
    ASSERT_EQ(std::memcmp(acc.data(), eigen_acc.data(), sizeof acc), 0);
  }
}

// The two-step rotation (Rz by the double angle, then R0 as a signed permutation) rounds each
// rotated entry of a link's hand-over differently from the 3x3 congruence by a few ulps of the
// block's largest entry (c^2 - s^2 and 2 c s add a rounding each; the 6.1e-17 entries of the URDF's
// R0 it leaves out are below half an ulp), and the symmetric shift to the parent's origin
// (shift_symmetric: Y = Br + P Cr / 2 and -(Y P + (Y P)^T) for -Br P + P Br^T - P Cr P) groups its
// sums otherwise than the products' form kept above; seven hand-overs and the projections
// I^A - U D^-1 U^T sum them into the base's blocks. Observed in 2000 states each: inertia at most
// 13 ulps (Panda) / 3 (PUMA), bias 10 / 6 ulps of the largest link bias, qddot 9 / 3 ulps of its
// largest entry; the bounds allow about 5x that. A dropped or mis-signed term (the antisymmetric
// part of B, a permutation's sign, the shift's P Cr / 2 in B or a sign of Y P + (Y P)^T) is off by
// a sizeable fraction of the entries: 1e12 ulps and more.
TEST(SerialChainArticulated, TwoStepRotationsAgreeWithTheProducts) {
  std::mt19937_64 rng(13);
  for (const auto& file : test::model_files()) {
    SCOPED_TRACE(file);
    const Worst w = two_step_difference(*test::load_model(file), rng);
    EXPECT_LE(w.inertia, 64.0);
    EXPECT_LE(w.bias, 64.0);
    EXPECT_LE(w.qddot, 64.0);
    std::printf("%s: inertia %.1f bias %.1f qddot %.1f ulps\n", file.c_str(), w.inertia, w.bias,
                w.qddot);
  }
}

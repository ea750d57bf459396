// Planar chains (serial_chain_planar.hpp): the recursions of serial_chain_recursion.hpp with every
// rotation about one axis, so angles are scalars and vectors 2-D. Each link's frame is reduced to
// (e1, e2) normal to its joint axis s with e1 x e2 = s; a parent-from-link rotation by theta is
// [c -s; s c]. Planar motion: w = w s, so w x (I w) has no component along s and a force's moment
// about s only needs its in-plane part; a force along s (gravity's axial part) gives no torque.
#include "armctl/model/serial_chain_planar.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace armctl::model::planar {
namespace {

using Eigen::Vector3d;

// The plane basis of a unit axis s: e1 from the coordinate axis least aligned with s (so an axis
// along a coordinate axis gets coordinate axes, exactly), e2 = s x e1.
void plane_basis(const Vector3d& s, Vector3d& e1, Vector3d& e2) {
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(s(i)) < std::abs(s(k))) k = i;
  e1 = Vector3d::Unit(k) - s(k) * s;
  e1.normalize();
  e2 = s.cross(e1);
}

// The link's full columns as combinations of (m, hx, hy, J): h = hx e1 + hy e2 + (axial part), and
// J = s^T I_o s over [Ixx, Ixy, Iyy, Ixz, Iyz, Izz].
void column_terms(const Vector3d& s, const Vector3d& e1, const Vector3d& e2, Link& l) {
  std::array<std::array<double, 4>, 10> w{};
  w[0][0] = 1.0;
  for (int k = 0; k < 3; ++k) w[1 + k][1] = e1(k), w[1 + k][2] = e2(k);
  w[4][3] = s(0) * s(0), w[5][3] = 2.0 * s(0) * s(1), w[6][3] = s(1) * s(1);
  w[7][3] = 2.0 * s(0) * s(2), w[8][3] = 2.0 * s(1) * s(2), w[9][3] = s(2) * s(2);
  l.num_columns = 0;
  for (int t = 0; t < 10; ++t) {
    ColumnTerms ct;
    ct.col = t;
    for (int k = 0; k < 4; ++k)
      if (w[t][k] != 0.0) ct.which[ct.count] = k, ct.weight[ct.count++] = w[t][k];
    if (ct.count > 0) l.columns[l.num_columns++] = ct;
  }
}

// x * w for a constant w (no product with a zero derivative).
inline double times(double x, double w) { return x * w; }
inline Dual times(const Dual& x, double w) { return {x.v * w, x.d * w}; }

inline void sin_cos(double q, double& s, double& c) { s = std::sin(q), c = std::cos(q); }
inline void sin_cos(const Dual& q, Dual& s, Dual& c) {
  const double sv = std::sin(q.v), cv = std::cos(q.v);
  s = Dual(sv, cv * q.d), c = Dual(cv, -sv * q.d);
}

// The joints' rotations at q: theta_i = phi_i + q_i.
template <typename S>
void placements(const PlanarChain& pc, const std::array<S, kMaxDof>& q, Kinematics<S>& k) {
  for (int i = 0; i < pc.n; ++i) {
    const Link& l = pc.links[i];
    S s, c;
    sin_cos(q[i], s, c);
    if (l.turned) {
      k.c[i] = times(c, l.cphi) - times(s, l.sphi);
      k.s[i] = times(c, l.sphi) + times(s, l.cphi);
    } else {
      k.c[i] = c, k.s[i] = s;
    }
  }
}

// Velocities and accelerations: a_i = R_i^T (a_parent + wd_parent (s x p_i) - w_parent^2 p_i).
template <typename S>
void motion(const PlanarChain& pc, const std::array<S, kMaxDof>& qdot,
            const std::array<S, kMaxDof>& qddot, bool with_gravity, Kinematics<S>& k) {
  S w(0.0), wd(0.0), ax(0.0), ay(0.0);
  if (with_gravity) ax = S(-pc.gx), ay = S(-pc.gy);
  for (int i = 0; i < pc.n; ++i) {
    const Link& l = pc.links[i];
    S tx = ax, ty = ay;
    if (i > 0) {
      const S w2 = w * w;
      tx = ax - (times(wd, l.py) + times(w2, l.px));
      ty = ay + (times(wd, l.px) - times(w2, l.py));
    }
    const S &c = k.c[i], &s = k.s[i];
    ax = c * tx + s * ty, ay = c * ty - s * tx;
    w = w + qdot[i], wd = wd + qddot[i];
    k.ax[i] = ax, k.ay[i] = ay, k.w[i] = w, k.wd[i] = wd;
  }
}

// Y from a forward pass. Joint j's torque from body b: N_b + r x F_b, r the body's origin from the
// joint's in the body's frame (carried r' = R^T (r + p)); per body, as its planar coefficients:
// m: r x a; hx: wd r_x + w^2 r_y + a_y; hy: wd r_y - w^2 r_x - a_x; J: wd.
template <typename S, typename Emit>
void regressor_to(const PlanarChain& pc, const Kinematics<S>& k, const std::array<S, kMaxDof>& qdot,
                  const std::array<S, kMaxDof>& qddot, const int* col_map, Emit&& emit) {
  const int n = pc.n;
  for (int j = 0; j < n; ++j) {
    S rx(0.0), ry(0.0);
    for (int b = j; b < n; ++b) {
      const Link& l = pc.links[b];
      const S &c = k.c[b], &s = k.s[b], &ax = k.ax[b], &ay = k.ay[b], &wd = k.wd[b];
      std::array<S, 4> co;
      if (b == j) {
        co = {S(0.0), ay, -ax, wd};
      } else {
        const S tx = rx + S(l.px), ty = ry + S(l.py);
        rx = c * tx + s * ty, ry = c * ty - s * tx;
        const S w2 = k.w[b] * k.w[b];
        co = {rx * ay - ry * ax, wd * rx + w2 * ry + ay, wd * ry - w2 * rx - ax, wd};
      }
      for (int t = 0; t < l.num_columns; ++t) {
        const ColumnTerms& ct = l.columns[t];
        const int oc = col_map[10 * b + ct.col];
        if (oc < 0) continue;
        S x = times(co[ct.which[0]], ct.weight[0]);
        for (int e = 1; e < ct.count; ++e) x = x + times(co[ct.which[e]], ct.weight[e]);
        emit(j, oc, x);
      }
    }
  }
  extra_columns_to<S>(pc.extra, n, qdot, qddot, col_map, emit);
}

// Rigid-body inverse dynamics on placed kinematics (Newton-Euler, tip to base): F = m a +
// wd (s x h) - w^2 h, N = J wd + h x a; f <- F + R f_child, n <- N + n_child + p x (R f_child).
template <typename S>
void rnea_placed(const PlanarChain& pc, const std::array<S, kMaxDof>& qdot,
                 const std::array<S, kMaxDof>& qddot, bool with_gravity, Kinematics<S>& k,
                 std::array<S, kMaxDof>& tau) {
  motion(pc, qdot, qddot, with_gravity, k);
  S fx(0.0), fy(0.0), nn(0.0);
  for (int i = pc.n - 1; i >= 0; --i) {
    if (i < pc.n - 1) {
      const Link& lc = pc.links[i + 1];
      const S &c = k.c[i + 1], &s = k.s[i + 1];
      const S fcx = c * fx - s * fy, fcy = s * fx + c * fy;
      nn = nn + (times(fcy, lc.px) - times(fcx, lc.py));
      fx = fcx, fy = fcy;
    }
    const Link& l = pc.links[i];
    const S &w = k.w[i], &wd = k.wd[i], &ax = k.ax[i], &ay = k.ay[i];
    const S w2 = w * w;
    fx = fx + (times(ax, l.m) - times(wd, l.hy) - times(w2, l.hx));
    fy = fy + (times(ay, l.m) + times(wd, l.hx) - times(w2, l.hy));
    nn = nn + (times(wd, l.J) + (times(ay, l.hx) - times(ax, l.hy)));
    tau[i] = nn;
  }
}

// The rigid-body M on placed kinematics by composite bodies: composite i into frame i-1
// (x' = p + R x): m += m_i, h += R h_i + m_i p, J += J_i + 2 p . (R h_i) + m_i |p|^2; column i is
// the wrench (s x h_i, J_i) of composite i at unit acceleration, carried to each joint j < i.
template <typename S, typename Set>
void mass_matrix_crba(const PlanarChain& pc, const Kinematics<S>& k, Set&& set) {
  const int n = pc.n;
  std::array<S, kMaxDof> m, hx, hy, J;
  for (int i = 0; i < n; ++i) {
    const Link& l = pc.links[i];
    m[i] = S(l.m), hx[i] = S(l.hx), hy[i] = S(l.hy), J[i] = S(l.J);
  }
  for (int i = n - 1; i > 0; --i) {
    const Link& l = pc.links[i];
    const S &c = k.c[i], &s = k.s[i];
    const S hRx = c * hx[i] - s * hy[i], hRy = s * hx[i] + c * hy[i];
    J[i - 1] = J[i - 1] + J[i] + S(2.0) * (times(hRx, l.px) + times(hRy, l.py)) +
               times(m[i], l.px * l.px + l.py * l.py);
    hx[i - 1] = hx[i - 1] + hRx + times(m[i], l.px);
    hy[i - 1] = hy[i - 1] + hRy + times(m[i], l.py);
    m[i - 1] = m[i - 1] + m[i];
  }
  for (int i = 0; i < n; ++i) {
    S fx = -hy[i], fy = hx[i], nn = J[i];
    set(i, i, nn);
    for (int j = i - 1; j >= 0; --j) {
      const Link& lc = pc.links[j + 1];
      const S &c = k.c[j + 1], &s = k.s[j + 1];
      const S fcx = c * fx - s * fy, fcy = s * fx + c * fy;
      nn = nn + (times(fcy, lc.px) - times(fcx, lc.py));
      fx = fcx, fy = fcy;
      set(j, i, nn);
    }
  }
}

// The double placements at q into ws.k, unless they are there already (the same bits of q).
void place(const PlanarChain& pc, const Vec& q, Workspace& ws) {
  bool same = ws.placed;
  for (int i = 0; i < pc.n && same; ++i)
    same = q(i) == ws.placed_q[i] && std::signbit(q(i)) == std::signbit(ws.placed_q[i]);
  if (same) return;
  for (int i = 0; i < pc.n; ++i) ws.placed_q[i] = q(i);
  placements(pc, ws.placed_q, ws.k);
  ws.placed = true;
}

void load(const Vec& v, int n, std::array<double, kMaxDof>& a) {
  for (int i = 0; i < n; ++i) a[i] = v(i);
}
void load(const Vec& v, const Vec& vdot, int n, std::array<Dual, kMaxDof>& a) {
  for (int i = 0; i < n; ++i) a[i] = Dual(v(i), vdot(i));
}

// A = L D L^T in place (unit lower L below the diagonal, 1 / D on it; column-major n x n, A
// symmetric positive definite), then b = A^-1 b: n divisions, no square root.
void ldlt_solve(int n, double* A, double* b) {
  std::array<double, kMaxDof> D;
  for (int j = 0; j < n; ++j) {
    D[j] = A[j + n * j];
    for (int k = 0; k < j; ++k) D[j] -= A[j + n * k] * A[j + n * k] * D[k];
    const double d_inv = 1.0 / D[j];
    A[j + n * j] = d_inv;
    for (int i = j + 1; i < n; ++i) {
      double x = A[i + n * j];
      for (int k = 0; k < j; ++k) x -= A[i + n * k] * A[j + n * k] * D[k];
      A[i + n * j] = x * d_inv;
    }
  }
  for (int i = 0; i < n; ++i)  // L y = b
    for (int k = 0; k < i; ++k) b[i] -= A[i + n * k] * b[k];
  for (int i = n - 1; i >= 0; --i) {  // D L^T x = y
    b[i] *= A[i + n * i];
    for (int k = i + 1; k < n; ++k) b[i] -= A[k + n * i] * b[k];
  }
}

}  // namespace

std::optional<PlanarChain> PlanarChain::detect(const ChainDescription& c) {
  const int n = c.dof();
  if (n < 1 || n > kMaxDof) return std::nullopt;
  PlanarChain pc;
  pc.n = n, pc.extra = c.extra;
  Vector3d s_par, e1_par, e2_par;
  for (int i = 0; i < n; ++i) {
    const ChainJoint& j = c.joints[i];
    if (j.kind != JointKind::revolute) return std::nullopt;
    Vector3d e1, e2;
    plane_basis(j.axis, e1, e2);
    const Vector3d s_in_parent = j.R0 * j.axis, e1_in_parent = j.R0 * e1;
    Link& l = pc.links[i];
    if (i == 0) {  // the base's plane: the first joint's, turned by its R0 (phi = 0)
      e1_par = e1_in_parent, e2_par = j.R0 * e2;
      pc.gx = e1_par.dot(c.gravity), pc.gy = e2_par.dot(c.gravity);
    } else {
      if ((s_in_parent - s_par).cwiseAbs().maxCoeff() > 1e-12) return std::nullopt;
      l.cphi = e1_par.dot(e1_in_parent), l.sphi = e2_par.dot(e1_in_parent);
      l.turned = !(l.cphi == 1.0 && l.sphi == 0.0);
      l.px = e1_par.dot(j.p0), l.py = e2_par.dot(j.p0);
    }
    const Vector10d& pi = c.pi[i];
    const Vector3d h = pi.segment<3>(1);
    Eigen::Matrix3d Io;
    Io << pi(4), pi(5), pi(7), pi(5), pi(6), pi(8), pi(7), pi(8), pi(9);
    l.m = pi(0), l.hx = e1.dot(h), l.hy = e2.dot(h), l.J = j.axis.dot(Io * j.axis);
    column_terms(j.axis, e1, e2, l);
    pc.armature[i] = j.armature, pc.damping[i] = j.damping, pc.friction[i] = j.friction;
    s_par = j.axis, e1_par = e1, e2_par = e2;
  }
  return pc;
}

void PlanarChain::regressor(const Vec& q, const Vec& qdot, const Vec& qddot, const int* col_map,
                            int r, Workspace& ws, Regressor& Y) const {
  load(qdot, n, ws.rqdot), load(qddot, n, ws.rqddot);
  place(*this, q, ws);
  motion(*this, ws.rqdot, ws.rqddot, true, ws.k);
  Y.setZero(n, r);
  regressor_to(*this, ws.k, ws.rqdot, ws.rqddot, col_map,
               [&](int i, int oc, double x) { Y(i, oc) = x; });
}

void PlanarChain::regressor_and_derivative(const Vec& q, const Vec& qdot, const Vec& qddot,
                                           const Vec& qdddot, const int* col_map, int r,
                                           Workspace& ws, Regressor& Y, Regressor& Y_dot) const {
  load(q, qdot, n, ws.q), load(qdot, qddot, n, ws.qdot), load(qddot, qdddot, n, ws.qddot);
  placements(*this, ws.q, ws.kd);
  motion(*this, ws.qdot, ws.qddot, true, ws.kd);
  Y.setZero(n, r);
  Y_dot.setZero(n, r);
  regressor_to(*this, ws.kd, ws.qdot, ws.qddot, col_map, [&](int i, int oc, const Dual& x) {
    Y(i, oc) = x.v;
    Y_dot(i, oc) = x.d;
  });
}

void PlanarChain::mass_matrix(const Vec& q, Workspace& ws, Mat& M) const {
  place(*this, q, ws);
  M.resize(n, n);
  mass_matrix_crba(*this, ws.k, [&](int i, int j, double x) { M(i, j) = M(j, i) = x; });
  for (int i = 0; i < n; ++i) M(i, i) += armature[i];
}

// G_i = sum over bodies b >= i of the moment of m_b g about joint i: the pass at rest, where the
// origins' accelerations are -g turned into each frame.
void PlanarChain::gravity(const Vec& q, Workspace& ws, Vec& G) const {
  place(*this, q, ws);
  for (int i = 0; i < n; ++i) ws.rqdot[i] = 0.0;
  rnea_placed(*this, ws.rqdot, ws.rqdot, true, ws.k, ws.rtau);
  G.resize(n);
  for (int i = 0; i < n; ++i) G(i) = ws.rtau[i];
}

void PlanarChain::coriolis(const Vec& q, const Vec& qdot, Workspace& ws, Mat& V) const {
  Mat Mdot(n, n), D(n, n);
  // M' = dM/dq qdot: M on q + eps qdot.
  load(q, qdot, n, ws.q);
  placements(*this, ws.q, ws.kd);
  mass_matrix_crba(*this, ws.kd,
                   [&](int i, int j, const Dual& x) { Mdot(i, j) = Mdot(j, i) = x.d; });
  // D(:, j) = d(M(q) qdot)/dq_j: M qdot is the inverse dynamics at velocity 0, acceleration qdot.
  for (int i = 0; i < n; ++i) ws.q[i] = q(i), ws.qdot[i] = 0.0, ws.qddot[i] = qdot(i);
  for (int j = 0; j < n; ++j) {
    ws.q[j].d = 1.0;
    placements(*this, ws.q, ws.kd);
    rnea_placed(*this, ws.qdot, ws.qddot, false, ws.kd, ws.tau);
    ws.q[j].d = 0.0;
    for (int i = 0; i < n; ++i) D(i, j) = ws.tau[i].d;
  }
  V = 0.5 * (Mdot + D - D.transpose());
}

void PlanarChain::inverse_dynamics(const Vec& q, const Vec& qdot, const Vec& qddot, Workspace& ws,
                                   Vec& tau) const {
  load(qdot, n, ws.rqdot), load(qddot, n, ws.rqddot);
  place(*this, q, ws);
  rnea_placed(*this, ws.rqdot, ws.rqddot, true, ws.k, ws.rtau);
  tau.resize(n);
  for (int i = 0; i < n; ++i) tau(i) = ws.rtau[i];
}

// M qddot = tau - friction - (c + G): the bias is the inverse dynamics at qddot = 0 on the same
// placements as M; M (armature included) is symmetric positive definite, so L D L^T.
void PlanarChain::forward_dynamics(const Vec& q, const Vec& qdot, const Vec& tau, Workspace& ws,
                                   Vec& qddot) const {
  load(qdot, n, ws.rqdot);
  place(*this, q, ws);
  mass_matrix_crba(*this, ws.k,
                   [&](int i, int j, double x) { ws.L[i + n * j] = ws.L[j + n * i] = x; });
  for (int i = 0; i < n; ++i) ws.L[i + n * i] += armature[i], ws.rqddot[i] = 0.0;
  rnea_placed(*this, ws.rqdot, ws.rqddot, true, ws.k, ws.rtau);
  for (int i = 0; i < n; ++i) {
    ws.rtau[i] = tau(i) - damping[i] * qdot(i) - ws.rtau[i];
    if (extra.coulomb) ws.rtau[i] -= friction[i] * std::tanh(qdot(i) / extra.coulomb_eps);
  }
  ldlt_solve(n, ws.L.data(), ws.rtau.data());
  qddot.resize(n);
  for (int i = 0; i < n; ++i) qddot(i) = ws.rtau[i];
}

}  // namespace armctl::model::planar

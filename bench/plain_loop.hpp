#pragma once
// The plain-loop floors of the benchmarks: the paper's 2-link update, and a whole sampled run of
// it against the closed-form arm, written as plain functions on fixed-size arrays with glibc's
// math and no virtual calls, Eigen or checks. armctl's update (controller_bench) and its whole
// in-process run (simulation_bench) are measured against them (docs/performance.md).
#include <algorithm>
#include <cmath>
#include <vector>

namespace armctl::bench {

// The floor of one update: the same arithmetic for the paper's arm and trajectory (one
// sincos for the trajectory, two for the regressors at qd, four tanh, the law, saturation and the
// forward step of the state) as one plain function on fixed-size arrays, with glibc's math and no
// virtual calls, Eigen or checks. The update is measured against it (docs/performance.md).
struct FloorLoop {
  double off[2], amp[2], w, Kp[2], Kv[2], A[2], B[2], Gamma[5], sigma, xi, th0[5], tau_max[2];
  double g;  // the regressor's gravity constant
  double s[7] = {}, s_dot[7] = {}, t = 0, tau[2] = {};
  double qd_out[2] = {}, qd_dot_out[2] = {}, theta_hat[5] = {}, vartheta[2] = {},
         tau_cmd[2] = {};  // for a row
  void update(double tk, const double q[2]) {
    const double h = tk - t;
    for (int i = 0; i < 7; ++i) s[i] += h * s_dot[i];
    t = tk;
    const double st = std::sin(w * tk), ct = std::cos(w * tk);
    double qd[2], v[2], a[2], j[2], e[2], tv[2], ts[2], dr[2];
    for (int i = 0; i < 2; ++i) {
      qd[i] = off[i] + amp[i] * (1.0 - ct), v[i] = amp[i] * w * st;
      a[i] = amp[i] * w * w * ct, j[i] = -amp[i] * w * w * w * st;
      qd_out[i] = qd[i], qd_dot_out[i] = v[i];
    }
    const double s1 = std::sin(qd[0]), c1 = std::cos(qd[0]), s2 = std::sin(qd[1]),
                 c2 = std::cos(qd[1]), s12 = s1 * c2 + c1 * s2, c12 = c1 * c2 - s1 * s2;
    const double w12 = v[0] + v[1];
    const double Y[2][5] = {
        {a[0] + a[1], (2 * a[0] + a[1]) * c2 - (2 * v[0] * v[1] + v[1] * v[1]) * s2, a[0], g * c1,
         g * c12},
        {a[0] + a[1], a[0] * c2 + v[0] * v[0] * s2, 0, 0, g * c12}};
    const double Yd[2][5] = {
        {j[0] + j[1],
         (2 * j[0] + j[1]) * c2 - (2 * a[0] + a[1]) * s2 * v[1] -
             (2 * a[0] * v[1] + 2 * v[0] * a[1] + 2 * v[1] * a[1]) * s2 -
             (2 * v[0] * v[1] + v[1] * v[1]) * c2 * v[1],
         j[0], -g * s1 * v[0], -g * s12 * w12},
        {j[0] + j[1], j[0] * c2 - a[0] * s2 * v[1] + 2 * v[0] * a[0] * s2 + v[0] * v[0] * c2 * v[1],
         0, 0, -g * s12 * w12}};
    for (int i = 0; i < 2; ++i) {
      e[i] = qd[i] - q[i];
      vartheta[i] = s[i] + B[i] * e[i];
      tv[i] = std::tanh(vartheta[i]);
      ts[i] = std::tanh(sigma * e[i]);
      dr[i] = ts[i] - tv[i];
    }
    double th[5];
    for (int k = 0; k < 5; ++k) {
      th[k] = th0[k] + Gamma[k] * (Y[0][k] * e[0] + Y[1][k] * e[1] + s[2 + k]);
      theta_hat[k] = th[k];
      s_dot[2 + k] = xi * (Y[0][k] * dr[0] + Y[1][k] * dr[1]) - (Yd[0][k] * e[0] + Yd[1][k] * e[1]);
    }
    for (int i = 0; i < 2; ++i) {
      double Yth = 0;
      for (int k = 0; k < 5; ++k) Yth += Y[i][k] * th[k];
      const double cmd = Yth + Kv[i] * tv[i] + Kp[i] * ts[i];
      tau_cmd[i] = cmd;
      tau[i] = std::min(std::max(cmd, -tau_max[i]), tau_max[i]);
      s_dot[i] = -A[i] * tv[i];
    }
  }
};

/// The paper's gains and trajectory (Section 7; theta_hat0 = 0), as scenarios/paper.yaml gives them.
inline FloorLoop paper_floor_loop() {
  const double deg = M_PI / 180;
  // Designated, so that every value lands in the member it is meant for (the paper's gains and
  // trajectory; theta_hat0 = 0).
  return FloorLoop{.off = {-90 * deg, -90 * deg},
                   .amp = {52.5 * deg, 52.5 * deg},
                   .w = 1.26,
                   .Kp = {240, 240},
                   .Kv = {10, 10},
                   .A = {10, 10},
                   .B = {10, 10},
                   .Gamma = {1.2, 3.36, 7.44, 19.33, 2.42},
                   .sigma = 6620,
                   .xi = 0.04,
                   .th0 = {0, 0, 0, 0, 0},
                   .tau_max = {150, 35},
                   .g = 9.81};
}

/// The floor of the closed-form 2-link arm (the paper's (1) with theta of Table I): M, Vm, G and
/// Fd from one sin/cos pair per joint angle, M^-1 by its 2 x 2 inverse.
struct FloorArm {
  double theta[5], g, fd[2];
  /// qddot at the state x = (q1, q2, q1', q2') under the torque tau.
  void qddot(const double x[4], const double tau[2], double out[2]) const {
    const double s1 = std::sin(x[0]), c1 = std::cos(x[0]), s2 = std::sin(x[1]), c2 = std::cos(x[1]);
    const double c12 = c1 * c2 - s1 * s2;
    const double m11 = theta[0] + theta[2] + 2.0 * theta[1] * c2, m12 = theta[0] + theta[1] * c2,
                 m22 = theta[0], h = -theta[1] * s2;
    const double r1 = tau[0] - h * (x[3] * x[2] + (x[2] + x[3]) * x[3]) -
                      g * (theta[3] * c1 + theta[4] * c12) - fd[0] * x[2];
    const double r2 = tau[1] + h * x[2] * x[2] - g * theta[4] * c12 - fd[1] * x[3];
    const double det = m11 * m22 - m12 * m12;
    out[0] = (m22 * r1 - m12 * r2) / det, out[1] = (m11 * r2 - m12 * r1) / det;
  }
};

/// The floor of a whole sampled run: the update at each tick (zero-order hold), one classical
/// RK4 step of the arm a tick, and the row an in-memory log keeps (t, q, qd, e, tau, tau_cmd,
/// theta_hat, vartheta, qdot, qd_dot: 22 values) stored into storage reserved once; then max |e_i|
/// after `settle_after`, the one metric the paper claims. No checks, no virtual calls.
struct FloorRun {
  FloorLoop c;
  FloorArm arm;
  double x[4];  // q1, q2, q1', q2'
  static constexpr int kWidth = 22;
  std::vector<double> rows;
  /// Runs `ticks` + 1 samples at `dt`; returns max |e_i| over t >= settle_after.
  double run(long ticks, double dt, double settle_after) {
    rows.clear();
    rows.reserve(static_cast<std::size_t>(ticks + 1) * kWidth);
    double max_e = 0;
    for (long k = 0; k <= ticks; ++k) {
      const double t = static_cast<double>(k) * dt;
      c.update(t, x);
      store_row(t);
      if (t >= settle_after)
        for (int i = 0; i < 2; ++i) max_e = std::max(max_e, std::abs(c.qd_out[i] - x[i]));
      if (k == ticks) break;
      rk4(dt);
    }
    return max_e;
  }
  void store_row(double t) {
    const double row[kWidth] = {t,
                                x[0],
                                x[1],
                                c.qd_out[0],
                                c.qd_out[1],
                                c.qd_out[0] - x[0],
                                c.qd_out[1] - x[1],
                                c.tau[0],
                                c.tau[1],
                                c.tau_cmd[0],
                                c.tau_cmd[1],
                                c.theta_hat[0],
                                c.theta_hat[1],
                                c.theta_hat[2],
                                c.theta_hat[3],
                                c.theta_hat[4],
                                c.vartheta[0],
                                c.vartheta[1],
                                x[2],
                                x[3],
                                c.qd_dot_out[0],
                                c.qd_dot_out[1]};
    rows.insert(rows.end(), row, row + kWidth);
  }
  void rhs(const double xs[4], double dx[4]) const {
    dx[0] = xs[2], dx[1] = xs[3];
    arm.qddot(xs, c.tau, dx + 2);
  }
  void rk4(double h) {
    double k1[4], k2[4], k3[4], k4[4], xt[4];
    rhs(x, k1);
    for (int i = 0; i < 4; ++i) xt[i] = x[i] + 0.5 * h * k1[i];
    rhs(xt, k2);
    for (int i = 0; i < 4; ++i) xt[i] = x[i] + 0.5 * h * k2[i];
    rhs(xt, k3);
    for (int i = 0; i < 4; ++i) xt[i] = x[i] + h * k3[i];
    rhs(xt, k4);
    for (int i = 0; i < 4; ++i) x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }
};

}  // namespace armctl::bench

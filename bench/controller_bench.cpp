// Cost of one digital update of the paper's controller (2 joints, 5 parameters) and its floor.
#include <algorithm>
#include <cmath>

#include <benchmark/benchmark.h>

#include "armctl/io/scenario.hpp"

using namespace armctl;

static void BM_BoundedAdaptiveOFB_Update(benchmark::State& state) {
  const auto sc = io::load_scenario(std::string(ARMCTL_SOURCE_DIR) + "/scenarios/paper.yaml");
  const auto& c = *sc.controller;
  auto d = c.make_data();
  c.reset(0.0, sc.initial.q, d);
  Vec q = sc.initial.q;
  long k = 0;
  for (auto _ : state) {
    ++k;
    q(0) += 1e-7;
    benchmark::DoNotOptimize(c.update(k * 1e-3, q, d));
  }
}
BENCHMARK(BM_BoundedAdaptiveOFB_Update);

// The model alone: regressor, its derivative and forward dynamics, the pieces of an update/step.
static void BM_TwoLink_Regressor(benchmark::State& state) {
  const auto sc = io::load_scenario(std::string(ARMCTL_SOURCE_DIR) + "/scenarios/paper.yaml");
  Vec q = sc.initial.q, qd = Vec::Constant(2, 0.3), qdd = Vec::Constant(2, -0.2);
  for (auto _ : state) {
    q(0) += 1e-9;
    benchmark::DoNotOptimize(sc.robot->Y(q, qd, qdd));
  }
}
BENCHMARK(BM_TwoLink_Regressor);

static void BM_TwoLink_ForwardDynamics(benchmark::State& state) {
  const auto sc = io::load_scenario(std::string(ARMCTL_SOURCE_DIR) + "/scenarios/paper.yaml");
  Vec q = sc.initial.q, qd = Vec::Constant(2, 0.3), tau = Vec::Constant(2, 1.0);
  for (auto _ : state) {
    q(0) += 1e-9;
    benchmark::DoNotOptimize(sc.robot->forward_dynamics(q, qd, tau));
  }
}
BENCHMARK(BM_TwoLink_ForwardDynamics);

// The floor for the update above: the same arithmetic for the paper's arm and trajectory (one
// sincos for the trajectory, two for the regressors at qd, four tanh, the law, saturation and the
// forward step of the state) as one plain function on fixed-size arrays, with glibc's math and no
// virtual calls, Eigen or checks. The update is measured against it (docs/performance.md).
namespace {
struct FloorLoop {
  double off[2], amp[2], w, Kp[2], Kv[2], A[2], B[2], Gamma[5], sigma, xi, th0[5], tau_max[2];
  double g;  // the regressor's gravity constant
  double s[7] = {}, s_dot[7] = {}, t = 0, tau[2] = {};
  void update(double tk, const double q[2]) {
    const double h = tk - t;
    for (int i = 0; i < 7; ++i) s[i] += h * s_dot[i];
    t = tk;
    const double st = std::sin(w * tk), ct = std::cos(w * tk);
    double qd[2], v[2], a[2], j[2], e[2], tv[2], ts[2], dr[2];
    for (int i = 0; i < 2; ++i) {
      qd[i] = off[i] + amp[i] * (1.0 - ct), v[i] = amp[i] * w * st;
      a[i] = amp[i] * w * w * ct, j[i] = -amp[i] * w * w * w * st;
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
      tv[i] = std::tanh(s[i] + B[i] * e[i]);
      ts[i] = std::tanh(sigma * e[i]);
      dr[i] = ts[i] - tv[i];
    }
    double th[5];
    for (int k = 0; k < 5; ++k) {
      th[k] = th0[k] + Gamma[k] * (Y[0][k] * e[0] + Y[1][k] * e[1] + s[2 + k]);
      s_dot[2 + k] = xi * (Y[0][k] * dr[0] + Y[1][k] * dr[1]) - (Yd[0][k] * e[0] + Yd[1][k] * e[1]);
    }
    for (int i = 0; i < 2; ++i) {
      double Yth = 0;
      for (int k = 0; k < 5; ++k) Yth += Y[i][k] * th[k];
      const double cmd = Yth + Kv[i] * tv[i] + Kp[i] * ts[i];
      tau[i] = std::min(std::max(cmd, -tau_max[i]), tau_max[i]);
      s_dot[i] = -A[i] * tv[i];
    }
  }
};
}  // namespace

static void BM_PlainLoopFloor_Update(benchmark::State& state) {
  const double deg = M_PI / 180;
  // Designated, so that every value lands in the member it is meant for (the paper's gains and
  // trajectory; theta_hat0 = 0).
  FloorLoop f{.off = {-90 * deg, -90 * deg},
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
  double q[2] = {-90 * deg, 30 * deg};
  long k = 0;
  for (auto _ : state) {
    ++k;
    q[0] += 1e-7;
    f.update(k * 1e-3, q);
    benchmark::DoNotOptimize(f.tau);
  }
}
BENCHMARK(BM_PlainLoopFloor_Update);

// Cost of one digital update of the paper's controller (2 joints, 5 parameters) and its floor.
#include <algorithm>
#include <cmath>

#include <benchmark/benchmark.h>

#include "armctl/io/scenario.hpp"
#include "plain_loop.hpp"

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

// The floor for the update above (bench/plain_loop.hpp).
static void BM_PlainLoopFloor_Update(benchmark::State& state) {
  const double deg = M_PI / 180;
  auto f = bench::paper_floor_loop();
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

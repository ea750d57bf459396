// The real-time controller API: cost of one rt::Controller::step against the bare law update it
// wraps (controller_bench's BM_BoundedAdaptiveOFB_Update), and the in-process cost of one run of
// the paper scenario, the reference for the Python bindings (bench/python_bench.py).
#include <benchmark/benchmark.h>

#include "armctl/app/check.hpp"
#include "armctl/app/run.hpp"
#include "armctl/c_api.h"
#include "armctl/io/scenario.hpp"
#include "armctl/rt/controller.hpp"

using namespace armctl;

namespace {
const std::string kPaper = std::string(ARMCTL_SOURCE_DIR) + "/scenarios/paper.yaml";
}

static void BM_Law_Update(benchmark::State& state) {
  const auto sc = io::load_scenario(kPaper);
  auto d = sc.controller->make_data();
  sc.controller->reset(0.0, sc.initial.q, d);
  Vec q = sc.initial.q;
  long k = 0;
  for (auto _ : state) {
    q(0) += 1e-7;
    benchmark::DoNotOptimize(sc.controller->update(++k * 1e-3, q, d));
  }
}
BENCHMARK(BM_Law_Update);

// arg 0: signals off, 1: on (the default: theta_hat / vartheta at every step).
static void BM_Rt_Step(benchmark::State& state) {
  const auto sc = io::load_scenario(kPaper);
  rt::Options o;
  o.compute_signals = state.range(0) != 0;
  auto c = rt::Controller::from_scenario(sc, o);
  c.reset(0.0, sc.initial.q);
  Vec q = sc.initial.q, tau(2);
  long k = 0;
  for (auto _ : state) {
    q(0) += 1e-7;
    benchmark::DoNotOptimize(c.step(++k * 1e-3, q, tau));
    benchmark::DoNotOptimize(tau.data());
  }
}
BENCHMARK(BM_Rt_Step)->Arg(0)->Arg(1);

static void BM_Rt_StepStreamed(benchmark::State& state) {
  const auto sc = io::load_scenario(kPaper);
  rt::Options o;
  o.compute_signals = false;
  auto c = rt::Controller::from_scenario(sc, o, rt::Reference::streamed);
  trajectory::Desired d = sc.trajectory->at(0.0);
  c.reset(0.0, sc.initial.q, d);
  Vec q = sc.initial.q, tau(2);
  long k = 0;
  for (auto _ : state) {
    const double t = ++k * 1e-3;
    sc.trajectory->evaluate(t, d);  // the caller's reference, here the same cosine
    q(0) += 1e-7;
    benchmark::DoNotOptimize(c.step(t, q, d, tau));
  }
}
BENCHMARK(BM_Rt_StepStreamed);

static void BM_CApi_Step(benchmark::State& state) {
  armctl_controller* c = nullptr;
  if (armctl_controller_create_from_file(kPaper.c_str(), nullptr, 0, &c) != ARMCTL_OK) {
    state.SkipWithError(armctl_last_error());
    return;
  }
  double q[2] = {-1.5707963267948966, 0.5235987755982988}, tau[2];
  armctl_controller_reset(c, 0.0, q);
  long k = 0;
  for (auto _ : state) {
    q[0] += 1e-7;
    benchmark::DoNotOptimize(armctl_controller_step(c, ++k * 1e-3, q, tau));
  }
  armctl_controller_destroy(c);
}
BENCHMARK(BM_CApi_Step);

// What `armctl run scenarios/paper.yaml` computes in-process (simulation and metrics, no
// admissibility check, no files): the reference for armctl.run from Python.
static void BM_RunScenario_Paper(benchmark::State& state) {
  const auto sc = io::load_scenario(kPaper);
  for (auto _ : state) benchmark::DoNotOptimize(app::run_scenario(sc).log.rows());
}
BENCHMARK(BM_RunScenario_Paper)->Unit(benchmark::kMillisecond);

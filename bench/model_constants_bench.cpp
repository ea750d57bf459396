// Cost of the model constants of Section 5 (analysis::model_constants) and of sup |G_i| per joint
// (analysis::gravity_component_sup), the model part of `armctl check`: the Table I arm (grid on the
// torus) and the Franka Panda read from models/panda.urdf (Sobol points in its joint-limit box).
// oneTBB uses every core the process may use; run with --benchmark_repetitions for medians.
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "armctl/analysis/model_constants.hpp"
#include "armctl/model/serial_chain.hpp"
#include "armctl/model/two_link_planar.hpp"
#include "armctl/model/urdf_loader.hpp"

using namespace armctl;

namespace {

const model::SerialChain& panda() {
  static const model::SerialChain arm(
      model::load_urdf(std::string(ARMCTL_SOURCE_DIR) + "/models/panda.urdf"));
  return arm;
}

const model::Manipulator& two_link() {
  static const model::TwoLinkPlanar arm;
  return arm;
}

}  // namespace

static void BM_ModelConstantsTwoLink(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(analysis::model_constants(two_link()));
}
BENCHMARK(BM_ModelConstantsTwoLink)->Unit(benchmark::kMillisecond)->UseRealTime();

static void BM_ModelConstantsPanda(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(analysis::model_constants(panda()));
}
BENCHMARK(BM_ModelConstantsPanda)->Unit(benchmark::kMillisecond)->UseRealTime();

// Each iteration on a fresh copy of the arm, which computes its own gravity_bound() (an arm keeps
// it once computed): the whole cost of sup |G_i|, as a newly loaded scenario pays it.
static void BM_GravitySupPanda(benchmark::State& state) {
  for (auto _ : state) {
    state.PauseTiming();
    const model::SerialChain arm = panda();
    state.ResumeTiming();
    benchmark::DoNotOptimize(analysis::gravity_component_sup(arm));
  }
}
BENCHMARK(BM_GravitySupPanda)->Unit(benchmark::kMillisecond)->UseRealTime();

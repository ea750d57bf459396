// Cost of `armctl check` on the paper's scenario (it also runs before every `armctl run`).
#include <benchmark/benchmark.h>

#include "armctl/app/check.hpp"
#include "armctl/io/scenario.hpp"

using namespace armctl;

static void BM_CheckPaper(benchmark::State& state) {
  const io::Scenario sc =
      io::load_scenario(std::string(ARMCTL_SOURCE_DIR) + "/scenarios/paper.yaml");
  for (auto _ : state) benchmark::DoNotOptimize(app::check_scenario(sc));
}
BENCHMARK(BM_CheckPaper)->Unit(benchmark::kMillisecond);

static void BM_ModelConstants(benchmark::State& state) {
  const io::Scenario sc =
      io::load_scenario(std::string(ARMCTL_SOURCE_DIR) + "/scenarios/paper.yaml");
  for (auto _ : state) benchmark::DoNotOptimize(analysis::model_constants(*sc.robot));
}
BENCHMARK(BM_ModelConstants)->Unit(benchmark::kMillisecond);

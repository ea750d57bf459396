// A 20 s run at 1 kHz, 10 plant substeps per control period, with MuJoCo 2.2 as the plant against
// our own dynamics: the same design on the paper's 2-link arm (paper-tuned-sampled.yaml) and on the
// Franka Panda (panda-paper-tuned.yaml). Report the medians and their ratio:
// --benchmark_repetitions=5 --benchmark_report_aggregates_only=true.
#include <benchmark/benchmark.h>

#include "armctl/app/run.hpp"
#include "armctl/io/scenario.hpp"

using namespace armctl;

namespace {

void run(benchmark::State& state, const char* file, std::vector<std::string> sets) {
  const auto sc = io::load_scenario(std::string(ARMCTL_SOURCE_DIR) + "/scenarios/" + file, sets);
  for (auto _ : state) {
    const auto r = app::run_scenario(sc);
    if (r.log.status != simulation::Status::ok) state.SkipWithError(r.log.message.c_str());
    benchmark::DoNotOptimize(r.metrics.joints.data());
  }
}

}  // namespace

BENCHMARK_CAPTURE(run, two_link_mujoco_plant_10_substeps, "paper-tuned-mujoco.yaml", {})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run, two_link_armctl_plant_10_substeps, "paper-tuned-sampled.yaml",
                  {"simulation.substeps=10"})
    ->Unit(benchmark::kMillisecond);

// The Franka Panda (7 joints): panda-paper-tuned-mujoco.yaml (panda.urdf through MuJoCo's URDF
// importer) against panda-paper-tuned.yaml on our dynamics at the same 10 substeps.
BENCHMARK_CAPTURE(run, panda_mujoco_plant_10_substeps, "panda-paper-tuned-mujoco.yaml", {})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run, panda_armctl_plant_10_substeps, "panda-paper-tuned.yaml",
                  {"simulation.substeps=10"})
    ->Unit(benchmark::kMillisecond);

// Whole 20 s runs of the paper's scenarios: sampled at 1 kHz (target <= 10 ms) and continuous at
// rtol = 1e-8 with each solver (report).
#include <benchmark/benchmark.h>

#include "armctl/app/run.hpp"
#include "armctl/io/scenario.hpp"

using namespace armctl;

namespace {

void run(benchmark::State& state, const char* file, std::vector<std::string> sets) {
  const auto sc = io::load_scenario(std::string(ARMCTL_SOURCE_DIR) + "/scenarios/" + file, sets);
  long evals = 0;
  for (auto _ : state) {
    const auto r = app::run_scenario(sc);
    evals = r.stats.rhs_evals;
    benchmark::DoNotOptimize(r.metrics.joints.data());
  }
  state.counters["rhs_evals"] = static_cast<double>(evals);
}

}  // namespace

BENCHMARK_CAPTURE(run, paper_sampled_1kHz, "paper.yaml", {"simulation.mode=sampled"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run, zero_error_sampled_1kHz, "paper-zero-error.yaml",
                  {"simulation.mode=sampled"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run, paper_dopri5_rtol1e - 8, "paper.yaml", {})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run, zero_error_dopri5_rtol1e - 8, "paper-zero-error.yaml", {})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run, paper_cvode_rtol1e - 8, "paper.yaml", {"simulation.integrator=cvode_bdf"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run, zero_error_cvode_rtol1e - 8, "paper-zero-error.yaml",
                  {"simulation.integrator=cvode_bdf"})
    ->Unit(benchmark::kMillisecond);

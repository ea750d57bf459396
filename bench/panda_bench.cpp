// The 7-joint Franka Panda (models/panda.urdf, 43 base parameters) through the paper's controller
// and the sampled closed loop: one digital update() of bounded_adaptive_ofb (target <= 5 us), the
// 20 s run sampled at 1 kHz with the RK4 plant in-process (target <= 100 ms), and its parts (the
// simulation alone, writing log.csv or log.npy). The 2-link paper run is measured beside it as the in-run
// reference for ratios. Scenarios: bench/panda/*.yaml. Results: docs/performance.md.
#include <filesystem>

#include <benchmark/benchmark.h>

#include "armctl/app/run.hpp"
#include "armctl/io/files.hpp"
#include "armctl/io/log_csv.hpp"
#include "armctl/io/run_dir.hpp"
#include "armctl/io/scenario.hpp"
#include "armctl/simulation/simulator.hpp"

using namespace armctl;

namespace {

io::Scenario scenario(const std::string& rel) {
  return io::load_scenario(std::string(ARMCTL_SOURCE_DIR) + "/" + rel);
}

const char* const kOfb = "bench/panda/panda-ofb-sampled.yaml";
const char* const kPd = "bench/panda/panda-pd-gravity-sampled.yaml";

// One update at a time advancing like the 1 kHz loop (t by 1 ms, q near the trajectory); with
// `with_signals`, also the logged signals at the same instant (what the sampled loop does per row).
void UpdateLoop(benchmark::State& state, const char* file, bool with_signals) {
  const auto sc = scenario(file);
  const auto& c = *sc.controller;
  auto d = c.make_data();
  c.reset(0.0, sc.initial.q, d);
  Vec q = sc.initial.q;
  SignalVec sig;
  long k = 0;
  for (auto _ : state) {
    ++k;
    q(0) += 1e-7;
    const double t = static_cast<double>(k) * 1e-3;
    benchmark::DoNotOptimize(c.update(t, q, d).data());
    if (!with_signals) continue;
    c.signals(t, q, d.s, *d.model_data, sig);
    benchmark::DoNotOptimize(sig.data());
  }
}
void Update(benchmark::State& state, const char* file) { UpdateLoop(state, file, false); }
void UpdateAndSignals(benchmark::State& state, const char* file) { UpdateLoop(state, file, true); }

// The simulation alone (simulator::simulate: controller, RK4 plant, the in-memory log).
void Simulate(benchmark::State& state, const char* file) {
  const auto sc = scenario(file);
  for (auto _ : state) {
    const auto log = simulation::simulate(*sc.robot, *sc.controller, *sc.trajectory, sc.initial,
                                          sc.simulation, sc.sensor);
    benchmark::DoNotOptimize(log.rows());
  }
}

// The scenario's run, simulated once outside the timed loop (what the log benchmarks write).
simulation::Log simulated(const char* file) {
  const auto sc = scenario(file);
  return simulation::simulate(*sc.robot, *sc.controller, *sc.trajectory, sc.initial, sc.simulation,
                              sc.sensor);
}

// io::run_scenario: the simulation plus the metrics (what `armctl run` does before writing).
void RunScenario(benchmark::State& state, const char* file) {
  const auto sc = scenario(file);
  for (auto _ : state) {
    const auto r = app::run_scenario(sc);
    benchmark::DoNotOptimize(r.metrics.joints.data());
  }
}

// Writing the run's log.csv (to a temporary directory).
void WriteLogCsv(benchmark::State& state, const char* file) {
  const auto log = simulated(file);
  const auto dir = std::filesystem::temp_directory_path() / "armctl-panda-bench";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "log.csv").string();
  for (auto _ : state) io::write_log_csv(log, path);
  state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(path));
  std::filesystem::remove_all(dir);
}

// What `armctl run` spends on the log besides the simulation: the rows handed one by one to the
// streaming writer (as the simulator does), committed, and the manifest written with the hash the
// writer took on the way (before the log streamed, the manifest read the finished file back).
void StreamLogCsvAndManifest(benchmark::State& state, const char* file) {
  const auto log = simulated(file);
  const auto dir = std::filesystem::temp_directory_path() / "armctl-panda-bench-stream";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "log.csv").string();
  for (auto _ : state) {
    io::LogCsvWriter csv(path);
    csv.begin(log.layout(), log.rows());
    for (std::size_t r = 0; r < log.rows(); ++r) csv.row(log.row_data(r));
    csv.commit();
    io::write_manifest(dir.string(), {"log.csv"}, {csv.digest("log.csv")});
  }
  state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(path));
  std::filesystem::remove_all(dir);
}

// The same for log.npy (output.log_format: npy): the rows copied into the writer's buffer as raw
// float64, committed, log.columns.json and the manifest written.
void StreamLogNpyAndManifest(benchmark::State& state, const char* file) {
  const auto log = simulated(file);
  const auto dir = std::filesystem::temp_directory_path() / "armctl-panda-bench-npy";
  std::filesystem::create_directories(dir);
  for (auto _ : state) {
    io::RunLogFiles logs(dir.string(), io::LogFormat::npy);
    logs.begin(log.layout(), log.rows());
    for (std::size_t r = 0; r < log.rows(); ++r) logs.row(log.row_data(r));
    const auto digests = logs.commit();
    io::write_manifest(dir.string(), io::RunLogFiles::files(io::LogFormat::npy), digests);
  }
  state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(dir / "log.npy"));
  std::filesystem::remove_all(dir);
}

}  // namespace

BENCHMARK_CAPTURE(Update, panda_ofb, kOfb);
BENCHMARK_CAPTURE(Update, paper_two_link, "scenarios/paper.yaml");
BENCHMARK_CAPTURE(UpdateAndSignals, panda_ofb, kOfb);
BENCHMARK_CAPTURE(Simulate, panda_ofb_sampled_1kHz, kOfb)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Simulate, panda_pd_gravity_sampled_1kHz, kPd)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(RunScenario, panda_ofb_sampled_1kHz, kOfb)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(WriteLogCsv, panda_ofb, kOfb)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(WriteLogCsv, panda_pd_gravity, kPd)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(StreamLogCsvAndManifest, panda_ofb, kOfb)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(StreamLogNpyAndManifest, panda_ofb, kOfb)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(StreamLogCsvAndManifest, panda_pd_gravity, kPd)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(StreamLogNpyAndManifest, panda_pd_gravity, kPd)->Unit(benchmark::kMillisecond);

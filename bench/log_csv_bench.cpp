// Writing log.csv: the writer as it was when the speed goal "log.csv at least 3x faster" was set
// (a reference copy below), io::LogCsvWriter today, and the floors under any exact writer: the
// shortest digits alone (fmt's Dragonbox, no text), the text alone (no file, no hash). Two logs:
// the Panda's 20 001 x 100 and the paper's zero-error 2-link run sampled at 1 kHz, 20 001 x 22.
// Process CPU time and wall time. Results: docs/performance.md.
#include <charconv>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <unistd.h>

#include "armctl/io/log_csv.hpp"
#include "armctl/io/scenario.hpp"
#include "armctl/io/shortest_double.hpp"
#include "armctl/simulation/simulator.hpp"

using namespace armctl;

namespace {

const char* const kPanda = "bench/panda/panda-ofb-sampled.yaml";
const char* const kZeroError = "scenarios/paper-zero-error.yaml";

// The scenario's log, simulated once outside the timed loop (sampled at 1 kHz).
simulation::Log simulated(const char* file) {
  const auto sc =
      io::load_scenario(std::string(ARMCTL_SOURCE_DIR) + "/" + file, {"simulation.mode=sampled"});
  return simulation::simulate(*sc.robot, *sc.controller, *sc.trajectory, sc.initial, sc.simulation,
                              sc.sensor);
}

// Reference copy of the writer when the goal was set: the whole in-memory log, each row by
// std::to_chars into a row buffer, through std::ofstream into a temporary, renamed into place
// (no hash then: the run directory had no manifest).
void write_as_at_goal(const simulation::Log& log, const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path tmp = target.parent_path() /
                       (".tmp-" + std::to_string(::getpid()) + "-" + target.filename().string());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    const auto& cols = log.columns();
    for (std::size_t i = 0; i < cols.size(); ++i) out << (i ? "," : "") << cols[i];
    out << '\n';
    std::vector<char> buf(static_cast<std::size_t>(log.width()) * 32 + 1);
    for (std::size_t r = 0; r < log.rows(); ++r) {
      char* p = buf.data();
      for (int c = 0; c < log.width(); ++c) {
        if (c) *p++ = ',';
        p = std::to_chars(p, buf.data() + buf.size(), log.at(r, c)).ptr;
      }
      *p++ = '\n';
      out.write(buf.data(), p - buf.data());
    }
  }
  fs::rename(tmp, target);
}

// Today's writer: the rows handed one by one to io::LogCsvWriter (as the simulator does) and
// committed, its XXH64 for the manifest taken on the way.
void stream(const simulation::Log& log, const std::string& path) {
  io::LogCsvWriter csv(path);
  csv.begin(log.layout(), log.rows());
  for (std::size_t r = 0; r < log.rows(); ++r) csv.row(log.row_data(r));
  csv.commit();
  benchmark::DoNotOptimize(csv.digest("log.csv").xxh64);
}

// Times `write(log, path)` into a scratch directory.
template <class Write>
void Timed(benchmark::State& state, const char* file, Write write) {
  const auto log = simulated(file);
  const auto dir = std::filesystem::temp_directory_path() / "armctl-log-csv-bench";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "log.csv").string();
  for (auto _ : state) write(log, path);
  state.counters["numbers"] = static_cast<double>(log.rows()) * log.width();
  state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(path));
  std::filesystem::remove_all(dir);
}

void AsAtGoal(benchmark::State& state, const char* file) { Timed(state, file, write_as_at_goal); }
void Writer(benchmark::State& state, const char* file) { Timed(state, file, stream); }

// Floor 1, the digits: what every exact shortest writer must compute for each number, fmt's
// Dragonbox decimal significand and exponent (the writer's first step), with no text at all.
void ShortestDigitsOnly(benchmark::State& state, const char* file) {
  const auto log = simulated(file);
  const double* v = log.row_data(0);
  const std::size_t n = log.rows() * static_cast<std::size_t>(log.width());
  for (auto _ : state) {
    std::uint64_t sum = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double x = v[i] < 0 ? -v[i] : v[i];
      if (x == 0 || !(x < 1e308)) continue;  // the writer's own early cases
      const auto dec = fmt::detail::dragonbox::to_decimal(x);
      sum += dec.significand + static_cast<std::uint64_t>(dec.exponent);
    }
    benchmark::DoNotOptimize(sum);
  }
  state.counters["numbers"] = static_cast<double>(n);
}

// Floor 2, the text: the rows formatted as the writer formats them (io::write_shortest, commas,
// newlines) into one reused buffer, with no file and no hash.
void TextOnly(benchmark::State& state, const char* file) {
  const auto log = simulated(file);
  std::vector<char> buf(static_cast<std::size_t>(log.width()) * 32 + io::kShortestScratch);
  for (auto _ : state) {
    std::size_t bytes = 0;
    for (std::size_t r = 0; r < log.rows(); ++r) {
      const double* v = log.row_data(r);
      char* p = buf.data();
      for (int c = 0; c < log.width(); ++c) {
        if (c) *p++ = ',';
        p = io::write_shortest(p, v[c]);
      }
      *p++ = '\n';
      bytes += static_cast<std::size_t>(p - buf.data());
    }
    benchmark::DoNotOptimize(bytes);
    benchmark::ClobberMemory();
  }
}

}  // namespace

#define ARMCTL_LOG_BENCH(f, name, file) \
  BENCHMARK_CAPTURE(f, name, file)      \
      ->Unit(benchmark::kMillisecond)   \
      ->MeasureProcessCPUTime()         \
      ->UseRealTime()

ARMCTL_LOG_BENCH(AsAtGoal, panda, kPanda);
ARMCTL_LOG_BENCH(Writer, panda, kPanda);
ARMCTL_LOG_BENCH(TextOnly, panda, kPanda);
ARMCTL_LOG_BENCH(ShortestDigitsOnly, panda, kPanda);
ARMCTL_LOG_BENCH(AsAtGoal, zero_error, kZeroError);
ARMCTL_LOG_BENCH(Writer, zero_error, kZeroError);
ARMCTL_LOG_BENCH(TextOnly, zero_error, kZeroError);
ARMCTL_LOG_BENCH(ShortestDigitsOnly, zero_error, kZeroError);

// Trials per second of `armctl tune` on the paper's case (scenarios/paper-tune.yaml): one trial =
// build the scenario from YAML, simulate 20 s, score against the envelope. Designs: the printed
// gains (the search's baseline, saturated and chaotic from q(0) = (-90, 30) deg) and the committed
// tuned design (scenarios/paper-tuned.yaml), in continuous (dopri5) and sampled (1 kHz ZOH) mode.
// Search: 32 trials of the real search (global + local stages) on 1 and 2 threads.
// Journal: the same trials with each one's line of the trials journal built and appended
// (BM_TrialJournaled), and that line alone (BM_JournalAppend).
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <benchmark/benchmark.h>

#include "armctl/io/scenario.hpp"
#include "armctl/tuning/evaluate.hpp"
#include "armctl/tuning/journal.hpp"
#include "armctl/tuning/spec.hpp"

using namespace armctl;

namespace {

const std::string kTune = std::string(ARMCTL_SOURCE_DIR) + "/scenarios/paper-tune.yaml";
const std::string kTuned = std::string(ARMCTL_SOURCE_DIR) + "/scenarios/paper-tuned.yaml";

// The tuning problem, with the controller section of paper-tuned.yaml when `tuned`.
io::Scenario problem(bool sampled, bool tuned) {
  std::vector<std::string> set;
  if (sampled) set.push_back("simulation.mode=sampled");
  if (tuned) {
    const YAML::Node t = YAML::LoadFile(kTuned)["controller"];
    for (const char* k : {"Kp", "Kv", "A", "B", "Gamma"}) {
      std::string v;
      for (const auto& x : t[k]) v += (v.empty() ? "" : ",") + x.Scalar();
      set.push_back(std::string("controller.") + k + "=[" + v + "]");
    }
    set.push_back("controller.sigma=" + t["sigma"].Scalar());
    set.push_back("controller.xi=" + t["xi"].Scalar());
  }
  return io::load_scenario(kTune, set);
}

void BM_Trial(benchmark::State& state) {
  const bool sampled = state.range(0), tuned = state.range(1);
  const io::Scenario sc = problem(sampled, tuned);
  const tuning::TuningSpec spec = tuning::read_tuning_spec(sc);
  const tuning::Evaluator ev(sc, spec);
  const tuning::Design d = tuning::design_at(spec, tuning::baseline_point(spec));
  for (auto _ : state) {
    auto r = ev.evaluate(d);
    benchmark::DoNotOptimize(r.worst.f);
  }
  state.counters["trials_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(std::string(sampled ? "sampled" : "continuous") + (tuned ? "/tuned" : "/printed"));
}
BENCHMARK(BM_Trial)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond)->UseRealTime();

// A journal in the temporary directory, removed when done.
struct ScratchJournal {
  std::string path = (std::filesystem::temp_directory_path() /
                      ("armctl-bench-journal-" + std::to_string(::getpid()) + ".jsonl"))
                         .string();
  tuning::JournalWriter writer;
  ScratchJournal(const io::Scenario& sc, const tuning::TuningSpec& spec)
      : writer(path, tuning::journal_header(sc, spec, tuning::journal_key(sc, spec))) {}
  ~ScratchJournal() { std::filesystem::remove(path); }
};

// What tune's callback does per trial besides the trial: its line, built and written.
void journal_trial(ScratchJournal& j, const tuning::TuningSpec& spec, const std::vector<double>& u,
                   const tuning::TrialResult& r, long id) {
  tuning::Trial t;
  t.id = id;
  t.u = u;
  t.f = r.worst.f;
  t.stage = "global";
  io::Json params = io::Json::object();
  for (const auto& [name, v] : tuning::design_at(spec, u).values) params[name] = v;
  j.writer.append(tuning::journal_line(t, params, r, 1.0));
}

void BM_TrialJournaled(benchmark::State& state) {
  const bool sampled = state.range(0), tuned = state.range(1);
  const io::Scenario sc = problem(sampled, tuned);
  const tuning::TuningSpec spec = tuning::read_tuning_spec(sc);
  const tuning::Evaluator ev(sc, spec);
  const std::vector<double> u = tuning::baseline_point(spec);
  const tuning::Design d = tuning::design_at(spec, u);
  ScratchJournal j(sc, spec);
  long id = 0;
  for (auto _ : state) {
    auto r = ev.evaluate(d);
    journal_trial(j, spec, u, r, id++);
    benchmark::DoNotOptimize(r.worst.f);
  }
  if (!j.writer.error().empty()) state.SkipWithError(j.writer.error().c_str());
  state.SetLabel(std::string(sampled ? "sampled" : "continuous") + (tuned ? "/tuned" : "/printed"));
}
BENCHMARK(BM_TrialJournaled)
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_JournalAppend(benchmark::State& state) {
  const io::Scenario sc = problem(false, false);
  const tuning::TuningSpec spec = tuning::read_tuning_spec(sc);
  const std::vector<double> u = tuning::baseline_point(spec);
  const tuning::TrialResult r = tuning::Evaluator(sc, spec).evaluate(tuning::design_at(spec, u));
  ScratchJournal j(sc, spec);
  long id = 0;
  for (auto _ : state) journal_trial(j, spec, u, r, id++);
  if (!j.writer.error().empty()) state.SkipWithError(j.writer.error().c_str());
}
BENCHMARK(BM_JournalAppend)->Unit(benchmark::kMicrosecond)->UseRealTime();

void BM_Search(benchmark::State& state) {
  const bool sampled = state.range(0);
  const int threads = static_cast<int>(state.range(1));
  const io::Scenario sc = problem(sampled, false);
  tuning::TuningSpec spec = tuning::read_tuning_spec(sc);
  const tuning::Evaluator ev(sc, spec);
  tuning::OptimizerOptions o = spec.optimizer;
  o.max_evals = 32;
  o.threads = threads;
  long trials = 0;
  for (auto _ : state) {
    const auto r = tuning::minimise(
        spec.dim, tuning::baseline_point(spec),
        [&](const std::vector<double>& u, long) {
          return ev.evaluate(tuning::design_at(spec, u)).worst.f;
        },
        o);
    trials += static_cast<long>(r.trials.size());
  }
  state.counters["trials_per_s"] =
      benchmark::Counter(static_cast<double>(trials), benchmark::Counter::kIsRate);
  state.SetLabel(std::string(sampled ? "sampled" : "continuous") + "/" + std::to_string(threads) +
                 " threads");
}
BENCHMARK(BM_Search)
    ->ArgsProduct({{0, 1}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace

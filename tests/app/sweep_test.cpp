// armctl sweep: expansion (seeds, grids, Latin hypercube), sharding, MPI, resume, bad specs.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "armctl/app/sweep.hpp"
#include "armctl/app/sweep_spec.hpp"
#include "armctl/error.hpp"
#include "scenario_fixture.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using armctl::test::run_armctl;
using armctl::test::slurp;

namespace {

// A Monte Carlo over plant masses, inertia and the initial state of the tuned paper design, short
// runs (2 s, claim window from 1 s) so the suite stays fast.
std::string mc_spec(const fs::path& dir, long samples, const std::string& extra = "") {
  fs::create_directories(dir);
  const fs::path p = dir / "spec.yaml";
  std::ofstream(p) << "name: test-mc\nscenario: "
                   << armctl::fixture::scenario_path("paper-tuned.yaml")
                   << "\nmethod: monte_carlo\nsamples: " << samples << "\nseed: 7\n"
                   << "set: [simulation.duration=2, simulation.settle_after=1]\n"
                   << "parameters:\n"
                   << "  robot.m[1]: {distribution: uniform, low: 0.8, high: 1.2, relative: true}\n"
                   << "  robot.I: {distribution: normal, mean: 1, std: 0.1, low: 0.8, high: 1.2, "
                      "relative: true}\n"
                   << "  initial.q_deg[1]: {distribution: uniform, low: 20, high: 40}\n"
                   << extra;
  return p.string();
}

std::vector<std::string> lines(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

long count_results(const fs::path& dir) {
  long n = 0;
  if (!fs::exists(dir / "results")) return 0;
  for (const auto& e : fs::directory_iterator(dir / "results"))
    if (e.path().extension() == ".json" && e.path().filename().string()[0] != '.') ++n;
  return n;
}

// The unsharded reference: one plan of `samples` tasks run by one process, merged.
struct Reference {
  fs::path root, dir;
  std::string csv;
};
const Reference& reference() {
  static const Reference r = [] {
    Reference ref;
    ref.root = armctl::test::scratch_dir("sweep-ref");
    ref.dir = ref.root / "sweep";
    const auto spec = mc_spec(ref.root, 6);
    EXPECT_EQ(run_armctl("sweep plan " + spec + " --out " + ref.dir.string()).code, 0);
    const auto run = run_armctl("sweep run " + ref.dir.string() + " --threads 1 --quiet");
    EXPECT_EQ(run.code, 0) << run.output;
    EXPECT_EQ(run_armctl("sweep merge " + ref.dir.string()).code, 0);
    ref.csv = slurp(ref.dir / "results.csv");
    return ref;
  }();
  return r;
}

}  // namespace

// Bug caught: a task seed drawn from a stream shared by all tasks (task i's values would change
// when the sample count does), or an expansion that is not reproducible.
TEST(SweepPlan, TaskValuesDependOnlyOnSeedAndIndex) {
  const auto root = armctl::test::scratch_dir("sweep-seeds");
  const auto small =
      armctl::app::expand_sweep(armctl::app::read_sweep_spec(mc_spec(root / "a", 4)));
  const auto large =
      armctl::app::expand_sweep(armctl::app::read_sweep_spec(mc_spec(root / "b", 9)));
  ASSERT_EQ(small.size(), 4u);
  ASSERT_EQ(large.size(), 9u);
  for (std::size_t i = 0; i < small.size(); ++i) {
    EXPECT_EQ(small[i].seed, large[i].seed);
    EXPECT_EQ(small[i].values, large[i].values);
    EXPECT_EQ(small[i].overrides, large[i].overrides);
  }
  std::set<std::uint64_t> seeds;
  for (const auto& t : large) seeds.insert(t.seed);
  EXPECT_EQ(seeds.size(), large.size());  // distinct tasks get distinct seeds
  // The relative mass stays inside +-20 % of the scenario's 5 kg; the truncated normal inside its bounds.
  for (const auto& t : large) {
    EXPECT_GE(t.values[0], 4.0);
    EXPECT_LE(t.values[0], 6.0);
    EXPECT_GE(t.values[1], 0.8);
    EXPECT_LE(t.values[1], 1.2);
  }
}

// Bug caught: a Latin hypercube that is just Monte Carlo (strata hit twice or missed).
TEST(SweepPlan, LatinHypercubeHitsEveryStratumOnce) {
  const auto root = armctl::test::scratch_dir("sweep-lhs");
  fs::create_directories(root);
  std::ofstream(root / "spec.yaml")
      << "scenario: " << armctl::fixture::scenario_path("paper-tuned.yaml")
      << "\nmethod: latin_hypercube\nsamples: 10\n"
      << "parameters:\n  controller.sigma: {distribution: uniform, low: 1000, high: 2000}\n"
      << "  controller.xi: {distribution: uniform, low: 0.001, high: 0.002}\n";
  const auto tasks =
      armctl::app::expand_sweep(armctl::app::read_sweep_spec((root / "spec.yaml").string()));
  ASSERT_EQ(tasks.size(), 10u);
  for (int j = 0; j < 2; ++j) {
    const double lo = j == 0 ? 1000 : 0.001, width = j == 0 ? 1000 : 0.001;
    std::set<int> strata;
    for (const auto& t : tasks) strata.insert(static_cast<int>((t.values[j] - lo) / width * 10));
    EXPECT_EQ(strata.size(), 10u) << "parameter " << j;
  }
}

// Bug caught: a grid in the wrong order or with the wrong points; integer rounding not applied.
TEST(SweepPlan, GridIsRowMajorWithExactPoints) {
  const auto root = armctl::test::scratch_dir("sweep-grid");
  fs::create_directories(root);
  std::ofstream(root / "spec.yaml")
      << "scenario: " << armctl::fixture::scenario_path("paper-tuned-sampled.yaml")
      << "\nmethod: grid\nseed_sensor: false\nparameters:\n"
      << "  simulation.rate_hz: {values: [1000, 2000]}\n"
      << "  sensor.counts_per_rev: {low: 4096, high: 65536, count: 3, scale: log, integer: true}\n";
  const auto tasks =
      armctl::app::expand_sweep(armctl::app::read_sweep_spec((root / "spec.yaml").string()));
  ASSERT_EQ(tasks.size(), 6u);
  const std::vector<std::vector<double>> expect = {{1000, 4096}, {1000, 16384}, {1000, 65536},
                                                   {2000, 4096}, {2000, 16384}, {2000, 65536}};
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(tasks[i].values, expect[i]) << i;
  EXPECT_EQ(tasks[4].overrides,
            (std::vector<std::string>{"simulation.rate_hz=2000", "sensor.counts_per_rev=16384"}));
}

// Hyndman-Fan type 7 by hand: h = p (n - 1). Bug caught: an off-by-one order statistic.
TEST(SweepMerge, QuantilesInterpolateOrderStatistics) {
  const std::vector<double> v = {1, 2, 4, 8};
  EXPECT_DOUBLE_EQ(armctl::app::quantile_sorted(v, 0.0), 1);
  EXPECT_DOUBLE_EQ(armctl::app::quantile_sorted(v, 0.5), 3);     // h = 1.5
  EXPECT_DOUBLE_EQ(armctl::app::quantile_sorted(v, 0.95), 7.4);  // h = 2.85: 4 + 0.85 * 4
  EXPECT_DOUBLE_EQ(armctl::app::quantile_sorted(v, 1.0), 8);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(armctl::app::quantile_sorted({1, inf}, 0.75), inf);  // "never settled" stays never
}

// Bug caught: results that depend on how tasks are split or ordered (shared state between tasks,
// a seed taken from the position in a shard), or a merge that loses or duplicates a shard's rows.
TEST(SweepRun, ShardsInAnyOrderMergeToTheUnshardedTable) {
  const Reference& ref = reference();
  const auto root = armctl::test::scratch_dir("sweep-shards");
  const fs::path dir = root / "sweep";
  ASSERT_EQ(run_armctl("sweep plan " + mc_spec(root, 6) + " --out " + dir.string()).code, 0);
  EXPECT_EQ(slurp(dir / "tasks.jsonl"), slurp(ref.dir / "tasks.jsonl"));
  for (const char* s : {"2/3", "0/3", "1/3"}) {
    const auto r = run_armctl("sweep run " + dir.string() + " --shard " + s + " --threads 2");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("ran 2 tasks"), std::string::npos) << r.output;
  }
  ASSERT_EQ(run_armctl("sweep merge " + dir.string()).code, 0);
  EXPECT_EQ(slurp(dir / "results.csv"), ref.csv);
  EXPECT_EQ(lines(dir / "results.csv").size(), 7u);
}

// Bug caught: a sweep task keeping its run's rows in memory (then bounded by max_log_rows) although
// it reports metrics only; the metrics it reports must not change for it.
TEST(SweepRun, TasksKeepNoRowsAndMergeToTheSameTable) {
  const Reference& ref = reference();
  const auto root = armctl::test::scratch_dir("sweep-no-rows");
  const fs::path dir = root / "sweep";
  ASSERT_EQ(run_armctl("sweep plan " + mc_spec(root, 6) + " --out " + dir.string()).code, 0);
  ::setenv("ARMCTL_LIMIT_MAX_LOG_ROWS", "100", 1);  // each task's 2 s run logs 2001 rows
  const auto r = run_armctl("sweep run " + dir.string() + " --threads 2 --quiet");
  ::unsetenv("ARMCTL_LIMIT_MAX_LOG_ROWS");
  ASSERT_EQ(r.code, 0) << r.output;
  ASSERT_EQ(run_armctl("sweep merge " + dir.string()).code, 0);
  EXPECT_EQ(slurp(dir / "results.csv"), ref.csv);
}

// Bug caught: --mpi not splitting by rank (every rank running every task, or none).
TEST(SweepRun, MpiRanksMergeToTheUnshardedTable) {
#ifndef ARMCTL_MPIEXEC
  GTEST_SKIP() << "built without MPI";
#else
  const Reference& ref = reference();
  const auto root = armctl::test::scratch_dir("sweep-mpi");
  const fs::path dir = root / "sweep";
  ASSERT_EQ(run_armctl("sweep plan " + mc_spec(root, 6) + " --out " + dir.string()).code, 0);
  const std::string as_root = ::geteuid() == 0 ? " --allow-run-as-root" : "";
  const std::string cmd = std::string(ARMCTL_MPIEXEC) + as_root + " --oversubscribe -n 2 " +
                          ARMCTL_BINARY + " sweep run " + dir.string() + " --mpi 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (p && std::fgets(buf, sizeof buf, p)) out += buf;
  ASSERT_EQ(p ? pclose(p) : -1, 0) << out;
  EXPECT_NE(out.find("2 MPI ranks: ran 6 tasks"), std::string::npos) << out;
  ASSERT_EQ(run_armctl("sweep merge " + dir.string()).code, 0);
  EXPECT_EQ(slurp(dir / "results.csv"), ref.csv);
#endif
}

// Bug caught: a resumed run that reruns finished tasks, trusts a half-written result, or skips one.
TEST(SweepRun, ResumeAfterKillCompletesEveryTaskOnce) {
  const auto root = armctl::test::scratch_dir("sweep-resume");
  const fs::path dir = root / "sweep";
  ASSERT_EQ(run_armctl("sweep plan " + mc_spec(root, 12) + " --out " + dir.string()).code, 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl(ARMCTL_BINARY, ARMCTL_BINARY, "sweep", "run", dir.c_str(), "--threads", "1", "--quiet",
          nullptr);
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (count_results(dir) < 3 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const long before = count_results(dir);
  ASSERT_GE(before, 3);
  ASSERT_LT(before, 12) << "the run finished before it could be killed; the test proves nothing";
  const auto r = run_armctl("sweep run " + dir.string() + " --threads 2");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("ran " + std::to_string(12 - before) + " tasks"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(std::to_string(before) + " already done"), std::string::npos) << r.output;
  EXPECT_EQ(count_results(dir), 12);
  const auto again = run_armctl("sweep run " + dir.string());
  EXPECT_NE(again.output.find("ran 0 tasks"), std::string::npos) << again.output;
  const auto m = run_armctl("sweep merge " + dir.string());
  EXPECT_EQ(m.code, 0) << m.output;
  EXPECT_NE(m.output.find("12 tasks, 12 ok"), std::string::npos) << m.output;
  // The first 6 tasks are the reference's 6 (same seed): the resumed results equal them.
  const auto ref = lines(reference().dir / "results.csv"), got = lines(dir / "results.csv");
  ASSERT_EQ(got.size(), 13u);
  for (std::size_t i = 0; i < ref.size(); ++i) EXPECT_EQ(got[i], ref[i]) << i;
}

// Bug caught: a divergence dropped as a gap (or aborting the run) instead of recorded as a result;
// a rerun command that does not reproduce the task.
TEST(SweepRun, DivergenceIsAResultAndTheRerunCommandReproducesATask) {
  const auto root = armctl::test::scratch_dir("sweep-diverge");
  const fs::path dir = root / "sweep";
  fs::create_directories(root);
  std::ofstream(root / "spec.yaml")
      << "scenario: " << armctl::fixture::scenario_path("paper-tuned.yaml")
      << "\nmethod: grid\nset: [simulation.duration=1, simulation.settle_after=0.5]\n"
      << "parameters:\n  simulation.max_qdot: {values: [0.5, 100]}\n";
  ASSERT_EQ(
      run_armctl("sweep plan " + (root / "spec.yaml").string() + " --out " + dir.string()).code, 0);
  const auto r = run_armctl("sweep run " + dir.string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("ran 2 tasks (1 failed)"), std::string::npos) << r.output;
  const auto m = run_armctl("sweep merge " + dir.string());
  EXPECT_NE(m.output.find("1 diverged, 1 ok"), std::string::npos) << m.output;
  const auto summary = nlohmann::json::parse(slurp(dir / "summary.json"));
  EXPECT_EQ(summary["all"]["worst"][0]["index"], 0);
  EXPECT_EQ(summary["all"]["worst"][0]["status"], "diverged");
  // Rerun task 1 alone with the command merge printed: same metrics as in its result.
  std::string cmd = summary["all"]["worst"][1]["command"];
  ASSERT_EQ(cmd.rfind("armctl ", 0), 0u);
  ASSERT_EQ(armctl::test::shell(std::string(ARMCTL_BINARY) + cmd.substr(6) + " --quiet"), 0) << cmd;
  const auto rerun = nlohmann::json::parse(slurp(dir / "rerun/000001/summary.json"));
  const auto result = nlohmann::json::parse(slurp(dir / "results/000001.json"));
  EXPECT_EQ(rerun["metrics"]["joints"], result["metrics"]["joints"]);
}

// Bug caught: scenarios compared on different draws (the pairing of common random numbers lost),
// or a task run on the wrong scenario copy.
TEST(SweepRun, SeveralScenariosShareEachSample) {
  const auto root = armctl::test::scratch_dir("sweep-multi");
  const fs::path dir = root / "sweep";
  fs::create_directories(root);
  std::ofstream(root / "spec.yaml")
      << "scenarios: [" << armctl::fixture::scenario_path("paper-tuned.yaml") << ", "
      << armctl::fixture::scenario_path("compare-dcal.yaml") << "]\nsamples: 2\n"
      << "set: [simulation.duration=1, simulation.settle_after=0.5]\n"
      << "parameters:\n  robot.m[1]: {distribution: uniform, low: 4, high: 6}\n";
  const auto tasks =
      armctl::app::expand_sweep(armctl::app::read_sweep_spec((root / "spec.yaml").string()));
  ASSERT_EQ(tasks.size(), 4u);
  for (long i = 0; i < 2; ++i) {
    EXPECT_EQ(tasks[i].scenario, 0);
    EXPECT_EQ(tasks[i + 2].scenario, 1);
    EXPECT_EQ(tasks[i].values, tasks[i + 2].values);
    EXPECT_EQ(tasks[i].seed, tasks[i + 2].seed);
  }
  ASSERT_EQ(
      run_armctl("sweep plan " + (root / "spec.yaml").string() + " --out " + dir.string()).code, 0);
  ASSERT_EQ(run_armctl("sweep run " + dir.string() + " --quiet").code, 0);
  ASSERT_EQ(run_armctl("sweep merge " + dir.string()).code, 0);
  const auto r3 = nlohmann::json::parse(slurp(dir / "results/000003.json"));
  const auto r1 = nlohmann::json::parse(slurp(dir / "results/000001.json"));
  EXPECT_EQ(r1["scenario"], "paper-tuned");
  EXPECT_EQ(r3["scenario"], "compare-dcal");
  EXPECT_NE(r1["metrics"]["joints"], r3["metrics"]["joints"]);  // different controllers, same draw
  const auto summary = nlohmann::json::parse(slurp(dir / "summary.json"));
  EXPECT_EQ(summary["scenarios"]["compare-dcal"]["tasks"], 2);
  EXPECT_EQ(summary["all"]["tasks"], 4);
}

namespace {
struct BadSpec {
  std::string name, parameters, header, expect;
};
}  // namespace

// Bug caught: a bad spec accepted (or rejected with a message that does not name the key), or a
// plan half-written before the error.
TEST(SweepPlan, BadSpecsExitTwoNamingTheKeyAndWriteNothing) {
  const std::vector<BadSpec> cases = {
      {"unknown-key", "  controller.Kpp: {distribution: uniform, low: 1, high: 2}\n",
       "samples: 3\n", "controller.Kpp: unknown key (did you mean 'Kp'?)"},
      {"bad-bounds", "  robot.m[1]: {distribution: uniform, low: 6, high: 4}\n", "samples: 3\n",
       "parameters.robot.m[1].high: must exceed low = 6"},
      {"loguniform-zero", "  controller.sigma: {distribution: loguniform, low: 0, high: 4}\n",
       "samples: 3\n", "parameters.controller.sigma.low: must be positive"},
      {"no-distribution", "  controller.sigma: {low: 1, high: 4}\n", "samples: 3\n",
       "parameters.controller.sigma.distribution: missing"},
      {"zero-samples", "  controller.sigma: {distribution: uniform, low: 1, high: 4}\n",
       "samples: 0\n", "samples: expected an integer >= 1"},
      {"breaks-scenario", "  robot.m[1]: {distribution: uniform, low: -2, high: -1}\n",
       "samples: 3\n", "paper-tuned.yaml: robot.m[1]: expected a positive number"},
      {"index-out-of-range", "  robot.m[2]: {distribution: uniform, low: 1, high: 2}\n",
       "samples: 3\n", "parameters.robot.m[2]: index 2 is out of range"},
      {"unknown-field", "  controller.sigma: {distribution: uniform, low: 1, high: 4, hihg: 3}\n",
       "samples: 3\n", "parameters.controller.sigma.hihg: unknown key"},
  };
  const auto root = armctl::test::scratch_dir("sweep-bad");
  fs::create_directories(root);
  for (const auto& c : cases) {
    const fs::path spec = root / (c.name + ".yaml"), out = root / (c.name + "-out");
    std::ofstream(spec) << "scenario: " << armctl::fixture::scenario_path("paper-tuned.yaml")
                        << "\n"
                        << c.header << "parameters:\n"
                        << c.parameters;
    const auto r = run_armctl("sweep plan " + spec.string() + " --out " + out.string());
    EXPECT_EQ(r.code, 2) << c.name << ": " << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.name << ": " << r.output;
    EXPECT_FALSE(fs::exists(out)) << c.name;
  }
  // Planning twice into one directory is refused and leaves the first plan alone.
  const fs::path dir = root / "twice";
  ASSERT_EQ(run_armctl("sweep plan " + mc_spec(root / "ok", 2) + " --out " + dir.string()).code, 0);
  const std::string tasks = slurp(dir / "tasks.jsonl");
  EXPECT_EQ(run_armctl("sweep plan " + mc_spec(root / "ok", 2) + " --out " + dir.string()).code, 2);
  EXPECT_EQ(slurp(dir / "tasks.jsonl"), tasks);
  EXPECT_EQ(run_armctl("sweep run " + dir.string() + " --shard 3/3").code, 2);
  EXPECT_EQ(run_armctl("sweep run " + (root / "nothing").string()).code, 2);
}

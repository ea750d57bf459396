// `armctl run`'s streamed path (app::run_scenario_streamed, run_file): the log.csv it streams and
// the metrics it accumulates are those of the in-memory run, and a run that stops leaves no
// half-written run directory under its final name.
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "armctl/app/compare.hpp"
#include "armctl/app/run.hpp"
#include "armctl/error.hpp"
#include "armctl/io/log_csv.hpp"
#include "armctl/io/run_dir.hpp"
#include "scenario_fixture.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using armctl::app::run_scenario;
using armctl::app::run_scenario_streamed;
using armctl::fixture::build_with;
using armctl::fixture::paper_doc;

namespace {

struct Case {
  const char* file;
  std::vector<std::string> sets;
};

// Continuous (dopri5 and CVODE), sampled, a plant with tau_ext columns, and a diverged run.
const std::vector<Case> kCases = {
    {"paper-zero-error.yaml", {"simulation.duration=2"}},
    {"paper-zero-error.yaml", {"simulation.duration=2", "simulation.mode=sampled"}},
    {"paper.yaml", {"simulation.duration=0.5", "simulation.integrator=cvode_bdf"}},
    {"mismatch-payload.yaml", {"simulation.duration=3", "plant.payload.t_attach=1"}},
    {"paper.yaml", {"simulation.max_qdot=0.5"}},  // diverges
};

int files_in(const fs::path& dir) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

}  // namespace

// Bug caught: a row lost or repeated on the way to the streamed file, a buffer not flushed at the
// end (a diverged run's last rows), the accumulator fed other rows than the log (or not told the
// loop's torque figures at the end), or the status/message/rows of a streamed run differing.
TEST(RunStreamed, SameLogAndMetricsAsTheInMemoryRun) {
  const auto dir = armctl::test::scratch_dir("run-streamed");
  fs::create_directories(dir);
  bool saw_diverged = false;
  for (const auto& c : kCases) {
    SCOPED_TRACE(c.file);
    const auto sc = build_with(paper_doc(c.file), c.sets);
    const auto memory = run_scenario(sc);
    const std::string a = (dir / "memory.csv").string(), b = (dir / "streamed.csv").string();
    armctl::io::write_log_csv(memory.log, a);
    armctl::io::LogCsvWriter csv(b, 4096);  // small: many flushes
    const auto streamed = run_scenario_streamed(sc, csv);
    csv.commit();
    ASSERT_GT(memory.log.rows(), 10u);
    EXPECT_EQ(streamed.log.rows(), 0u);  // nothing kept
    EXPECT_EQ(streamed.stats.rows, memory.log.rows());
    EXPECT_EQ(armctl::test::slurp(b), armctl::test::slurp(a));
    EXPECT_EQ(streamed.log.status, memory.log.status);
    EXPECT_EQ(streamed.log.message, memory.log.message);
    EXPECT_EQ(streamed.log.t_failure, memory.log.t_failure);
    EXPECT_EQ(armctl::analysis::to_json(streamed.metrics).dump(),
              armctl::analysis::to_json(memory.metrics).dump());
    saw_diverged |= memory.log.status == armctl::simulation::Status::diverged;
  }
  EXPECT_TRUE(saw_diverged);
}

// Bug caught: a run stopped by an error part-way (here the log's size limit) leaving a log.csv,
// summary.json or temporary file under the run directory, or spoiling the complete run already
// there (its manifest must still verify and its log.csv be unchanged).
TEST(RunStreamed, StoppedRunLeavesNoHalfWrittenDirectory) {
  const auto dir = armctl::test::scratch_dir("run-stopped");
  const std::string scenario = armctl::fixture::scenario_path("paper-zero-error.yaml");
  auto run = [&](const std::string& duration) {
    return armctl::app::run_file({scenario, {"simulation.duration=" + duration}, dir.string()});
  };
  ::setenv("ARMCTL_LIMIT_MAX_LOG_BYTES", "200000", 1);  // ~700 rows of the paper's log
  EXPECT_THROW(run("5"), armctl::InputError);
  // Only the lock remains (created before the run).
  EXPECT_FALSE(fs::exists(dir / "log.csv"));
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  EXPECT_FALSE(fs::exists(dir / "manifest.json"));
  EXPECT_EQ(files_in(dir), 1);

  run("0.2");  // fits
  const std::string kept = armctl::test::slurp(dir / "log.csv");
  EXPECT_THROW(run("5"), armctl::InputError);
  ::unsetenv("ARMCTL_LIMIT_MAX_LOG_BYTES");
  EXPECT_EQ(armctl::test::slurp(dir / "log.csv"), kept);
  EXPECT_NO_THROW(armctl::io::load_run_dir(dir.string()));  // manifest verifies
  EXPECT_EQ(files_in(dir), 4);                              // lock, manifest, log, summary
}

// Bug caught: an interrupted `armctl run` (Ctrl-C: RunRequest::interrupt) leaving a log.csv,
// summary.json, manifest or temporary file of its own, or spoiling the complete run already in
// the directory. The admissibility part is cached first, so the stop reaches the simulator.
TEST(RunStreamed, InterruptedRunWritesNothing) {
  const auto dir = armctl::test::scratch_dir("run-interrupted");
  const auto cache = armctl::test::scratch_dir("run-interrupted-cache");
  ::setenv("ARMCTL_CACHE_DIR", cache.string().c_str(), 1);
  const std::string scenario = armctl::fixture::scenario_path("paper-zero-error.yaml");
  armctl::app::run_file({scenario, {"simulation.duration=0.2"}, dir.string()});
  const std::string kept = armctl::test::slurp(dir / "log.csv");
  std::atomic<bool> stop{true};
  EXPECT_THROW(armctl::app::run_file({scenario, {"simulation.duration=0.2"}, dir.string(), &stop}),
               armctl::Interrupted);
  ::unsetenv("ARMCTL_CACHE_DIR");
  EXPECT_EQ(armctl::test::slurp(dir / "log.csv"), kept);
  EXPECT_NO_THROW(armctl::io::load_run_dir(dir.string()));  // manifest verifies
  EXPECT_EQ(files_in(dir), 4);                              // lock, manifest, log, summary
}

// Bug caught: a diverged streamed run whose directory is not complete (manifest not matching the
// streamed file, or the summary missing its status).
TEST(RunStreamed, DivergedRunDirectoryIsComplete) {
  const auto dir = armctl::test::scratch_dir("run-diverged");
  const auto o = armctl::app::run_file(
      {armctl::fixture::scenario_path("paper.yaml"), {"simulation.max_qdot=0.5"}, dir.string()});
  ASSERT_TRUE(o.diverged());
  const auto data = armctl::io::load_run_dir(dir.string());  // verifies the manifest
  EXPECT_EQ(data.log.rows(), o.result.stats.rows);
  EXPECT_NE(armctl::test::slurp(dir / "summary.json").find("\"diverged\""), std::string::npos);
}

// Bug caught: lifting the in-memory row limit for every run (compare, sweep, tune, Python keep
// their rows) instead of only for the streamed one.
TEST(RunStreamed, OnlyRunsKeptInMemoryAreBoundedByRows) {
  const auto dir = armctl::test::scratch_dir("run-rows");
  fs::create_directories(dir);
  const auto sc = build_with(paper_doc("paper-zero-error.yaml"), {"simulation.duration=1"});
  ::setenv("ARMCTL_LIMIT_MAX_LOG_ROWS", "500", 1);  // the run logs 1001 rows
  std::string message;
  try {
    (void)run_scenario(sc);
  } catch (const armctl::InputError& e) {
    message = e.what();
  }
  armctl::io::LogCsvWriter csv((dir / "log.csv").string());
  const auto streamed = run_scenario_streamed(sc, csv);
  ::unsetenv("ARMCTL_LIMIT_MAX_LOG_ROWS");
  EXPECT_NE(message.find("max_log_rows"), std::string::npos) << message;
  EXPECT_EQ(streamed.stats.rows, 1001u);
}

// Bug caught: `armctl compare` keeping every run's rows in memory again (its runs would be bounded
// by max_log_rows), or a compared run's directory differing from what `armctl run` writes for the
// same scenario (log bytes, metrics, an unverifiable manifest).
TEST(RunStreamed, CompareStreamsEachRunLikeRun) {
  const auto dir = armctl::test::scratch_dir("compare-streamed");
  std::vector<armctl::io::Scenario> scs;
  scs.push_back(build_with(paper_doc("paper-zero-error.yaml"), {"simulation.duration=1"}));
  scs.push_back(build_with(paper_doc("paper-zero-error.yaml"),
                           {"simulation.duration=1", "name=softer", "controller.Kp=[40,10]"}));
  const auto memory = run_scenario(scs[1]);
  ::setenv("ARMCTL_LIMIT_MAX_LOG_ROWS", "500", 1);  // each run logs 1001 rows
  armctl::app::CompareOutcome out;
  EXPECT_NO_THROW(out = armctl::app::compare_scenarios(scs, {{}, {}, (dir / "cmp").string()}));
  ::unsetenv("ARMCTL_LIMIT_MAX_LOG_ROWS");
  ASSERT_EQ(out.entries.size(), 2u);
  const auto softer = armctl::io::load_run_dir((dir / "cmp" / "softer").string());  // verifies
  EXPECT_EQ(softer.log.rows(), memory.log.rows());
  const std::string in_memory = (dir / "memory.csv").string();
  armctl::io::write_log_csv(memory.log, in_memory);
  EXPECT_EQ(armctl::test::slurp(dir / "cmp" / "softer" / "log.csv"),
            armctl::test::slurp(in_memory));
  EXPECT_EQ(armctl::analysis::to_json(out.runs[1].metrics).dump(),
            armctl::analysis::to_json(memory.metrics).dump());
  EXPECT_TRUE(out.entries[1].metrics.has_value());
}

// Bug caught: the metrics-only path (sweep tasks) keeping rows, being bounded by max_log_rows, or
// accumulating other metrics than the in-memory run.
TEST(RunStreamed, MetricsOnlyRunKeepsNoRows) {
  const auto sc = build_with(paper_doc("paper-zero-error.yaml"),
                             {"simulation.duration=1", "simulation.mode=sampled"});
  const auto memory = run_scenario(sc);
  ::setenv("ARMCTL_LIMIT_MAX_LOG_ROWS", "500", 1);
  const auto metrics_only = armctl::app::run_scenario_metrics(sc);
  ::unsetenv("ARMCTL_LIMIT_MAX_LOG_ROWS");
  EXPECT_EQ(metrics_only.log.rows(), 0u);
  EXPECT_EQ(metrics_only.stats.rows, memory.log.rows());
  EXPECT_EQ(armctl::analysis::to_json(metrics_only.metrics).dump(),
            armctl::analysis::to_json(memory.metrics).dump());
}

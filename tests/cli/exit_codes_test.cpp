// Exit codes for user mistakes: 2 (bad input) or 3 (numerical failure), never 4 (internal error,
// a bug) and never a crash. Each case is a defect found on hostile input.
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "scenario_fixture.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using armctl::test::run_armctl;

namespace {
const std::string kPaper = armctl::fixture::scenario_path("paper.yaml");
const std::string kSmallTune = std::string(ARMCTL_SOURCE_DIR) + "/tests/tuning/small-tune.yaml";
}  // namespace

TEST(ExitCodes, DirectoryAsScenario) {  // bug: exit 4 ("bad file") and a yaml-cpp leak
  const auto r =
      run_armctl("run " + std::string(ARMCTL_SOURCE_DIR) + "/scenarios --out /dev/null/x");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("directory"), std::string::npos) << r.output;
}

TEST(ExitCodes, TraversalNameWritesNothing) {  // bug: name ../../x wrote runs/../../x
  const fs::path cwd = armctl::test::scratch_dir("exit-traversal");
  fs::create_directories(cwd / "a" / "b");
  // From cwd/a/b, runs/../../x would be cwd/a/x; ../../../x would be cwd/x.
  for (const std::string name : {"../../x", "../../../x"}) {
    const int code = armctl::test::shell("cd " + (cwd / "a" / "b").string() + " && " +
                                         ARMCTL_BINARY + " run " + kPaper + " --set name=" + name +
                                         " --set simulation.duration=0.1 --quiet 2>/dev/null");
    EXPECT_EQ(code, 2) << name;
    EXPECT_FALSE(fs::exists(cwd / "a" / "x"));
    EXPECT_FALSE(fs::exists(cwd / "x"));
    EXPECT_FALSE(fs::exists(cwd / "a" / "b" / "runs"));
  }
}

TEST(ExitCodes, BudgetSeconds) {  // bug: --budget-s nan was ignored; 1e-9 ended in exit 4
  for (const std::string b : {"nan", "1e-9", "-1", "inf"}) {
    const auto r = run_armctl("tune " + kSmallTune + " --budget-s " + b + " --quiet --out " +
                              armctl::test::scratch_dir("exit-budget").string());
    EXPECT_EQ(r.code, 2) << b << ": " << r.output;
  }
}

TEST(ExitCodes, RobustVariationsLimited) {  // bug: --robust 2147483647 grew to gigabytes
  const auto r = run_armctl("tune " + kSmallTune + " --robust 2147483647 --quiet --out " +
                            armctl::test::scratch_dir("exit-robust").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("max_robust_variations"), std::string::npos) << r.output;
}

TEST(ExitCodes, StdoutWriteErrorIsNotSuccess) {  // bug: `> /dev/full` ended with exit 0
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  // A scenario that passes every check (exit 0 when its report can be written).
  const std::string ok = armctl::fixture::scenario_path("admissible-example.yaml");
  ASSERT_EQ(armctl::test::shell(std::string(ARMCTL_BINARY) + " check " + ok + " > /dev/null 2>&1"),
            0);
  EXPECT_EQ(
      armctl::test::shell(std::string(ARMCTL_BINARY) + " check " + ok + " > /dev/full 2>/dev/null"),
      2);
}

TEST(ExitCodes,
     SigtermKeepsTheTrialsOfTune) {  // bug: SIGTERM to tune lost every trial (Ctrl-C kept them)
  const fs::path out = armctl::test::scratch_dir("exit-sigterm");
  const std::string cmd = "( " + std::string(ARMCTL_BINARY) + " tune " + kSmallTune +
                          " --evals 100000 --threads 1 --quiet --out " + out.string() +
                          " > /dev/null 2>&1 & pid=$!; sleep 4; kill -TERM $pid; wait $pid )";
  const int code = armctl::test::shell(cmd);
  EXPECT_TRUE(code == 0 || code == 1) << code;  // 1: the best so far is outside the envelope
  ASSERT_TRUE(fs::exists(out / "tune.json"));
  const auto j = nlohmann::json::parse(armctl::test::slurp(out / "tune.json"));
  EXPECT_EQ(j["stop_reason"], "interrupted");
  EXPECT_GT(j["trials"].size(), 0u);
}

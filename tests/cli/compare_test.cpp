// armctl compare, run as a user would: the binary, its exit code, its message, its files.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../support/test_support.hpp"

namespace fs = std::filesystem;
using armctl::test::scratch_dir;
using armctl::test::shell;
using armctl::test::slurp;

namespace {

struct Result {
  int code;
  std::string output;  // stdout and stderr
};

Result run_armctl(const std::string& args, const fs::path& dir) {
  fs::create_directories(dir);
  const fs::path out = dir / "output.txt";
  const int code = shell(std::string(ARMCTL_BINARY) + " " + args + " > " + out.string() + " 2>&1");
  return {code, slurp(out)};
}

std::string scen(const std::string& f) {
  return std::string(ARMCTL_SOURCE_DIR) + "/scenarios/" + f;
}

}  // namespace

TEST(CompareCli, RefusesDifferentInitialState) {
  const fs::path dir = scratch_dir("cmp-refuse");
  const auto r = run_armctl("compare " + scen("paper.yaml") + " " + scen("paper-zero-error.yaml") +
                                " --out " + (dir / "out").string(),
                            dir);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("paper-zero-error.yaml"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("section 'initial' differs"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--allow-different"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out" / "compare.md"));  // nothing run
}

TEST(CompareCli, RefusesDifferentRobot) {
  const fs::path dir = scratch_dir("cmp-robot");
  fs::create_directories(dir);
  std::string text = slurp(scen("compare-dcal.yaml"));  // the same scenario, heavier link 2
  text.replace(text.find("m: [10, 5]"), 10, "m: [10, 6]");
  std::ofstream(dir / "heavy.yaml") << text;
  const auto r = run_armctl("compare " + scen("paper.yaml") + " " + (dir / "heavy.yaml").string() +
                                " --out " + (dir / "out").string(),
                            dir);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("section 'robot' differs"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("robot.m"), std::string::npos) << r.output;
}

TEST(CompareCli, WritesRunsAndTables) {
  const fs::path dir = scratch_dir("cmp-ok");
  // Short runs from zero initial error; --set applies to every scenario.
  const auto r = run_armctl(
      "compare " + scen("compare-dcal.yaml") + " " + scen("compare-slotine-li.yaml") + " " +
          scen("compare-pd-gravity.yaml") + " --out " + (dir / "out").string() +
          " --jobs 2 --quiet --set simulation.duration=1 --set simulation.settle_after=0.5"
          " --set 'initial.q_deg=[-90,-90]'",
      dir);
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* name : {"compare-dcal", "compare-slotine-li", "compare-pd-gravity"}) {
    EXPECT_TRUE(fs::exists(dir / "out" / name / "log.csv")) << name;
    EXPECT_TRUE(fs::exists(dir / "out" / name / "summary.json")) << name;
  }
  const auto j = nlohmann::json::parse(slurp(dir / "out" / "compare.json"));
  ASSERT_EQ(j["runs"].size(), 3u);
  EXPECT_EQ(j["runs"][0]["controller"], "dcal_ofb");
  EXPECT_EQ(j["runs"][1]["gains"]["velocity"], "measured");
  EXPECT_EQ(j["runs"][2]["joints"].size(), 2u);
  EXPECT_TRUE(j["runs"][2]["param_error"].is_null());  // pd_gravity does not adapt
  EXPECT_NE(slurp(dir / "out" / "compare.md").find("k=[94.87, 38.73]"), std::string::npos);
}

TEST(CompareCli, AllowDifferentRunsAnyway) {
  const fs::path dir = scratch_dir("cmp-allow");
  const auto r = run_armctl("compare " + scen("paper.yaml") + " " + scen("paper-zero-error.yaml") +
                                " --allow-different --quiet --set simulation.duration=0.5 --out " +
                                (dir / "out").string(),
                            dir);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("warning"), std::string::npos) << r.output;
  EXPECT_NE(slurp(dir / "out" / "compare.md").find("--allow-different"), std::string::npos);
}

TEST(CompareCli, NeedsTwoScenarios) {
  const fs::path dir = scratch_dir("cmp-one");
  EXPECT_EQ(
      run_armctl("compare " + scen("paper.yaml") + " --out " + (dir / "out").string(), dir).code,
      2);
}

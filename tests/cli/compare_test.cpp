// armctl compare, run as a user would: the binary, its exit code, its files.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {
const std::string src = ARMCTL_SOURCE_DIR;

struct Result {
  int code;
  std::string output;
};

Result armctl(const std::string& args) {
  const fs::path out = fs::temp_directory_path() / ("armctl-compare-test-" + std::to_string(::getpid()) + ".txt");
  const std::string cmd = std::string(ARMCTL_BINARY) + " " + args + " > " + out.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream in(out);
  std::stringstream ss;
  ss << in.rdbuf();
  fs::remove(out);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ss.str()};
}

std::string scen(const std::string& f) { return src + "/scenarios/" + f; }
}  // namespace

TEST(CompareCli, RefusesDifferentInitialState) {
  const auto r = armctl("compare " + scen("paper.yaml") + " " + scen("paper-zero-error.yaml") +
                        " --out " + (fs::temp_directory_path() / "armctl-cmp-refuse").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("paper-zero-error.yaml"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("section 'initial' differs"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--allow-different"), std::string::npos) << r.output;
}

TEST(CompareCli, RefusesDifferentRobot) {
  const fs::path dir = fs::temp_directory_path() / ("armctl-cmp-robot-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  // The same scenario with a heavier link 2.
  std::ifstream in(scen("compare-dcal.yaml"));
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  text.replace(text.find("m: [10, 5]"), 10, "m: [10, 6]");
  std::ofstream(dir / "heavy.yaml") << text;
  const auto r = armctl("compare " + scen("paper.yaml") + " " + (dir / "heavy.yaml").string() +
                        " --out " + (dir / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("section 'robot' differs"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("robot.m"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

TEST(CompareCli, WritesRunsAndTables) {
  const fs::path dir = fs::temp_directory_path() / ("armctl-cmp-ok-" + std::to_string(::getpid()));
  // Short runs from zero initial error; --set applies to every scenario.
  const auto r = armctl("compare " + scen("compare-dcal.yaml") + " " + scen("compare-slotine-li.yaml") +
                        " " + scen("compare-pd-gravity.yaml") + " --out " + dir.string() +
                        " --jobs 2 --quiet --set simulation.duration=1 --set simulation.settle_after=0.5"
                        " --set initial.q_deg=[-90,-90]");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* name : {"compare-dcal", "compare-slotine-li", "compare-pd-gravity"}) {
    EXPECT_TRUE(fs::exists(dir / name / "log.csv")) << name;
    EXPECT_TRUE(fs::exists(dir / name / "summary.json")) << name;
  }
  std::ifstream js(dir / "compare.json");
  const auto j = nlohmann::json::parse(js);
  ASSERT_EQ(j["runs"].size(), 3u);
  EXPECT_EQ(j["runs"][0]["controller"], "dcal_ofb");
  EXPECT_EQ(j["runs"][1]["gains"]["velocity"], "measured");
  EXPECT_EQ(j["runs"][2]["joints"].size(), 2u);
  EXPECT_TRUE(j["runs"][2]["param_error"].is_null());  // pd_gravity does not adapt
  EXPECT_TRUE(fs::exists(dir / "compare.md"));
  fs::remove_all(dir);
}

TEST(CompareCli, AllowDifferentRunsAnyway) {
  const fs::path dir = fs::temp_directory_path() / ("armctl-cmp-allow-" + std::to_string(::getpid()));
  const auto r = armctl("compare " + scen("paper.yaml") + " " + scen("paper-zero-error.yaml") +
                        " --allow-different --quiet --set simulation.duration=0.5 --out " + dir.string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("warning"), std::string::npos) << r.output;
  std::ifstream md(dir / "compare.md");
  std::stringstream ss;
  ss << md.rdbuf();
  EXPECT_NE(ss.str().find("--allow-different"), std::string::npos);
  fs::remove_all(dir);
}

TEST(CompareCli, NeedsTwoScenarios) {
  const auto r = armctl("compare " + scen("paper.yaml") + " --out /tmp/x");
  EXPECT_EQ(r.code, 2) << r.output;
}

// `armctl run` end to end: files written, exit codes, no half-written output.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "scenario_fixture.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

using armctl::test::run_armctl;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("armctl-cli-test-" + name);
  fs::remove_all(d);
  return d;
}

}  // namespace

TEST(CliRun, WritesLogAndSummary) {
  const auto dir = fresh_dir("ok");
  const auto r = run_armctl("run " + armctl::fixture::scenario_path("paper-zero-error.yaml") +
                            " --set simulation.duration=2 --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("max|e|"), std::string::npos);
  std::ifstream csv(dir / "log.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header,
            "t,q1,q2,qd1,qd2,e1,e2,tau1,tau2,tau_cmd1,tau_cmd2,theta_hat1,theta_hat2,theta_hat3,"
            "theta_hat4,theta_hat5,vartheta1,vartheta2,qdot1,qdot2,qd_dot1,qd_dot2");
  int lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  EXPECT_EQ(lines, 2001);
  std::ifstream js(dir / "summary.json");
  const auto j = nlohmann::json::parse(js);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["scenario"]["controller"]["sigma"], 6620.0);
  // the override is in the resolved scenario
  EXPECT_EQ(j["scenario"]["simulation"]["duration"], 2.0);
  EXPECT_TRUE(j.contains("git_revision"));
  EXPECT_EQ(j["metrics"]["joints"].size(), 2u);
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().rfind(".tmp", 0), std::string::npos) << entry.path();
}

// The revision in summary.json is the commit the binary was built from, taken at build time: a
// revision taken when the build was configured goes stale with the next commit. (The "-dirty"
// suffix is left out: editing a file after the build is not an error of the build.)
TEST(CliRun, SummaryNamesTheCommitBuilt) {
  const std::string cmd =
      std::string("git -C ") + ARMCTL_SOURCE_DIR + " describe --always --abbrev=12 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  char buf[256] = {};
  const bool got = p && std::fgets(buf, sizeof buf, p);
  if (p) pclose(p);
  std::string head = got ? buf : "";
  if (!head.empty() && head.back() == '\n') head.pop_back();
  if (head.empty()) GTEST_SKIP() << "the sources are not a git checkout";
  const auto dir = fresh_dir("revision");
  const auto r = run_armctl("run " + armctl::fixture::scenario_path("paper-zero-error.yaml") +
                            " --set simulation.duration=0.01 --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream js(dir / "summary.json");
  std::string revision = nlohmann::json::parse(js)["git_revision"];
  if (revision.size() > 6 && revision.ends_with("-dirty")) revision.resize(revision.size() - 6);
  EXPECT_EQ(revision, head) << "armctl was built from other sources than the checkout's HEAD";
}

TEST(CliRun, BadInputExitsTwoWithOneClearMessage) {
  const auto dir = fresh_dir("bad");
  const auto r = run_armctl("run " + armctl::fixture::scenario_path("paper.yaml") +
                            " --set controller.Kpp=[1,1] --out " + dir.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("paper.yaml: controller.Kpp: unknown key (did you mean 'Kp'?)"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "log.csv"));
  EXPECT_EQ(run_armctl("run /nonexistent.yaml").code, 2);
  // --out naming an existing file: exit 2, the file is left as it was.
  fs::create_directories(dir);
  { std::ofstream(dir / "a-file") << "keep"; }
  const auto f = run_armctl("run " + armctl::fixture::scenario_path("paper-zero-error.yaml") +
                            " --set simulation.duration=1 --out " + (dir / "a-file").string());
  EXPECT_EQ(f.code, 2) << f.output;
  EXPECT_NE(f.output.find("exists and is not a directory"), std::string::npos) << f.output;
  std::ifstream kept(dir / "a-file");
  std::string content;
  kept >> content;
  EXPECT_EQ(content, "keep");
  EXPECT_EQ(run_armctl("run").code, 2);
  EXPECT_EQ(run_armctl("frobnicate").code, 2);
}

TEST(CliRun, DivergedRunExitsThreeAndKeepsTheLog) {
  const auto dir = fresh_dir("diverged");
  const auto r = run_armctl("run " + armctl::fixture::scenario_path("paper.yaml") +
                            " --set simulation.max_qdot=0.5 --out " + dir.string());
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("diverged"), std::string::npos);
  std::ifstream js(dir / "summary.json");
  const auto j = nlohmann::json::parse(js);
  EXPECT_EQ(j["status"], "diverged");
  EXPECT_TRUE(fs::file_size(dir / "log.csv") > 100);
}

// `armctl plot` on a run directory someone else made: every name that reaches a gnuplot script
// (summary.json's scenario.name and metrics.theta_names, log.csv's channel names, the directory's
// own name) carries a command; none may run, and no file may land outside the output directory.
// Bug caught: names were written into the scripts unescaped, and a newline in one ran gnuplot's
// `system`; a channel named ../x made plot write outside its directory.
#include <filesystem>
#include <fstream>
#include <regex>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "scenario_fixture.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using armctl::test::run_armctl;
using armctl::test::slurp;

namespace {

// A gnuplot command that creates `marker` if it ever runs, in the three ways gnuplot runs one.
std::string payload(const fs::path& marker) {
  return "x'\nsystem \"touch " + marker.string() + "\"\nprint system(\"touch " + marker.string() +
         "\")\n`touch " + marker.string() + "`\r#'";
}

fs::path make_run(const fs::path& root, const std::string& dir_name) {
  const fs::path run = root / dir_name;
  const auto r = run_armctl("run " + armctl::fixture::scenario_path("paper.yaml") +
                            " --set simulation.duration=0.2 --quiet --out '" + run.string() + "'");
  EXPECT_EQ(r.code, 0) << r.output;
  return run;
}

}  // namespace

TEST(PlotInjection, NamesFromSummaryAndDirectoryNeverRun) {
  const fs::path root = armctl::test::scratch_dir("plot-inject");
  fs::create_directories(root);
  const fs::path marker = root / "PWNED";
  // The run directory's own name is the label when summary.json has none: a quote and a
  // backquote in it (a newline cannot pass through the shell quoting here).
  const fs::path run = make_run(root, "run'x`touch " + marker.string() + "`");
  nlohmann::ordered_json s = nlohmann::ordered_json::parse(slurp(run / "summary.json"));
  s["scenario"]["name"] = payload(marker);
  for (auto& n : s["metrics"]["theta_names"]) n = payload(marker);
  std::ofstream(run / "summary.json") << s.dump(2);
  fs::remove(run / "manifest.json");  // a hand-edited directory: nothing to check it against
  const fs::path out = root / "figs";
  const auto r = run_armctl("plot '" + run.string() + "' --format svg --out '" + out.string() + "'");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_FALSE(fs::exists(marker)) << "a command in a name ran";
  for (const auto& e : fs::directory_iterator(out)) {
    if (e.path().extension() != ".gp") continue;
    const std::string gp = slurp(e.path());
    // No line of any script starts with the injected commands.
    EXPECT_FALSE(std::regex_search(gp, std::regex("(^|\n)\\s*(system|print system|`)"))) << e.path();
  }
  // Nothing written beside the output directory: root holds the run, figs and nothing else.
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(root)) ++entries;
  EXPECT_EQ(entries, 2);
}

TEST(PlotInjection, ChannelNamesFromTheLogHeaderRefused) {
  const fs::path root = armctl::test::scratch_dir("plot-inject-header");
  fs::create_directories(root);
  const fs::path run = make_run(root, "run");
  const std::string log = slurp(run / "log.csv");
  for (const std::string bad : {"../../escape1", "a'system(\"touch x\")'1", "theta hat1"}) {
    std::string t = log;
    t.replace(t.find("vartheta1"), 9, bad);
    std::ofstream(run / "log.csv") << t;
    fs::remove(run / "manifest.json");
    const auto r = run_armctl("plot " + run.string() + " --scripts-only --out " + (root / "figs").string());
    EXPECT_EQ(r.code, 2) << bad << ": " << r.output;
    EXPECT_NE(r.output.find("log.csv: header"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(root / "escape.gp"));
    EXPECT_FALSE(fs::exists(root.parent_path() / "escape.gp"));
  }
}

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

// `text` single-quoted for /bin/sh.
std::string sq(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

fs::path make_run(const fs::path& root, const std::string& dir_name) {
  const fs::path run = root / dir_name;
  const auto r = run_armctl("run " + armctl::fixture::scenario_path("paper.yaml") +
                            " --set simulation.duration=0.2 --quiet --out " + sq(run.string()));
  EXPECT_EQ(r.code, 0) << r.output;
  return run;
}

bool any_marker(const fs::path& root) {
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.path().filename() == "PWNED") return true;
  return false;
}

}  // namespace

TEST(PlotInjection, NamesFromSummaryAndDirectoryNeverRun) {
  const fs::path root = armctl::test::scratch_dir("plot-inject");
  fs::create_directories(root);
  const fs::path marker = root / "PWNED";
  // Run A: the scenario name and the parameter names in summary.json carry the commands.
  const fs::path a = make_run(root, "a");
  nlohmann::ordered_json s = nlohmann::ordered_json::parse(slurp(a / "summary.json"));
  s["scenario"]["name"] = payload(marker);
  s["metrics"]["theta_names"] = std::vector<std::string>(5, payload(marker));
  std::ofstream(a / "summary.json") << s.dump(2);
  fs::remove(a / "manifest.json");  // a hand-edited directory: nothing to check it against
  // Run B: no summary.json, so its label is the directory's own name, with a quote and a
  // backquote command in it (gnuplot runs in the figure directory: a relative marker).
  const fs::path b = make_run(root, "b'x`touch PWNED`");
  fs::remove(b / "summary.json");
  fs::remove(b / "manifest.json");
  const auto r1 =
      run_armctl("plot " + sq(a.string()) + " --format svg --out " + sq((root / "figs").string()));
  EXPECT_EQ(r1.code, 0) << r1.output;
  const auto r2 = run_armctl("plot --compare " + sq(a.string()) + " " + sq(b.string()) +
                             " --format svg --out " + sq((root / "figs-compare").string()));
  EXPECT_EQ(r2.code, 0) << r2.output;
  EXPECT_FALSE(any_marker(root)) << "a command in a name ran";
  for (const fs::path& out : {root / "figs", root / "figs-compare"})
    for (const auto& e : fs::directory_iterator(out)) {
      if (e.path().extension() != ".gp") continue;
      const std::string gp = slurp(e.path());
      // No line of any script starts with the injected commands.
      EXPECT_FALSE(std::regex_search(gp, std::regex("(^|\n)\\s*(system|print system|`)")))
          << e.path();
    }
  // Nothing written beside the output directories: root holds a, b, figs, figs-compare.
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(root)) ++entries;
  EXPECT_EQ(entries, 4);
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
    const auto r =
        run_armctl("plot " + run.string() + " --scripts-only --out " + (root / "figs").string());
    EXPECT_EQ(r.code, 2) << bad << ": " << r.output;
    EXPECT_NE(r.output.find("log.csv: header"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(root / "escape.gp"));
    EXPECT_FALSE(fs::exists(root.parent_path() / "escape.gp"));
  }
}

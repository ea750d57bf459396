// `armctl plot SWEEPDIR [--x KEY]` on a merged sweep: a small sweep planned, run, merged and
// plotted as a user would; and a results.csv someone else edited, whose scenario name carries
// gnuplot commands.
#include <filesystem>
#include <fstream>
#include <regex>

#include <gtest/gtest.h>

#include "scenario_fixture.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using armctl::test::run_armctl;
using armctl::test::slurp;

namespace {

// Two designs of the same problem, 3 Monte Carlo samples each over link 2's mass, 1 s runs.
fs::path merged_sweep(const fs::path& root) {
  fs::create_directories(root);
  std::ofstream(root / "spec.yaml")
      << "name: plot-sweep\nscenarios: [" << armctl::fixture::scenario_path("compare-dcal.yaml")
      << ", " << armctl::fixture::scenario_path("compare-pd-gravity.yaml") << "]\n"
      << "method: monte_carlo\nsamples: 3\nseed: 5\n"
      << "set: [simulation.duration=1, simulation.settle_after=0.5, simulation.log_dt=0.01]\n"
      << "parameters:\n  robot.m[1]: {distribution: uniform, low: 0.8, high: 1.2, relative: "
         "true}\n";
  const fs::path dir = root / "sweep";
  for (const std::string& cmd :
       {"sweep plan " + (root / "spec.yaml").string() + " --out " + dir.string(),
        "sweep run " + dir.string() + " --threads 2", "sweep merge " + dir.string()}) {
    const auto r = run_armctl(cmd);
    EXPECT_EQ(r.code, 0) << cmd << ": " << r.output;
  }
  return dir;
}

}  // namespace

// Catches: a merged sweep not recognised by plot, a missing figure, --x not drawn, and a CDF
// that is not a CDF (fractions outside [0, 1] or not increasing within a scenario's block).
TEST(PlotSweep, MergedSweepGivesCdfAndScatterImages) {
  const fs::path root = armctl::test::scratch_dir("plot-sweep");
  const fs::path dir = merged_sweep(root);
  const fs::path figs = root / "figs";
  const auto r = run_armctl("plot " + dir.string() + " --x robot.m[1] --out " + figs.string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"sweep_cdf.png", "sweep_cdf.gp", "sweep_scatter.png", "sweep_scatter.gp"})
    EXPECT_GT(fs::exists(figs / f) ? fs::file_size(figs / f) : 0, 0u) << f;
  // Two scenarios -> two blocks of 1 + 3 lines (the first at fraction 0), fractions rising to 1.
  std::ifstream in(figs / "sweep_cdf_e.dat");
  std::vector<std::vector<double>> blocks(1);
  for (std::string l; std::getline(in, l);) {
    if (l.empty()) {
      if (!blocks.back().empty()) blocks.emplace_back();
      continue;
    }
    blocks.back().push_back(std::stod(l.substr(l.find(' ') + 1)));
  }
  if (blocks.back().empty()) blocks.pop_back();
  ASSERT_EQ(blocks.size(), 2u);
  for (const auto& b : blocks) {
    ASSERT_EQ(b.size(), 4u);
    EXPECT_EQ(b.front(), 0.0);
    EXPECT_EQ(b.back(), 1.0);
    EXPECT_TRUE(std::is_sorted(b.begin(), b.end()));
  }
  const std::string scatter = slurp(figs / "sweep_scatter.gp");
  EXPECT_NE(scatter.find("set xlabel 'robot.m[1]'"), std::string::npos) << scatter;
}

// Catches: --x naming no column accepted (an empty plot), with a message naming the table.
TEST(PlotSweep, UnknownXKeyIsBadInput) {
  const fs::path root = armctl::test::scratch_dir("plot-sweep-x");
  const fs::path dir = merged_sweep(root);
  const auto r = run_armctl("plot " + dir.string() + " --x robot.nope --scripts-only --out " +
                            (root / "figs").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("results.csv"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("robot.nope"), std::string::npos) << r.output;
}

// Catches: a scenario name from results.csv written into a script unescaped (a quote ends the
// string, a backquote or system() runs a command when gnuplot renders it).
TEST(PlotSweep, HostileScenarioNameInTheTableNeverRuns) {
  const fs::path root = armctl::test::scratch_dir("plot-sweep-inject");
  const fs::path dir = merged_sweep(root);
  std::string csv = slurp(dir / "results.csv");
  const std::string name = "compare-dcal";
  const std::string hostile = "x' . system(\"touch PWNED\") . '`touch PWNED`\"";
  for (auto p = csv.find(name); p != std::string::npos; p = csv.find(name, p + hostile.size()))
    csv.replace(p, name.size(), hostile);
  std::ofstream(dir / "results.csv") << csv;
  const fs::path figs = root / "figs";
  const auto r = run_armctl("plot " + dir.string() + " --format svg --out " + figs.string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const auto& e : fs::recursive_directory_iterator(root))
    EXPECT_NE(e.path().filename(), "PWNED") << "a command in a name ran: " << e.path();
  const std::string gp = slurp(figs / "sweep_cdf.gp");
  // The name appears only inside a single-quoted gnuplot string, its quote doubled.
  EXPECT_NE(gp.find("title 'x'' . system(\"touch PWNED\") . ''`touch PWNED`\"'"), std::string::npos)
      << gp;
  EXPECT_FALSE(std::regex_search(gp, std::regex("(^|\n)\\s*(system|print system|`)"))) << gp;
}

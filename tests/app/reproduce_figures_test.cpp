// `armctl reproduce` draws each run's figures in the background while the next scenario simulates
// (app/figure_queue.hpp): the report is the one of drawing them in turn, and a figure that cannot
// be drawn still fails the reproduction, with the error the serial order would have stopped on.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>

#include "../support/test_support.hpp"
#include "armctl/app/reproduce.hpp"
#include "armctl/error.hpp"

namespace fs = std::filesystem;
using namespace armctl;
using armctl::test::slurp;

namespace {

const std::string kScenarios = std::string(ARMCTL_SOURCE_DIR) + "/scenarios";

// Three runs of the 2-link arm: the two required files and a stand-in comparison (the paper's
// controller with a small sigma, as compare-dcal.yaml), so there is a compare/ figure pair too.
fs::path small_scenarios(const std::string& name) {
  const fs::path dir = armctl::test::scratch_dir(name);
  fs::remove_all(dir);
  fs::create_directories(dir / "scenarios");
  for (const char* f : {"paper.yaml", "paper-zero-error.yaml"})
    fs::copy_file(kScenarios + "/" + f, dir / "scenarios" / f);
  std::string text = slurp(kScenarios + "/paper-zero-error.yaml");
  text = std::regex_replace(text, std::regex("\nname: [^\n]*"), "\nname: compare-dcal");
  text = std::regex_replace(text, std::regex("sigma: 6620"), "sigma: 100");
  std::ofstream(dir / "scenarios" / "compare-dcal.yaml") << text;
  return dir;
}

app::ReproduceOptions quick(const fs::path& dir, const std::string& out, int jobs,
                            int simulations = 1) {
  app::ReproduceOptions o;
  o.scenarios_dir = (dir / "scenarios").string();
  o.out_dir = (dir / out).string();
  o.quick = true;
  o.figure_jobs = jobs;
  o.simulation_jobs = simulations;
  return o;
}

// report.md without what differs from one reproduction to the next: the date line and the
// measured wall times (the last cell of the scenario and mismatch rows), and the output directory.
std::string comparable(std::string report, const std::string& out_dir) {
  report = std::regex_replace(report, std::regex("\nMade by [^\n]*"), "\nMade by -");
  report = std::regex_replace(report, std::regex("\\| [0-9.e+-]+ \\|\n"), "| - |\n");
  for (auto p = report.find(out_dir); p != std::string::npos; p = report.find(out_dir, p))
    report.replace(p, out_dir.size(), "OUT");
  return report;
}

// A gnuplot that refuses the figures of the zero-error run after a second and those of the
// comparison at once, and otherwise is the real one.
fs::path refusing_gnuplot(const fs::path& dir) {
  const fs::path exe = dir / "gnuplot-refusing";
  std::ofstream(exe) << "#!/bin/sh\n"
                        "case \"$(/bin/pwd -P)\" in\n"
                        "  */figures/paper-zero-error) sleep 1; echo 'refused by the test' >&2; "
                        "exit 1;;\n"
                        "  */figures/compare-dcal) echo 'refused by the test' >&2; exit 1;;\n"
                        "esac\n"
                        "exec gnuplot \"$@\"\n";
  fs::permissions(exe, fs::perms::owner_all);
  return exe;
}

}  // namespace

// One drawing at a time finishes in the runs' order; three at once finish out of it (the
// zero-error run simulates longer than the printed one, and its figures differ in cost). Catches
// figures stored by completion order (under the wrong run or heading), a drawing lost or taken
// twice, and the comparison figures dropped: the reports must be the same.
TEST(ReproduceFigures, ReportIsTheSameForAnyNumberOfDrawingsAtOnce) {
  const fs::path dir = small_scenarios("reproduce-figures-order");
  const auto one = app::reproduce(quick(dir, "one", 1));
  const auto three = app::reproduce(quick(dir, "three", 3));
  const std::string a = comparable(slurp(one.report_path), (dir / "one").string());
  const std::string b = comparable(slurp(three.report_path), (dir / "three").string());
  EXPECT_EQ(a, b);
  ASSERT_EQ(one.runs.size(), three.runs.size());
  int figures = 0;
  for (std::size_t k = 0; k < one.runs.size(); ++k) {
    ASSERT_EQ(one.runs[k].figures.size(), three.runs[k].figures.size()) << one.runs[k].spec.file;
    for (const auto& f : three.runs[k].figures) {
      EXPECT_NE(f.image.find("/figures/" + three.runs[k].scenario->name + "/"), std::string::npos)
          << f.image;
      EXPECT_TRUE(fs::exists(f.image)) << f.image;
      ++figures;
    }
  }
  EXPECT_GE(figures, 3 * 6);  // every run drew its figures
  EXPECT_EQ(three.compare_figures.size(), 2u);
  EXPECT_NE(a.find("(figures/compare/compare_errors.png)"), std::string::npos);
  // report.html carries no wall times: byte for byte the same but for the output directory.
  std::string html_one = slurp(one.html_path), html_three = slurp(three.html_path);
  EXPECT_EQ(comparable(html_one, (dir / "one").string()),
            comparable(html_three, (dir / "three").string()));
}

// The zero-error run's figures fail slowly, the comparison's at once: the error is the zero-error
// run's (the one the serial order stops on), the reproduction fails (exit 2 from the command) and
// writes no report. Catches a figure error lost in the background, the first error to finish
// reported instead of the first in order, and a report written without its figures.
TEST(ReproduceFigures, AFigureThatCannotBeDrawnFailsWithTheFirstErrorInOrder) {
  const fs::path dir = small_scenarios("reproduce-figures-error");
  const fs::path exe = refusing_gnuplot(dir);
  ::setenv("ARMCTL_GNUPLOT", exe.c_str(), 1);
  for (const int jobs : {1, 3}) {
    SCOPED_TRACE(jobs);
    const std::string out = "out" + std::to_string(jobs);
    try {
      app::reproduce(quick(dir, out, jobs));
      ADD_FAILURE() << "a figure gnuplot refused did not fail the reproduction";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("paper-zero-error"), std::string::npos) << what;
      EXPECT_EQ(what.find("compare-dcal"), std::string::npos) << what;
      EXPECT_NE(what.find("refused by the test"), std::string::npos) << what;
    }
    EXPECT_FALSE(fs::exists(dir / out / "report.md"));
    EXPECT_FALSE(fs::exists(dir / out / "report.html"));
  }
  ::unsetenv("ARMCTL_GNUPLOT");
}

namespace {

// Every file of OUT/runs/ (log.csv, summary.json, manifest.json) by its path under runs/, with
// what is measured blanked: wall times ("wall_s") and so summary.json's size and hash in the
// manifest.
std::map<std::string, std::string> run_files(const fs::path& out) {
  static const std::regex wall("(\"wall[a-z_]*\": )[0-9.e+-]+");
  static const std::regex summary(
      "(\"summary.json\": \\{\\s*\"bytes\": )[0-9]+(,\\s*\"xxh64\": \")[0-9a-f]+");
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(out / "runs"))
    if (e.is_regular_file())
      files[fs::relative(e.path(), out).generic_string()] =
          std::regex_replace(std::regex_replace(slurp(e.path()), wall, "$1-"), summary, "$1-$2-");
  return files;
}

}  // namespace

// Scenarios simulated two or three at once are taken back in the list's order: the report, every
// run directory's files, the figures and their order, and the progress lines are those of the
// serial order. Catches runs stored or printed in completion order (a shorter run finishing
// first), a run lost or taken twice, and two simulations sharing state (their logs would differ).
TEST(ReproduceFigures, ScenariosSimulatedAtOnceGiveTheSerialOutputs) {
  const fs::path dir = small_scenarios("reproduce-simulations-at-once");
  std::ostringstream serial_lines, parallel_lines;
  app::ReproduceOptions so = quick(dir, "serial", 1, 1), po = quick(dir, "parallel", 2, 3);
  so.progress = &serial_lines;
  po.progress = &parallel_lines;
  const auto serial = app::reproduce(so);
  const auto parallel = app::reproduce(po);
  EXPECT_EQ(comparable(slurp(serial.report_path), (dir / "serial").string()),
            comparable(slurp(parallel.report_path), (dir / "parallel").string()));
  EXPECT_EQ(comparable(slurp(serial.html_path), (dir / "serial").string()),
            comparable(slurp(parallel.html_path), (dir / "parallel").string()));
  const auto a = run_files(dir / "serial"), b = run_files(dir / "parallel");
  EXPECT_EQ(a.size(), b.size());
  EXPECT_GE(a.size(), 6u);  // log.csv and summary.json of the three runs at least
  for (const auto& [name, text] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    EXPECT_TRUE(text == b.at(name)) << name << " differs";
  }
  ASSERT_EQ(serial.runs.size(), parallel.runs.size());
  for (std::size_t k = 0; k < serial.runs.size(); ++k) {
    EXPECT_EQ(serial.runs[k].spec.file, parallel.runs[k].spec.file);
    ASSERT_EQ(serial.runs[k].figures.size(), parallel.runs[k].figures.size());
    for (std::size_t f = 0; f < serial.runs[k].figures.size(); ++f)
      EXPECT_EQ(serial.runs[k].figures[f].id, parallel.runs[k].figures[f].id);
  }
  const auto lines = [](const std::string& text, const std::string& out) {
    std::string t = std::regex_replace(text, std::regex("in [0-9.e+-]+ s wall"), "in - s wall");
    for (auto p = t.find(out); p != std::string::npos; p = t.find(out, p))
      t.replace(p, out.size(), "OUT");
    return t;
  };
  EXPECT_EQ(lines(serial_lines.str(), (dir / "serial").string()),
            lines(parallel_lines.str(), (dir / "parallel").string()));
  EXPECT_NE(serial_lines.str().find("run  armctl run"), std::string::npos);
}

// Two scenarios whose run directories cannot be written (a file stands where each goes): with
// three simulated at once the later one may fail first, but the error is the earlier one's, as
// in the serial order, and no report is written. Catches the first error to finish reported.
TEST(ReproduceFigures, ScenariosSimulatedAtOnceFailWithTheFirstErrorInOrder) {
  const fs::path dir = small_scenarios("reproduce-simulations-error");
  for (const int jobs : {1, 3}) {
    SCOPED_TRACE(jobs);
    const fs::path out = dir / ("out" + std::to_string(jobs));
    fs::create_directories(out / "runs");
    std::ofstream(out / "runs" / "paper-zero-error") << "in the way\n";
    std::ofstream(out / "runs" / "compare-dcal") << "in the way\n";
    try {
      app::reproduce(quick(dir, out.filename().string(), 1, jobs));
      ADD_FAILURE() << "a run directory that cannot be written did not fail the reproduction";
    } catch (const std::exception& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("paper-zero-error"), std::string::npos) << what;
      EXPECT_EQ(what.find("compare-dcal"), std::string::npos) << what;
    }
    EXPECT_FALSE(fs::exists(out / "report.md"));
  }
}

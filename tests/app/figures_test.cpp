// armctl plot: the gnuplot scripts have the expected panels, the images are real PNG/SVG/PDF files,
// a log with missing columns or a missing gnuplot is exit code 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "../support/test_support.hpp"
#include "armctl/app/figures.hpp"
#include "armctl/app/run.hpp"
#include "armctl/error.hpp"
#include "armctl/io/gnuplot.hpp"
#include "armctl/io/log_csv.hpp"
#include "armctl/io/scenario.hpp"

namespace fs = std::filesystem;
using namespace armctl;
using armctl::test::shell;
using armctl::test::slurp;

namespace {

// Plot commands, each once: a command written for the data blocks and again for a whole log.csv
// (`if (blocks) { ... } else { ... }`) counts once.
int count_plot_commands(const std::string& gp) {
  std::istringstream in(gp);
  std::string line;
  int n = 0;
  bool other_branch = false;
  while (std::getline(in, line)) {
    if (line == "} else {") other_branch = true;
    if (line == "}") other_branch = false;
    if (line.rfind("plot ", 0) == 0 && !other_branch) ++n;
  }
  return n;
}

std::string layout(const std::string& gp) {
  std::smatch m;
  const std::regex re("set multiplot layout ([0-9]+),([0-9]+)");
  return std::regex_search(gp, m, re) ? m[1].str() + "," + m[2].str() : "";
}

std::string fmt_duration(double d) { return fmt::format("simulation.duration={}", d); }

// The default figure options but the .gp scripts only (no images).
app::FigureOptions scripts_only() {
  app::FigureOptions o;
  o.render = false;
  return o;
}

// A short run of the paper's arm (0.3 s, 31 rows) in a fresh directory.
fs::path short_run(const std::string& name) {
  const fs::path dir = armctl::test::scratch_dir("figures-test-" + name);
  fs::remove_all(dir);
  const io::Scenario sc =
      io::load_scenario(std::string(ARMCTL_SOURCE_DIR) + "/scenarios/paper.yaml",
                        {"simulation.duration=0.3", "simulation.log_dt=0.01"});
  io::write_run_dir(dir.string(), sc, app::run_scenario(sc));
  return dir;
}

// A short run of the 7-joint Panda arm (models/panda.urdf) with `controller` from `armctl init`
// (example gains, started on the trajectory), stiff solver so PD's fast wrist poles stay cheap.
fs::path panda_run(const std::string& name, const std::string& controller, double duration) {
  const fs::path dir = armctl::test::scratch_dir("figures-test-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path yaml = dir / "scenario.yaml";
  EXPECT_EQ(shell(std::string(ARMCTL_BINARY) + " init --robot " + ARMCTL_SOURCE_DIR +
                  "/models/panda.urdf --controller " + controller + " > " + yaml.string()),
            0);
  const io::Scenario sc = io::load_scenario(
      yaml.string(),
      {fmt_duration(duration), "simulation.log_dt=0.01", "simulation.integrator=cvode_bdf"});
  io::write_run_dir((dir / "run").string(), sc, app::run_scenario(sc));
  return dir / "run";
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + what.size())) ++n;
  return n;
}

}  // namespace

// A 7-joint run gets one panel per joint (small multiples) with one shared time axis. Catches
// the figure that drew all seven joints into one panel, and panels that each carry their own
// time axis (labels on every row, the panels squeezed).
TEST(Figures, SevenJointRunHasOnePanelPerJointAndOneTimeAxis) {
  const fs::path run = panda_run("panda-pd", "pd_gravity", 1.0);
  app::FigureOptions o;
  o.format = app::FigureFormat::svg;
  const auto figs = app::plot_run(io::load_run_dir(run.string()), (run / "figures").string(), o);
  std::map<std::string, const app::Figure*> by_id;
  for (const auto& f : figs) by_id[f.id] = &f;
  for (const char* id : {"positions", "errors", "torques", "edot_f"}) {
    SCOPED_TRACE(id);
    ASSERT_TRUE(by_id.count(id));
    const std::string gp = slurp(by_id[id]->script);
    const std::string svg = slurp(by_id[id]->image);
    // 101 logged rows: too few for a zoom column on the torques (chatter_window needs 500).
    EXPECT_EQ(gp.find("zoom_t0"), std::string::npos);
    EXPECT_EQ(count_plot_commands(gp), 7) << "one plot per joint";
    EXPECT_EQ(count(svg, ">t [s]<"), 1) << "one time axis, under the bottom panel";
    EXPECT_EQ(count(gp, "set format x ''"), 6) << "the upper six panels share the bottom axis";
  }
  EXPECT_EQ(by_id.count("torque1"), 0u) << "one torque figure for all joints, not seven";
  const std::string err = slurp(by_id["errors"]->image);
  for (int i = 1; i <= 7; ++i) EXPECT_EQ(count(err, fmt::format(">|e{}| [rad]<", i)), 1) << i;
  const std::string tq = slurp(by_id["torques"]->script);
  EXPECT_NE(tq.find("bounds +-tau_max"), std::string::npos);
  EXPECT_NE(tq.find("set yrange [-1.25*87:1.25*87]"), std::string::npos)
      << "the URDF's effort of joint 1";
}

// 43 parameters: ||theta - theta_hat|| plus the six largest |theta_i| (recomputed here from
// summary.json's theta_true), each with its unit. Catches a 43-panel grid and a selection that is
// not the largest parameters.
TEST(Figures, ManyParametersShowTheErrorNormAndTheLargest) {
  const fs::path run = panda_run("panda-ofb", "bounded_adaptive_ofb", 0.2);
  const io::RunData data = io::load_run_dir(run.string());
  ASSERT_EQ(data.theta_true.size(), 43u);
  app::FigureOptions scripts_only;
  scripts_only.render = false;
  app::plot_run(data, (run / "figures").string(), scripts_only);
  const std::string gp = slurp(run / "figures/theta_hat.gp");
  EXPECT_EQ(count_plot_commands(gp), 7);
  EXPECT_NE(gp.find("||theta - theta_hat||"), std::string::npos);
  std::vector<int> order(43);
  for (int k = 0; k < 43; ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return std::abs(data.theta_true[a]) > std::abs(data.theta_true[b]);
  });
  for (int j = 0; j < 6; ++j)
    EXPECT_NE(gp.find(fmt::format("using col('t'):col('theta_hat{}')", order[j] + 1)),
              std::string::npos)
        << j;
  EXPECT_EQ(gp.find(fmt::format("using col('t'):col('theta_hat{}')", order[6] + 1)),
            std::string::npos);
  // Units from the names: masses [kg], first moments [kg m], inertias [kg m^2].
  EXPECT_GE(count(gp, "set ylabel '[kg"), 6) << gp;
}

// A torque that switches sign at every logged row between t = 0.5 and 0.7 s gets a zoom column
// on that stretch. Catches a zoom placed elsewhere (or none) and the switching hidden in a band.
TEST(Figures, ChatteringTorqueGetsAZoomWhereItChatters) {
  const fs::path dir = armctl::test::scratch_dir("figures-test-chatter");
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream csv(dir / "log.csv");
  csv << "t,q1,q2,q3,qd1,qd2,qd3,e1,e2,e3,tau1,tau2,tau3,tau_cmd1,tau_cmd2,tau_cmd3\n";
  for (int k = 0; k <= 1000; ++k) {
    const double t = k * 1e-3;
    const double tau1 = t >= 0.5 && t <= 0.7 ? (k % 2 ? 10.0 : -10.0) : std::sin(t);
    csv << fmt::format("{},0,0,0,0,0,0,0,0,0,{},{},{},{},0,0\n", t, tau1, std::cos(t), t, tau1);
  }
  csv.close();
  app::FigureOptions scripts_only;
  scripts_only.render = false;
  app::plot_run(io::load_run_dir(dir.string()), (dir / "figures").string(), scripts_only);
  const std::string gp = slurp(dir / "figures/torques.gp");
  EXPECT_EQ(count_plot_commands(gp), 6) << "3 joints, each with its zoom panel";
  std::smatch m;
  ASSERT_TRUE(
      std::regex_search(gp, m, std::regex("zoom_t0 = ([0-9.e-]+)\n.*zoom_t1 = ([0-9.e-]+)")));
  const double t0 = std::stod(m[1]), t1 = std::stod(m[2]);
  EXPECT_GE(t0, 0.5 - 1e-9);  // the 100-row window lies inside the switching stretch
  EXPECT_LE(t1, 0.7 + 1e-9);
}

// Four runs are a joints x runs grid, not four overlaid lines per panel.
TEST(Figures, CompareMoreThanThreeRunsIsAGrid) {
  std::vector<io::RunData> runs;
  for (const char* k : {"g1", "g2", "g3", "g4"})
    runs.push_back(io::load_run_dir(short_run(std::string("grid-") + k).string()));
  const fs::path out = armctl::test::scratch_dir("figures-test-grid-out");
  fs::remove_all(out);
  app::FigureOptions scripts_only;
  scripts_only.render = false;
  app::plot_compare(runs, out.string(), scripts_only);
  for (const char* id : {"compare_errors", "compare_torques"}) {
    const std::string gp = slurp(out / (std::string(id) + ".gp"));
    EXPECT_EQ(count_plot_commands(gp), 8) << id << ": 2 joints x 4 runs";
    EXPECT_EQ(gp.find("for [k=1:|logs|]"), std::string::npos) << id << ": no overlay";
    for (int k = 1; k <= 4; ++k)
      EXPECT_NE(gp.find(fmt::format("set title names[{}]", k)), std::string::npos);
  }
  runs.pop_back();  // three: still overlaid
  app::plot_compare(runs, out.string(), scripts_only);
  EXPECT_NE(slurp(out / "compare_errors.gp").find("for [k=1:|logs|]"), std::string::npos);
}

TEST(Figures, RunFiguresHaveTheExpectedPanelsAndArePngFiles) {
  const fs::path run = short_run("png");
  const auto figs = app::plot_run(io::load_run_dir(run.string()), (run / "figures").string());
  // id -> (panels, layout) for the 2-link arm with the bounded adaptive OFB controller.
  const std::map<std::string, std::pair<int, std::string>> want{
      {"positions", {2, "2,1"}},
      {"errors", {4, "2,2"}},
      {"torque1", {2, "2,1"}},
      {"torque2", {2, "2,1"}},
      {"theta_hat", {5, "3,2"}},
      {"vartheta", {2, "2,1"}},
      // e' against the surrogate (A/B) vartheta, one panel per joint
      {"velocity", {2, "2,1"}}};
  ASSERT_EQ(figs.size(), want.size());
  for (const auto& f : figs) {
    SCOPED_TRACE(f.id);
    ASSERT_TRUE(want.count(f.id));
    const std::string gp = slurp(f.script);
    EXPECT_EQ(count_plot_commands(gp), want.at(f.id).first);
    EXPECT_EQ(layout(gp), want.at(f.id).second);
    // The script reads its own data file (the log's rows and columns it draws), and says how to
    // read the whole log instead. Bug caught: a figure still reading all of log.csv per curve.
    EXPECT_NE(gp.find("logfile = '" + f.id + ".bin'"), std::string::npos)
        << "the script reads its data file";
    EXPECT_NE(gp.find("logfile='../log.csv'"), std::string::npos);
    EXPECT_TRUE(fs::exists(run / "figures" / (f.id + ".bin")));
    const std::string png = slurp(f.image);
    EXPECT_GT(png.size(), 1000u);
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  }
  // The true parameters and the bounds come from summary.json.
  const std::string th = slurp(run / "figures/theta_hat.gp");
  EXPECT_NE(th.find("true value 8.333"), std::string::npos);
  EXPECT_NE(slurp(run / "figures/torque2.gp").find("bounds ±35 N m"), std::string::npos);
  EXPECT_NE(slurp(run / "figures/errors.gp").find("settle band 0.001 rad"), std::string::npos);
}

TEST(Figures, KeptScriptRerunsStandalone) {
  const fs::path run = short_run("rerun");
  app::plot_run(io::load_run_dir(run.string()), (run / "figures").string(), scripts_only());
  EXPECT_FALSE(fs::exists(run / "figures/errors.png"));
  io::run_gnuplot("errors.gp", (run / "figures").string());  // what a user does after restyling
  EXPECT_GT(fs::file_size(run / "figures/errors.png"), 1000u);
}

// The scripts read logfile's columns by number, col('name') looking the name up in its header
// line (gnuplot would evaluate a quoted name for every row). Runs the lookup lines of a kept script
// in gnuplot against the run's whole log.csv and another file (other columns). Catches an
// off-by-one number, the lookup tied to one file, and an unknown name giving column 0 (the row
// number, which gnuplot would plot without a word) instead of a column it rejects; and the header
// read (a shell started) also when the script reads its binary blocks, which need no names.
TEST(Figures, ColumnNamesAreLookedUpInTheFileRead) {
  const fs::path run = short_run("column-lookup");
  app::FigureOptions scripts_only;
  scripts_only.render = false;
  app::plot_run(io::load_run_dir(run.string()), (run / "figures").string(), scripts_only);
  const std::string gp = slurp(run / "figures/errors.gp");
  EXPECT_NE(gp.find("using col('t'):"), std::string::npos) << gp;
  EXPECT_EQ(gp.find("using 't'"), std::string::npos) << "a name gnuplot evaluates per row";
  std::string lookup;
  std::istringstream in(gp);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("logfile_header =", 0) == 0 || line.rfind("col(name) =", 0) == 0 ||
        line.rfind("if (strstrt(logfile,", 0) == 0)
      lookup += line + "\n";
  ASSERT_FALSE(lookup.empty()) << gp;
  const auto header_index = [](const fs::path& csv, const std::string& name) {
    std::ifstream f(csv);
    std::string head, field;
    std::getline(f, head);
    std::istringstream fields(head);
    for (int k = 1; std::getline(fields, field, ','); ++k)
      if (field == name) return k;
    return -1;
  };
  for (const fs::path& csv : {run / "log.csv", run / "figures/other.csv"}) {
    if (csv.filename() == "other.csv")  // another file: the same names, other columns
      std::ofstream(csv) << "e1,x,t,e2\n0,0,0,0\n";
    std::ofstream(run / "figures/probe.gp")
        << "logfile = '" << csv.string() << "'\n"
        << lookup << "set print 'probe.txt'\nprint col('t'), col('e2'), col('no_such')\n";
    io::run_gnuplot("probe.gp", (run / "figures").string());
    std::istringstream got(slurp(run / "figures/probe.txt"));
    int t = 0, e2 = 0, missing = 0;
    got >> t >> e2 >> missing;
    EXPECT_EQ(t, header_index(csv, "t")) << csv;
    EXPECT_EQ(e2, header_index(csv, "e2")) << csv;
    EXPECT_GT(e2, 1) << csv;
    EXPECT_EQ(missing, 1000000) << "past the last column, which gnuplot rejects: " << csv;
  }
  std::ofstream(run / "figures/probe.gp")
      << "logfile = '" << (run / "log.csv").string() << "'\nblocks = 1\n"
      << lookup << "set print 'probe.txt'\nprint strlen(logfile_header)\n";
  io::run_gnuplot("probe.gp", (run / "figures").string());
  EXPECT_EQ(slurp(run / "figures/probe.txt"), "0\n") << "no header read for the binary blocks";
  // The header is read through a shell: a logfile whose name closes the shell's quotes must be
  // refused, not run. Catches the guard missing or the name reaching the shell unquoted.
  const fs::path marker = run / "figures/marker";
  std::ofstream(run / "figures/probe.gp")
      << "logfile = \"x'; touch " << marker.string() << "; '\"\n"
      << lookup << "print col('t')\n";
  EXPECT_THROW(io::run_gnuplot("probe.gp", (run / "figures").string()), std::exception);
  EXPECT_FALSE(fs::exists(marker)) << "a file name ran a command";
}

TEST(Figures, RelativeRunAndOutputDirectories) {
  const fs::path run = short_run("relative");
  ASSERT_EQ(shell("cd " + run.parent_path().string() + " && " + ARMCTL_BINARY + " plot " +
                  run.filename().string() + " --out " + run.filename().string() +
                  "/rel-figs > /dev/null"),
            0);
  EXPECT_GT(fs::file_size(run / "rel-figs/positions.png"), 1000u);
}

TEST(Figures, SvgAndPdf) {
  const fs::path run = short_run("svg");
  ASSERT_EQ(
      shell(std::string(ARMCTL_BINARY) + " plot " + run.string() + " --format svg > /dev/null"), 0);
  const std::string svg = slurp(run / "figures/errors.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(slurp(run / "figures/errors.gp").find("set terminal svg"), std::string::npos);
  ASSERT_EQ(
      shell(std::string(ARMCTL_BINARY) + " plot " + run.string() + " --format pdf > /dev/null"), 0);
  EXPECT_EQ(slurp(run / "figures/positions.pdf").substr(0, 5), "%PDF-");
}

TEST(Figures, CompareOverlaysRunsOnePanelPerJoint) {
  const fs::path a = short_run("cmp-a"), b = short_run("cmp-b");
  const fs::path out = armctl::test::scratch_dir("figures-test-cmp-out");
  fs::remove_all(out);
  ASSERT_EQ(shell(std::string(ARMCTL_BINARY) + " plot --compare " + a.string() + " " + b.string() +
                  " --out " + out.string() + " > /dev/null"),
            0);
  for (const char* id : {"compare_errors", "compare_torques"}) {
    const std::string gp = slurp(out / (std::string(id) + ".gp"));
    EXPECT_EQ(count_plot_commands(gp), 2) << id;
    EXPECT_NE(gp.find("array logs[2]"), std::string::npos) << id;
    EXPECT_EQ(slurp(out / (std::string(id) + ".png")).substr(1, 3), "PNG") << id;
  }
}

TEST(Figures, LogWithMissingColumnIsExitCode2) {
  const fs::path run = short_run("missing");
  // Drop the last fixed column, tau_cmd2, from the header and every row.
  std::ifstream in(run / "log.csv");
  std::ostringstream kept;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    cells.erase(cells.begin() +
                10);  // t, q1, q2, qd1, qd2, e1, e2, tau1, tau2, tau_cmd1, [tau_cmd2]
    for (std::size_t i = 0; i < cells.size(); ++i) kept << (i ? "," : "") << cells[i];
    kept << "\n";
  }
  in.close();
  std::ofstream(run / "log.csv") << kept.str();
  fs::remove(run / "manifest.json");  // edited by hand: the log reader's own check must catch it
  EXPECT_THROW(io::load_run_dir(run.string()), InputError);
  const fs::path err = run / "stderr.txt";
  EXPECT_EQ(shell(std::string(ARMCTL_BINARY) + " plot " + run.string() + " 2> " + err.string()), 2);
  EXPECT_NE(slurp(err).find("missing column 'tau_cmd2'"), std::string::npos) << slurp(err);
}

TEST(Figures, MissingGnuplotSaysHowToInstallIt) {
  const fs::path run = short_run("nognuplot");
  const fs::path err = run / "stderr.txt";
  EXPECT_EQ(shell("ARMCTL_GNUPLOT=/nonexistent/gnuplot " + std::string(ARMCTL_BINARY) + " plot " +
                  run.string() + " 2> " + err.string()),
            2);
  EXPECT_NE(slurp(err).find("apt-get install gnuplot-nox"), std::string::npos) << slurp(err);
  EXPECT_EQ(shell("PATH=/nonexistent " + std::string(ARMCTL_BINARY) + " plot " + run.string() +
                  " 2> /dev/null"),
            2);
}

TEST(Figures, CompareRejectsDifferentArms) {
  const fs::path a = short_run("arm2");
  const fs::path b = armctl::test::scratch_dir("figures-test-arm1");
  fs::remove_all(b);
  fs::create_directories(b);
  std::ofstream(b / "log.csv") << "t,q1,qd1,e1,tau1,tau_cmd1\n0,0,0,0,0,0\n0.1,0,0,0,0,0\n";
  EXPECT_THROW(app::plot_compare({io::load_run_dir(a.string()), io::load_run_dir(b.string())},
                                 (b / "out").string(), scripts_only()),
               InputError);
}

TEST(Figures, GnuplotQuoting) {
  EXPECT_EQ(io::gnuplot_quote("it's"), "'it''s'");
  EXPECT_THROW(app::parse_figure_format("jpg"), InputError);
}

// Drafts (--every N) thin log.csv itself: every N-th logged row, as documented. Bug caught: the
// thinning applied to the extremum-keeping data file, so `--every` no longer meant logged rows.
TEST(Figures, DraftsReadTheLogItself) {
  const fs::path run = short_run("every");
  app::FigureOptions o;
  o.render = false;
  o.every = 2;
  app::plot_run(io::load_run_dir(run.string()), (run / "figures").string(), o);
  EXPECT_NE(slurp(run / "figures/errors.gp").find("logfile = '../log.csv'"), std::string::npos);
  EXPECT_NE(slurp(run / "figures/errors.gp").find("every_n = 2"), std::string::npos);
  EXPECT_FALSE(fs::exists(run / "figures/errors.csv"));
}

namespace {

// What each curve of a kept script draws, as gnuplot reads it (`set table`, no image): per curve
// the number of points and its lowest and highest y, in the script's order.
struct Drawn {
  std::size_t points = 0;
  double lo = INFINITY, hi = -INFINITY;    // as gnuplot computed them (printed with 17 digits)
  std::set<std::pair<double, double>> xy;  // every point drawn
};
std::vector<Drawn> drawn_curves(const fs::path& dir, const std::string& id,
                                const std::string& logfile,
                                const std::map<std::string, std::string>& replace = {}) {
  std::istringstream gp(slurp(dir / (id + ".gp")));
  std::ofstream probe(dir / "probe.gp");
  probe << "set format xy '%.17g'\n";  // the table's numbers with every digit
  if (!logfile.empty()) probe << "logfile = '" << logfile << "'\n";
  for (std::string line; std::getline(gp, line);)
    probe << (line.rfind("set format", 0) == 0     ? "set format xy '%.17g'"
              : line.rfind("set terminal", 0) == 0 ? "set terminal unknown"
              : line.rfind("set output", 0) == 0   ? "set table 'probe.txt'"
              : replace.count(line)                ? replace.at(line)
                                                   : line)
          << "\n";
  probe << "unset table\n";
  probe.close();
  io::run_gnuplot("probe.gp", dir.string());
  std::vector<Drawn> out;
  std::istringstream table(slurp(dir / "probe.txt"));
  for (std::string line; std::getline(table, line);) {
    if (line.rfind("# Curve title", 0) == 0) continue;
    if (line.rfind("# Curve", 0) == 0) out.emplace_back();
    double x, y;
    if (out.empty() || line.empty() || line[0] == '#' ||
        std::sscanf(line.c_str(), "%lf %lf", &x, &y) != 2)
      continue;
    Drawn& c = out.back();
    ++c.points;
    c.lo = std::min(c.lo, y);
    c.hi = std::max(c.hi, y);
    c.xy.insert({x, y});
  }
  return out;
}

}  // namespace

// Each curve reads its own data block, which keeps that curve's extrema per pixel column: a
// single-sample spike of one curve (tau_cmd2, qdot1 in the velocity figure, vartheta1) is drawn as
// in the whole log.csv, and a curve without one keeps few rows. gnuplot reads both the kept files
// and the whole log (logfile='log.csv'); every curve of every figure must reach the same lowest and
// highest value. Catches a block that keeps only the union's rows thinned again
// (the spike of a curve lost when another curve's extrema were kept instead), a curve pointed at
// another curve's block, and a block whose columns were left empty.
TEST(Figures, EachCurveKeepsItsOwnExtremaPerPixelColumn) {
  const fs::path dir = armctl::test::scratch_dir("figures-test-curve-blocks");
  fs::remove_all(dir);
  const io::Scenario sc =
      io::load_scenario(std::string(ARMCTL_SOURCE_DIR) + "/scenarios/paper.yaml",
                        {"simulation.duration=4", "simulation.log_dt=0.001"});
  io::write_run_dir(dir.string(), sc, app::run_scenario(sc));
  io::RunData run = io::load_run_dir(dir.string());
  simulation::Log spiked(run.log.dof(), run.log.channels(), run.log.has_velocity());
  for (std::size_t r = 0; r < run.log.rows(); ++r) {
    std::vector<double> row(run.log.row_data(r), run.log.row_data(r) + run.log.width());
    if (r == 1234) row[run.log.col_tau_cmd(1)] += 1e4;  // one sample, one curve
    if (r == 2345) row[run.log.col_qdot(0)] -= 50;
    if (r == 3001) row[run.log.col_channel("vartheta")] += 7;
    spiked.append_raw(row);
  }
  run.log = spiked;
  io::write_log_csv(run.log, run.log_path);
  app::FigureOptions o;
  o.render = false;
  o.width = 400;  // 10 rows per bucket: a thinned block is far smaller than the log
  const auto figs = app::plot_run(run, (dir / "figures").string(), o);
  ASSERT_GE(figs.size(), 6u);
  int curves = 0;
  for (const auto& f : figs) {
    SCOPED_TRACE(f.id);
    const auto kept = drawn_curves(dir / "figures", f.id, "");
    const auto full = drawn_curves(dir / "figures", f.id, run.log_path);
    ASSERT_EQ(kept.size(), full.size());
    for (std::size_t k = 0; k < kept.size(); ++k) {
      EXPECT_EQ(kept[k].hi, full[k].hi) << "curve " << k;  // exact: the same samples
      EXPECT_EQ(kept[k].lo, full[k].lo) << "curve " << k;
      // Every point drawn from the blocks is one gnuplot draws from the whole log, to the last
      // bit: a value the block holds ready (q*deg, |e|, qd_dot - qdot) is gnuplot's own.
      const auto stray = std::count_if(kept[k].xy.begin(), kept[k].xy.end(),
                                       [&](const auto& p) { return !full[k].xy.count(p); });
      EXPECT_EQ(stray, 0) << "curve " << k << " of " << kept[k].xy.size();
      if (full[k].points != run.log.rows()) {  // a constant (a bound, the band): sampled
        EXPECT_EQ(kept[k].points, full[k].points) << "curve " << k;
        continue;
      }
      ++curves;
      // first, last, min, max per bucket (and min |x| for |x|), plus the ends and one spike
      EXPECT_LE(kept[k].points, 5u * 400 + 4) << "curve " << k;
    }
  }
  EXPECT_GE(curves, 14);
  const auto torque = drawn_curves(dir / "figures", "torque2", "");
  ASSERT_EQ(torque.size(), 6u);                     // tau2 and tau_cmd2, each with its two bounds
  EXPECT_GT(torque[3].hi, 1e3);                     // the commanded torque's spike is drawn
  EXPECT_LT(torque[0].hi, 1e3);                     // not the applied torque's (the bound)
  EXPECT_LT(torque[0].points, run.log.rows() / 2);  // which is thinned
}

// The same run written as log.csv and as log.npy (output.log_format: npy) gives the same figure
// data byte for byte. Catches a reader of log.npy that loses or reorders a row or a column, a
// value changed on the way, or a figure path that still needs log.csv; and drafts (--every),
// which hand gnuplot log.csv itself, refused with a message for a run that has only log.npy.
TEST(Figures, NpyRunGivesTheSameFigureDataAsCsvRun) {
  const std::string file = std::string(ARMCTL_SOURCE_DIR) + "/scenarios/paper-zero-error.yaml";
  const std::vector<std::string> base = {"simulation.duration=2", "simulation.mode=sampled"};
  std::map<std::string, std::map<std::string, std::string>> data;  // format -> file -> bytes
  for (const std::string format : {"csv", "npy"}) {
    const fs::path dir = armctl::test::scratch_dir("figures-test-format-" + format);
    fs::remove_all(dir);
    auto set = base;
    set.push_back("output.log_format=" + format);
    app::run_into_dir((dir / "run").string(), io::load_scenario(file, set));
    const io::RunData run = io::load_run_dir((dir / "run").string());
    EXPECT_EQ(run.log_is_csv, format == "csv");
    app::FigureOptions o;
    o.render = false;
    app::plot_run(run, (dir / "fig").string(), o);
    for (const auto& e : fs::directory_iterator(dir / "fig"))
      if (e.path().extension() == ".bin") data[format][e.path().filename()] = slurp(e.path());
    if (format == "npy") {
      o.every = 5;
      EXPECT_THROW(app::plot_run(run, (dir / "draft").string(), o), InputError);
    }
  }
  ASSERT_GE(data["csv"].size(), 4u);
  ASSERT_EQ(data["csv"].size(), data["npy"].size());
  for (const auto& [name, bytes] : data["csv"]) EXPECT_TRUE(data["npy"][name] == bytes) << name;
}

// The compare figures read each run's blocks of e_i and tau_i (run<k>.bin, offsets in block_at):
// every curve reaches the lowest and highest value it reaches from the runs' whole log.csv files.
// Catches a block offset or row count of another run or column (e1 read as tau1, run 2 as run 1).
TEST(Figures, CompareCurvesReadTheirOwnBlocks) {
  std::vector<io::RunData> runs;
  std::map<std::string, std::string> whole{
      {"blocks = 1  # 1: logs[k] hold one float64 data block "
       "per column; 0: whole log.csv files",
       "blocks = 0"}};
  for (const char* k : {"1", "2"}) {
    const fs::path dir = armctl::test::scratch_dir(std::string("figures-test-cmp-blocks-") + k);
    fs::remove_all(dir);
    const io::Scenario sc = io::load_scenario(
        std::string(ARMCTL_SOURCE_DIR) +
            (k[0] == '1' ? "/scenarios/paper.yaml" : "/scenarios/paper-zero-error.yaml"),
        {"simulation.duration=2", "simulation.log_dt=0.001"});
    io::write_run_dir(dir.string(), sc, app::run_scenario(sc));
    runs.push_back(io::load_run_dir(dir.string()));
    whole[fmt::format("logs[{0}] = 'run{0}.bin'; names[{0}] = '{1}'", k, runs.back().label)] =
        fmt::format("logs[{0}] = '{1}'; names[{0}] = '{2}'", k, (dir / "log.csv").string(),
                    runs.back().label);
  }
  const fs::path out = armctl::test::scratch_dir("figures-test-cmp-blocks-out");
  fs::remove_all(out);
  app::FigureOptions o;
  o.render = false;
  o.width = 200;  // 10 rows per bucket
  app::plot_compare(runs, out.string(), o);
  for (const char* id : {"compare_errors", "compare_torques"}) {
    SCOPED_TRACE(id);
    const auto kept = drawn_curves(out, id, "");
    const auto full = drawn_curves(out, id, "", whole);
    ASSERT_EQ(kept.size(), full.size());
    ASSERT_GE(kept.size(), 4u);
    int thinned = 0;
    for (std::size_t k = 0; k < kept.size(); ++k) {
      EXPECT_EQ(kept[k].hi, full[k].hi) << "curve " << k;
      EXPECT_EQ(kept[k].lo, full[k].lo) << "curve " << k;
      thinned += kept[k].points < full[k].points;
    }
    EXPECT_GE(thinned, 4) << "each run's e_i or tau_i read from its block, not the whole log";
  }
}

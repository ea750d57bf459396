// The sweep view: `armctl plot SWEEPDIR [--x KEY]` on a merged sweep (results.csv from
// `armctl sweep merge`). Per scenario of the sweep (a design), the empirical CDF of the worst
// joint's max |e| after settle_after and of the settling time, and with --x a scatter of max |e|
// against one swept key. Scenario names and keys come from the table: they reach the scripts only
// as quoted gnuplot strings (io::gnuplot_quote), never as script text.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "armctl/app/figures.hpp"
#include "armctl/app/figures_script.hpp"
#include "armctl/error.hpp"
#include "armctl/io/files.hpp"
#include "armctl/io/gnuplot.hpp"
#include "armctl/io/limits.hpp"

namespace armctl::app {
namespace fs = std::filesystem;
using namespace figures_detail;
using io::gnuplot_quote;

namespace {

struct SweepTable {
  std::string file;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t column(const std::string& name, const std::string& what) const {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end())
      throw InputError(file, "no column '" + io::gnuplot_text(name) + "' (" + what + ")");
    return static_cast<std::size_t>(it - header.begin());
  }
};

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells(1);
  for (char c : line) {
    if (c == ',')
      cells.emplace_back();
    else
      cells.back().push_back(c);
  }
  return cells;
}

SweepTable read_results(const std::string& dir) {
  SweepTable t;
  t.file = (fs::path(dir) / "results.csv").string();
  std::error_code ec;
  if (!fs::is_regular_file(t.file, ec) ||
      fs::file_size(t.file, ec) > io::limit_value(io::kMaxLogBytes))
    throw InputError(t.file, "expected a regular file within the log size limit");
  std::ifstream in(t.file, std::ios::binary);
  std::string line;
  if (!std::getline(in, line)) throw InputError(t.file, "empty: run armctl sweep merge");
  t.header = split_csv(line);
  for (long n = 2; std::getline(in, line); ++n) {
    t.rows.push_back(split_csv(line));
    if (t.rows.back().size() != t.header.size())
      throw InputError(t.file, fmt::format("line {}: {} cells, the header has {}", n,
                                           t.rows.back().size(), t.header.size()));
  }
  if (t.rows.empty()) throw InputError(t.file, "no rows: run armctl sweep merge");
  return t;
}

double cell(const std::string& s) {  // empty or not a number: NaN (a run that never settled)
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return !s.empty() && *end == '\0' && std::isfinite(v) ? v : std::nan("");
}

// Scenario names in the order they first appear, and each row's group.
std::vector<std::string> groups_of(const SweepTable& t, std::vector<int>& group) {
  const std::size_t c = t.column("scenario", "a merged sweep's results.csv has one");
  std::vector<std::string> names;
  for (const auto& r : t.rows) {
    auto it = std::find(names.begin(), names.end(), r[c]);
    if (it == names.end()) it = names.insert(names.end(), r[c]);
    group.push_back(static_cast<int>(it - names.begin()));
  }
  return names;
}

// One gnuplot data block per group (blank-line pairs between): "x y" lines.
void write_blocks(const std::string& path, const std::vector<std::vector<std::string>>& blocks) {
  io::write_file_atomically(path, [&](std::ostream& o) {
    for (const auto& b : blocks) {
      for (const auto& l : b) o << l << '\n';
      o << (b.empty() ? "NaN NaN\n" : "") << "\n\n";
    }
  });
}

// The CDF of one column per group over all its rows: runs with no value keep it below 1.
bool write_cdf(const SweepTable& t, const std::vector<int>& group, std::size_t ngroups,
               std::size_t col, const std::string& path) {
  std::vector<std::vector<double>> v(ngroups);
  std::vector<double> n(ngroups, 0);
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    ++n[group[i]];
    if (const double x = cell(t.rows[i][col]); std::isfinite(x)) v[group[i]].push_back(x);
  }
  std::vector<std::vector<std::string>> blocks(ngroups);
  bool any = false;
  for (std::size_t g = 0; g < ngroups; ++g) {
    std::sort(v[g].begin(), v[g].end());
    if (!v[g].empty()) blocks[g].push_back(fmt_num(v[g][0]) + " 0"), any = true;
    for (std::size_t k = 0; k < v[g].size(); ++k)
      blocks[g].push_back(fmt_num(v[g][k]) + " " + fmt_num((k + 1) / n[g]));
  }
  write_blocks(path, blocks);
  return any;
}

std::string curves(const std::string& file, const std::vector<std::string>& names,
                   const std::string& style, const std::string& extra = "") {
  std::string s = "plot ";
  for (std::size_t g = 0; g < names.size(); ++g)
    s += fmt::format("{}{} index {} using 1:2 with {} ls {}{} title {}", g ? ", \\\n     " : "",
                     gnuplot_quote(file), g, style, ls(static_cast<int>(g)), extra,
                     gnuplot_quote(names[g]));
  return s + "\n";
}

std::string cdf_panel(const std::string& file, bool any, const std::vector<std::string>& names,
                      const std::string& title, const std::string& xlabel, bool logx) {
  std::string s = fmt::format("set title {}\nset xlabel {}\nset ylabel 'fraction of runs'\n",
                              gnuplot_quote(title), gnuplot_quote(xlabel));
  s += std::string(logx ? "set logscale x\nset format x '%.0e'\n"
                        : "unset logscale x\nset format x '%g'\n") +
       "set yrange [0:1.02]\nset key inside bottom right\n";
  if (!any)
    return s +
           "set xrange [0:1]\nset label 1 'no run has a value' at graph 0.5, graph 0.5 "
           "center\nplot 2 notitle\nunset label 1\n";
  return s + curves(file, names, "steps");
}

}  // namespace

std::vector<Figure> plot_sweep(const std::string& sweep_dir, const std::string& out_dir,
                               const FigureOptions& o, const std::string& x_key) {
  const SweepTable t = read_results(sweep_dir);
  std::vector<int> group;
  const std::vector<std::string> names = groups_of(t, group);
  const std::size_t ce = t.column("max_abs_e_after", "written by armctl sweep merge");
  const std::size_t cs = t.column("settling_time", "written by armctl sweep merge");
  const std::size_t cx = x_key.empty() ? 0 : t.column(x_key, "--x names a column of the table");
  if (o.render) io::find_gnuplot();  // fail before writing anything
  io::ensure_directory(out_dir);
  const bool any_e = write_cdf(t, group, names.size(), ce, out_dir + "/sweep_cdf_e.dat");
  const bool any_s = write_cdf(t, group, names.size(), cs, out_dir + "/sweep_cdf_settle.dat");
  Script cdf{"sweep_cdf", "", "", "", 1, 2, 2};
  cdf.caption =
      "empirical CDF per scenario of the sweep: worst joint's max |e| after "
      "settle_after, and settling time (runs that never settle keep a curve below 1)";
  cdf.hint = "The data: sweep_cdf_e.dat, sweep_cdf_settle.dat (from results.csv)";
  const std::string data_format =  // the .dat blocks: "x y" lines, no header
      "set datafile separator whitespace\nset datafile nocolumnheaders\n";
  cdf.body = data_format + multiplot(cdf, "Sweep: distribution over the samples") +
             cdf_panel("sweep_cdf_e.dat", any_e, names, "max |e| after settle_after",
                       "max |e| [rad]", true) +
             cdf_panel("sweep_cdf_settle.dat", any_s, names, "settling time", "t [s]", false) +
             "unset multiplot\n";
  std::vector<Script> scripts{cdf};
  if (!x_key.empty()) {
    std::vector<std::vector<std::string>> blocks(names.size());
    bool any = false;
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      const double x = cell(t.rows[i][cx]), y = cell(t.rows[i][ce]);
      if (std::isfinite(x) && std::isfinite(y) && y > 0)
        blocks[group[i]].push_back(fmt_num(x) + " " + fmt_num(y)), any = true;
    }
    if (!any)
      throw InputError(t.file, "no row has numbers in both '" + io::gnuplot_text(x_key) +
                                   "' and max_abs_e_after");
    write_blocks(out_dir + "/sweep_scatter.dat", blocks);
    Script sc{"sweep_scatter", "", "", "", 1, 1, 1};
    sc.caption = "worst joint's max |e| after settle_after against a swept key, per scenario";
    sc.hint = "The data: sweep_scatter.dat (from results.csv)";
    sc.body =
        data_format +
        fmt::format(
            "set title 'max |e| after settle_after against a swept key'\nset xlabel {}\nset ylabel "
            "'max |e| [rad]'\nset logscale y\nset format y '%.0e'\n",
            gnuplot_quote(x_key));
    sc.body += curves("sweep_scatter.dat", names, "points", " pt 7 ps 0.5");
    scripts.push_back(sc);
  }
  return render(scripts, out_dir, o, t.file, "");
}

}  // namespace armctl::app

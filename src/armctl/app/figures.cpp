#include "armctl/app/figures.hpp"
#include "armctl/app/figures_data.hpp"
#include "armctl/app/figures_script.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <limits>
#include <numbers>
#include <regex>
#include <sstream>
#include <thread>

#include <unistd.h>

#include <fmt/format.h>

#include "armctl/error.hpp"
#include "armctl/io/files.hpp"
#include "armctl/io/gnuplot.hpp"
#include "armctl/version.hpp"

namespace armctl::app {

using io::ensure_directory;
using io::find_gnuplot;
using io::gnuplot_quote;
using io::run_gnuplot;
using io::write_file_atomically;

namespace fs = std::filesystem;

FigureFormat parse_figure_format(const std::string& name) {
  if (auto f = enum_value(kFigureFormatNames, name)) return *f;
  throw InputError("--format", "expected png, svg or pdf, got '" + name + "'");
}

namespace figures_detail {

// Colour-blind-safe palette (Okabe-Ito) for joints / runs, styles 1-8; 20 = desired, 21 = bounds,
// 22 = marker. `alpha` (hex "00".."ff", transparency) makes the run colours see-through.
constexpr const char* kPalette[] = {"0072b2", "d55e00", "009e73", "cc79a7",
                                    "e69f00", "56b4e9", "000000", "f0e442"};
std::string palette_styles(const std::string& alpha = "") {
  std::string out;
  for (int k = 0; k < 8; ++k)
    out += fmt::format("set style line {} lc rgb '#{}{}' lw 1.5\n", k + 1, alpha, kPalette[k]);
  return out;
}
constexpr const char* kMarkStyles = R"(set style line 20 lc rgb '#000000' lw 2 dt 2
set style line 21 lc rgb '#c00000' lw 1.5 dt 2
set style line 22 lc rgb '#606060' lw 1 dt 3
set style line 23 lc rgb '#a8a8a8' lw 1
)";

std::string ls(int k) { return std::to_string(k % 8 + 1); }  // k from 0

std::string terminal(const FigureOptions& o, const Script& s) {
  const int h = s.height ? s.height : std::max(800, s.rows * o.row_height + 100);
  const int w = s.width ? s.width : o.width;
  switch (o.format) {
    case FigureFormat::png:
      return fmt::format("set terminal pngcairo size {},{} noenhanced font 'Sans,{}'", w, h,
                         o.font_size);
    case FigureFormat::svg:
      return fmt::format(
          "set terminal svg size {},{} dynamic noenhanced font 'Sans,{}' "
          "background rgb 'white'",
          w, h, o.font_size);
    case FigureFormat::pdf:
      return fmt::format("set terminal pdfcairo size {:.2f}in,{:.2f}in noenhanced font 'Sans,{}'",
                         w / 100.0, h / 100.0, o.font_size);
  }
  return {};
}

std::string rel(const std::string& path, const std::string& from_dir) {
  return fs::relative(fs::absolute(path), fs::absolute(from_dir)).generic_string();
}

const std::string& csv_log_path(const RunData& run) {
  if (!run.log_is_csv)
    throw InputError(run.log_path,
                     "--every needs the run's log.csv (this run wrote log.npy only: "
                     "run it again with --log-format csv or both)");
  return run.log_path;
}

// Header, variables a user may override with -e, terminal, styles, multiplot layout.
std::string preamble(const Script& s, const FigureOptions& o, const std::string& source,
                     const std::string& data_vars) {
  const std::string img = s.id + "." + extension(o.format);
  std::string out = fmt::format(
      "# {}: {}{}\n"
      "# Made by armctl {} ({}) from {}.\n"
      "# Restyle freely, then re-run from this directory:  gnuplot {}.gp   (writes {})\n"
      "# {}\n",
      s.id, io::gnuplot_text(s.caption), s.paper_ref.empty() ? "" : " (paper " + s.paper_ref + ")",
      kVersion, kGitRevision, io::gnuplot_text(source), s.id, img,
      s.hint.empty()
          ? fmt::format("Another run, another name:  gnuplot -e \"logfile='../other/log.csv'; "
                        "outfile='x.{}'\" {}.gp",
                        extension(o.format), s.id)
          : io::gnuplot_text(s.hint));
  out += data_vars;
  out += fmt::format("if (!exists(\"outfile\")) outfile = {}\n", gnuplot_quote(img));
  out += fmt::format("if (!exists(\"every_n\")) every_n = {}  # plot every n-th row\n", o.every);
  out += "set datafile separator ','\nset datafile columnheaders\n";
  out += terminal(o, s) + "\nset output outfile\n";
  out += palette_styles() + kMarkStyles;
  out +=
      "set grid\nset key below horizontal height 1.5 samplen 3 width -1\nset offsets 0, 0, graph "
      "0.06, graph 0.06\nset xlabel 't [s]'\ndeg = 180/pi\n";
  return out;
}

std::string multiplot(const Script& s, const std::string& title) {
  return fmt::format("set multiplot layout {},{} title {}\n", s.rows, s.cols, gnuplot_quote(title));
}

std::string fmt_num(double x) { return fmt::format("{:.10g}", x); }

// The settle band line(s) and the settle_after marker, for the panel being set up.
std::string settle_marks(const std::optional<double>& after) {
  if (!after) return {};
  return fmt::format(
      "set arrow 1 from {0}, graph 0 to {0}, graph 1 nohead ls 22\n"
      "set label 1 'settle_after = {0} s' at {0}, graph 0.06 offset 0.5,0 tc rgb '#606060'\n",
      fmt_num(*after));
}
constexpr const char* kUnsetMarks = "unset arrow 1\nunset label 1\n";

std::string channel_caption(const std::string& name) {
  if (name == "vartheta")
    return "filter state vartheta of (11), the controller's velocity surrogate";
  if (name == "theta_hat") return "parameter estimates theta_hat against the true values";
  return "controller signal '" + name + "'";
}

const std::string L = "logfile";

// The true error rate qd_dot_i - qdot_i (i from 0) as a series whose extrema the data file keeps.
Series error_rate(const RunData& r, int i) {
  return {fmt::format("qd_dot{}", i + 1),
          [log = &r.log, a = r.log.col_qd_dot(i), b = r.log.col_qdot(i)](std::size_t k) {
            return log->at(k, a) - log->at(k, b);
          }};
}

// Fig. 4: positions against desired, one panel per joint, degrees.
Script positions_script(const RunData& r) {
  const int n = r.log.dof();
  Script s{"positions", "joint positions q against desired qd [deg]", "Fig. 4", "", n, 1, 0};
  s.body = multiplot(s, "Joint positions, run " + r.label);
  for (int i = 1; i <= n; ++i) {
    s.body += fmt::format(
        "set title 'Joint {0}'\nset ylabel 'q{0} [deg]'\n"
        "plot {1} using 't':(column('q{0}')*deg) with lines ls {2} title 'q{0} (actual)', \\\n"
        "     {1} using 't':(column('qd{0}')*deg) with lines ls 20 title 'qd{0} (desired)'\n",
        i, L, ls(i - 1));
    ++s.panels;
  }
  return s;
}

// Fig. 5: errors; per joint a linear panel and |e| on a log scale with the band.
Script errors_script(const RunData& r) {
  const int n = r.log.dof();
  Script s{"errors",
           "tracking errors e = qd - q [rad] per joint: linear (left) and |e| on a log scale with "
           "the settle "
           "band (right)",
           "Fig. 5",
           "",
           n,
           2,
           0};
  s.body = multiplot(s, "Tracking errors, run " + r.label);
  const std::string b = r.settle_band ? fmt_num(*r.settle_band) : "";
  for (int i = 1; i <= n; ++i) {
    s.body += fmt::format(
        "set title 'Joint {0}: e{0}'\nset ylabel 'e{0} [rad]'\n"
        "plot {1} using 't':'e{0}' with lines ls {2} title 'e{0}'",
        i, L, ls(i - 1));
    if (r.settle_band)
      s.body += fmt::format(
          ", \\\n     {0} with lines ls 21 title 'settle band ±{0} rad', -{0} with lines ls 21 "
          "notitle",
          b);
    s.body += fmt::format(
        "\nset title 'Joint {0}: |e{0}|, log scale'\nset ylabel '|e{0}| [rad]'\n"
        "set logscale y\nset format y '%.0e'\nset yrange [1e-9<*:*]\n{3}"
        "plot {1} using 't':(abs(column('e{0}'))) with lines ls {2} title '|e{0}|'",
        i, L, ls(i - 1), settle_marks(r.settle_after));
    if (r.settle_band)
      s.body += fmt::format(", \\\n     {0} with lines ls 21 title 'settle band {0} rad'", b);
    s.body +=
        std::string("\n") + kUnsetMarks + "unset logscale y\nset format y '% h'\nset autoscale y\n";
    s.panels += 2;
  }
  return s;
}

// Figs. 6-7: applied and commanded torque of joint i (1-based) with the bounds.
Script torque_script(const RunData& r, int i) {
  Script s{fmt::format("torque{}", i),
           fmt::format("joint {} torque: applied tau{} (after saturation (16)) and commanded "
                       "tau_cmd{} [N m], bounds dashed",
                       i, i, i),
           i <= 2 ? fmt::format("Fig. {}", 5 + i) : "",
           "",
           2,
           1,
           0};
  s.body = multiplot(s, fmt::format("Joint {} torque, run {}", i, r.label));
  std::string bounds;
  if (!r.tau_max.empty()) {
    const std::string tm = fmt_num(r.tau_max[i - 1]);
    bounds = fmt::format(
        ", \\\n     {0} with lines ls 21 title 'bounds ±{0} N m', -{0} with lines ls 21 notitle",
        tm);
    s.body += fmt::format("set yrange [-1.25*{0}:1.25*{0}]\n", tm);
  }
  s.body += fmt::format(
      "set title 'Applied torque tau{0}'\nset ylabel 'tau{0} [N m]'\n"
      "plot {1} using 't':'tau{0}' with lines ls {2} title 'tau{0} (applied)'{3}\n"
      "set autoscale y\n"
      "set title 'Commanded torque tau_cmd{0} (before saturation)'\nset ylabel 'tau_cmd{0} [N m]'\n"
      "plot {1} using 't':'tau_cmd{0}' with lines ls {4} title 'tau_cmd{0} (commanded)'{3}\n",
      i, L, ls(i - 1), bounds, ls(i + 1));
  s.panels = 2;
  return s;
}

std::string param_unit(const std::string& name);

// Fig. 8 (theta_hat, against the true values) and every other controller channel.
Script channel_script(const RunData& r, const control::Channel& ch) {
  const bool estimates = ch.name == "theta_hat";
  const bool truth = estimates && static_cast<int>(r.theta_true.size()) == ch.size;
  Script s{ch.name, channel_caption(ch.name), estimates ? "Fig. 8" : "", "", 1, 1, 0};
  // One panel per component: stacked up to 4, else two columns.
  s.cols = estimates || ch.size > 4 ? 2 : 1;
  if (ch.size == 1) s.cols = 1;
  s.rows = (ch.size + s.cols - 1) / s.cols;
  s.body =
      multiplot(s, (estimates ? std::string("Parameter estimates") : channel_caption(ch.name)) +
                       ", run " + r.label);
  for (int k = 1; k <= ch.size; ++k) {
    const std::string col = ch.name + std::to_string(k);
    const std::string what = estimates && k <= static_cast<int>(r.theta_names.size())
                                 ? " = " + r.theta_names[k - 1]
                                 : "";
    const std::string unit = estimates && k <= static_cast<int>(r.theta_names.size())
                                 ? param_unit(r.theta_names[k - 1])
                                 : "";
    s.body += fmt::format(
        "set title {}\nset ylabel {}\n", gnuplot_quote(col + what),
        gnuplot_quote(estimates ? "estimate [" + (unit.empty() ? "SI" : unit) + "]" : col));
    s.body +=
        fmt::format("plot {} using 't':'{}' with lines ls {} title '{}'", L, col, ls(k - 1), col);
    if (truth)
      s.body += fmt::format(", \\\n     {} with lines ls 20 title 'true value {:.4g}'",
                            fmt_num(r.theta_true[k - 1]), r.theta_true[k - 1]);
    s.body += "\n";
    ++s.panels;
  }
  return s;
}

// The true error rate e' = qd_dot - qdot (ground truth the controller never sees) against the
// controller's velocity surrogate scaled to rad/s, one panel per joint. The paper has no such figure.
Script velocity_script(const RunData& r) {
  const int n = r.log.dof();
  const auto& vs = *r.velocity_surrogate;
  Script s{"velocity",
           "true error rate e' = qd_dot - qdot [rad/s] (simulation ground truth) against the "
           "controller's velocity surrogate " +
               vs.meaning,
           "",
           "",
           n,
           1,
           0};
  s.body = multiplot(s, "Velocity estimation, run " + r.label);
  for (int i = 1; i <= n; ++i) {
    s.series.push_back(error_rate(r, i - 1));
    const std::string scale = fmt_num(vs.scale(i - 1));
    s.body += fmt::format(
        "set title 'Joint {0}'\nset ylabel 'rad/s'\n"
        "plot {1} using 't':(column('qd_dot{0}')-column('qdot{0}')) with lines ls 20 title \"e'{0} "
        "(true)\", \\\n"
        "     {1} using 't':({3}*column('{2}{0}')) with lines ls {4} title {5}\n",
        i, L, vs.channel, scale, ls(i - 1),
        gnuplot_quote(fmt::format("{} * {}{} (surrogate)", scale, vs.channel, i)));
    ++s.panels;
  }
  return s;
}

// ---- Small multiples for arms with many joints (or many parameters) ----
// One panel per row with a shared time axis: tic labels and the t label on the bottom row only,
// one legend above the panels (every panel draws the same roles in the same styles), and an
// optional narrow zoom column on the right. Panels are placed by screen margins, not by
// `multiplot layout`, so the main and zoom columns can differ in width.

Stack stack_of(int rows, const FigureOptions& o, bool zoom) { return {rows, zoom, o.panel_height}; }

// A panel placed by its edges (screen fractions); tic labels and t label on the bottom row only.
std::string margins_at(double l, double r, double t, double b) {
  return fmt::format(
      "set lmargin at screen {:.4f}; set rmargin at screen {:.4f}; set tmargin at screen {:.4f}; "
      "set bmargin at screen {:.4f}\n",
      l, r, t, b);
}
std::string time_axis(bool bottom) {
  return bottom ? "set format x '% h'\nset xlabel 't [s]'\n" : "set format x ''\nunset xlabel\n";
}

// Margins (and x tics) for the panel in row `row`, column 0 (main) or 1 (zoom).
std::string panel_at(const Stack& st, int row, int col) {
  const double H = st.height();
  const double top = 1 - kHeadPx / H, bottom = kFootPx / H, h = (top - bottom) / st.rows;
  const double l = col == 0 ? 0.09 : 0.77, r = col == 0 ? (st.zoom ? 0.73 : 0.98) : 0.98;
  return margins_at(l, r, top - row * h - 7 / H, top - (row + 1) * h + 7 / H) +
         time_axis(row == st.rows - 1);
}

// Before the first panel: title, the legend above the panels; after it the legend is dropped.
std::string stack_begin(const Stack& st, const std::string& title) {
  return fmt::format(
      "set multiplot title {}\nunset title\nset offsets 0, 0, graph 0.08, graph 0.08\n"
      "set key at screen 0.5, screen {:.4f} center center horizontal noautotitle samplen 3 width "
      "1\n"
      "set style textbox opaque noborder\n",
      gnuplot_quote(title), 1 - 52.0 / st.height());
}

// A joint's label inside the top-left corner of its panel.
std::string panel_label(const std::string& text) {
  return fmt::format(
      "set label 3 {} at graph 0.005, graph 0.88 left front boxed tc rgb '#404040'\n",
      gnuplot_quote(text));
}

Script stack_script(std::string id, std::string caption, std::string ref, const Stack& st) {
  Script s{std::move(id), std::move(caption), std::move(ref), "", st.rows, 1, 0};
  s.height = st.height();
  return s;
}

// Fig. 4 for n joints.
Script positions_stack(const RunData& r, const FigureOptions& o) {
  const int n = r.log.dof();
  const Stack st = stack_of(n, o);
  Script s = stack_script(
      "positions", "joint positions q against desired qd [deg], one panel per joint", "Fig. 4", st);
  s.body = stack_begin(st, "Joint positions, run " + r.label);
  for (int i = 1; i <= n; ++i) {
    s.body +=
        panel_at(st, i - 1) + panel_label(fmt::format("joint {}", i)) +
        fmt::format(
            "set ylabel 'q{0} [deg]'\n"
            "plot {1} using 't':(column('q{0}')*deg) with lines ls 1 title 'q (actual)', \\\n"
            "     {1} using 't':(column('qd{0}')*deg) with lines ls 20 title 'qd (desired)'\n",
            i, L) +
        (i == 1 ? kKeyOff : "");
    ++s.panels;
  }
  return s;
}

// Fig. 5 for n joints: |e_i| on a log scale with the band and settle_after, one panel per joint.
Script errors_stack(const RunData& r, const FigureOptions& o) {
  const int n = r.log.dof();
  const Stack st = stack_of(n, o);
  Script s = stack_script(
      "errors",
      "tracking errors |e_i| = |qd_i - q_i| [rad] on a log scale, one panel per joint, with the "
      "settle band",
      "Fig. 5", st);
  s.body = stack_begin(st, "Tracking errors, run " + r.label);
  s.body += "set logscale y\nset format y '%.0e'\nset yrange [1e-9<*:*]\nset ytics 100\n" +
            settle_marks(r.settle_after);
  for (int i = 1; i <= n; ++i) {
    s.body += panel_at(st, i - 1) + panel_label(fmt::format("joint {}", i)) +
              fmt::format(
                  "set ylabel '|e{0}| [rad]'\nplot {1} using 't':(abs(column('e{0}'))) with lines "
                  "ls 1 title '|e_i|'",
                  i, L);
    if (r.settle_band)
      s.body += fmt::format(", \\\n     {0} with lines ls 21 title 'settle band {0} rad'",
                            fmt_num(*r.settle_band));
    s.body += std::string("\n") + (i == 1 ? kKeyOff : "");
    if (i == 1) s.body += "unset label 1\n";  // the settle_after text once
    ++s.panels;
  }
  return s;
}

// Where the applied torque switches most: for each joint, the window of `width` logged rows with
// the most reversals of sign of tau_i's increments larger than 2 % of its scale (tau_max_i, else its
// peak). A window in which one joint reverses at least every 5th row counts as chattering; then the
// torque figure gets a zoom column on it (at full scale a chattering torque is a solid band).
struct ChatterWindow {
  double t0 = 0, t1 = 0;
  int reversals = 0, joint = 0;  // joint from 1
};

std::size_t chatter_rows(std::size_t rows) { return std::min<std::size_t>(100, rows / 10); }

std::optional<ChatterWindow> chatter_window(const RunData& r) {
  const auto& log = r.log;
  const std::size_t rows = log.rows();
  const std::size_t width = chatter_rows(rows);
  if (width < 50) return std::nullopt;  // under 500 logged rows: too coarse to tell switching
  std::optional<ChatterWindow> best;
  std::vector<int> rev(rows, 0);
  for (int i = 0; i < log.dof(); ++i) {
    const int c = log.col_tau(i);
    double scale = i < static_cast<int>(r.tau_max.size()) ? r.tau_max[i] : 0.0;
    if (!(scale > 0))
      for (std::size_t k = 0; k < rows; ++k) scale = std::max(scale, std::abs(log.at(k, c)));
    std::fill(rev.begin(), rev.end(), 0);
    for (std::size_t k = 1; k + 1 < rows; ++k) {
      const double d1 = log.at(k, c) - log.at(k - 1, c), d2 = log.at(k + 1, c) - log.at(k, c);
      rev[k] = d1 * d2 < 0 && std::min(std::abs(d1), std::abs(d2)) > 0.02 * scale;
    }
    int count = 0;
    for (std::size_t k = 0; k < rows; ++k) {
      count += rev[k] - (k >= width ? rev[k - width] : 0);
      if (k + 1 >= width && count * 5 >= static_cast<int>(width) &&
          (!best || count > best->reversals))
        best = ChatterWindow{log.t(k + 1 - width), log.t(k), count, i + 1};
    }
  }
  return best;
}

// Figs. 6-7 for n joints: applied torque (commanded in grey behind it) with the bounds, one panel
// per joint; a zoom column on the window where the torque chatters most.
Script torques_stack(const RunData& r, const FigureOptions& o) {
  const int n = r.log.dof();
  const auto zoom = chatter_window(r);
  const Stack st = stack_of(n, o, zoom.has_value());
  std::string caption =
      "applied torque tau_i (after saturation (16)) and commanded tau_cmd_i (grey) [N m], one "
      "panel "
      "per joint, bounds +-tau_max dashed";
  if (zoom)
    caption += fmt::format(
        "; right: zoom on t = {:.4g}..{:.4g} s, where the torque switches most (joint {}: {} "
        "reversals in {} logged rows)",
        zoom->t0, zoom->t1, zoom->joint, zoom->reversals, chatter_rows(r.log.rows()));
  Script s = stack_script("torques", caption, "Figs. 6-7", st);
  s.cols = zoom ? 2 : 1;
  if (zoom) s.keep_all.emplace_back(zoom->t0, zoom->t1);  // the zoom panel draws every row
  if (zoom)
    s.body += fmt::format(
        "if (!exists(\"zoom_t0\")) zoom_t0 = {}\nif (!exists(\"zoom_t1\")) zoom_t1 = {}\n",
        fmt_num(zoom->t0), fmt_num(zoom->t1));
  s.body += stack_begin(st, "Joint torques, run " + r.label);
  for (int i = 1; i <= n; ++i) {
    std::string plot = fmt::format(
        "plot {0} using 't':'tau_cmd{1}' with lines ls 23 title 'tau_cmd (commanded)', \\\n"
        "     {0} using 't':'tau{1}' with lines ls 1 title 'tau (applied)'",
        L, i);
    std::string range = "set autoscale y\n";
    if (!r.tau_max.empty()) {
      const std::string tm = fmt_num(r.tau_max[i - 1]);
      plot += fmt::format(
          ", \\\n     {0} with lines ls 21 title 'bounds +-tau_max', -{0} with lines ls 21 notitle",
          tm);
      range = fmt::format("set yrange [-1.25*{0}:1.25*{0}]\n", tm);
    }
    s.body +=
        panel_at(st, i - 1) + range + panel_label(fmt::format("joint {}", i)) +
        fmt::format("unset title\nset ylabel 'tau{} [N m]'\nset autoscale x\nset xtics autofreq\n",
                    i) +
        plot + "\n" + (i == 1 ? kKeyOff : "");
    ++s.panels;
    if (!zoom) continue;
    s.body += panel_at(st, i - 1, 1) +
              "unset label 3\nunset ylabel\nset xrange [zoom_t0:zoom_t1]\nset xtics 0.5 * (zoom_t1 "
              "- zoom_t0)\n" +
              (i == 1 ? "set title 'zoom: most switching' offset 0,-0.6\n" : "unset title\n") +
              plot + "\n";
    ++s.panels;
  }
  s.body += "unset title\n";
  return s;
}

// The velocity figure for n joints.
Script velocity_stack(const RunData& r, const FigureOptions& o) {
  const int n = r.log.dof();
  const auto& vs = *r.velocity_surrogate;
  const Stack st = stack_of(n, o);
  Script s = stack_script(
      "velocity",
      "true error rate e' = qd_dot - qdot [rad/s] (simulation ground truth) against the "
      "controller's velocity surrogate " +
          vs.meaning + ", one panel per joint",
      "", st);
  s.body = stack_begin(st, "Velocity estimation, run " + r.label);
  for (int i = 1; i <= n; ++i) {
    s.series.push_back(error_rate(r, i - 1));
    const std::string scale = fmt_num(vs.scale(i - 1));
    s.body += panel_at(st, i - 1) +
              panel_label(fmt::format("joint {}: surrogate = {} * {}{}", i, scale, vs.channel, i)) +
              fmt::format(
                  "set ylabel 'rad/s'\n"
                  "plot {0} using 't':(column('qd_dot{1}')-column('qdot{1}')) with lines ls 20 "
                  "title \"e' (true)\", \\\n"
                  "     {0} using 't':({2}*column('{3}{1}')) with lines ls 1 title 'scale_i * "
                  "{3}_i (surrogate)'\n",
                  L, i, scale, vs.channel) +
              (i == 1 ? kKeyOff : "");
    ++s.panels;
  }
  return s;
}

// A controller channel with many components (e.g. vartheta of a 7-joint arm), one per row.
Script channel_stack(const RunData& r, const control::Channel& ch, const FigureOptions& o) {
  const Stack st = stack_of(ch.size, o);
  Script s = stack_script(ch.name, channel_caption(ch.name) + ", one panel per component", "", st);
  s.body = stack_begin(st, channel_caption(ch.name) + ", run " + r.label) + kKeyOff;
  for (int k = 1; k <= ch.size; ++k) {
    s.body +=
        panel_at(st, k - 1) +
        fmt::format("set ylabel '{0}{1}'\nplot {2} using 't':'{0}{1}' with lines ls 1 notitle\n",
                    ch.name, k, L);
    ++s.panels;
  }
  return s;
}

// The SI unit of a parameter from its name, as the arms name them: a serial chain's m1 [kg],
// m1*cx1 [kg m], Ixx1 and Ia1 [kg m^2], fv1 [N m s/rad], fc1 [N m] (revolute joints); the 2-link
// arm's products such as "m2 lc2^2 + I2" or "m1 lc1 + m2 l1", fd1 [N m s/rad]. A base parameter
// combination has the unit of its leading term. "" when the name is not understood.
std::string param_unit(const std::string& name) {
  const std::string lead = name.substr(0, std::min(name.find(" + "), name.find(" - ")));
  int mass = 0, length = 0;
  std::size_t pos = 0;
  while (pos < lead.size()) {
    const std::size_t end = std::min(lead.find(' ', pos), lead.find('*', pos));
    std::string f = lead.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    pos = end == std::string::npos ? lead.size() : end + 1;
    if (f.empty()) continue;
    int power = 1;
    if (const auto caret = f.find('^'); caret != std::string::npos) {
      power = std::atoi(f.c_str() + caret + 1);
      f.resize(caret);
    }
    std::size_t digits = f.size();
    while (digits > 0 && std::isdigit(static_cast<unsigned char>(f[digits - 1]))) --digits;
    const std::string stem = f.substr(0, digits);
    if (digits == f.size() || digits == 0) return "";  // every factor ends in its link number
    if (lead == f && (stem == "fv" || stem == "fd")) return "N m s/rad";
    if (lead == f && stem == "fc") return "N m";
    if (stem == "m")
      mass += power;
    else if (stem == "l" || stem == "lc" || stem == "cx" || stem == "cy" || stem == "cz")
      length += power;
    else if (stem == "Ia" || (stem.size() == 3 && stem[0] == 'I') || stem == "I")
      mass += 1, length += 2;
    else
      return "";
  }
  if (mass == 0 && length == 0) return "";
  std::string u = mass ? (mass == 1 ? "kg" : fmt::format("kg^{}", mass)) : "";
  if (length)
    u += (u.empty() ? "" : " ") + (length == 1 ? std::string("m") : fmt::format("m^{}", length));
  return u;
}

// Above this many parameters the estimate figure shows the error norm and a selection.
constexpr int kMaxParamPanels = 8;
constexpr int kSelectedParams = 6;

// The parameters drawn: the largest |theta_i| (true values, else the final estimates).
std::vector<int> selected_params(const RunData& r, const control::Channel& ch, bool truth) {
  const int col = r.log.col_channel(ch.name);
  std::vector<std::pair<double, int>> mag;
  for (int k = 0; k < ch.size; ++k)
    mag.emplace_back(std::abs(truth ? r.theta_true[k] : r.log.at(r.log.rows() - 1, col + k)), k);
  std::stable_sort(mag.begin(), mag.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<int> out;
  for (int j = 0; j < std::min<int>(kSelectedParams, ch.size); ++j) out.push_back(mag[j].second);
  return out;
}

// The selected parameters' panels below the norm: theta_hat_k over time with its true value.
void append_param_panels(Script& s, const Stack& st, const RunData& r, const control::Channel& ch,
                         const std::vector<int>& chosen, bool truth) {
  for (std::size_t j = 0; j < chosen.size(); ++j) {
    const int k = chosen[j] + 1;
    const std::string name =
        k <= static_cast<int>(r.theta_names.size()) ? r.theta_names[k - 1] : "";
    const std::string unit = param_unit(name);
    std::string label = fmt::format("{}{}{}", ch.name, k, name.empty() ? "" : " = " + name);
    if (label.size() > 110) label = label.substr(0, 107) + "...";
    s.body +=
        panel_at(st, static_cast<int>(j) + 1) + panel_label(label) +
        fmt::format("set ylabel {}\nplot {} using 't':'{}{}' with lines ls 2 notitle",
                    gnuplot_quote(fmt::format("[{}]", unit.empty() ? "SI" : unit)), L, ch.name, k);
    if (truth)
      s.body += fmt::format(", \\\n     {} with lines ls 20 notitle", fmt_num(r.theta_true[k - 1]));
    s.body += "\n";
    ++s.panels;
  }
}

// Fig. 8 for many parameters: ||theta - theta_hat|| over time (with ||theta||, its value at
// theta_hat = 0), then the largest parameters with their true values and units.
Script params_stack(const RunData& r, const control::Channel& ch, const FigureOptions& o) {
  const bool truth = static_cast<int>(r.theta_true.size()) == ch.size;
  const auto chosen = selected_params(r, ch, truth);
  const Stack st = stack_of(1 + static_cast<int>(chosen.size()), o);
  Script s =
      stack_script(ch.name,
                   fmt::format("parameter estimates: {} over time, then the {} parameters of "
                               "largest |{}| of {} with their "
                               "true values",
                               truth ? "||theta - theta_hat|| (mixed SI units)" : "||theta_hat||",
                               chosen.size(), truth ? "theta_i" : "final theta_hat_i", ch.size),
                   "Fig. 8", st);
  std::string norm, ref;
  double ref_value = 0;
  for (int k = 1; k <= ch.size; ++k) {
    const std::string c = fmt::format("column('{}{}')", ch.name, k);
    norm += (k > 1 ? "+" : "") +
            (truth ? fmt::format("({}-({}))**2", c, fmt_num(r.theta_true[k - 1])) : c + "**2");
    if (truth) ref_value += r.theta_true[k - 1] * r.theta_true[k - 1];
  }
  s.series.push_back({ch.name + "1", [&r, &ch, truth](std::size_t row) {  // the first panel's norm
                        const int c = r.log.col_channel(ch.name);
                        double sum = 0;
                        for (int k = 0; k < ch.size; ++k) {
                          const double d = r.log.at(row, c + k) - (truth ? r.theta_true[k] : 0.0);
                          sum += d * d;
                        }
                        return std::sqrt(sum);
                      }});
  s.body =
      stack_begin(st, fmt::format("Parameter estimates ({} parameters), run {}", ch.size, r.label));
  s.body += panel_at(st, 0) + panel_label(truth ? "||theta - theta_hat||" : "||theta_hat||") +
            fmt::format("set ylabel '{}'\nplot {} using 't':(sqrt({})) with lines ls 1 title '{}'",
                        truth ? "error norm" : "norm", L, norm,
                        truth ? "||theta - theta_hat||" : "||theta_hat||");
  if (truth)
    s.body += fmt::format(
        ", \\\n     {} with lines ls 22 title '||theta|| = {:.4g} (error at theta_hat = 0)'",
        fmt_num(std::sqrt(ref_value)), std::sqrt(ref_value));
  s.body += fmt::format(
      ", \\\n     keyentry with lines ls 2 title 'theta_hat_k', keyentry with lines ls 20 title "
      "'true value'\n{}",
      kKeyOff);
  s.panels = 1;
  append_param_panels(s, st, r, ch, chosen, truth);
  return s;
}

// Arms with this many joints get the small multiples; fewer keep the paper's layouts (Figs. 4-8).
constexpr int kStackFromJoints = 3;

std::vector<Script> run_scripts(const RunData& r, const FigureOptions& o) {
  const bool stacked = r.log.dof() >= kStackFromJoints;
  std::vector<Script> out;
  out.push_back(stacked ? positions_stack(r, o) : positions_script(r));
  out.push_back(stacked ? errors_stack(r, o) : errors_script(r));
  if (stacked)
    out.push_back(torques_stack(r, o));
  else
    for (int i = 1; i <= r.log.dof(); ++i) out.push_back(torque_script(r, i));
  for (const auto& ch : r.log.channels()) {
    if (ch.name == "theta_hat" && ch.size > kMaxParamPanels)
      out.push_back(params_stack(r, ch, o));
    else if (ch.name != "theta_hat" && ch.size > 4)
      out.push_back(channel_stack(r, ch, o));
    else
      out.push_back(channel_script(r, ch));
  }
  if (r.velocity_surrogate && r.log.has_velocity())
    out.push_back(stacked ? velocity_stack(r, o) : velocity_script(r));
  for (auto& s : out) s.body += "unset multiplot\n";
  return out;
}

// A complete image ends as its format requires: PNG with the IEND chunk, SVG with </svg>, PDF
// with %%EOF (a write cut short by a full disk does not).
bool image_complete(const std::string& path, FigureFormat f) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  const std::streamoff size = in ? static_cast<std::streamoff>(in.tellg()) : 0;
  if (size < 8) return false;
  const std::streamoff tail_len = std::min<std::streamoff>(size, 64);
  std::string tail(static_cast<std::size_t>(tail_len), '\0');
  in.seekg(size - tail_len);
  in.read(tail.data(), tail_len);
  switch (f) {
    case FigureFormat::png:
      return tail.compare(tail.size() - 8, 8, std::string("IEND\xae\x42\x60\x82", 8)) == 0;
    case FigureFormat::svg: return tail.find("</svg>") != std::string::npos;
    case FigureFormat::pdf: return tail.find("%%EOF") != std::string::npos;
  }
  return false;
}

// Draws figures [b, e) in one gnuplot process (a process start per figure was most of the cost of
// small figures): each to a fresh temporary file (random name, created without following links),
// checked to be complete (a full disk truncates it), then moved into place.
void draw_group(const std::vector<Script>& scripts, const std::vector<Figure>& figs, std::size_t b,
                std::size_t e, const std::string& out_dir, const FigureOptions& o,
                const std::string& source) {
  std::vector<std::string> tmps;
  try {
    std::vector<io::GnuplotJob> jobs;
    for (std::size_t i = b; i < e; ++i) {
      tmps.push_back(io::create_temporary(figs[i].image));
      jobs.push_back({scripts[i].id + ".gp",
                      {"outfile=" + gnuplot_quote(fs::path(tmps.back()).filename().string())}});
    }
    try {
      io::run_gnuplot_batch(jobs, out_dir, o.stop);
    } catch (const InputError&) {
      throw;
    } catch (const Interrupted&) {  // Ctrl-C: gnuplot killed, its images removed below
      throw;
    } catch (const std::runtime_error& err) {  // gnuplot refused the data (e.g. nothing to draw)
      throw InputError(source, std::string("cannot be drawn: ") + err.what());
    }
    for (std::size_t k = 0; k < tmps.size(); ++k)
      if (!image_complete(tmps[k], o.format))
        throw InputError(figs[b + k].image, "gnuplot wrote no complete image (disk full?)");
  } catch (...) {
    for (const auto& t : tmps) ::unlink(t.c_str());
    throw;
  }
  for (std::size_t k = 0; k < tmps.size(); ++k) io::move_into_place(tmps[k], figs[b + k].image);
}

// Draws the figures in up to `jobs` gnuplot processes at once, each a consecutive share of them;
// progress and the first error are reported in the figures' order.
void draw_all(const std::vector<Script>& scripts, const std::vector<Figure>& figs,
              const std::string& out_dir, const FigureOptions& o, const std::string& source) {
  const std::size_t n = scripts.size();
  if (n == 0) return;
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t jobs = std::clamp<std::size_t>(o.jobs > 0 ? o.jobs : std::min(2u, cores), 1, n);
  std::vector<std::size_t> start;
  for (std::size_t g = 0; g <= jobs; ++g) start.push_back(g * n / jobs);
  std::vector<std::promise<void>> done(jobs);
  std::vector<std::future<void>> results;
  for (auto& d : done) results.push_back(d.get_future());
  std::exception_ptr error;
  {
    std::vector<std::jthread> workers;  // joined at the end of this block, before `done` goes
    for (std::size_t g = 0; g < jobs; ++g)
      workers.emplace_back([&, g] {
        try {
          draw_group(scripts, figs, start[g], start[g + 1], out_dir, o, source);
          done[g].set_value();
        } catch (...) {
          done[g].set_exception(std::current_exception());
        }
      });
    for (std::size_t g = 0; g < jobs && !error; ++g) {  // as each share is drawn, in order
      try {
        results[g].get();
      } catch (...) {
        error = std::current_exception();
        break;
      }
      if (o.progress)
        for (std::size_t i = start[g]; i < start[g + 1]; ++i) o.progress(figs[i]);
    }
  }
  if (error) std::rethrow_exception(error);
}

// gnuplot evaluates a quoted column name in `using` ('t':'tau1') as an expression for every row
// (two signal-mask system calls per value: a third of the CPU time of a large figure, most of it
// in the kernel); a column number is read at once. col('name') gives the number from logfile's
// header line, once per plot clause, so a script still reads another file by its names. A name the
// header lacks gives a column past the end, which gnuplot rejects as it rejects an unknown name.
// The header is read by a shell (`head`) with logfile inside single quotes, where only a single
// quote is special: a logfile naming one is refused, so no path can run a command.
constexpr const char* kColumnLookup =
    "if (strstrt(logfile, \"'\") > 0) exit error \"logfile: a file name with a single quote "
    "cannot be read by column name\"\n"
    "logfile_header = exists(\"blocks\") && blocks ? \"\" : system(\"head -n 1 '\" . logfile . "
    "\"' | tr , ' '\")  # for col('name'): not needed (nor a shell started) to read the blocks\n"
    "col(name) = (col_k = sum [c=1:words(logfile_header)] (word(logfile_header, c) eq name ? c : "
    "0), col_k > 0 ? col_k : 1000000)\n";

// logfile's `using 'a':'b'` and `using 'a':(...)` read through col() (kColumnLookup).
std::string columns_once(const std::string& body) {
  static const std::regex both("(logfile (?:index \\S+ )?every every_n using )'(\\w+)':'(\\w+)'");
  static const std::regex first("(logfile (?:index \\S+ )?every every_n using )'(\\w+)':");
  return std::regex_replace(std::regex_replace(body, both, "$1col('$2'):col('$3')"), first,
                            "$1col('$2'):");
}

std::vector<Figure> render(const std::vector<Script>& scripts, const std::string& out_dir,
                           const FigureOptions& o, const std::string& source,
                           const std::string& data_vars) {
  ensure_directory(out_dir);
  std::vector<Figure> figs;
  for (const auto& s : scripts) {
    Figure f{s.id,
             s.caption,
             s.paper_ref,
             (fs::path(out_dir) / (s.id + "." + extension(o.format))).string(),
             (fs::path(out_dir) / (s.id + ".gp")).string(),
             s.panels};
    static const std::regex clause("((?:logfile|logs\\[\\w+\\])(?: index \\S+)?) using ");
    // every data clause honours every_n
    std::string body = columns_once(std::regex_replace(s.body, clause, "$1 every every_n using "));
    std::string vars = s.data_vars.empty() ? data_vars : s.data_vars;
    if (body.find("col('") != std::string::npos) vars += kColumnLookup;
    const std::string text = preamble(s, o, source, vars) + body;
    write_file_atomically(f.script, [&](std::ostream& os) { os << text; });
    figs.push_back(f);
  }
  if (o.render)
    draw_all(scripts, figs, out_dir, o, source);
  else if (o.progress)
    for (const auto& f : figs) o.progress(f);
  return figs;
}

// The curves of a figure that read logfile, in order: each rewritten to read its own data block
// (`logfile index block(k) using`), and the block of rows that keep that curve's extrema.
std::vector<Block> curve_blocks(Script& s, const simulation::Log& log, int buckets,
                                std::vector<std::string>& specs) {
  static const std::string from = "logfile using ";
  std::vector<Block> blocks;
  specs.clear();  // a curve drawn again (the zoom panel) reads the same block
  for (auto pos = s.body.find(from); pos != std::string::npos; pos = s.body.find(from, pos)) {
    const std::size_t at = pos + from.size();
    const std::string spec = s.body.substr(at, s.body.find(" with ", at) - at);
    const auto k =
        static_cast<std::size_t>(std::find(specs.begin(), specs.end(), spec) - specs.begin());
    const std::string to = fmt::format("logfile index block({}) using ", k);
    s.body.replace(pos, from.size(), to);
    pos += to.size();
    if (k < specs.size()) continue;
    specs.push_back(spec);
    Decimation d{buckets, columns_named(log, spec), {}, s.keep_all};
    d.keep_small = spec.find("abs(") != std::string::npos;  // |x| on a log axis keeps its dips
    for (const auto& x : s.series)  // an expression of several columns keeps its own extrema
      if (d.columns.size() > 1 && std::count(d.columns.begin(), d.columns.end(), log.col(x.column)))
        d.series.push_back(x.value);
    blocks.push_back({d.columns, decimate_rows(log, d)});
  }
  return blocks;
}

// A curve's `using` spec reading its binary block: each quoted log name ('t', column('e1')) replaced
// by its field in the block's records (t first, then `columns` in order).
std::string spec_by_field(const std::string& spec, const simulation::Log& log,
                          const std::vector<int>& columns) {
  static const std::regex quoted("'([A-Za-z_][A-Za-z0-9_]*)'");
  std::string out;
  auto last = spec.cbegin();
  for (auto it = std::sregex_iterator(spec.begin(), spec.end(), quoted);
       it != std::sregex_iterator(); ++it) {
    const std::string name = (*it)[1].str();
    const auto c = std::find(columns.begin(), columns.end(), log.col(name));
    out.append(last, (*it)[0].first);
    out += name == "t"          ? std::string("1")
           : c != columns.end() ? std::to_string(c - columns.begin() + 2)
                                : (*it)[0].str();
    last = (*it)[0].second;
  }
  return out.append(last, spec.cend());
}

// Each plot command whose curves read data blocks (`SOURCE index block(k) using SPEC with`) as
// `if (blocks) { ... } else { ... }`: first every such clause as `binary(SOURCE, k, SPEC)` (the
// binary block, gnuplot parsing no digits), then the clause reading a whole log.csv (no index).
using BinaryClause = std::function<std::string(const std::string&, int, const std::string&)>;
std::string binary_branches(const std::string& body, const BinaryClause& binary) {
  static const std::regex clause(
      R"(((?:logfile|logs\[[^\]]+\])) index block\((\d+)\) using (.*?) with )");
  std::string out, cmd;
  std::istringstream in(body);
  for (std::string line; std::getline(in, line);) {
    cmd += line + "\n";
    if (!line.empty() && line.back() == '\\') continue;
    if (cmd.rfind("plot ", 0) != 0 || cmd.find(" index block(") == std::string::npos) {
      out += cmd, cmd.clear();
      continue;
    }
    std::string bin;
    auto last = cmd.cbegin();
    for (auto it = std::sregex_iterator(cmd.begin(), cmd.end(), clause);
         it != std::sregex_iterator(); ++it) {
      bin.append(last, (*it)[0].first);
      bin += binary((*it)[1].str(), std::stoi((*it)[2].str()), (*it)[3].str()) + " with ";
      last = (*it)[0].second;
    }
    bin.append(last, cmd.cend());
    out += "if (blocks) {\n" + bin + "} else {\n" +
           std::regex_replace(cmd, clause, "$1 using $3 with ") + "}\n";
    cmd.clear();
  }
  return out + cmd;
}

// A curve `1:(y)` whose y is one of the scripts' simple expressions of its fields (gnuplot
// evaluates an expression for every row, with two signal system calls each): the same double,
// computed here in gnuplot's order of operations, for the block to hold instead of its columns.
std::function<double(std::size_t)> drawn_value(const std::string& spec, const simulation::Log& log,
                                               const std::vector<int>& columns) {
  static const std::regex scaled(R"(1:\(column\((\d+)\)\*deg\))");
  static const std::regex absolute(R"(1:\(abs\(column\((\d+)\)\)\))");
  static const std::regex difference(R"(1:\(column\((\d+)\)-column\((\d+)\)\))");
  static const std::regex times(R"(1:\(([0-9][0-9.eE+-]*)\*column\((\d+)\)\))");
  const auto col = [&](const std::ssub_match& field) {
    const int j = std::stoi(field.str());
    return j >= 2 && j - 2 < static_cast<int>(columns.size()) ? columns[j - 2] : -1;
  };
  const simulation::Log* L = &log;
  std::smatch m;
  constexpr double deg = 180 / std::numbers::pi;  // the scripts' deg = 180/pi
  if (std::regex_match(spec, m, scaled) && col(m[1]) > 0)
    return [L, a = col(m[1])](std::size_t r) { return L->at(r, a) * deg; };
  if (std::regex_match(spec, m, absolute) && col(m[1]) > 0)
    return [L, a = col(m[1])](std::size_t r) { return std::abs(L->at(r, a)); };
  if (std::regex_match(spec, m, difference) && col(m[1]) > 0 && col(m[2]) > 0)
    return [L, a = col(m[1]), b = col(m[2])](std::size_t r) { return L->at(r, a) - L->at(r, b); };
  if (!std::regex_match(spec, m, times) || col(m[2]) <= 0) return {};
  const std::string literal = m[1].str();
  char* end = nullptr;
  const double k = std::strtod(literal.c_str(), &end);
  if (end != literal.c_str() + literal.size()) return {};  // not one number (1-2*x): gnuplot's
  return [L, k, a = col(m[2])](std::size_t r) { return k * L->at(r, a); };
}

void attach_data(std::vector<Script>& scripts, const RunData& run, const std::string& out_dir,
                 const FigureOptions& o) {
  if (o.every > 1) return;
  for (auto& s : scripts) {
    std::vector<std::string> specs;
    std::vector<Block> blocks = curve_blocks(s, run.log, o.width, specs);
    for (std::size_t k = 0; k < blocks.size(); ++k) {
      specs[k] = spec_by_field(specs[k], run.log, blocks[k].columns);
      if ((blocks[k].value = drawn_value(specs[k], run.log, blocks[k].columns))) specs[k] = "1:2";
    }
    const std::string file = s.id + ".bin";
    const std::vector<BinaryBlock> at =
        write_figure_blocks((fs::path(out_dir) / file).string(), run.log, blocks);
    s.body = binary_branches(s.body, [&](const std::string& source, int k, const std::string&) {
      const BinaryBlock& b = at[k];
      return fmt::format(
          "{} binary skip={} record={} format='%{}float64' endian={} every every_n using {}",
          source, b.offset, b.rows, b.fields, figure_data_endian(), specs[k]);
    });
    const std::string whole =
        run.log_is_csv
            ? fmt::format("the whole log: logfile='{}'",
                          io::gnuplot_text(rel(run.log_path, out_dir)))
            : std::string(
                  "the whole log as gnuplot reads it: log.csv (run --log-format csv or both)");
    s.data_vars = fmt::format(
        "if (!exists(\"logfile\")) logfile = {0}  # one block of float64 per curve: the rows of "
        "{1} "
        "that keep its extrema per pixel column; {2}\n"
        "blocks = logfile eq {0}  # 1: each curve reads its block of {0} (binary); 0: logfile is a "
        "whole log.csv, read by column names\n",
        gnuplot_quote(file), io::gnuplot_text(run.log_path), whole);
  }
}

// Band, settle_after and bounds of overlaid runs: from the first run that has them.
struct CompareMarks {
  std::optional<double> band, after;
  std::vector<double> tau_max;
};

CompareMarks compare_marks(const std::vector<RunData>& runs) {
  CompareMarks m;
  for (const auto& r : runs) {
    if (!m.band) m.band = r.settle_band;
    if (!m.after) m.after = r.settle_after;
    if (m.tau_max.empty()) m.tau_max = r.tau_max;
  }
  return m;
}

// Overlaid runs: the run colours partly transparent ('#AARRGGBB'), so a run drawn first shows
// through the chattering band of a later one (pngcairo, pdfcairo).
std::string overlay_styles() { return palette_styles("50"); }

Script compare_errors_script(int n, const CompareMarks& m) {
  Script s{"compare_errors",
           "|e| of each joint on a log scale, runs overlaid, with the settle band",
           "Fig. 9",
           "",
           n,
           1,
           n};
  s.body = overlay_styles() + multiplot(s, "Tracking errors, runs compared");
  s.body += "set logscale y\nset format y '%.0e'\nset yrange [1e-9<*:*]\n" + settle_marks(m.after);
  for (int i = 1; i <= n; ++i) {
    s.body += fmt::format(
        "set title 'Joint {0}'\nset ylabel '|e{0}| [rad]'\n"
        "plot for [k=1:|logs|] logs[k] index block({1}) using 't':(abs(column('e{0}'))) with lines "
        "ls ((k-1)%8+1) title names[k]",
        i, i - 1);
    if (m.band)
      s.body += fmt::format(", \\\n     {0} with lines ls 21 title 'settle band {0} rad'",
                            fmt_num(*m.band));
    s.body += "\n";
  }
  s.body += std::string(kUnsetMarks) + "unset multiplot\n";
  return s;
}

Script compare_torques_script(int n, const CompareMarks& m) {
  Script s{"compare_torques",
           "applied torque of each joint, runs overlaid, bounds dashed",
           "Fig. 9",
           "",
           n,
           1,
           n};
  s.body = overlay_styles() + multiplot(s, "Applied torques, runs compared");
  for (int i = 1; i <= n; ++i) {
    s.body += fmt::format(
        "set title 'Joint {0}'\nset ylabel 'tau{0} [N m]'\n"
        "plot for [k=1:|logs|] logs[k] index block({1}) using 't':'tau{0}' with lines ls "
        "((k-1)%8+1) title names[k]",
        i, n + i - 1);
    if (!m.tau_max.empty()) {
      const std::string tm = fmt_num(m.tau_max[i - 1]);
      s.body += fmt::format(
          ", \\\n     {0} with lines ls 21 title 'bounds ±{0} N m', -{0} with lines ls 21 notitle",
          tm);
    }
    s.body += "\n";
  }
  s.body += "unset multiplot\n";
  return s;
}

// More than overlay_max runs: a grid of small multiples, one row per joint and one column per
// run, the time axis shared down each column and the y range shared along each row (taken from
// the data of all runs), so the runs compare at a glance without overlaid lines hiding each other.
struct Grid {
  int rows = 1, cols = 1, panel_px = 170, width = 1200;
  int height() const { return kHeadPx + rows * panel_px + kFootPx; }
};

std::string grid_panel(const Grid& g, int row, int col) {
  const double H = g.height(), W = g.width;
  const double top = 1 - kHeadPx / H, bottom = kFootPx / H, h = (top - bottom) / g.rows;
  const double left = 90 / W, right = 1 - 15 / W, w = (right - left) / g.cols;
  std::string s = margins_at(left + col * w + 10 / W, left + (col + 1) * w - 10 / W,
                             top - row * h - 7 / H, top - (row + 1) * h + 7 / H) +
                  time_axis(row == g.rows - 1);
  s += col == 0 ? "set format y '% h'\n" : "set format y ''\nunset ylabel\n";
  return s;
}

// Max over runs of |column| of joint i (0-based) and its smallest positive value.
std::pair<double, double> abs_range(const std::vector<RunData>& runs,
                                    int (simulation::Log::*col)(int) const, int i) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (const auto& r : runs)
    for (std::size_t k = 0; k < r.log.rows(); ++k) {
      const double v = std::abs(r.log.at(k, (r.log.*col)(i)));
      if (std::isfinite(v)) hi = std::max(hi, v);
      if (v > 0 && std::isfinite(v)) lo = std::min(lo, v);
    }
  return {std::isfinite(lo) ? lo : 0.0, hi};
}

Script compare_grid_script(const std::vector<RunData>& runs, const CompareMarks& m,
                           const FigureOptions& o, bool errors) {
  const int n = runs[0].log.dof(), K = static_cast<int>(runs.size());
  const Grid g{n, K, o.panel_height, std::max(o.width, 90 + 15 + K * 260)};
  Script s{
      errors ? "compare_errors" : "compare_torques",
      errors
          ? "|e| of each joint (rows) for each run (columns) on a log scale, with the settle band"
          : "applied torque of each joint (rows) for each run (columns), bounds dashed",
      "Fig. 9",
      "",
      n,
      K,
      0};
  s.height = g.height();
  s.width = g.width;
  s.body = fmt::format(
      "set multiplot title {}\nunset title\nunset key\nset offsets 0, 0, 0, 0\n",
      gnuplot_quote(errors ? "Tracking errors, runs compared" : "Applied torques, runs compared"));
  double t_end = 0;  // a common time axis, also when a run stopped early (diverged)
  for (const auto& r : runs)
    t_end = std::max(t_end, r.log.rows() ? r.log.t(r.log.rows() - 1) : 0.0);
  if (t_end > 0) s.body += fmt::format("set xrange [0:{}]\n", fmt_num(t_end));
  if (errors) s.body += "set logscale y\nset ytics 100\n";
  for (int i = 1; i <= n; ++i) {
    const auto [lo, hi] =
        abs_range(runs, errors ? &simulation::Log::col_e : &simulation::Log::col_tau, i - 1);
    std::string range;
    if (errors) {
      const double top = std::max({hi, m.band.value_or(0.0), 1e-8}) * 2;
      range = fmt::format("set yrange [{}:{}]\n", fmt_num(std::max(1e-9, std::min(lo, top / 1e3))),
                          fmt_num(top));
    } else {
      const double tm = m.tau_max.empty() ? hi : m.tau_max[i - 1];
      range = fmt::format("set yrange [{0}:{1}]\n", fmt_num(-1.25 * std::max(tm, 1e-12)),
                          fmt_num(1.25 * std::max(tm, 1e-12)));
    }
    for (int k = 1; k <= K; ++k) {
      s.body += grid_panel(g, i - 1, k - 1) + range;
      if (errors) s.body += k == 1 ? "set format y '%.0e'\n" : "";
      if (k == 1)
        s.body += errors ? fmt::format("set ylabel '|e{}| [rad]'\n", i)
                         : fmt::format("set ylabel 'tau{} [N m]'\n", i);
      s.body +=
          i == 1 ? "set title names[" + std::to_string(k) + "] noenhanced\n" : "unset title\n";
      s.body +=
          fmt::format("plot logs[{0}] index block({3}) using 't':{1} with lines ls {2} notitle", k,
                      errors ? fmt::format("(abs(column('e{}')))", i) : fmt::format("'tau{}'", i),
                      ls(k - 1), errors ? i - 1 : n + i - 1);
      if (errors && m.band)
        s.body += fmt::format(", {} with lines ls 21 notitle", fmt_num(*m.band));
      if (!errors && !m.tau_max.empty())
        s.body += fmt::format(", {0} with lines ls 21 notitle, -{0} with lines ls 21 notitle",
                              fmt_num(m.tau_max[i - 1]));
      s.body += "\n";
      ++s.panels;
    }
  }
  s.body += "unset multiplot\n";
  return s;
}

// Each run's data once for both compare figures (unless drafts thin log.csv): out_dir/run<k>.bin
// with one float64 block per column (e_1..e_n, then tau_1..tau_n: block(i-1) and block(n+i-1)),
// records of t and that column for the rows that keep its extrema per pixel column.
struct CompareData {
  std::vector<std::string> files;            ///< run<k>.bin, one per run (none: drafts)
  std::vector<std::vector<BinaryBlock>> at;  ///< per run, where each block lies
};

CompareData compare_data(const std::vector<RunData>& runs, const std::string& out_dir,
                         const FigureOptions& o) {
  CompareData out;
  if (o.every > 1) return out;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto& log = runs[k].log;
    std::vector<int> columns;
    for (int i = 0; i < log.dof(); ++i) columns.push_back(log.col_e(i));
    for (int i = 0; i < log.dof(); ++i) columns.push_back(log.col_tau(i));
    std::vector<Block> blocks;
    for (std::size_t c = 0; c < columns.size(); ++c) {
      Decimation d{o.width, {columns[c]}, {}, {}};
      d.keep_small = c < static_cast<std::size_t>(log.dof());  // |e| on a log axis
      blocks.push_back({{columns[c]}, decimate_rows(log, d)});
    }
    out.files.push_back(fmt::format("run{}.bin", k + 1));
    out.at.push_back(
        write_figure_blocks((fs::path(out_dir) / out.files.back()).string(), log, blocks));
  }
  return out;
}

// `array NAME[K*B] = [...]`: field `f` of run k's block j at (k-1)*B + j + 1 (j from 0).
std::string block_array(const std::string& name, const CompareData& data,
                        std::size_t BinaryBlock::*f) {
  std::string values;
  for (const auto& run : data.at)
    for (const auto& b : run) values += (values.empty() ? "" : ", ") + std::to_string(b.*f);
  const std::size_t B = data.at.front().size();
  return fmt::format("array {}[{}] = [{}]\n", name, data.at.size() * B, values);
}

// The gnuplot arrays logs[k], names[k] (labels: scenario names, made unique); `source` lists the
// logs; with data files, block_at and block_rows (each run's blocks: byte offset, records).
std::string compare_vars(const std::vector<RunData>& runs, const std::string& out_dir,
                         std::string& source, const CompareData& data) {
  std::vector<std::string> labels;
  for (const auto& r : runs) {
    std::string l = r.label;
    if (std::count(labels.begin(), labels.end(), l)) l += " (" + r.dir + ")";
    labels.push_back(l);
  }
  const int K = static_cast<int>(runs.size());
  std::string vars = fmt::format(
      "array logs[{0}]\narray names[{0}]\n"
      "blocks = {1}  # 1: logs[k] hold one float64 data block per column; 0: whole log.csv files\n"
      "block(k) = blocks ? k : 0\n",
      K, data.files.empty() ? 0 : 1);
  for (int k = 0; k < K; ++k) {
    vars += fmt::format(
        "logs[{}] = {}; names[{}] = {}\n", k + 1,
        gnuplot_quote(data.files.empty() ? rel(csv_log_path(runs[k]), out_dir) : data.files[k]),
        k + 1, gnuplot_quote(labels[k]));
    source += (k ? ", " : "") + runs[k].log_path;
  }
  if (!data.files.empty())
    vars += "# block j (from 0) of logs[k]: bytes before it and records (t, value), at (k-1)*" +
            std::to_string(data.at.front().size()) + " + j + 1\n" +
            block_array("block_at", data, &BinaryBlock::offset) +
            block_array("block_rows", data, &BinaryBlock::rows);
  return vars;
}

// The binary clause of a compare curve: logs[k]'s block j, records of t and one value.
BinaryClause compare_clause(std::size_t blocks_per_run) {
  return [blocks_per_run](const std::string& source, int j, const std::string& spec) {
    static const std::regex quoted("'([A-Za-z_][A-Za-z0-9_]*)'");
    const std::string k = source.substr(5, source.size() - 6);  // logs[k]
    const std::string at = fmt::format("({}-1)*{}+{}", k, blocks_per_run, j + 1);
    std::string fields = std::regex_replace(spec, std::regex("'t'"), "1");
    fields = std::regex_replace(fields, quoted, "2");
    return fmt::format(
        "{} binary skip=block_at[{}] format='%2float64' endian={} every "
        "every_n::0::block_rows[{}]-1 "
        "using {}",
        source, at, figure_data_endian(), at, fields);
  };
}

}  // namespace figures_detail

using namespace figures_detail;

std::vector<Figure> plot_run(const RunData& run, const std::string& out_dir,
                             const FigureOptions& o) {
  if (o.render) find_gnuplot();  // fail before writing anything
  ensure_directory(out_dir);
  const std::string vars =
      fmt::format("if (!exists(\"logfile\")) logfile = {}\n",
                  gnuplot_quote(rel(o.every > 1 ? csv_log_path(run) : run.log_path, out_dir)));
  std::vector<Script> scripts = run_scripts(run, o);
  attach_data(scripts, run, out_dir, o);
  return render(scripts, out_dir, o, run.log_path, vars);
}

std::vector<Figure> plot_compare(const std::vector<RunData>& runs, const std::string& out_dir,
                                 const FigureOptions& o) {
  if (runs.size() < 2) throw InputError("--compare", "needs at least two run directories");
  const int n = runs[0].log.dof();
  for (const auto& r : runs)
    if (r.log.dof() != n)
      throw InputError(
          r.log_path, fmt::format("has {} joints but {} has {}: runs to compare must share the arm",
                                  r.log.dof(), runs[0].log_path, n));
  if (o.render) find_gnuplot();
  ensure_directory(out_dir);
  std::string source;
  const CompareData data = compare_data(runs, out_dir, o);
  const std::string vars = compare_vars(runs, out_dir, source, data);
  const CompareMarks marks = compare_marks(runs);
  std::vector<Script> scripts =
      static_cast<int>(runs.size()) > o.overlay_max
          ? std::vector<Script>{compare_grid_script(runs, marks, o, true),
                                compare_grid_script(runs, marks, o, false)}
          : std::vector<Script>{compare_errors_script(n, marks), compare_torques_script(n, marks)};
  if (!data.files.empty())
    for (auto& s : scripts)
      s.body = binary_branches(s.body, compare_clause(data.at.front().size()));
  return render(scripts, out_dir, o, source, vars);
}

}  // namespace armctl::app

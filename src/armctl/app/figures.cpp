#include "armctl/app/figures.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>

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

namespace {

// Colour-blind-safe palette (Okabe-Ito) for joints / runs, styles 1-8; 20 = desired, 21 = bounds,
// 22 = marker. `alpha` (hex "00".."ff", transparency) makes the run colours see-through.
constexpr const char* kPalette[] = {"0072b2", "d55e00", "009e73", "cc79a7", "e69f00", "56b4e9", "000000", "f0e442"};
std::string palette_styles(const std::string& alpha = "") {
  std::string out;
  for (int k = 0; k < 8; ++k)
    out += fmt::format("set style line {} lc rgb '#{}{}' lw 1.5\n", k + 1, alpha, kPalette[k]);
  return out;
}
constexpr const char* kMarkStyles = R"(set style line 20 lc rgb '#000000' lw 2 dt 2
set style line 21 lc rgb '#c00000' lw 1.5 dt 2
set style line 22 lc rgb '#606060' lw 1 dt 3
)";

std::string ls(int k) { return std::to_string(k % 8 + 1); }  // k from 0

struct Script {
  std::string id, caption, paper_ref, body;
  int rows = 1, cols = 1, panels = 0;
};

std::string terminal(const FigureOptions& o, int rows) {
  const int h = std::max(800, rows * o.row_height + 100);
  switch (o.format) {
    case FigureFormat::png:
      return fmt::format("set terminal pngcairo size {},{} noenhanced font 'Sans,{}'", o.width, h,
                         o.font_size);
    case FigureFormat::svg:
      return fmt::format("set terminal svg size {},{} dynamic noenhanced font 'Sans,{}' "
                         "background rgb 'white'",
                         o.width, h, o.font_size);
    case FigureFormat::pdf:
      return fmt::format("set terminal pdfcairo size {:.2f}in,{:.2f}in noenhanced font 'Sans,{}'",
                         o.width / 100.0, h / 100.0, o.font_size);
  }
  return {};
}

std::string rel(const std::string& path, const std::string& from_dir) {
  return fs::relative(fs::absolute(path), fs::absolute(from_dir)).generic_string();
}

// Header, variables a user may override with -e, terminal, styles, multiplot layout.
std::string preamble(const Script& s, const FigureOptions& o, const std::string& source,
                     const std::string& data_vars) {
  const std::string img = s.id + "." + extension(o.format);
  std::string out = fmt::format(
      "# {}: {}{}\n"
      "# Made by armctl {} ({}) from {}.\n"
      "# Restyle freely, then re-run from this directory:  gnuplot {}.gp   (writes {})\n"
      "# Another run, another name:  gnuplot -e \"logfile='../other/log.csv'; outfile='x.{}'\" {}.gp\n",
      s.id, s.caption, s.paper_ref.empty() ? "" : " (paper " + s.paper_ref + ")", kVersion,
      kGitRevision, io::gnuplot_text(source), s.id, img, extension(o.format), s.id);
  out += data_vars;
  out += fmt::format("if (!exists(\"outfile\")) outfile = {}\n", gnuplot_quote(img));
  out += fmt::format("if (!exists(\"every_n\")) every_n = {}  # plot every n-th row\n", o.every);
  out += "set datafile separator ','\nset datafile columnheaders\n";
  out += terminal(o, s.rows) + "\nset output outfile\n";
  out += palette_styles() + kMarkStyles;
  out += "set grid\nset key below horizontal height 1.5 samplen 3 width -1\nset offsets 0, 0, graph 0.06, graph 0.06\nset xlabel 't [s]'\ndeg = 180/pi\n";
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
  if (name == "vartheta") return "filter state vartheta of (11), the controller's velocity surrogate";
  if (name == "theta_hat") return "parameter estimates theta_hat against the true values";
  return "controller signal '" + name + "'";
}

const std::string L = "logfile";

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
           "tracking errors e = qd - q [rad] per joint: linear (left) and |e| on a log scale with the settle "
           "band (right)",
           "Fig. 5", "", n, 2, 0};
  s.body = multiplot(s, "Tracking errors, run " + r.label);
  const std::string b = r.settle_band ? fmt_num(*r.settle_band) : "";
  for (int i = 1; i <= n; ++i) {
    s.body += fmt::format("set title 'Joint {0}: e{0}'\nset ylabel 'e{0} [rad]'\n"
                          "plot {1} using 't':'e{0}' with lines ls {2} title 'e{0}'",
                          i, L, ls(i - 1));
    if (r.settle_band)
      s.body += fmt::format(", \\\n     {0} with lines ls 21 title 'settle band ±{0} rad', -{0} with lines ls 21 notitle", b);
    s.body += fmt::format("\nset title 'Joint {0}: |e{0}|, log scale'\nset ylabel '|e{0}| [rad]'\n"
                          "set logscale y\nset format y '%.0e'\nset yrange [1e-9<*:*]\n{3}"
                          "plot {1} using 't':(abs(column('e{0}'))) with lines ls {2} title '|e{0}|'",
                          i, L, ls(i - 1), settle_marks(r.settle_after));
    if (r.settle_band) s.body += fmt::format(", \\\n     {0} with lines ls 21 title 'settle band {0} rad'", b);
    s.body += std::string("\n") + kUnsetMarks + "unset logscale y\nset format y '% h'\nset autoscale y\n";
    s.panels += 2;
  }
  return s;
}

// Figs. 6-7: applied and commanded torque of joint i (1-based) with the bounds.
Script torque_script(const RunData& r, int i) {
  Script s{fmt::format("torque{}", i),
           fmt::format("joint {} torque: applied tau{} (after saturation (16)) and commanded tau_cmd{} [N m], bounds dashed", i, i, i),
           i <= 2 ? fmt::format("Fig. {}", 5 + i) : "", "", 2, 1, 0};
  s.body = multiplot(s, fmt::format("Joint {} torque, run {}", i, r.label));
  std::string bounds;
  if (!r.tau_max.empty()) {
    const std::string tm = fmt_num(r.tau_max[i - 1]);
    bounds = fmt::format(", \\\n     {0} with lines ls 21 title 'bounds ±{0} N m', -{0} with lines ls 21 notitle", tm);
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

// Fig. 8 (theta_hat, against the true values) and every other controller channel.
Script channel_script(const RunData& r, const control::Channel& ch) {
  const bool estimates = ch.name == "theta_hat";
  const bool truth = estimates && static_cast<int>(r.theta_true.size()) == ch.size;
  Script s{ch.name, channel_caption(ch.name), estimates ? "Fig. 8" : "", "", 1, 1, 0};
  // One panel per component: stacked up to 4, else two columns.
  s.cols = estimates || ch.size > 4 ? 2 : 1;
  if (ch.size == 1) s.cols = 1;
  s.rows = (ch.size + s.cols - 1) / s.cols;
  s.body = multiplot(s, (estimates ? std::string("Parameter estimates") : channel_caption(ch.name)) + ", run " + r.label);
  for (int k = 1; k <= ch.size; ++k) {
    const std::string col = ch.name + std::to_string(k);
    const std::string what =
        estimates && k <= static_cast<int>(r.theta_names.size()) ? " = " + r.theta_names[k - 1] : "";
    s.body += fmt::format("set title {}\nset ylabel {}\n", gnuplot_quote(col + what),
                          gnuplot_quote(estimates ? "estimate [SI]" : col));
    s.body += fmt::format("plot {} using 't':'{}' with lines ls {} title '{}'", L, col, ls(k - 1), col);
    if (truth)
      s.body += fmt::format(", \\\n     {} with lines ls 20 title 'true value {:.4g}'", fmt_num(r.theta_true[k - 1]), r.theta_true[k - 1]);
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
           "controller's velocity surrogate " + vs.meaning,
           "", "", n, 1, 0};
  s.body = multiplot(s, "Velocity estimation, run " + r.label);
  for (int i = 1; i <= n; ++i) {
    const std::string scale = fmt_num(vs.scale(i - 1));
    s.body += fmt::format(
        "set title 'Joint {0}'\nset ylabel 'rad/s'\n"
        "plot {1} using 't':(column('qd_dot{0}')-column('qdot{0}')) with lines ls 20 title \"e'{0} (true)\", \\\n"
        "     {1} using 't':({3}*column('{2}{0}')) with lines ls {4} title {5}\n",
        i, L, vs.channel, scale, ls(i - 1),
        gnuplot_quote(fmt::format("{} * {}{} (surrogate)", scale, vs.channel, i)));
    ++s.panels;
  }
  return s;
}

std::vector<Script> run_scripts(const RunData& r) {
  std::vector<Script> out{positions_script(r), errors_script(r)};
  for (int i = 1; i <= r.log.dof(); ++i) out.push_back(torque_script(r, i));
  for (const auto& ch : r.log.channels()) out.push_back(channel_script(r, ch));
  if (r.velocity_surrogate && r.log.has_velocity()) out.push_back(velocity_script(r));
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
    case FigureFormat::png: return tail.compare(tail.size() - 8, 8, std::string("IEND\xae\x42\x60\x82", 8)) == 0;
    case FigureFormat::svg: return tail.find("</svg>") != std::string::npos;
    case FigureFormat::pdf: return tail.find("%%EOF") != std::string::npos;
  }
  return false;
}

std::vector<Figure> render(const std::vector<Script>& scripts, const std::string& out_dir,
                           const FigureOptions& o, const std::string& source,
                           const std::string& data_vars) {
  ensure_directory(out_dir);
  std::vector<Figure> figs;
  for (const auto& s : scripts) {
    Figure f{s.id, s.caption, s.paper_ref, (fs::path(out_dir) / (s.id + "." + extension(o.format))).string(),
             (fs::path(out_dir) / (s.id + ".gp")).string(), s.panels};
    std::string body = s.body;  // every data clause honours every_n
    for (const std::string from : {"logfile using ", "logs[k] using "}) {
      const std::string to = from.substr(0, from.size() - 6) + "every every_n using ";
      for (auto pos = body.find(from); pos != std::string::npos; pos = body.find(from, pos + to.size()))
        body.replace(pos, from.size(), to);
    }
    const std::string text = preamble(s, o, source, data_vars) + body;
    write_file_atomically(f.script, [&](std::ostream& os) { os << text; });
    if (o.render) {
      // Draw to a fresh temporary file (random name, created without following links), check
      // the image is complete (a full disk truncates it), then move it into place.
      const std::string tmp_path = io::create_temporary(f.image);
      const std::string tmp = fs::path(tmp_path).filename().string();
      try {
        try {
          run_gnuplot(s.id + ".gp", out_dir, {"outfile=" + gnuplot_quote(tmp)});
        } catch (const InputError&) {
          throw;
        } catch (const std::runtime_error& e) {  // gnuplot refused the data (e.g. nothing to draw)
          throw InputError(source, std::string("cannot be drawn: ") + e.what());
        }
        if (!image_complete(tmp_path, o.format))
          throw InputError(f.image, "gnuplot wrote no complete image (disk full?)");
      } catch (...) {
        ::unlink(tmp_path.c_str());
        throw;
      }
      io::move_into_place(tmp_path, f.image);
    }
    figs.push_back(f);
    if (o.progress) o.progress(f);
  }
  return figs;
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
  Script s{"compare_errors", "|e| of each joint on a log scale, runs overlaid, with the settle band",
           "Fig. 9", "", n, 1, n};
  s.body = overlay_styles() + multiplot(s, "Tracking errors, runs compared");
  s.body += "set logscale y\nset format y '%.0e'\nset yrange [1e-9<*:*]\n" + settle_marks(m.after);
  for (int i = 1; i <= n; ++i) {
    s.body += fmt::format(
        "set title 'Joint {0}'\nset ylabel '|e{0}| [rad]'\n"
        "plot for [k=1:|logs|] logs[k] using 't':(abs(column('e{0}'))) with lines ls ((k-1)%8+1) title names[k]",
        i);
    if (m.band) s.body += fmt::format(", \\\n     {0} with lines ls 21 title 'settle band {0} rad'", fmt_num(*m.band));
    s.body += "\n";
  }
  s.body += std::string(kUnsetMarks) + "unset multiplot\n";
  return s;
}

Script compare_torques_script(int n, const CompareMarks& m) {
  Script s{"compare_torques", "applied torque of each joint, runs overlaid, bounds dashed", "Fig. 9", "", n, 1, n};
  s.body = overlay_styles() + multiplot(s, "Applied torques, runs compared");
  for (int i = 1; i <= n; ++i) {
    s.body += fmt::format(
        "set title 'Joint {0}'\nset ylabel 'tau{0} [N m]'\n"
        "plot for [k=1:|logs|] logs[k] using 't':'tau{0}' with lines ls ((k-1)%8+1) title names[k]",
        i);
    if (!m.tau_max.empty()) {
      const std::string tm = fmt_num(m.tau_max[i - 1]);
      s.body += fmt::format(", \\\n     {0} with lines ls 21 title 'bounds ±{0} N m', -{0} with lines ls 21 notitle", tm);
    }
    s.body += "\n";
  }
  s.body += "unset multiplot\n";
  return s;
}

// The gnuplot arrays logs[k], names[k] (labels: scenario names, made unique); `source` lists the logs.
std::string compare_vars(const std::vector<RunData>& runs, const std::string& out_dir, std::string& source) {
  std::vector<std::string> labels;
  for (const auto& r : runs) {
    std::string l = r.label;
    if (std::count(labels.begin(), labels.end(), l)) l += " (" + r.dir + ")";
    labels.push_back(l);
  }
  const int K = static_cast<int>(runs.size());
  std::string vars = fmt::format("array logs[{}]\narray names[{}]\n", K, K);
  for (int k = 0; k < K; ++k) {
    vars += fmt::format("logs[{}] = {}; names[{}] = {}\n", k + 1, gnuplot_quote(rel(runs[k].log_path, out_dir)),
                        k + 1, gnuplot_quote(labels[k]));
    source += (k ? ", " : "") + runs[k].log_path;
  }
  return vars;
}

}  // namespace

std::vector<Figure> plot_run(const RunData& run, const std::string& out_dir, const FigureOptions& o) {
  if (o.render) find_gnuplot();  // fail before writing anything
  ensure_directory(out_dir);
  const std::string vars =
      fmt::format("if (!exists(\"logfile\")) logfile = {}\n", gnuplot_quote(rel(run.log_path, out_dir)));
  return render(run_scripts(run), out_dir, o, run.log_path, vars);
}

std::vector<Figure> plot_compare(const std::vector<RunData>& runs, const std::string& out_dir,
                                 const FigureOptions& o) {
  if (runs.size() < 2) throw InputError("--compare", "needs at least two run directories");
  const int n = runs[0].log.dof();
  for (const auto& r : runs)
    if (r.log.dof() != n)
      throw InputError(r.log_path, fmt::format("has {} joints but {} has {}: runs to compare must share the arm",
                                               r.log.dof(), runs[0].log_path, n));
  if (o.render) find_gnuplot();
  ensure_directory(out_dir);
  std::string source;
  const std::string vars = compare_vars(runs, out_dir, source);
  const CompareMarks marks = compare_marks(runs);
  return render({compare_errors_script(n, marks), compare_torques_script(n, marks)}, out_dir, o, source,
                vars);
}

}  // namespace armctl::app

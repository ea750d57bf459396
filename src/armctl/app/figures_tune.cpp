// The tuning view of `armctl plot TUNEDIR` (TUNEDIR from `armctl tune`): the envelope with the
// baseline's and the best design's responses, and the search's convergence from tune.json.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "armctl/app/figures.hpp"
#include "armctl/app/figures_data.hpp"
#include "armctl/app/figures_script.hpp"
#include "armctl/error.hpp"
#include "armctl/io/files.hpp"
#include "armctl/io/gnuplot.hpp"
#include "armctl/io/limits.hpp"

namespace armctl::app {

using namespace figures_detail;
using io::gnuplot_quote;
namespace fs = std::filesystem;

namespace {

const io::Json& need(const io::Json& j, const std::string& key, const std::string& file,
                     bool array) {
  if (!j.is_object() || !j.contains(key) || (array ? !j[key].is_array() : !j[key].is_object()))
    throw InputError(file, fmt::format("key '{}': expected {} (as armctl tune writes it)", key,
                                       array ? "an array" : "an object"));
  return j[key];
}

double number(const io::Json& j, const std::string& key, const std::string& file) {
  if (!j.is_object() || !j.contains(key)) throw InputError(file, "key '" + key + "': missing");
  if (j[key].is_null()) return std::nan("");  // a non-finite value is written as null
  if (!j[key].is_number()) throw InputError(file, "key '" + key + "': expected a number");
  return j[key].get<double>();
}

std::vector<double> numbers(const io::Json& j, const std::string& key, const std::string& file) {
  const io::Json& a = need(j, key, file, true);
  std::vector<double> out;
  for (const auto& x : a) {
    if (!x.is_number()) throw InputError(file, "key '" + key + "': expected a list of numbers");
    out.push_back(x.get<double>());
  }
  return out;
}

// The trial of the best id (tune.json's best.id).
const io::Json& best_trial(const io::Json& tune, const std::string& file) {
  const double id = number(need(tune, "best", file, false), "id", file);
  for (const auto& t : need(tune, "trials", file, true))
    if (t.is_object() && t.contains("id") && t["id"].is_number() && t["id"].get<double>() == id)
      return t;
  throw InputError(file, fmt::format("key 'best.id': trial {} is not in 'trials'", id));
}

// The violation's unit: the envelope term is rad s; the others appear only when the spec has them.
std::string violation_unit_of(const io::Json& tune) {
  const io::Json& t = tune.contains("tuning") ? tune["tuning"] : io::Json();
  const bool saturation =
      t.is_object() && t.contains("allow_saturation") && t["allow_saturation"] == false;
  const bool constraints = t.is_object() && t.contains("constraints") &&
                           t["constraints"].is_array() && !t["constraints"].empty();
  if (!saturation && !constraints) return "rad s";
  std::string u = "rad s (envelope)";
  if (saturation) u += " + s (saturation)";
  if (constraints) u += " + 1 (constraints)";
  return u;
}

}  // namespace

io::Json read_tune_json(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw InputError(path, "missing: a tune directory holds tune.json (written by `armctl tune`)");
  if (fs::file_size(path, ec) > io::limit_value(io::kMaxInputBytes))
    throw InputError(
        path, io::limit_message(io::kMaxInputBytes, static_cast<double>(fs::file_size(path, ec))));
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open");
  io::Json j;
  try {
    j = io::Json::parse(in);
  } catch (const std::exception& e) {
    throw InputError(path, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) throw InputError(path, "expected a JSON object (as armctl tune writes it)");
  return j;
}

std::vector<BoundHit> bounds_reached(const io::Json& tune, const std::string& file,
                                     double tolerance) {
  const io::Json& best = best_trial(tune, file);
  const std::vector<double> u = numbers(best, "u", file);
  std::vector<BoundHit> hits;
  for (const auto& p : need(tune, "free", file, true)) {
    if (!p.is_object() || !p.contains("name") || !p["name"].is_string())
      throw InputError(file, "key 'free': each entry needs a 'name'");
    const std::string name = p["name"].get<std::string>();
    const auto lo = numbers(p, "min", file), hi = numbers(p, "max", file);
    const int offset = static_cast<int>(number(p, "offset", file));
    const std::string mode =
        p.contains("mode") && p["mode"].is_string() ? p["mode"].get<std::string>() : "per_entry";
    std::vector<bool> log(lo.size(), false);
    if (p.contains("log") && p["log"].is_array())
      for (std::size_t c = 0; c < std::min(log.size(), p["log"].size()); ++c)
        log[c] = p["log"][c] == true;
    if (lo.size() != hi.size() || offset < 0 || offset + lo.size() > u.size())
      throw InputError(
          file, "key 'free." + name + "': min, max and offset do not match the best trial's 'u'");
    for (std::size_t c = 0; c < lo.size(); ++c) {
      const double x = std::clamp(u[offset + c], 0.0, 1.0);  // the optimiser's unit-box coordinate
      if (x > tolerance && x < 1 - tolerance) continue;
      BoundHit h;
      h.name = mode == "per_entry" && lo.size() > 1 ? fmt::format("{}[{}]", name, c + 1)
               : mode == "scale"                    ? name + " (multiplier)"
                                                    : name;
      h.value = log[c] ? std::exp(std::log(lo[c]) + x * (std::log(hi[c]) - std::log(lo[c])))
                       : lo[c] + x * (hi[c] - lo[c]);
      h.at_max = x >= 1 - tolerance;
      h.bound = h.at_max ? hi[c] : lo[c];
      h.distance = h.at_max ? 1 - x : x;
      h.log = log[c];
      hits.push_back(h);
    }
  }
  return hits;
}

std::string bound_text(const BoundHit& h) {
  return fmt::format("{} = {:.6g} at its {} {:.6g} ({:.2g} % of the {}range from it)", h.name,
                     h.value, h.at_max ? "max" : "min", h.bound, 100 * h.distance,
                     h.log ? "log " : "");
}

PlotDirKind plot_dir_kind(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir, "no such directory");
  if (fs::exists(fs::path(dir) / "tune.json", ec)) return PlotDirKind::tune;
  if (fs::exists(fs::path(dir) / "log.csv", ec) || fs::exists(fs::path(dir) / "log.npy", ec))
    return PlotDirKind::run;
  if (fs::exists(fs::path(dir) / "results.csv", ec)) return PlotDirKind::sweep;
  throw InputError(
      dir, fmt::format(
               "neither a run directory (no {0}/log.csv or log.npy, from `armctl run`) nor a tune "
               "directory (no {0}/tune.json, from `armctl tune`) nor a merged sweep (no "
               "{0}/results.csv, from `armctl sweep merge`)",
               dir));
}

namespace {

struct Envelope {
  std::vector<std::pair<double, double>> points;
  std::vector<int> joints;  // 1-based
};

Envelope envelope_of(const io::Json& tune, const std::string& file) {
  const io::Json& env = need(need(tune, "tuning", file, false), "envelope", file, false);
  Envelope e;
  for (const auto& p : need(env, "points", file, true)) {
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
      throw InputError(file, "key 'tuning.envelope.points': expected [time s, bound rad] pairs");
    e.points.emplace_back(p[0].get<double>(), p[1].get<double>());
  }
  if (e.points.empty()) throw InputError(file, "key 'tuning.envelope.points': empty");
  for (double j : numbers(env, "joints", file)) e.joints.push_back(static_cast<int>(j));
  return e;
}

// The envelope b(t) as a datablock (numbers only): its points, the last bound held to t_end.
std::string envelope_block(const Envelope& e, double t_end) {
  std::string s = "$envelope << EOD\nt,bound\n";
  for (const auto& [t, b] : e.points) s += fmt::format("{},{}\n", fmt_num(t), fmt_num(b));
  if (t_end > e.points.back().first)
    s += fmt::format("{},{}\n", fmt_num(t_end), fmt_num(e.points.back().second));
  return s + "EOD\n";
}

// Per joint |e_i| of the baseline and the best design on a log scale, the envelope dashed; either
// run may be missing (nullptr), not both.
Script envelope_script(const RunData* best, const RunData* baseline, const Envelope& env,
                       const FigureOptions& o) {
  const int n = (best ? best : baseline)->log.dof();
  double t_end = 0;
  for (const RunData* r : {best, baseline})
    if (r && r->log.rows()) t_end = std::max(t_end, r->log.t(r->log.rows() - 1));
  const bool stacked = n >= 3;
  const Stack st = stack_of(n, o);
  Script s = stacked ? stack_script("tune_envelope", "", "", st)
                     : Script{"tune_envelope", "", "", "", n, 1, 0};
  s.caption = std::string("|e_i| [rad] on a log scale per joint: ") +
              (baseline && best ? "the baseline design (the scenario's own), " : "") +
              (baseline && !best ? "the baseline design (the scenario's own) and " : "") +
              (best ? "the best design (the rerun of tuned.yaml, verify/) and " : "") +
              "the envelope b(t) it was scored against (dashed)";
  std::string other;  // the data variables this script reads
  if (best) other += "best_log='../x/log.csv'";
  if (baseline) other += std::string(best ? "; " : "") + "baseline_log='../y/log.csv'";
  s.hint = "Other runs:  gnuplot -e \"" + other + "\" tune_envelope.gp";
  s.body = envelope_block(env, t_end);
  const std::string title =
      std::string("Error envelope: ") + (baseline && best ? "baseline and best design"
                                         : best           ? "best design (no baseline run)"
                                                          : "baseline (no best design's run)");
  s.body += stacked ? stack_begin(st, title) : multiplot(s, title);
  s.body += "set logscale y\nset format y '%.0e'\nset yrange [1e-9<*:*]\n";
  if (stacked) s.body += "set ytics 100\n";
  for (int i = 1; i <= n; ++i) {
    const bool constrained = std::count(env.joints.begin(), env.joints.end(), i) > 0;
    const std::string what =
        fmt::format("joint {}{}", i, constrained ? "" : " (not constrained by the envelope)");
    s.body +=
        stacked ? panel_at(st, i - 1) + panel_label(what) : fmt::format("set title '{}'\n", what);
    std::vector<std::string> curves;
    if (baseline)
      curves.push_back(fmt::format(
          "baseline_log every every_n using 't':(abs(column('e{}'))) with lines ls 2 title "
          "'baseline'",
          i));
    if (best)
      curves.push_back(fmt::format(
          "best_log every every_n using 't':(abs(column('e{}'))) with lines ls 1 title 'best "
          "(verify/)'",
          i));
    if (constrained)
      curves.push_back("$envelope using 1:2 with lines ls 21 title 'envelope b(t)'");
    else if (stacked && i == 1)
      curves.push_back("keyentry with lines ls 21 title 'envelope b(t)'");
    s.body += fmt::format("set ylabel '|e{}| [rad]'\nplot ", i);
    for (std::size_t k = 0; k < curves.size(); ++k) s.body += (k ? ", \\\n     " : "") + curves[k];
    s.body += std::string("\n") + (stacked && i == 1 ? kKeyOff : "");
    ++s.panels;
  }
  s.body += "unset multiplot\n";
  return s;
}

struct TrialRow {
  double id = 0, f = 0, violation = 0;
  bool feasible = false;
};

std::vector<TrialRow> trial_rows(const io::Json& tune, const std::string& file) {
  std::vector<TrialRow> rows;
  for (const auto& t : need(tune, "trials", file, true)) {
    TrialRow r{number(t, "id", file), number(t, "f", file), number(t, "violation", file), false};
    r.feasible = t.contains("feasible") && t["feasible"] == true;
    rows.push_back(r);
  }
  if (rows.empty()) throw InputError(file, "key 'trials': no trial");
  std::stable_sort(rows.begin(), rows.end(),
                   [](const TrialRow& a, const TrialRow& b) { return a.id < b.id; });
  return rows;
}

// trials.csv beside the figure: per trial its objective and violation, and those of the best so far.
void write_trials_csv(const std::string& path, const std::vector<TrialRow>& rows) {
  io::write_file_atomically(path, [&](std::ostream& os) {
    os << "id,f,best_f,violation,best_violation,feasible\n";
    double best_f = std::numeric_limits<double>::infinity(), best_v = std::nan("");
    for (const auto& r : rows) {
      if (r.f < best_f) best_f = r.f, best_v = r.violation;
      const auto num = [](double x) { return std::isfinite(x) ? fmt_num(x) : std::string("NaN"); };
      os << num(r.id) << ',' << num(r.f) << ',' << num(best_f) << ',' << num(r.violation) << ','
         << num(best_v) << ',' << (r.feasible ? 1 : 0) << '\n';
    }
  });
}

// A log axis over the positive finite values of `field`: a factor 2 beyond them (1e-3..1 if none).
std::pair<double, double> log_range(const std::vector<TrialRow>& rows, double TrialRow::*field) {
  double lo = INFINITY, hi = 0;
  for (const auto& r : rows)
    if (const double x = r.*field; std::isfinite(x) && x > 0)
      lo = std::min(lo, x), hi = std::max(hi, x);
  if (!(hi > 0)) return {1e-3, 1.0};
  return {lo / 2, hi * 2};
}

constexpr int kBoundLinePx = 20, kMaxBoundLines = 12;  // the bound list under the panels

// The bound list, as labels at screen positions under the panels (names quoted: user text):
// `lines` lines of kBoundLinePx on a figure H pixels high.
std::string bound_labels(const std::vector<BoundHit>& hits, int lines, int H) {
  std::vector<std::string> text{
      hits.empty() ? fmt::format("No free parameter ended within {:g} % of its range's bounds.",
                                 100 * kBoundTolerance)
                   : fmt::format("Free parameters at a range bound in the best trial (within {:g} "
                                 "% of the searched range):",
                                 100 * kBoundTolerance)};
  for (int k = 0; k < std::min<int>(static_cast<int>(hits.size()), kMaxBoundLines); ++k)
    text.push_back("  " + bound_text(hits[k]));
  if (static_cast<int>(hits.size()) > kMaxBoundLines)
    text.push_back(
        fmt::format("  ... and {} more (armctl plot prints all)", hits.size() - kMaxBoundLines));
  std::string out;
  for (std::size_t k = 0; k < text.size(); ++k)
    out += fmt::format("set label {} {} at screen 0.02, screen {:.4f} left tc rgb '{}'\n", 10 + k,
                       gnuplot_quote(text[k]), (lines - static_cast<double>(k)) * kBoundLinePx / H,
                       hits.empty() ? "#404040" : "#c00000");
  return out;
}

// The two convergence panels, and under them the free parameters that ended at a bound.
Script convergence_script(const std::vector<TrialRow>& rows, const std::string& unit,
                          const std::vector<BoundHit>& hits, const FigureOptions& o) {
  constexpr int kPanelPx = 300;
  const int lines = 1 + std::min<int>(static_cast<int>(hits.size()), kMaxBoundLines) +
                    (static_cast<int>(hits.size()) > kMaxBoundLines);
  const int H = kHeadPx + 2 * kPanelPx + kFootPx + 25 + lines * kBoundLinePx;
  Script s{"tune_convergence", "", "", "", 2, 1, 2};
  s.caption = "objective f and constraint violation V [" + unit +
              "] of every trial (dots: feasible green) and of the best "
              "so far (line), log scales with 0 on the bottom edge; free parameters at a range "
              "bound listed below";
  s.height = H;
  s.width = o.width;
  s.hint = "The data: trials.csv (from tune.json), written by armctl plot beside this script";
  const auto first_feasible =
      std::find_if(rows.begin(), rows.end(), [](const TrialRow& r) { return r.feasible; });
  s.body = "if (!exists(\"trials\")) trials = 'trials.csv'\n";
  s.body += "fmax(a, b) = a > b ? a : b\n";
  s.body +=
      "set multiplot title 'Tuning convergence'\nset xlabel 'trial id'\nset logscale y\nset format "
      "y '%.0e'\n";
  if (first_feasible != rows.end())
    s.body += fmt::format(
        "set arrow 1 from {0}, graph 0 to {0}, graph 1 nohead ls 22\n"
        "set label 1 'first feasible: trial {0}' at {0}, graph 0.92 offset 0.5,0 tc rgb "
        "'#606060'\n",
        fmt_num(first_feasible->id));
  const double top = 1 - kHeadPx / double(H), ph = kPanelPx / double(H);
  const auto panel =
      [&](int k) {  // one trial axis: tic labels and its label under the bottom panel
        return fmt::format(
            "set lmargin at screen 0.09; set rmargin at screen 0.98; set tmargin at screen {:.4f}; "
            "set bmargin at screen {:.4f}\n{}",
            top - k * ph - 5.0 / H, top - (k + 1) * ph + 5.0 / H,
            k == 0 ? "unset xlabel\nset format x ''\n"
                   : "set xlabel 'trial id'\nset format x '% h'\n");
      };
  // Log axes over the positive values; a value of 0 (f of a design settled at once, V inside the
  // envelope) is drawn on the bottom edge, so every trial shows. Fixed ranges: no autoscale failure.
  const auto [f_lo, f_hi] = log_range(rows, &TrialRow::f);
  const auto [v_lo, v_hi] = log_range(rows, &TrialRow::violation);
  s.body +=
      panel(0) +
      fmt::format("set ylabel 'f (0 on the bottom edge)'\nset yrange [{0}:{1}]\nf_floor = {0}\n",
                  fmt_num(f_lo), fmt_num(f_hi)) +
      "set key at graph 0.99, graph 0.97 right top opaque\n"
      "plot trials using 'id':(column('feasible') > 0 ? NaN : fmax(column('f'), f_floor)) with "
      "points pt 7 ps 0.5 lc rgb '#a8a8a8' title 'f of a trial', \\\n"
      "     trials using 'id':(column('feasible') > 0 ? fmax(column('f'), f_floor) : NaN) with "
      "points pt 7 ps 0.5 lc rgb '#009e73' title 'f of a feasible trial', \\\n"
      "     trials using 'id':(fmax(column('best_f'), f_floor)) with steps ls 1 title 'best so "
      "far'\n";
  s.body += panel(1) +
            fmt::format("unset label 1\nset ylabel {}\nset yrange [{}:{}]\nv_floor = {}\n",
                        gnuplot_quote("V [" + unit + "] (0 on the bottom edge)"), fmt_num(v_lo),
                        fmt_num(v_hi), fmt_num(v_lo)) +
            "plot trials using 'id':(column('feasible') > 0 ? NaN : fmax(column('violation'), "
            "v_floor)) with points pt 7 ps 0.5 lc rgb '#a8a8a8' title 'V of a trial', \\\n"
            "     trials using 'id':(column('feasible') > 0 ? fmax(column('violation'), v_floor) : "
            "NaN) with points pt 7 ps 0.5 lc rgb '#009e73' title 'V of a feasible trial', \\\n"
            "     trials using 'id':(fmax(column('best_violation'), v_floor)) with steps ls 1 "
            "title 'V of the best so far'\n";
  s.body += bound_labels(hits, lines, H);
  s.body +=
      "unset border; unset tics; unset xlabel; unset ylabel; unset key; unset arrow 1; unset "
      "logscale y\n"
      "set lmargin at screen 0; set rmargin at screen 1; set tmargin at screen 0.01; set bmargin "
      "at screen 0\n"
      "plot [0:1][0:1] NaN notitle\nunset multiplot\n";
  return s;
}

}  // namespace

namespace {

// Why DIR/baseline/ is not there: the reason tune.json gives (the baseline could not be run), or a
// directory written before armctl tune kept the baseline's run.
std::string baseline_missing(const io::Json& tune) {
  if (tune.contains("baseline_run_error") && tune["baseline_run_error"].is_string())
    return "armctl tune could not run it: " + tune["baseline_run_error"].get<std::string>();
  return "a tune directory from an armctl tune that did not keep the baseline's run yet; run "
         "armctl tune again to have it";
}

// One run of the tuning view (verify/ or baseline/), or nothing and a note saying what is not drawn
// and why: the figures that do not need it are still drawn.
std::optional<RunData> view_run(const std::string& tune_dir, const std::string& sub,
                                const std::string& what, const std::string& if_missing,
                                std::vector<std::string>& notes) {
  const fs::path dir = fs::path(tune_dir) / sub;
  std::error_code ec;
  std::string why;
  if (!fs::exists(dir / "log.csv", ec) && !fs::exists(dir / "log.npy", ec)) {
    why = dir.string() + "/ is missing (" + if_missing + ")";
  } else {
    try {
      return io::load_run_dir(dir.string());
    } catch (const InputError& e) {
      why = std::string("it cannot be read: ") + e.what();
    }
  }
  notes.push_back("tune_envelope: " + what + " is not drawn: " + why);
  return std::nullopt;
}

// out_dir/<name>: a run's errors once (the rows keeping every extremum per pixel column,
// app/figures_data.hpp), unless drafts thin log.csv itself; the file the script reads.
std::string error_data(const RunData& r, const std::string& out_dir, const std::string& name,
                       const FigureOptions& o) {
  if (o.every > 1) return rel(csv_log_path(r), out_dir);
  Decimation d{o.width, {}, {}, {}};
  for (int i = 0; i < r.log.dof(); ++i) d.columns.push_back(r.log.col_e(i));
  write_figure_data((fs::path(out_dir) / name).string(), r.log, d.columns, decimate_rows(r.log, d));
  return name;
}

}  // namespace

TuneView plot_tune(const std::string& tune_dir, const std::string& out_dir,
                   const FigureOptions& o) {
  const std::string file = (fs::path(tune_dir) / "tune.json").string();
  const io::Json tune = read_tune_json(file);
  // not one cut short or mixed
  io::verify_manifest(tune_dir, {"tuned.yaml", "tune.json"}, "armctl tune");
  TuneView v;
  v.violation_unit = violation_unit_of(tune);
  v.at_bounds = bounds_reached(tune, file);
  const Envelope env = envelope_of(tune, file);
  const std::vector<TrialRow> rows = trial_rows(tune, file);
  const std::optional<RunData> best = view_run(
      tune_dir, "verify", "the best design (the rerun of tuned.yaml)",
      "armctl tune writes the rerun of tuned.yaml there; the directory is incomplete", v.notes);
  std::optional<RunData> baseline =
      view_run(tune_dir, "baseline", "the baseline design", baseline_missing(tune), v.notes);
  if (best && baseline && baseline->log.dof() != best->log.dof()) {
    v.notes.push_back(
        fmt::format("tune_envelope: the baseline design is not drawn: {} has {} joints, {} has {}",
                    baseline->log_path, baseline->log.dof(), best->log_path, best->log.dof()));
    baseline.reset();
  }
  if (!best && !baseline)
    v.notes.push_back("tune_envelope is not drawn: it needs verify/ or baseline/ (above)");
  if (o.render) io::find_gnuplot();  // fail before writing anything
  io::ensure_directory(out_dir);
  std::string vars;
  if (best)
    vars += fmt::format("if (!exists(\"best_log\")) best_log = {}  # from {}\n",
                        gnuplot_quote(error_data(*best, out_dir, "best.csv", o)),
                        io::gnuplot_text(rel(best->log_path, out_dir)));
  if (baseline)
    vars += fmt::format("if (!exists(\"baseline_log\")) baseline_log = {}  # from {}\n",
                        gnuplot_quote(error_data(*baseline, out_dir, "baseline.csv", o)),
                        io::gnuplot_text(rel(baseline->log_path, out_dir)));
  write_trials_csv((fs::path(out_dir) / "trials.csv").string(), rows);
  std::vector<Script> scripts;
  if (best || baseline)
    scripts.push_back(
        envelope_script(best ? &*best : nullptr, baseline ? &*baseline : nullptr, env, o));
  scripts.push_back(convergence_script(rows, v.violation_unit, v.at_bounds, o));
  v.figures = render(scripts, out_dir, o, file, vars);
  return v;
}

}  // namespace armctl::app

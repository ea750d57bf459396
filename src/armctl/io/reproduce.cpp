#include "armctl/io/reproduce.hpp"

#include <chrono>
#include <ctime>
#include <filesystem>
#include <ostream>

#include <fmt/format.h>

#include "armctl/error.hpp"
#include "armctl/io/check.hpp"
#include "armctl/io/files.hpp"
#include "armctl/io/gnuplot.hpp"
#include "armctl/version.hpp"

namespace armctl::io {

namespace fs = std::filesystem;

const std::vector<ReproScenario>& reproduction_scenarios() {
  static const std::vector<ReproScenario> list{
      {"paper.yaml", "proposed", "the paper's case study as printed: printed gains, q(0) = (-90, 30) deg",
       true, ""},
      {"paper-zero-error.yaml", "proposed", "the same, started on the trajectory: q(0) = qd(0)", true, ""},
      {"paper-tuned.yaml", "proposed", "the paper's controller with gains from `armctl tune`", false,
       "written by `armctl tune`"},
      {"paper-tuned-nosat.yaml", "proposed",
       "the paper's controller tuned with `allow_saturation: false` (commanded torque within the limits)",
       false, "written by `armctl tune`"},
      {"paper-tuned-sampled.yaml", "proposed",
       "the paper's controller tuned as a digital loop at 1 kHz (sampled mode)", false,
       "written by `armctl tune`"},
      {"compare-dcal.yaml", "comparison",
       "filter-based DCAL output feedback (Burg et al. 1997 / Zhang et al. 2000 family), the paper's comparison",
       false, "the dcal_ofb comparison scenario"},
      {"compare-slotine-li.yaml", "comparison", "Slotine-Li adaptive controller, an extra reference", false,
       "the slotine_li comparison scenario"},
  };
  return list;
}

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::holds: return "holds";
    case Verdict::does_not_hold: return "does not hold";
    case Verdict::not_evaluated: return "not evaluated";
  }
  return "?";
}

const ReproRun* Reproduction::find(const std::string& file) const {
  for (const auto& r : runs)
    if (r.spec.file == file && r.ran()) return &r;
  return nullptr;
}

namespace {

constexpr double kPaperBand = 1e-3;    // rad: "within 0.001 radians" (Conclusion)
constexpr double kPaperSettle = 6.0;   // s: "settling time is less than 6 seconds" (Conclusion)

// Relative to the working directory when below it, else absolute.
std::string shown_path(const std::string& p) {
  const std::string rel = fs::proximate(p).generic_string();
  return rel.rfind("..", 0) == 0 ? fs::absolute(p).lexically_normal().generic_string() : rel;
}

std::string run_command(const ReproRun& r) {
  std::string c = "armctl run " + shown_path(r.path);
  for (const auto& o : r.overrides) c += " --set " + o;
  return c;
}

template <typename F>
std::string per_joint(int n, F f, const char* sep = " / ") {
  std::string s;
  for (int i = 0; i < n; ++i) s += (i ? sep : "") + f(i);
  return s;
}

bool diverged(const ReproRun& r) { return r.result.log.status != simulation::Status::ok; }

// Largest settling time over the joints; none if a joint never settles (or the run diverged).
std::optional<double> settling(const ReproRun& r) {
  if (diverged(r) || r.result.metrics.joints.empty()) return std::nullopt;
  double worst = 0;
  for (const auto& j : r.result.metrics.joints) {
    if (!j.settling_time) return std::nullopt;
    worst = std::max(worst, *j.settling_time);
  }
  return worst;
}

std::string settling_text(const ReproRun& r) {
  const auto& js = r.result.metrics.joints;
  return per_joint(static_cast<int>(js.size()), [&](int i) {
    return js[i].settling_time ? fmt::format("{:.2f} s", *js[i].settling_time) : std::string("never");
  });
}

std::string diverged_text(const ReproRun& r) {
  return fmt::format("the run diverged at t = {:.3g} s ({})", r.result.log.t_failure, r.result.log.message);
}

Claim skipped_claim(Claim c, const std::string& file, const Reproduction& rep) {
  c.verdict = Verdict::not_evaluated;
  for (const auto& r : rep.runs)
    if (r.spec.file == file) c.why = file + ": " + r.skipped;
  if (c.why.empty()) c.why = file + " was not run";
  return c;
}

struct Proposed {
  const char* file;
  const char* suffix;
};
constexpr Proposed kProposed[] = {{"paper.yaml", ""},
                                  {"paper-zero-error.yaml", "z"},
                                  {"paper-tuned.yaml", "t"},
                                  {"paper-tuned-nosat.yaml", "n"},
                                  {"paper-tuned-sampled.yaml", "d"}};

std::string tau_max_text(const Vec& tau_max) {
  return per_joint(static_cast<int>(tau_max.size()), [&](int i) { return fmt::format("{:g}", tau_max[i]); });
}

// C1: tracking error within 0.001 rad.
void claim_tracking(const Reproduction& rep, std::vector<Claim>& out) {
  for (const auto& p : kProposed) {
    Claim c{std::string("C1") + p.suffix, "tracking error within 0.001 rad (0.03 deg) in steady state",
            p.file, "max |e_i| <= 0.001 rad", "", Verdict::not_evaluated, "", ""};
    const ReproRun* r = rep.find(p.file);
    if (!r) { out.push_back(skipped_claim(c, p.file, rep)); continue; }
    const auto& m = r->result.metrics;
    const auto& sc = *r->scenario;
    c.command = run_command(*r);
    c.quick = rep.options.quick;
    c.measured = fmt::format("max |e_i| for t >= {:g} s: {} rad", sc.metrics.settle_after,
                             per_joint(static_cast<int>(m.joints.size()),
                                       [&](int i) { return fmt::format("{:.3g}", m.joints[i].max_abs_e_after); }));
    if (diverged(*r)) {
      c.verdict = Verdict::does_not_hold;
      c.why = diverged_text(*r);
    } else {
      bool ok = true;
      for (const auto& j : m.joints) ok = ok && j.max_abs_e_after <= kPaperBand;
      c.verdict = ok ? Verdict::holds : Verdict::does_not_hold;
      c.why = fmt::format("steady state taken as t >= {:g} s (the settling claim), up to t = {:g} s",
                          sc.metrics.settle_after, m.t_end);
    }
    out.push_back(c);
  }
}

// C2: settling time under 6 s.
void claim_settling(const Reproduction& rep, std::vector<Claim>& out) {
  for (const auto& p : kProposed) {
    Claim c{std::string("C2") + p.suffix, "settling time less than 6 s", p.file, "t_s < 6 s", "",
            Verdict::not_evaluated, "", ""};
    const ReproRun* r = rep.find(p.file);
    if (!r) { out.push_back(skipped_claim(c, p.file, rep)); continue; }
    const auto& sc = *r->scenario;
    c.command = run_command(*r);
    c.quick = rep.options.quick;
    c.measured = fmt::format("settling into the {:g} rad band: {}", sc.metrics.settle_band, settling_text(*r));
    const auto ts = settling(*r);
    if (diverged(*r)) {
      c.verdict = Verdict::does_not_hold;
      c.why = diverged_text(*r);
    } else {
      c.verdict = ts && *ts < kPaperSettle ? Verdict::holds : Verdict::does_not_hold;
      c.why = fmt::format("t_s = first time after which |e_i| stays inside the band until t = {:g} s",
                          r->result.metrics.t_end);
      if (ts && *ts == 0.0) c.why += "; the run starts inside the band";
    }
    out.push_back(c);
  }
}

// C3: torque within the bounds: applied (holds by (16)) and, stricter, commanded.
void claim_torque(const Reproduction& rep, std::vector<Claim>& out) {
  for (const auto& p : kProposed) {
    for (const bool commanded : {false, true}) {
      Claim c{std::string(commanded ? "C3b" : "C3") + p.suffix,
              commanded ? "torque within +-150 / +-35 N m, read strictly: the commanded torque never needs the saturation"
                        : "applied torque within +-150 / +-35 N m",
              p.file, "", "", Verdict::not_evaluated, "", ""};
      const ReproRun* r = rep.find(p.file);
      if (!r) { out.push_back(skipped_claim(c, p.file, rep)); continue; }
      const auto& sc = *r->scenario;
      const auto& js = r->result.metrics.joints;
      const int n = static_cast<int>(js.size());
      c.paper_value = "|tau_i| <= " + tau_max_text(sc.tau_max) + " N m";
      c.command = run_command(*r);
      c.quick = rep.options.quick;
      bool ok = true;
      for (int i = 0; i < n; ++i)
        ok = ok && (commanded ? js[i].peak_tau_cmd : js[i].peak_tau) <= sc.tau_max[i] * (1 + 1e-12);
      c.verdict = ok ? Verdict::holds : Verdict::does_not_hold;
      if (!commanded) {
        c.measured = "peak |tau_i|: " + per_joint(n, [&](int i) { return fmt::format("{:.1f}", js[i].peak_tau); }) + " N m";
        c.why = "by construction: the saturation (16) clips the command; see C3b" + std::string(p.suffix) +
                " for the command itself";
      } else {
        c.measured = "peak |tau_cmd_i|: " +
                     per_joint(n, [&](int i) { return fmt::format("{:.1f}", js[i].peak_tau_cmd); }) +
                     " N m; saturated " +
                     per_joint(n, [&](int i) { return fmt::format("{:.1f}%", 100 * js[i].saturated_fraction); }) +
                     " of the logged instants";
        c.why = "our stricter reading of Figs. 6-7 (the paper shows the input torque inside the bounds); peaks "
                "over the logged instants" +
                (sc.simulation.mode == simulation::Mode::continuous
                     ? fmt::format(" (every {:g} s)", sc.simulation.log_dt)
                     : std::string());
      }
      if (diverged(*r)) c.why += "; " + diverged_text(*r);
      out.push_back(c);
    }
  }
}

// C4: faster settling than the comparison controller (Section 8).
void claim_faster(const Reproduction& rep, std::vector<Claim>& out) {
  struct Cmp {
    const char* id;
    const char* file;
    const char* claim;
  };
  const Cmp cmps[] = {
      {"C4", "compare-dcal.yaml", "settles faster than the comparison controller (Zhang et al. [3]; here filter-based DCAL OFB)"},
      {"C4s", "compare-slotine-li.yaml", "(not a claim of the paper) settles faster than Slotine-Li"}};
  for (const auto& k : cmps) {
    Claim c{k.id, k.claim, "", "t_s(proposed) < t_s(comparison)", "", Verdict::not_evaluated, "", ""};
    const ReproRun* comp = rep.find(k.file);
    if (!comp) {
      c.scenario = k.file;
      out.push_back(skipped_claim(c, k.file, rep));
      continue;
    }
    // The proposed run from the same initial state, else the paper's.
    const ReproRun* prop = nullptr;
    for (const char* f : {"paper.yaml", "paper-zero-error.yaml"}) {
      const ReproRun* r = rep.find(f);
      if (r && r->scenario->initial.q.size() == comp->scenario->initial.q.size() &&
          r->scenario->initial.q.isApprox(comp->scenario->initial.q, 1e-12) && !prop)
        prop = r;
    }
    const bool same_start = prop != nullptr;
    if (!prop) prop = rep.find("paper.yaml");
    if (!prop) { out.push_back(skipped_claim(c, "paper.yaml", rep)); continue; }
    c.scenario = prop->spec.file + " vs " + k.file;
    c.command = run_command(*prop) + " && " + run_command(*comp);
    c.quick = rep.options.quick;
    const auto tp = settling(*prop), tc = settling(*comp);
    auto txt = [](const std::optional<double>& t) { return t ? fmt::format("{:.2f} s", *t) : std::string("never"); };
    c.measured = fmt::format("t_s: {} vs {}", txt(tp), txt(tc));
    if (!tp)
      c.verdict = Verdict::does_not_hold;
    else
      c.verdict = !tc || *tp < *tc ? Verdict::holds : Verdict::does_not_hold;
    c.why = same_start ? "both from the same initial state"
                       : "initial states differ (no proposed run starts where the comparison does)";
    if (!tp) c.why += "; the proposed controller never settles";
    out.push_back(c);
  }
}

// C5: condition (18), the torque bound, and C6: all of (16)-(19), from `armctl check`
// (io::check_scenario; docs/admissibility.md). Judged on the scenario as written (not shortened).
std::string check_command(const ReproRun& r) { return "armctl check " + shown_path(r.path); }

void claim_admissible(const Reproduction& rep, std::vector<Claim>& out) {
  for (const auto& [file, suffix] : {std::pair{"paper.yaml", ""}, std::pair{"paper-tuned.yaml", "t"}}) {
    Claim c{std::string("C5") + suffix,
            "the gains meet the torque condition (18): sup_t ||Yd_i|| ||theta_hat||_M + kv_i + kp_i < tau_max_i",
            file, "met (Sections 4-5: the design keeps tau inside the bounds)", "", Verdict::not_evaluated, "", ""};
    const ReproRun* r = rep.find(file);
    if (!r) { out.push_back(skipped_claim(c, file, rep)); continue; }
    c.command = check_command(*r);
    const auto report = check_scenario(load_scenario(r->path));  // as written, not shortened
    std::vector<const analysis::Condition*> bound, gains;
    for (const auto& k : report.conditions) {
      if (k.equation != "(18)") continue;
      (k.name == "torque_gains" ? gains : bound).push_back(&k);
    }
    if (bound.empty()) {
      c.why = "armctl check evaluates (18) only for bounded_adaptive_ofb, not " + report.controller_type;
      out.push_back(c);
      continue;
    }
    auto values = [](const std::vector<const analysis::Condition*>& v) {
      return per_joint(static_cast<int>(v.size()), [&](int i) { return fmt::format("{:.4g}", v[i]->value); });
    };
    c.measured = "sup_t ||Yd_i|| ||theta_hat||_M + kv_i + kp_i = " + values(bound) + " N m (kv_i + kp_i = " +
                 values(gains) + ") vs tau_max_i = " + tau_max_text(r->scenario->tau_max) + " N m";
    bool pass = true;
    for (const auto* k : bound) pass = pass && k->pass;
    for (const auto* k : gains) pass = pass && k->pass;
    c.verdict = pass ? Verdict::holds : Verdict::does_not_hold;
    c.why = "by armctl check";
    for (const auto* k : gains)
      if (!k->pass) {
        c.why += "; fails even without the sup||Yd|| ||theta_hat||_M term (kv + kp >= tau_max)";
        break;
      }
    for (const auto* k : bound)
      if (!k->note.empty()) {
        c.why += "; " + k->note + " (limits.theta_max not in the scenario)";
        break;
      }
    if (std::string(file) == "paper.yaml") c.why += "; paper-zero-error.yaml has the same gains and trajectory";
    out.push_back(c);
  }
  for (const auto& p : kProposed) {
    Claim c{std::string("C6") + p.suffix, "the design is admissible: all conditions (16)-(19) of Sections 4-5 hold",
            p.file, "admissible", "", Verdict::not_evaluated, "", ""};
    const ReproRun* r = rep.find(p.file);
    if (!r) { out.push_back(skipped_claim(c, p.file, rep)); continue; }
    c.command = check_command(*r);
    const auto report = check_scenario(load_scenario(r->path));  // as written, not shortened
    const auto failed = report.failures();
    c.measured = fmt::format("{} of {} conditions fail", failed.size(), report.conditions.size());
    if (!failed.empty()) c.measured += ": " + analysis::failure_summary(report);
    c.verdict = failed.empty() ? Verdict::holds : Verdict::does_not_hold;
    c.why = "by armctl check (see docs/admissibility.md for the readings of the garbled formulas)";
    if (!report.controller_conditions) c.why += "; only (16) applies to " + report.controller_type;
    out.push_back(c);
  }
}

std::string md(std::string s) {  // a markdown table cell
  std::string out;
  for (char ch : s) {
    if (ch == '|') out += "\\|";
    else if (ch == '\n') out += ' ';
    else out += ch;
  }
  return out;
}

std::string deg_list(const Vec& q) {
  return per_joint(static_cast<int>(q.size()), [&](int i) { return fmt::format("{:.4g}", q[i] * 180 / M_PI); }, ", ");
}

std::string now_utc() {
  const std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", std::gmtime(&t));
  return buf;
}

}  // namespace

const std::vector<ClaimBuilder>& claim_builders() {
  static const std::vector<ClaimBuilder> b{claim_tracking, claim_settling, claim_torque, claim_faster,
                                           claim_admissible};
  return b;
}

std::vector<Claim> evaluate_claims(const Reproduction& r) {
  std::vector<Claim> out;
  for (const auto& b : claim_builders()) b(r, out);
  return out;
}

Reproduction reproduce(const ReproduceOptions& o) {
  Reproduction rep;
  rep.options = o;
  std::ostream* log = o.progress;
  if (!fs::is_directory(o.scenarios_dir))
    throw InputError(o.scenarios_dir, "scenarios directory not found (give --scenarios DIR)");
  if (o.figures) {  // before any run: say at once that figures cannot be made
    try {
      find_gnuplot();
    } catch (const InputError& e) {
      throw InputError(e.where(), std::string(e.what()).substr(e.where().size() + 2) +
                                      "; or skip the figures with --no-figures");
    }
  }
  ensure_directory(o.out_dir);
  FigureOptions fo;
  fo.format = o.format;
  for (const auto& spec : reproduction_scenarios()) {
    ReproRun r;
    r.spec = spec;
    r.path = (fs::path(o.scenarios_dir) / spec.file).string();
    r.present = fs::exists(r.path);
    if (!r.present) {
      if (spec.required) throw InputError(r.path, "missing: the reproduction needs it");
      r.skipped = "not present in " + shown_path(o.scenarios_dir) + " (" + spec.if_absent + ")";
      if (log) *log << "skip " << spec.file << ": " << r.skipped << "\n";
      rep.runs.push_back(std::move(r));
      continue;
    }
    try {
      if (o.quick) {  // shorten: the claims need t > 6 s, the figures do not need 1 ms rows
        const Scenario full = load_scenario(r.path);
        if (full.simulation.duration > o.quick_duration)
          r.overrides.push_back(fmt::format("simulation.duration={:g}", o.quick_duration));
        if (full.simulation.mode == simulation::Mode::continuous && full.simulation.log_dt < o.quick_log_dt)
          r.overrides.push_back(fmt::format("simulation.log_dt={:g}", o.quick_log_dt));
      }
      r.scenario = load_scenario(r.path, r.overrides);
    } catch (const InputError& e) {
      if (spec.required) throw;
      r.skipped = std::string("could not be loaded: ") + e.what();
      if (log) *log << "skip " << spec.file << ": " << r.skipped << "\n";
      rep.runs.push_back(std::move(r));
      continue;
    }
    if (log) *log << "run  " << run_command(r) << "\n" << std::flush;
    try {
      r.result = run_scenario(*r.scenario);
    } catch (const NumericalFailure& e) {
      r.result.log.status = simulation::Status::diverged;
      r.result.log.message = e.what();
    }
    if (r.result.log.rows() == 0) {
      r.skipped = "the run produced no log (" + r.result.log.message + ")";
      rep.runs.push_back(std::move(r));
      continue;
    }
    r.run_dir = "runs/" + r.scenario->name;
    write_run_dir((fs::path(o.out_dir) / r.run_dir).string(), *r.scenario, r.result);
    if (log) *log << "     " << human_summary(*r.scenario, r.result);
    if (o.figures) {
      r.figure_dir = "figures/" + r.scenario->name;
      r.figures = plot_run(load_run_dir((fs::path(o.out_dir) / r.run_dir).string()),
                           (fs::path(o.out_dir) / r.figure_dir).string(), fo);
      if (log) *log << "     " << r.figures.size() << " figures in " << shown_path((fs::path(o.out_dir) / r.figure_dir).string()) << "\n";
    }
    rep.runs.push_back(std::move(r));
  }
  if (o.figures) {
    std::vector<RunData> data;
    for (const auto& r : rep.runs)
      if (r.ran()) data.push_back(load_run_dir((fs::path(o.out_dir) / r.run_dir).string()));
    if (data.size() >= 2) rep.compare_figures = plot_compare(data, (fs::path(o.out_dir) / "figures/compare").string(), fo);
  }
  rep.claims = evaluate_claims(rep);
  rep.report_path = (fs::path(o.out_dir) / "report.md").string();
  const std::string text = report_markdown(rep);
  write_file_atomically(rep.report_path, [&](std::ostream& os) { os << text; });
  return rep;
}

std::string report_markdown(const Reproduction& rep) {
  const auto& o = rep.options;
  std::string s = "# Reproduction report: adaptive output-feedback tracking with bounded torque\n\n";
  s += fmt::format("Made by `armctl reproduce{}` (armctl {}, revision {}) on {}, from the scenarios in `{}`.\n\n",
                   o.quick ? " --quick" : "", kVersion, kGitRevision, now_utc(), shown_path(o.scenarios_dir));
  if (o.quick)
    s += fmt::format("**Quick mode**: runs cut to {:g} s and logged every {:g} s (continuous mode). Verdicts "
                     "marked *(quick)* come from these short runs; `armctl reproduce` makes the full 20 s runs.\n\n",
                     o.quick_duration, o.quick_log_dt);
  s += "## Scenarios\n\n";
  s += "| scenario | file | role | controller | q(0) [deg] | mode, duration | status | max \\|e\\| after settle_after [rad] | settling | wall [s] |\n";
  s += "|---|---|---|---|---|---|---|---|---|---|\n";
  std::string skipped;
  for (const auto& r : rep.runs) {
    if (!r.ran()) {
      skipped += "- `" + r.spec.file + "` (" + r.spec.what + "): " + r.skipped + "\n";
      continue;
    }
    const auto& sc = *r.scenario;
    const auto& m = r.result.metrics;
    std::string status = simulation::to_string(r.result.log.status);
    if (diverged(r)) status += fmt::format(" at t = {:.3g} s", r.result.log.t_failure);
    s += fmt::format("| {} | `{}` | {}: {} | {} | {} | {}, {:g} s | {} | {} | {} | {:.3g} |\n", sc.name,
                     shown_path(r.path), r.spec.role, md(r.spec.what), sc.controller->type(),
                     deg_list(sc.initial.q),
                     sc.simulation.mode == simulation::Mode::sampled ? "sampled" : "continuous",
                     sc.simulation.duration, status,
                     per_joint(static_cast<int>(m.joints.size()),
                               [&](int i) { return fmt::format("{:.3g}", m.joints[i].max_abs_e_after); }),
                     settling_text(r), r.result.stats.wall_s);
  }
  if (!skipped.empty()) s += "\nNot run:\n\n" + skipped;
  s += "\nEach run directory (`runs/<scenario>/`) holds `log.csv` and `summary.json`.\n\n";

  s += "## Claims\n\n";
  s += "| # | claim of the paper | judged on | paper | measured | verdict | why / caveat | reproduce with |\n";
  s += "|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : rep.claims) {
    std::string v = std::string("**") + to_string(c.verdict) + "**";
    if (c.quick && c.verdict != Verdict::not_evaluated) v += " *(quick)*";
    s += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", c.id, md(c.claim), md(c.scenario),
                     md(c.paper_value), md(c.measured), v, md(c.why),
                     c.command.empty() ? "" : "`" + md(c.command) + "`");
  }
  s += "\nVerdicts: *holds* = our run meets the paper's stated value; *does not hold* = it does not; "
       "*not evaluated* = the run or the tool needed is missing (the caveat says which). The paper's values "
       "are from its Section 7 and Conclusion; settling uses each scenario's `settle_band`.\n\n";

  s += "## Figures\n\n";
  s += "Each image has its gnuplot script next to it (`.gp`, reading the run's `log.csv`): edit it and run "
       "`gnuplot NAME.gp` in that directory. See docs/figures.md.\n\n";
  auto figs = [&](const std::vector<Figure>& fs_) {
    for (const auto& f : fs_) {
      const std::string img = fs::relative(f.image, o.out_dir).generic_string();
      const std::string gp = fs::relative(f.script, o.out_dir).generic_string();
      s += fmt::format("![{}]({})\n\n*{}*{}. Script: [`{}`]({})\n\n", f.id, img, md(f.caption),
                       f.paper_ref.empty() ? "" : " (paper " + f.paper_ref + ")", gp, gp);
    }
  };
  for (const auto& r : rep.runs) {
    if (!r.ran() || r.figures.empty()) continue;
    s += "### " + r.scenario->name + "\n\n" + r.spec.what + ".\n\n";
    figs(r.figures);
  }
  if (!rep.compare_figures.empty()) {
    s += "### All runs compared (paper Figs. 9-10 style)\n\n";
    figs(rep.compare_figures);
  }
  if (!o.figures) s += "(figures not made: --no-figures)\n";
  return s;
}

std::string claims_text(const std::vector<Claim>& claims) {
  std::string s;
  for (const auto& c : claims) {
    s += fmt::format("  {:<5} {:<14} {:<24} {}\n", c.id,
                     std::string(to_string(c.verdict)) + (c.quick && c.verdict != Verdict::not_evaluated ? "*" : ""),
                     c.scenario.substr(0, 24), c.measured.empty() ? c.why : c.measured);
  }
  return s;
}

}  // namespace armctl::io

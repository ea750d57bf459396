#include "armctl/app/claims.hpp"

#include <fmt/format.h>

#include "armctl/analysis/metrics.hpp"
#include "armctl/app/check.hpp"
#include "armctl/names.hpp"

namespace armctl::app {

const PaperValues& paper_values() {
  static const PaperValues v;
  return v;
}

namespace {

// The 2-link rows: the paper's case study, the tuned designs, the comparisons, the mismatch study.
std::vector<ReproScenario> two_link_scenarios() {
  return {
      {"paper.yaml", "proposed",
       "the paper's case study as printed: printed gains, q(0) = (-90, 30) deg", true, "",
       ReproScenario::PaperFigures::case_study},
      {"paper-zero-error.yaml", "proposed", "the same, started on the trajectory: q(0) = qd(0)",
       true, "", ReproScenario::PaperFigures::case_study},
      {"paper-tuned.yaml", "proposed", "the paper's controller with gains from `armctl tune`",
       false, "written by `armctl tune`"},
      {"paper-tuned-nosat.yaml", "proposed",
       "the paper's controller tuned with `allow_saturation: false` (commanded torque within the "
       "limits)",
       false, "written by `armctl tune`"},
      {"paper-tuned-sampled.yaml", "proposed",
       "the paper's controller tuned as a digital loop at 1 kHz (sampled mode)", false,
       "written by `armctl tune`"},
      {"compare-dcal.yaml", "comparison",
       "filter-based DCAL output feedback (Burg et al. 1997 / Zhang et al. 2000 family), the "
       "paper's comparison",
       false, "the dcal_ofb comparison scenario", ReproScenario::PaperFigures::comparison},
      {"compare-slotine-li.yaml", "comparison",
       "Slotine-Li adaptive controller, an extra reference", false,
       "the slotine_li comparison scenario"},
      {"paper-tuned-mujoco.yaml", "cross-engine",
       "paper-tuned-sampled with MuJoCo 2.2 as the simulated arm (same arm, RK4, 10 substeps)",
       false, "the MuJoCo plant scenario"},
      {"mismatch-payload.yaml", "mismatch",
       "1 kg payload (20 % of m2) at the tip from t = 8 s, adaptation on", false,
       "a mismatch scenario"},
      {"mismatch-payload-fixed.yaml", "mismatch",
       "1 kg payload (20 % of m2) at the tip from t = 8 s, adaptation off (Gamma = 0, nominal "
       "theta_hat)",
       false, "a mismatch scenario"},
      {"mismatch-friction.yaml", "mismatch",
       "unmodelled friction (20 % of sup |G| at peak speed) from t = 8 s, adaptation on", false,
       "a mismatch scenario"},
      {"mismatch-friction-fixed.yaml", "mismatch",
       "unmodelled friction (20 % of sup |G| at peak speed) from t = 8 s, adaptation off", false,
       "a mismatch scenario"},
      {"mismatch-disturbance.yaml", "mismatch",
       "step disturbance of 10 % of tau_max from t = 8 s, adaptation on", false,
       "a mismatch scenario"},
      {"mismatch-disturbance-fixed.yaml", "mismatch",
       "step disturbance of 10 % of tau_max from t = 8 s, adaptation off", false,
       "a mismatch scenario"},
  };
}

// The same mismatch study on the Panda design with margin (0.4 s of CPU per 20 s run: not kept
// for --arms).
std::vector<ReproScenario> panda_mismatch_scenarios() {
  return {
      {"panda-mismatch-payload.yaml", "mismatch",
       "Panda: 2 kg at the flange from t = 8 s, adaptation on", false, "a mismatch scenario"},
      {"panda-mismatch-payload-fixed.yaml", "mismatch",
       "Panda: 2 kg at the flange from t = 8 s, adaptation off (Gamma = 0, nominal theta_hat)",
       false, "a mismatch scenario"},
      {"panda-mismatch-friction.yaml", "mismatch",
       "Panda: unmodelled friction (20 % of Gaz et al. 2019) from t = 8 s, adaptation on", false,
       "a mismatch scenario"},
      {"panda-mismatch-friction-fixed.yaml", "mismatch",
       "Panda: unmodelled friction (20 % of Gaz et al. 2019) from t = 8 s, adaptation off", false,
       "a mismatch scenario"},
      {"panda-mismatch-disturbance.yaml", "mismatch",
       "Panda: step disturbance of 10 % of tau_max from t = 8 s, adaptation on", false,
       "a mismatch scenario"},
      {"panda-mismatch-disturbance-fixed.yaml", "mismatch",
       "Panda: step disturbance of 10 % of tau_max from t = 8 s, adaptation off", false,
       "a mismatch scenario"},
  };
}

}  // namespace

const std::vector<ReproScenario>& reproduction_scenarios() {
  static const std::vector<ReproScenario> list = [] {
    std::vector<ReproScenario> all = two_link_scenarios();
    for (auto& s : panda_mismatch_scenarios()) all.push_back(std::move(s));
    return all;
  }();
  return list;
}

const std::vector<std::string>& reproduction_arms() {
  static const std::vector<std::string> arms{"panda", "puma560"};
  return arms;
}

namespace {

// The file of an arm's controller row. The Panda's paper row is the design with margin:
// panda-paper-tuned.yaml (the first search's result) sits on the edge of the 0.001 rad band and
// its verdict flips with round-off of the plant (docs/reproduction.md, "A Panda design with
// margin"), so the report judges the refined design; the band-edge file stays a scenario.
std::string arm_file(const std::string& arm, const std::string& key) {
  if (arm == "panda" && key == "paper") return "panda-paper-tuned-margin.yaml";
  return arm + "-" + key + "-tuned.yaml";
}

}  // namespace

std::vector<ReproScenario> arm_scenarios() {
  struct Controller {
    const char *key, *role, *what;
  };
  static const Controller controllers[] = {
      {"paper", "proposed", "the paper's controller (bounded_adaptive_ofb), tuned"},
      {"dcal", "comparison", "filter-based DCAL output feedback, tuned"},
      {"slotine-li", "comparison", "Slotine-Li adaptive controller, tuned"},
      {"pd-gravity", "comparison", "PD + exact gravity compensation, tuned"}};
  std::vector<ReproScenario> out;
  for (const auto& arm : reproduction_arms())
    for (const auto& c : controllers) {
      const std::string file = arm_file(arm, c.key);
      const std::string what =
          c.what + std::string(file.find("-margin") != std::string::npos
                                   ? ", refined inside a 0.8e-3 rad envelope (margin)"
                                   : "");
      ReproScenario s{file, c.role, arm + " arm (URDF): " + what,
                      true, "",     ReproScenario::PaperFigures::none,
                      arm};
      out.push_back(s);
    }
  return out;
}

const std::vector<ReproScenario>& arm_plant_scenarios() {
  using P = ReproScenario::PaperFigures;
  auto row = [](const char* file, const char* role, const char* what) {
    return ReproScenario{file, role, what, false, "a Panda plant scenario", P::none, "panda"};
  };
  static const std::vector<ReproScenario> list{
      row("panda-paper-tuned-margin-mujoco.yaml", "cross-engine",
          "panda arm (URDF): the paper design with margin, MuJoCo 2.2 as the simulated arm"),
  };
  return list;
}

const std::vector<ProposedRun>& proposed_runs() {
  static const std::vector<ProposedRun> list{{"paper.yaml", ""},
                                             {"paper-zero-error.yaml", "z"},
                                             {"paper-tuned.yaml", "t"},
                                             {"paper-tuned-nosat.yaml", "n"},
                                             {"paper-tuned-sampled.yaml", "d"}};
  return list;
}

const std::vector<ComparisonClaim>& comparison_claims() {
  static const std::vector<ComparisonClaim> list{
      {"C4", "compare-dcal.yaml",
       "settles faster than the comparison controller (Zhang et al. [3]; here filter-based DCAL "
       "OFB)"},
      {"C4s", "compare-slotine-li.yaml",
       "(not a claim of the paper) settles faster than Slotine-Li"}};
  return list;
}

namespace {

bool diverged(const ReproRun& r) { return r.result.log.status != simulation::Status::ok; }

// The arm's settling time (analysis::slowest_settling); none if the run diverged.
std::optional<double> settling(const ReproRun& r) {
  if (diverged(r)) return std::nullopt;
  return analysis::slowest_settling(r.result.metrics.joints);
}

std::string settling_text(const ReproRun& r) {
  const auto& js = r.result.metrics.joints;
  return per_joint(static_cast<int>(js.size()), [&](int i) {
    return js[i].settling_time ? fmt::format("{:.2f} s", *js[i].settling_time)
                               : std::string("never");
  });
}

std::string diverged_text(const ReproRun& r) {
  return fmt::format("the run diverged at t = {:.3g} s ({})", r.result.log.t_failure,
                     r.result.log.message);
}

Claim skipped_claim(Claim c, const std::string& file, const Reproduction& rep) {
  c.verdict = Verdict::not_evaluated;
  for (const auto& r : rep.runs)
    if (r.spec.file == file) c.why = file + ": " + r.skipped;
  if (c.why.empty()) c.why = file + " was not run";
  return c;
}

std::string tau_max_text(const Vec& tau_max) {
  return per_joint(static_cast<int>(tau_max.size()),
                   [&](int i) { return fmt::format("{:g}", tau_max[i]); });
}

// C1: tracking error within 0.001 rad.
Claim claim_tracking_on(const Reproduction& rep, const ReproRun& r, Claim c) {
  const auto& m = r.result.metrics;
  const auto& sc = *r.scenario;
  c.command = run_command(r);
  c.quick = rep.options.quick;
  c.measured = fmt::format("max |e_i| for t >= {:g} s: {} rad", sc.metrics.settle_after,
                           per_joint(static_cast<int>(m.joints.size()), [&](int i) {
                             return fmt::format("{:.3g}", m.joints[i].max_abs_e_after);
                           }));
  if (diverged(r)) {
    c.verdict = Verdict::does_not_hold;
    c.why = diverged_text(r);
    return c;
  }
  bool ok = true;
  for (const auto& j : m.joints) ok = ok && j.max_abs_e_after <= paper_values().band;
  c.verdict = ok ? Verdict::holds : Verdict::does_not_hold;
  c.why = fmt::format("steady state taken as t >= {:g} s (the settling claim), up to t = {:g} s",
                      sc.metrics.settle_after, m.t_end);
  return c;
}

// The claim `id` + suffix on each proposed run: judged by on(rep, run, claim), or skipped when the
// run is missing.
template <typename On>
void claim_each_proposed(const Reproduction& rep, const char* id, const char* claim,
                         const char* paper_value, On on, std::vector<Claim>& out) {
  for (const auto& p : proposed_runs()) {
    Claim c;  // measured, why, command: filled by `on`; verdict: not_evaluated until then
    c.id = std::string(id) + p.suffix;
    c.claim = claim;
    c.scenario = p.file;
    c.paper_value = paper_value;
    const ReproRun* r = rep.find(p.file);
    out.push_back(r ? on(rep, *r, c) : skipped_claim(c, p.file, rep));
  }
}

void claim_tracking(const Reproduction& rep, std::vector<Claim>& out) {
  claim_each_proposed(rep, "C1", "tracking error within 0.001 rad (0.03 deg) in steady state",
                      "max |e_i| <= 0.001 rad", claim_tracking_on, out);
}

// C2: settling time under 6 s.
Claim claim_settling_on(const Reproduction& rep, const ReproRun& r, Claim c) {
  const auto& sc = *r.scenario;
  c.command = run_command(r);
  c.quick = rep.options.quick;
  c.measured =
      fmt::format("settling into the {:g} rad band: {}", sc.metrics.settle_band, settling_text(r));
  const auto ts = settling(r);
  if (diverged(r)) {
    c.verdict = Verdict::does_not_hold;
    c.why = diverged_text(r);
    return c;
  }
  c.verdict = ts && *ts < paper_values().settling ? Verdict::holds : Verdict::does_not_hold;
  c.why = fmt::format("t_s = first time after which |e_i| stays inside the band until t = {:g} s",
                      r.result.metrics.t_end);
  if (ts && *ts == 0.0) c.why += "; the run starts inside the band";
  return c;
}

void claim_settling(const Reproduction& rep, std::vector<Claim>& out) {
  claim_each_proposed(rep, "C2", "settling time less than 6 s", "t_s < 6 s", claim_settling_on,
                      out);
}

// C3: torque within the bounds: applied (holds by (16)) and, stricter (C3b), commanded.
Claim claim_torque_on(const Reproduction& rep, const ReproRun& r, Claim c, bool commanded,
                      const std::string& suffix) {
  const auto& sc = *r.scenario;
  const auto& js = r.result.metrics.joints;
  const int n = static_cast<int>(js.size());
  c.paper_value = "|tau_i| <= " + tau_max_text(sc.tau_max) + " N m";
  c.command = run_command(r);
  c.quick = rep.options.quick;
  bool ok = true;
  for (int i = 0; i < n; ++i)
    ok = ok && (commanded ? js[i].peak_tau_cmd : js[i].peak_tau) <= sc.tau_max[i] * (1 + 1e-12);
  // A diverged run meets no claim: its peaks cover only the time before it stopped (as C1, C2).
  c.verdict = ok && !diverged(r) ? Verdict::holds : Verdict::does_not_hold;
  if (!commanded) {
    c.measured = "peak |tau_i|: " +
                 per_joint(n, [&](int i) { return fmt::format("{:.1f}", js[i].peak_tau); }) +
                 " N m";
    c.why = "by construction: the saturation (16) clips the command; see C3b" + suffix +
            " for the command itself";
  } else {
    c.measured =
        "peak |tau_cmd_i|: " +
        per_joint(n, [&](int i) { return fmt::format("{:.1f}", js[i].peak_tau_cmd); }) +
        " N m; saturated " +
        per_joint(n,
                  [&](int i) { return fmt::format("{:.1f}%", 100 * js[i].saturated_fraction); }) +
        " of the time";
    c.why = std::string(
                "our stricter reading of Figs. 6-7 (the paper shows the input torque inside the "
                "bounds); "
                "peaks and saturation measured in the loop, at every ") +
            (sc.simulation.mode == simulation::Mode::continuous ? "accepted solver step"
                                                                : "control sample");
  }
  if (diverged(r)) c.why = diverged_text(r) + "; the peaks are those before it";
  return c;
}

void claim_torque(const Reproduction& rep, std::vector<Claim>& out) {
  for (const auto& p : proposed_runs()) {
    for (const bool commanded : {false, true}) {
      Claim c{std::string(commanded ? "C3b" : "C3") + p.suffix,
              commanded ? "torque within +-150 / +-35 N m, read strictly: the commanded torque "
                          "never needs the saturation"
                        : "applied torque within +-150 / +-35 N m",
              p.file,
              "",
              "",
              Verdict::not_evaluated,
              "",
              ""};
      const ReproRun* r = rep.find(p.file);
      out.push_back(r ? claim_torque_on(rep, *r, c, commanded, p.suffix)
                      : skipped_claim(c, p.file, rep));
    }
  }
}

}  // namespace

// The proposed run from the same initial state as `comp`, else the paper's; `same_start` says which.
const ReproRun* proposed_for(const Reproduction& rep, const ReproRun& comp, bool& same_start) {
  const ReproRun* prop = nullptr;
  for (const char* f : {"paper.yaml", "paper-zero-error.yaml"}) {
    const ReproRun* r = rep.find(f);
    if (r && r->scenario->initial.q.size() == comp.scenario->initial.q.size() &&
        r->scenario->initial.q.isApprox(comp.scenario->initial.q, 1e-12) && !prop)
      prop = r;
  }
  same_start = prop != nullptr;
  return prop ? prop : rep.find("paper.yaml");
}

namespace {

// C4: faster settling than the comparison controller (Section 8).
void claim_faster(const Reproduction& rep, std::vector<Claim>& out) {
  for (const auto& k : comparison_claims()) {
    Claim c{k.id, k.claim, "", "t_s(proposed) < t_s(comparison)", "", Verdict::not_evaluated,
            "",   ""};
    const ReproRun* comp = rep.find(k.file);
    if (!comp) {
      c.scenario = k.file;
      out.push_back(skipped_claim(c, k.file, rep));
      continue;
    }
    bool same_start = false;
    const ReproRun* prop = proposed_for(rep, *comp, same_start);
    if (!prop) {
      out.push_back(skipped_claim(c, "paper.yaml", rep));
      continue;
    }
    c.scenario = prop->spec.file + " vs " + k.file;
    c.command = run_command(*prop) + " && " + run_command(*comp);
    c.quick = rep.options.quick;
    const auto tp = settling(*prop), tc = settling(*comp);
    auto txt = [](const std::optional<double>& t) {
      return t ? fmt::format("{:.2f} s", *t) : std::string("never");
    };
    c.measured = fmt::format("t_s: {} vs {}", txt(tp), txt(tc));
    c.verdict = tp && (!tc || *tp < *tc) ? Verdict::holds : Verdict::does_not_hold;
    c.why = same_start ? "both from the same initial state"
                       : "initial states differ (no proposed run starts where the comparison does)";
    if (diverged(*prop))
      c.why += "; the proposed run diverged: " + diverged_text(*prop);
    else if (!tp)
      c.why += "; the proposed controller never settles";
    if (diverged(*comp)) c.why += "; the comparison run diverged: " + diverged_text(*comp);
    out.push_back(c);
  }
}

// C5: condition (18), the torque bound, and C6: all of (16)-(19), from `armctl check`
// (app::check_scenario; docs/admissibility.md). Judged on the scenario as written (not shortened).
std::string check_command(const ReproRun& r) { return "armctl check " + shown_path(r.path); }

std::string condition_values(const std::vector<const analysis::Condition*>& v) {
  return per_joint(static_cast<int>(v.size()),
                   [&](int i) { return fmt::format("{:.4g}", v[i]->value); });
}

Claim claim_condition_18_on(const ReproRun& r, Claim c, const std::string& file) {
  c.command = check_command(r);
  const auto report = check_scenario(io::load_scenario(r.path));  // as written, not shortened
  std::vector<const analysis::Condition*> bound, gains;
  for (const auto& k : report.conditions) {
    if (k.equation != "(18)") continue;
    (k.name == "torque_gains" ? gains : bound).push_back(&k);
  }
  if (bound.empty()) {
    c.why =
        "armctl check evaluates (18) only for bounded_adaptive_ofb, not " + report.controller_type;
    return c;
  }
  c.measured = "sup_t ||Yd_i|| ||theta_hat||_M + kv_i + kp_i = " + condition_values(bound) +
               " N m (kv_i + kp_i = " + condition_values(gains) +
               ") vs tau_max_i = " + tau_max_text(r.scenario->tau_max) + " N m";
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
  if (file == "paper.yaml") c.why += "; paper-zero-error.yaml has the same gains and trajectory";
  return c;
}

void claim_condition_18(const Reproduction& rep, std::vector<Claim>& out) {
  for (const auto& [file, suffix] :
       {std::pair{"paper.yaml", ""}, std::pair{"paper-tuned.yaml", "t"}}) {
    Claim c{std::string("C5") + suffix,
            "the gains meet the torque condition (18): sup_t ||Yd_i|| ||theta_hat||_M + kv_i + "
            "kp_i < tau_max_i",
            file,
            "met (Sections 4-5: the design keeps tau inside the bounds)",
            "",
            Verdict::not_evaluated,
            "",
            ""};
    const ReproRun* r = rep.find(file);
    out.push_back(r ? claim_condition_18_on(*r, c, file) : skipped_claim(c, file, rep));
  }
}

Claim claim_admissible_on(const ReproRun& r, Claim c) {
  c.command = check_command(r);
  const auto report = check_scenario(io::load_scenario(r.path));  // as written, not shortened
  const auto failed = report.failures();
  c.measured = fmt::format("{} of {} conditions fail", failed.size(), report.conditions.size());
  if (!failed.empty()) c.measured += ": " + analysis::failure_summary(report);
  c.verdict = failed.empty() ? Verdict::holds : Verdict::does_not_hold;
  c.why = "by armctl check (see docs/admissibility.md for the readings of the garbled formulas)";
  if (!report.controller_conditions) c.why += "; only (16) applies to " + report.controller_type;
  return c;
}

void claim_admissible(const Reproduction& rep, std::vector<Claim>& out) {
  for (const auto& p : proposed_runs()) {
    Claim c{std::string("C6") + p.suffix,
            "the design is admissible: all conditions (16)-(19) of Sections 4-5 hold",
            p.file,
            "admissible",
            "",
            Verdict::not_evaluated,
            "",
            ""};
    const ReproRun* r = rep.find(p.file);
    out.push_back(r ? claim_admissible_on(*r, c) : skipped_claim(c, p.file, rep));
  }
}

// The arms of --arms: C1-C3b on each arm run, the id suffixed with the file's stem.
void claim_arms(const Reproduction& rep, std::vector<Claim>& out) {
  if (!rep.options.arms) return;
  std::vector<ReproScenario> judged = arm_scenarios();
  for (const auto& s : arm_plant_scenarios())
    if (s.role != "mismatch") judged.push_back(s);
  for (const auto& spec : judged) {
    const std::string stem = spec.file.substr(0, spec.file.size() - 5), file = spec.file;
    const std::string tau = "torque within the arm's limits tau_max";
    Claim c1{"C1-" + stem, "tracking error within 0.001 rad in steady state",
             file,         "max |e_i| <= 0.001 rad",
             "",           Verdict::not_evaluated,
             "",           ""};
    Claim c2{"C2-" + stem, "settling time less than 6 s", file, "t_s < 6 s",
             "",           Verdict::not_evaluated,        "",   ""};
    Claim c3{"C3-" + stem, "applied " + tau, file, "", "", Verdict::not_evaluated, "", ""};
    Claim c3b{"C3b-" + stem,
              tau + ", read strictly: the commanded torque never needs the saturation",
              file,
              "",
              "",
              Verdict::not_evaluated,
              "",
              ""};
    const ReproRun* r = rep.find(file);
    if (!r) {
      for (Claim* c : {&c1, &c2, &c3, &c3b}) out.push_back(skipped_claim(*c, file, rep));
      continue;
    }
    out.push_back(claim_tracking_on(rep, *r, c1));
    out.push_back(claim_settling_on(rep, *r, c2));
    out.push_back(claim_torque_on(rep, *r, c3, false, "-" + stem));
    out.push_back(claim_torque_on(rep, *r, c3b, true, "-" + stem));
  }
}

}  // namespace

const std::vector<ClaimBuilder>& claim_builders() {
  static const std::vector<ClaimBuilder> b{claim_tracking, claim_settling,     claim_torque,
                                           claim_faster,   claim_condition_18, claim_admissible,
                                           claim_arms};
  return b;
}

std::vector<Claim> evaluate_claims(const Reproduction& r) {
  std::vector<Claim> out;
  for (const auto& b : claim_builders()) b(r, out);
  return out;
}

}  // namespace armctl::app

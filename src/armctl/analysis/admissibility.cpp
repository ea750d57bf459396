#include "armctl/analysis/admissibility.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace armctl::analysis {
namespace {

using Json = nlohmann::ordered_json;

Json num(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }
Json vec_json(const Eigen::Ref<const Eigen::VectorXd>& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(num(v(i)));
  return a;
}

Json estimate_json(const Estimate& e) {
  return {{"kind", e.kind},
          {"method", e.method},
          {"sampling", e.sampling},
          {"samples", e.samples},
          {"grid_per_axis", e.grid_per_axis},
          {"directions", e.directions},
          {"refined_starts", e.refined_starts}};
}

}  // namespace

bool AdmissibilityReport::all_pass() const {
  for (const auto& c : conditions)
    if (!c.pass) return false;
  return true;
}

std::vector<const Condition*> AdmissibilityReport::failures() const {
  std::vector<const Condition*> f;
  for (const auto& c : conditions)
    if (!c.pass) f.push_back(&c);
  return f;
}

namespace {

// (16): tau_max_i > sup_q |G_i(q)|, whatever the controller.
void gravity_conditions(const AdmissibilityInput& in, AdmissibilityReport& r) {
  for (int i = 0; i < in.arm->dof(); ++i)
    r.conditions.push_back(
        control::make_condition("gravity", "(16)", i + 1, in.tau_max(i), ">", r.gravity_sup(i),
                                "torque limit above the largest gravity torque sup|G_i|"));
}

// What the controller's own conditions may use, including the residual-dynamics constants of (9)
// (controller-independent except sigma in gamma1), which are also reported.
control::AdmissibilityContext context(const AdmissibilityInput& in, const AdmissibilityOptions& o,
                                      AdmissibilityReport& r, Json& notes) {
  const ModelConstants& k = r.constants;
  const TrajectoryBounds& tb = r.trajectory;
  control::AdmissibilityContext ctx;
  ctx.arm = in.arm;
  ctx.desired = in.desired;
  ctx.tau_max = in.tau_max;
  ctx.theta_max = in.theta_max;
  ctx.q0 = in.q0;
  ctx.qdot0 = in.qdot0;
  ctx.t0 = in.t0;
  ctx.d = o.d;
  ctx.lambda_min_M = k.lambda_min_M.value;
  ctx.lambda_max_M = k.lambda_max_M.value;
  ctx.kC1 = k.kC1.value;
  ctx.qd_dot_max = tb.qd_dot_max;
  ctx.qd_ddot_max = tb.qd_ddot_max;
  ctx.Yd_row_max = tb.Yd_row_max;
  ctx.continuity = tb.continuity;
  const double qv = tb.qd_dot_max, qa = tb.qd_ddot_max;
  ctx.delta = k.kG.value + k.kM.value * qa + k.kC2.value * qv * qv;
  ctx.delta_alpha = 2.0 * (k.k1.value + k.k2.value * qa + k.kC1.value * qv * qv);
  ctx.alpha = ctx.delta > 0 ? ctx.delta_alpha / ctx.delta : std::numeric_limits<double>::infinity();
  ctx.c1 = k.kC1.value * qv;
  Json& D = r.derived;
  D["delta"] = num(ctx.delta);
  D["alpha"] = num(ctx.alpha);
  D["delta_alpha"] = num(ctx.delta_alpha);
  D["c1"] = num(ctx.c1);
  notes["delta"] =
      "printed delta is garbled; used kG + kM ||qd''||_M + kC2 ||qd'||_M^2 (docs/paper-notes.md)";
  return ctx;
}

}  // namespace

AdmissibilityModel admissibility_model(const AdmissibilityInput& in,
                                       const AdmissibilityOptions& o) {
  const model::Manipulator& arm = *in.arm;
  AdmissibilityModel m;
  m.constants = model_constants(arm, o.constants);
  m.gravity_sup = gravity_component_sup(arm, o.constants);
  m.trajectory = trajectory_bounds(*in.desired, arm, in.t0, in.t0 + in.duration, o.trajectory);
  return m;
}

AdmissibilityReport check_admissibility(const AdmissibilityInput& in,
                                        const AdmissibilityOptions& o) {
  return check_admissibility(in, o, admissibility_model(in, o));
}

AdmissibilityReport check_admissibility(const AdmissibilityInput& in, const AdmissibilityOptions& o,
                                        const AdmissibilityModel& m) {
  AdmissibilityReport r;
  r.controller_type = in.controller ? in.controller->type() : "none";
  r.constants = m.constants;
  r.gravity_sup = m.gravity_sup;
  r.trajectory = m.trajectory;
  gravity_conditions(in, r);
  Json notes = Json::object();
  const control::AdmissibilityContext ctx = context(in, o, r, notes);
  control::AdmissibilityResult own;
  r.controller_conditions = in.controller && in.controller->admissibility(ctx, own);
  if (!r.controller_conditions) {
    r.notes.push_back(fmt::format(
        "controller type '{}': (17)-(19) are the conditions of bounded_adaptive_ofb; only the "
        "controller-independent condition (16) and the constants are reported",
        r.controller_type));
    notes["gamma1"] = "needs sigma of bounded_adaptive_ofb: not evaluated";
    r.derived["notes"] = notes;
    return r;
  }
  for (auto& c : own.conditions) r.conditions.push_back(std::move(c));
  for (auto& [key, value] : own.derived.items()) r.derived[key] = value;
  for (auto& [key, value] : own.derived_notes.items()) notes[key] = value;
  r.derived["notes"] = notes;
  for (auto& note : own.notes) r.notes.push_back(std::move(note));
  return r;
}

Json to_json(const AdmissibilityReport& r) {
  const ModelConstants& k = r.constants;
  Json c = {{"lambda_min_M", num(k.lambda_min_M.value)},
            {"lambda_max_M", num(k.lambda_max_M.value)},
            {"kM", num(k.kM.value)},
            {"kC1", num(k.kC1.value)},
            {"kC2", num(k.kC2.value)},
            {"kG", num(k.kG.value)},
            {"k1", num(k.k1.value)},
            {"k2", num(k.k2.value)}};
  c["gravity_sup"] = vec_json(r.gravity_sup);
  c["estimation"] = {{"lambda_min_M", estimate_json(k.lambda_min_M)},
                     {"lambda_max_M", estimate_json(k.lambda_max_M)},
                     {"kM", estimate_json(k.kM)},
                     {"kC1", estimate_json(k.kC1)},
                     {"kC2", estimate_json(k.kC2)},
                     {"kG", estimate_json(k.kG)},
                     {"k1", estimate_json(k.k1)},
                     {"k2", estimate_json(k.k2)}};
  const TrajectoryBounds& tb = r.trajectory;
  Json t = {{"qd_dot_max", num(tb.qd_dot_max)},
            {"qd_ddot_max", num(tb.qd_ddot_max)},
            {"qd_dddot_max", num(tb.qd_dddot_max)},
            {"Yd_row_max", vec_json(tb.Yd_row_max)},
            {"continuity", tb.continuity == trajectory::Trajectory::kSmooth ? Json("smooth")
                                                                            : Json(tb.continuity)},
            {"t0", tb.t0},
            {"t1", tb.t1},
            {"samples", tb.samples},
            {"method", tb.method}};
  Json conds = Json::array();
  for (const auto& x : r.conditions)
    conds.push_back({{"name", x.name},
                     {"equation", x.equation},
                     {"joint", x.joint ? Json(*x.joint) : Json(nullptr)},
                     {"value", num(x.value)},
                     {"required", num(x.required)},
                     {"margin", num(x.margin)},
                     {"pass", x.pass},
                     {"note", x.note}});
  Json j = {{"constants", c}, {"trajectory", t}, {"derived", r.derived}, {"conditions", conds}};
  j["controller_type"] = r.controller_type;
  j["controller_conditions"] = r.controller_conditions;
  j["notes"] = r.notes;
  j["all_pass"] = r.all_pass();
  return j;
}

namespace {
std::string fmt_num(double v) {
  if (std::isnan(v)) return "undefined";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{:.5g}", v);
}
// One line per constant: lower/upper estimate, q samples, directions, refinement starts.
std::string estimation_lines(const ModelConstants& k) {
  std::string out;
  const std::pair<const char*, const Estimate*> rows[] = {{"lambda_min_M", &k.lambda_min_M},
                                                          {"lambda_max_M", &k.lambda_max_M},
                                                          {"kM", &k.kM},
                                                          {"kC1", &k.kC1},
                                                          {"kC2", &k.kC2},
                                                          {"kG", &k.kG},
                                                          {"k1", &k.k1}};
  for (const auto& [name, e] : rows)
    out += fmt::format(
        "  {:<12} {}: {} {}{}{}, {} NLopt starts\n", name, e->kind, e->samples,
        e->sampling == "grid" ? fmt::format("grid points ({}/joint)", e->grid_per_axis)
                              : std::string("Sobol points"),
        e->directions > 0 ? fmt::format(" x {} directions", e->directions) : "",
        e->method.find("joint-limit box") != std::string::npos ? " in the joint-limit box"
                                                               : " on the torus",
        e->refined_starts);
  return out;
}
}  // namespace

std::string format_report(const AdmissibilityReport& r) {
  const ModelConstants& k = r.constants;
  std::string out =
      "model constants (suprema: lower estimates; lambda_min_M: upper estimate of the infimum; k2 "
      "= lambda_max_M)\n";
  out += fmt::format(
      "  lambda_min_M {}  lambda_max_M {}  kM {}  kC1 {}  kC2 {}  kG {}  k1 {}  k2 {}\n",
      fmt_num(k.lambda_min_M.value), fmt_num(k.lambda_max_M.value), fmt_num(k.kM.value),
      fmt_num(k.kC1.value), fmt_num(k.kC2.value), fmt_num(k.kG.value), fmt_num(k.k1.value),
      fmt_num(k.k2.value));
  out += estimation_lines(k);
  const TrajectoryBounds& tb = r.trajectory;
  out += fmt::format(
      "trajectory on [{:g}, {:g}] s: ||qd'||_M {}  ||qd''||_M {}  ||qd'''||_M {}  C^{}\n", tb.t0,
      tb.t1, fmt_num(tb.qd_dot_max), fmt_num(tb.qd_ddot_max), fmt_num(tb.qd_dddot_max),
      tb.continuity == trajectory::Trajectory::kSmooth ? "inf" : std::to_string(tb.continuity));
  if (r.controller_conditions) {
    const auto& D = r.derived;
    auto g = [&](const char* key) {
      return D.contains(key) && D[key].is_number() ? fmt_num(D[key].get<double>())
                                                   : std::string("undefined");
    };
    out += fmt::format("derived: delta {}  alpha {}  c1 {}  gamma1 {}  ||theta_hat||_M {}  X {}\n",
                       g("delta"), g("alpha"), g("c1"), g("gamma1"), g("theta_hat_M"), g("X"));
    out += fmt::format("  xi1..xi6: {} {} {} {} {} {}  xi_min {}  xi_max {}\n", g("xi1"), g("xi2"),
                       g("xi3"), g("xi4"), g("xi5"), g("xi6"), g("xi_min"), g("xi_max"));
  }
  out += fmt::format("\n{:<23} {:<12} {:>5} {:>12} {:>3} {:>12} {:>12}  {:<4}  {}\n", "condition",
                     "eq.", "joint", "value", "", "required", "margin", "", "meaning");
  for (const auto& c : r.conditions) {
    const bool smooth = c.name == "trajectory_C3" && c.value == trajectory::Trajectory::kSmooth;
    out += fmt::format("{:<23} {:<12} {:>5} {:>12} {:>3} {:>12} {:>12}  {:<4}  {}\n", c.name,
                       c.equation, c.joint ? std::to_string(*c.joint) : "-",
                       smooth ? "smooth" : fmt_num(c.value), c.relation, fmt_num(c.required),
                       smooth ? "inf" : fmt_num(c.margin), c.pass ? "pass" : "FAIL", c.meaning);
    if (!c.note.empty()) out += fmt::format("{:<23} note: {}\n", "", c.note);
  }
  for (const auto& n : r.notes) out += "note: " + n + "\n";
  const auto f = r.failures();
  out += f.empty() ? "all conditions hold\n"
                   : fmt::format("{} of {} conditions FAIL\n", f.size(), r.conditions.size());
  return out;
}

AdmissibilityOptions quick_options(int dof, const AdmissibilityOptions& full) {
  AdmissibilityOptions o = full;
  if (dof <= 2) return o;
  ConstantsOptions& c = o.constants;
  c.max_directions = 8;  // a prefix of the seeded random directions (n >= 3: random ones)
  c.sobol_max = 512;     // a prefix of the Sobol sequence
  c.eval_budget = 4096;  // kC2 (8 x 8 direction pairs): 64 points
  c.refine_starts = 0;
  return o;
}

AdmissibilityOptions warning_options(int dof, const AdmissibilityOptions& full) {
  AdmissibilityOptions o = full;
  ConstantsOptions& c = o.constants;
  if (dof <= 2) {
    c.q_budget = 256;    // a 16 x 16 grid (check: 48 x 48)
    c.angle_points = 3;  // 6 directions on the circle (check: 12)
    c.refine_starts = 1;
    c.refine_evals = 100;
  } else {
    c.max_directions = 8;  // a prefix of the seeded random directions
    c.sobol_min = 16;
    c.sobol_max = 128;    // a prefix of the Sobol sequence
    c.eval_budget = 512;  // kM, kC1 (8 directions): 64 points; kC2 (8 x 8): sobol_min
    c.refine_starts = 0;
    c.vm_from_inertia = true;
  }
  o.trajectory.max_samples = 1001;
  o.trajectory.dt = std::max(o.trajectory.dt, 0.02);
  o.trajectory.refine_starts = 1;
  return o;
}

std::string failure_summary(const AdmissibilityReport& r) {
  std::string s;
  for (const Condition* c : r.failures()) {
    if (!s.empty()) s += ", ";
    s += c->equation + " " + c->name + (c->joint ? fmt::format(" joint {}", *c->joint) : "");
  }
  return s;
}

}  // namespace armctl::analysis

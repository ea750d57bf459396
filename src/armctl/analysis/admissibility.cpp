#include "armctl/analysis/admissibility.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "armctl/control/bounded_adaptive_ofb.hpp"

namespace armctl::analysis {
namespace {

using Json = nlohmann::ordered_json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Json num(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }
Json vec_json(const Eigen::Ref<const Eigen::VectorXd>& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(num(v(i)));
  return a;
}

// A condition "value REL required"; margin > 0 iff it holds (NaN: cannot be evaluated, fails).
Condition make(std::string name, std::string eq, std::optional<int> joint, double value,
               std::string rel, double required, std::string meaning, std::string note = {}) {
  Condition c;
  c.name = std::move(name);
  c.equation = std::move(eq);
  c.joint = joint;
  c.value = value;
  c.required = required;
  c.relation = rel;
  if (rel == ">" || rel == ">=") c.margin = value - required;
  else c.margin = required - value;  // "<", "<="
  c.pass = std::isfinite(c.margin) && (rel.size() == 2 ? c.margin >= 0 : c.margin > 0);
  c.meaning = std::move(meaning);
  c.note = std::move(note);
  return c;
}

Json estimate_json(const Estimate& e) {
  return {{"kind", e.kind}, {"method", e.method}, {"grid_per_axis", e.grid_per_axis},
          {"directions", e.directions}, {"refined_starts", e.refined_starts}};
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

AdmissibilityReport check_admissibility(const AdmissibilityInput& in, const AdmissibilityOptions& o) {
  const model::Manipulator& arm = *in.arm;
  const int n = arm.dof();
  AdmissibilityReport r;
  r.controller_type = in.controller ? in.controller->type() : "none";
  r.constants = model_constants(arm, o.constants);
  r.gravity_sup = gravity_component_sup(arm, o.constants);
  r.trajectory = trajectory_bounds(*in.desired, arm, in.t0, in.t0 + in.duration, o.trajectory);
  const ModelConstants& k = r.constants;
  const TrajectoryBounds& tb = r.trajectory;
  Json& D = r.derived;
  Json notes = Json::object();

  // (16)
  for (int i = 0; i < n; ++i)
    r.conditions.push_back(make("gravity", "(16)", i + 1, in.tau_max(i), ">", r.gravity_sup(i),
                                "torque limit above the largest gravity torque sup|G_i|"));

  // Residual-dynamics constants of (9): controller-independent except sigma in gamma1.
  const double qv = tb.qd_dot_max, qa = tb.qd_ddot_max;
  const double delta = k.kG.value + k.kM.value * qa + k.kC2.value * qv * qv;
  const double delta_alpha = 2.0 * (k.k1.value + k.k2.value * qa + k.kC1.value * qv * qv);
  const double alpha = delta > 0 ? delta_alpha / delta : std::numeric_limits<double>::infinity();
  const double c1 = k.kC1.value * qv;
  D["delta"] = num(delta);
  D["alpha"] = num(alpha);
  D["delta_alpha"] = num(delta_alpha);
  D["c1"] = num(c1);
  notes["delta"] = "printed delta is garbled; used kG + kM ||qd''||_M + kC2 ||qd'||_M^2 (NOTES.md, docs)";

  const auto* ofb = dynamic_cast<const control::BoundedAdaptiveOFB*>(in.controller);
  if (!ofb) {
    r.notes.push_back(fmt::format(
        "controller type '{}': (17)-(19) are the conditions of bounded_adaptive_ofb; only the "
        "controller-independent condition (16) and the constants are reported",
        r.controller_type));
    notes["gamma1"] = "needs sigma of bounded_adaptive_ofb: not evaluated";
    D["notes"] = notes;
    return r;
  }
  r.controller_conditions = true;
  const control::BoundedAdaptiveOFBGains& g = ofb->gains();
  const double sigma = g.sigma, xi = g.xi;
  const double lmM = k.lambda_min_M.value, lMM = k.lambda_max_M.value;
  const double Kp_min = g.Kp.minCoeff(), Kp_max = g.Kp.maxCoeff();
  const double Kv_max = g.Kv.maxCoeff();
  const double B_min = g.B.minCoeff(), A_max = g.A.maxCoeff();
  const double KvBA_min = g.Kv.cwiseProduct(g.A).cwiseQuotient(g.B).minCoeff();
  const double KvB_min = g.Kv.cwiseQuotient(g.B).minCoeff();
  const double Fd_min = arm.Fd().minCoeff(), Fd_max = arm.Fd().maxCoeff();
  const double sqn = std::sqrt(static_cast<double>(n));

  // Section 2: qd three times differentiable; (13) needs Yd' and hence qd'''.
  {
    Condition c = make("trajectory_C3", "Sec. 2, (13)", std::nullopt, tb.continuity, ">=", 3,
                       "qd is three times continuously differentiable (the update law needs qd''')");
    if (tb.continuity == trajectory::Trajectory::kSmooth) c.note = "C-infinity (value 1000 stands for smooth)";
    else if (tb.continuity < 3)
      c.note = fmt::format("{} trajectory is only C{}: qd''' jumps, so Yd' in (13) does", in.desired->type(),
                           tb.continuity);
    r.conditions.push_back(c);
  }

  // (17): bound on ||theta_hat||.
  const ParamVec& theta = arm.theta();
  ParamVec theta_max;
  std::string theta_note;
  if (in.theta_max) {
    theta_max = *in.theta_max;
  } else {
    theta_max = 2.0 * theta.cwiseAbs();
    theta_note = "limits.theta_max not given: DEFAULT 2|theta_true| used (an assumption, not the user's bound)";
    r.notes.push_back(theta_note);
  }
  {
    double worst = 0;
    for (Eigen::Index i = 0; i < theta.size(); ++i)
      worst = std::max(worst, theta_max(i) > 0 ? std::abs(theta(i)) / theta_max(i)
                                                : (theta(i) == 0 ? 0.0 : std::numeric_limits<double>::infinity()));
    r.conditions.push_back(make("theta_max_bounds_theta", "(17)", std::nullopt, worst, "<=", 1.0,
                                "max_i |theta_i| / theta_max_i: the bound holds for the true arm",
                                theta_note));
  }
  const double kappa = g.Gamma.maxCoeff() / g.Gamma.minCoeff();  // lambda_max(Gamma^-1)/lambda_min(Gamma^-1)
  const double tilde0 = (theta_max + g.theta_hat0.cwiseAbs()).norm();  // >= ||theta - theta_hat(0)||
  const double theta_hat_M = theta_max.norm() + std::sqrt(kappa) * tilde0;
  const double theta_hat_M_printed =
      std::sqrt(kappa) * ((theta_max - g.theta_hat0).norm() + theta_max.norm());
  D["theta_max"] = vec_json(theta_max);
  D["theta_max_source"] = in.theta_max ? "scenario" : "default 2|theta_true|";
  D["kappa_Gamma"] = num(kappa);
  D["theta_hat_M"] = num(theta_hat_M);
  D["theta_hat_M_printed"] = num(theta_hat_M_printed);
  notes["theta_hat_M"] =
      "||theta_max|| + sqrt(kappa) || theta_max + |theta_hat(0)| ||, from V(t) <= V(0) with "
      "|theta_i| <= theta_max_i (docs); the printed form is theta_hat_M_printed";
  {
    trajectory::Desired d0 = in.desired->at(in.t0);
    const double e0 = std::max((d0.q - in.q0).norm(), (d0.qdot - in.qdot0).norm());
    r.conditions.push_back(make("zero_initial_error", "(17)", std::nullopt, e0, "<=", 1e-9,
                                "max(||e(0)||, ||e'(0)||): (17) assumes e(0) = e'(0) = vartheta(0) = 0",
                                // 1e-9 rad: only representation error of equal angles given in degrees
                                "vartheta(0) = 0 holds by the filter's start x(0) = -B e(0)"));
  }

  // (18)
  for (int i = 0; i < n; ++i) {
    Condition c = make("torque_gains", "(18)", i + 1, g.Kv(i) + g.Kp(i), "<", in.tau_max(i),
                       "kv_i + kp_i below tau_max_i (necessary for (18) whatever theta_hat)");
    r.conditions.push_back(c);
  }
  for (int i = 0; i < n; ++i) {
    const double lhs = tb.Yd_row_max(i) * theta_hat_M + g.Kv(i) + g.Kp(i);
    r.conditions.push_back(make("torque_bound", "(18)", i + 1, lhs, "<", in.tau_max(i),
                                "sup_t ||Yd_i|| ||theta_hat||_M + kv_i + kp_i below tau_max_i: tau never saturates",
                                theta_note.empty() ? "" : "uses the default theta_max"));
  }

  // Section 5.
  const double gamma1 = delta_alpha / std::tanh(alpha * sigma);
  const double gamma2 = 2.0 * c1 + Fd_max;
  const double gamma3 = k.kC1.value * sqn + sigma * lMM;
  const double gamma4 = Kv_max + Kp_max + gamma1;
  const double gamma5 = lMM * A_max + gamma2;
  const double gamma6 = k.kC1.value * sqn + gamma3;
  const double sech2d = 1.0 / std::pow(std::cosh(o.d), 2);
  const double X = lmM * B_min * sech2d;
  const double kp_gap = Kp_min - gamma1;
  const double xi1 = (kp_gap > 0 && X > 4 * gamma6) ? 2.0 * gamma1 / std::sqrt(kp_gap * (X - 4 * gamma6)) : kNaN;
  const double xi2 = X > 4 * gamma2 * gamma2 ? 4.0 * std::abs(Fd_min - c1) / (X - 4 * gamma2 * gamma2) : kNaN;
  const double xi3 = kp_gap > 0 ? kp_gap * KvBA_min / (kp_gap * Kv_max + gamma4 * gamma4) : kNaN;
  const double xi4 = X * KvBA_min / (X * Kv_max + gamma5 * gamma5);
  const double xi5 = std::sqrt(Kp_min * lmM / (2.0 * sigma)) / lMM;
  const double xi6 = std::sqrt(KvB_min * lmM / 2.0) / lMM;
  const double xi_min = std::max(xi1, xi2);  // NaN-propagating below
  const double xi_max = std::min({xi3, xi4, xi5, xi6});
  const bool lo_ok = std::isfinite(xi1) && std::isfinite(xi2);
  const bool hi_ok = std::isfinite(xi3);
  const double gammas[6] = {gamma1, gamma2, gamma3, gamma4, gamma5, gamma6};
  for (int i = 0; i < 6; ++i) D[fmt::format("gamma{}", i + 1)] = num(gammas[i]);
  D["d"] = o.d;
  D["sech2_d"] = sech2d;
  D["X"] = num(X);
  const double xis[6] = {xi1, xi2, xi3, xi4, xi5, xi6};
  for (int i = 0; i < 6; ++i) D[fmt::format("xi{}", i + 1)] = num(xis[i]);
  D["xi_min"] = lo_ok ? num(xi_min) : Json(nullptr);
  D["xi_max"] = hi_ok ? num(xi_max) : Json(nullptr);
  D["lambda_min_Kp"] = Kp_min;
  D["lambda_min_KvB^-1A"] = KvBA_min;
  D["lambda_min_KvB^-1"] = KvB_min;
  notes["gamma1"] = "delta alpha / tanh(alpha sigma), (9)";
  notes["X"] = "lambda_min(M) lambda_min(B) sech^2(d), the common term of xi1, xi2, xi4";
  notes["xi1"] = "read as 2 gamma1 / sqrt((lambda_min(Kp) - gamma1)(X - 4 gamma6)) (two printed lines multiplied)";
  notes["xi2"] = "as printed: 4 |lambda_min(Fd) - c1| / (X - 4 gamma2^2)";
  notes["xi4"] = "printed lambda_min{kv} in the denominator read as lambda_max(Kv), as in xi3 (docs)";
  if (!std::isfinite(xi1))
    notes["xi1_undefined"] = fmt::format("needs lambda_min(Kp) > gamma1 and X > 4 gamma6: X = {:.4g}, 4 gamma6 = {:.4g}",
                                         X, 4 * gamma6);
  if (!std::isfinite(xi2))
    notes["xi2_undefined"] = fmt::format("needs X > 4 gamma2^2: X = {:.4g}, 4 gamma2^2 = {:.4g}", X,
                                         4 * gamma2 * gamma2);
  D["notes"] = notes;

  r.conditions.push_back(make("Kp_above_gamma1", "(19)", std::nullopt, Kp_min, ">", gamma1,
                              "lambda_min(Kp) dominates the residual-dynamics gain gamma1"));
  {
    Condition c = make("xi_above_xi_min", "(19)", std::nullopt, xi, ">", lo_ok ? xi_min : kNaN,
                       "xi > xi_min = max(xi1, xi2)");
    if (!lo_ok) c.note = "xi_min undefined (a denominator of xi1/xi2 is not positive, see derived.notes)";
    r.conditions.push_back(c);
  }
  {
    Condition c = make("xi_below_xi_max", "(19)", std::nullopt, xi, "<", hi_ok ? xi_max : kNaN,
                       "xi < xi_max = min(xi3..xi6)");
    if (!hi_ok) c.note = "xi_max undefined: xi3 needs lambda_min(Kp) > gamma1";
    r.conditions.push_back(c);
  }
  {
    Condition c = make("xi_interval_nonempty", "(19)", std::nullopt, lo_ok ? xi_min : kNaN, "<",
                       hi_ok ? xi_max : kNaN, "some xi satisfies (19) with these gains");
    r.conditions.push_back(c);
  }
  // (18) needs kp_i < tau_max_i and (19) needs kp_i >= lambda_min(Kp) > gamma1 >= delta alpha
  // (tanh <= 1): no gains satisfy both when some tau_max_i <= delta alpha.
  if (in.tau_max.minCoeff() <= delta_alpha)
    r.notes.push_back(fmt::format(
        "(18) and (19) are jointly infeasible here: they need tau_max_i > kp_i > gamma1 >= delta alpha = "
        "2 (k1 + k2 ||qd''||_M + kC1 ||qd'||_M^2) = {:.5g} for every joint, and min tau_max = {:.5g}; "
        "no choice of Kp, Kv, sigma helps",
        delta_alpha, in.tau_max.minCoeff()));
  r.notes.push_back(fmt::format(
      "(19) is regional: it assumes |vartheta_i| <= d = {:g} along the motion (--d), which is not "
      "checked before the run",
      o.d));
  return r;
}

Json to_json(const AdmissibilityReport& r) {
  const ModelConstants& k = r.constants;
  Json c = {{"lambda_min_M", num(k.lambda_min_M.value)}, {"lambda_max_M", num(k.lambda_max_M.value)},
            {"kM", num(k.kM.value)},  {"kC1", num(k.kC1.value)}, {"kC2", num(k.kC2.value)},
            {"kG", num(k.kG.value)},  {"k1", num(k.k1.value)},   {"k2", num(k.k2.value)}};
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
            {"continuity", tb.continuity == trajectory::Trajectory::kSmooth ? Json("smooth") : Json(tb.continuity)},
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
}  // namespace

std::string format_report(const AdmissibilityReport& r) {
  const ModelConstants& k = r.constants;
  std::string out = "model constants (suprema: lower estimates; lambda_min_M: upper estimate of the infimum)\n";
  out += fmt::format("  lambda_min_M {}  lambda_max_M {}  kM {}  kC1 {}  kC2 {}  kG {}  k1 {}  k2 {}\n",
                     fmt_num(k.lambda_min_M.value), fmt_num(k.lambda_max_M.value), fmt_num(k.kM.value),
                     fmt_num(k.kC1.value), fmt_num(k.kC2.value), fmt_num(k.kG.value), fmt_num(k.k1.value),
                     fmt_num(k.k2.value));
  out += fmt::format("  ({} q points per joint; NLopt refinement)\n", k.kM.grid_per_axis);
  const TrajectoryBounds& tb = r.trajectory;
  out += fmt::format("trajectory on [{:g}, {:g}] s: ||qd'||_M {}  ||qd''||_M {}  ||qd'''||_M {}  C^{}\n", tb.t0,
                     tb.t1, fmt_num(tb.qd_dot_max), fmt_num(tb.qd_ddot_max), fmt_num(tb.qd_dddot_max),
                     tb.continuity == trajectory::Trajectory::kSmooth ? "inf" : std::to_string(tb.continuity));
  if (r.controller_conditions) {
    const auto& D = r.derived;
    auto g = [&](const char* key) {
      return D.contains(key) && D[key].is_number() ? fmt_num(D[key].get<double>()) : std::string("undefined");
    };
    out += fmt::format("derived: delta {}  alpha {}  c1 {}  gamma1 {}  ||theta_hat||_M {}  X {}\n", g("delta"),
                       g("alpha"), g("c1"), g("gamma1"), g("theta_hat_M"), g("X"));
    out += fmt::format("  xi1..xi6: {} {} {} {} {} {}  xi_min {}  xi_max {}\n", g("xi1"), g("xi2"), g("xi3"),
                       g("xi4"), g("xi5"), g("xi6"), g("xi_min"), g("xi_max"));
  }
  out += fmt::format("\n{:<23} {:<12} {:>5} {:>12} {:>3} {:>12} {:>12}  {:<4}  {}\n", "condition", "eq.", "joint",
                     "value", "", "required", "margin", "", "meaning");
  for (const auto& c : r.conditions) {
    const bool smooth = c.name == "trajectory_C3" && c.value == trajectory::Trajectory::kSmooth;
    out += fmt::format("{:<23} {:<12} {:>5} {:>12} {:>3} {:>12} {:>12}  {:<4}  {}\n", c.name, c.equation,
                       c.joint ? std::to_string(*c.joint) : "-", smooth ? "smooth" : fmt_num(c.value),
                       c.relation, fmt_num(c.required), smooth ? "inf" : fmt_num(c.margin),
                       c.pass ? "pass" : "FAIL", c.meaning);
    if (!c.note.empty()) out += fmt::format("{:<23} note: {}\n", "", c.note);
  }
  for (const auto& n : r.notes) out += "note: " + n + "\n";
  const auto f = r.failures();
  out += f.empty() ? "all conditions hold\n"
                   : fmt::format("{} of {} conditions FAIL\n", f.size(), r.conditions.size());
  return out;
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

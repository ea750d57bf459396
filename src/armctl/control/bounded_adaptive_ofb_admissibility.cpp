// The admissibility conditions (17)-(19) of the bounded adaptive output-feedback controller, with
// the constants gamma1..6 and xi1..6 of Section 5. Readings of the garbled formulas and every
// output field: docs/admissibility.md.
#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "armctl/control/bounded_adaptive_ofb.hpp"

namespace armctl::control {
namespace {

using Json = nlohmann::ordered_json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Json num(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }
Json vec_json(const Eigen::Ref<const Eigen::VectorXd>& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(num(v(i)));
  return a;
}

// Section 2: qd three times differentiable; (13) needs Yd' and hence qd'''.
Condition smoothness(const AdmissibilityContext& ctx) {
  Condition c =
      make_condition("trajectory_C3", "Sec. 2, (13)", std::nullopt, ctx.continuity, ">=", 3,
                     "qd is three times continuously differentiable (the update law needs qd''')");
  if (ctx.continuity == trajectory::Trajectory::kSmooth)
    c.note = "C-infinity (value 1000 stands for smooth)";
  else if (ctx.continuity < 3)
    c.note = fmt::format("{} trajectory is only C{}: qd''' jumps, so Yd' in (13) does",
                         ctx.desired->type(), ctx.continuity);
  return c;
}

// (17): the bound ||theta_hat||_M on the estimate; returns it and the theta_max used.
double estimate_bound(const AdmissibilityContext& ctx, const BoundedAdaptiveOFBGains& g,
                      AdmissibilityResult& out, std::string& theta_note) {
  const ParamVec& theta = ctx.arm->theta();
  ParamVec theta_max;
  if (ctx.theta_max) {
    theta_max = *ctx.theta_max;
  } else {
    theta_max = 2.0 * theta.cwiseAbs();
    theta_note =
        "limits.theta_max not given: DEFAULT 2|theta_true| used (an assumption, not the user's "
        "bound)";
    out.notes.push_back(theta_note);
  }
  double worst = 0;
  for (Eigen::Index i = 0; i < theta.size(); ++i)
    worst = std::max(worst, theta_max(i) > 0
                                ? std::abs(theta(i)) / theta_max(i)
                                : (theta(i) == 0 ? 0.0 : std::numeric_limits<double>::infinity()));
  out.conditions.push_back(make_condition(
      "theta_max_bounds_theta", "(17)", std::nullopt, worst, "<=", 1.0,
      "max_i |theta_i| / theta_max_i: the bound holds for the true arm", theta_note));
  // lambda_max(Gamma^-1)/lambda_min(Gamma^-1); a zero gain (adaptation off) is outside the proof.
  const double kappa = g.Gamma.minCoeff() > 0 ? g.Gamma.maxCoeff() / g.Gamma.minCoeff()
                                              : std::numeric_limits<double>::infinity();
  // >= ||theta - theta_hat(0)||
  const double tilde0 = (theta_max + g.theta_hat0.cwiseAbs()).norm();
  const double theta_hat_M = theta_max.norm() + std::sqrt(kappa) * tilde0;
  const double theta_hat_M_printed =
      std::sqrt(kappa) * ((theta_max - g.theta_hat0).norm() + theta_max.norm());
  Json& D = out.derived;
  D["theta_max"] = vec_json(theta_max);
  D["theta_max_source"] = ctx.theta_max ? "scenario" : "default 2|theta_true|";
  D["kappa_Gamma"] = num(kappa);
  D["theta_hat_M"] = num(theta_hat_M);
  D["theta_hat_M_printed"] = num(theta_hat_M_printed);
  out.derived_notes["theta_hat_M"] =
      "||theta_max|| + sqrt(kappa) || theta_max + |theta_hat(0)| ||, from V(t) <= V(0) with "
      "|theta_i| <= theta_max_i (docs); the printed form is theta_hat_M_printed";
  trajectory::Desired d0 = ctx.desired->at(ctx.t0);
  const double e0 = std::max((d0.q - ctx.q0).norm(), (d0.qdot - ctx.qdot0).norm());
  out.conditions.push_back(
      make_condition("zero_initial_error", "(17)", std::nullopt, e0, "<=", 1e-9,
                     "max(||e(0)||, ||e'(0)||): (17) assumes e(0) = e'(0) = vartheta(0) = 0",
                     // 1e-9 rad: only representation error of equal angles given in degrees
                     "vartheta(0) = 0 holds by the filter's start x(0) = -B e(0)"));
  return theta_hat_M;
}

// Section 5: gamma1..6, X and xi1..6 (written to out.derived); xi[0..5] = xi1..xi6.
struct Section5 {
  double gamma1 = 0, X = 0, xi[6] = {};
  double xi_min = 0, xi_max = 0;
  bool lo_ok = false, hi_ok = false;
};

Section5 section5(const AdmissibilityContext& ctx, const BoundedAdaptiveOFBGains& g,
                  AdmissibilityResult& out) {
  const int n = ctx.arm->dof();
  const double sigma = g.sigma;
  const double lmM = ctx.lambda_min_M, lMM = ctx.lambda_max_M;
  const double Kp_min = g.Kp.minCoeff(), Kp_max = g.Kp.maxCoeff();
  const double Kv_max = g.Kv.maxCoeff();
  const double B_min = g.B.minCoeff(), A_max = g.A.maxCoeff();
  const double KvBA_min = g.Kv.cwiseProduct(g.A).cwiseQuotient(g.B).minCoeff();
  const double KvB_min = g.Kv.cwiseQuotient(g.B).minCoeff();
  const double Fd_min = ctx.arm->Fd().minCoeff(), Fd_max = ctx.arm->Fd().maxCoeff();
  const double sqn = std::sqrt(static_cast<double>(n));
  const double c1 = ctx.c1;
  Section5 r;
  const double gamma1 = r.gamma1 = ctx.delta_alpha / std::tanh(ctx.alpha * sigma);
  const double gamma2 = 2.0 * c1 + Fd_max;
  const double gamma3 = ctx.kC1 * sqn + sigma * lMM;
  const double gamma4 = Kv_max + Kp_max + gamma1;
  const double gamma5 = lMM * A_max + gamma2;
  const double gamma6 = ctx.kC1 * sqn + gamma3;
  const double sech2d = 1.0 / std::pow(std::cosh(ctx.d), 2);
  const double X = r.X = lmM * B_min * sech2d;
  const double kp_gap = Kp_min - gamma1;
  double* xi = r.xi;
  xi[0] =
      (kp_gap > 0 && X > 4 * gamma6) ? 2.0 * gamma1 / std::sqrt(kp_gap * (X - 4 * gamma6)) : kNaN;
  xi[1] = X > 4 * gamma2 * gamma2 ? 4.0 * std::abs(Fd_min - c1) / (X - 4 * gamma2 * gamma2) : kNaN;
  xi[2] = kp_gap > 0 ? kp_gap * KvBA_min / (kp_gap * Kv_max + gamma4 * gamma4) : kNaN;
  xi[3] = X * KvBA_min / (X * Kv_max + gamma5 * gamma5);
  xi[4] = std::sqrt(Kp_min * lmM / (2.0 * sigma)) / lMM;
  xi[5] = std::sqrt(KvB_min * lmM / 2.0) / lMM;
  r.xi_min = std::max(xi[0], xi[1]);  // NaN-propagating below
  r.xi_max = std::min({xi[2], xi[3], xi[4], xi[5]});
  r.lo_ok = std::isfinite(xi[0]) && std::isfinite(xi[1]);
  r.hi_ok = std::isfinite(xi[2]);
  Json& D = out.derived;
  const double gammas[6] = {gamma1, gamma2, gamma3, gamma4, gamma5, gamma6};
  for (int i = 0; i < 6; ++i) D[fmt::format("gamma{}", i + 1)] = num(gammas[i]);
  D["d"] = ctx.d;
  D["sech2_d"] = sech2d;
  D["X"] = num(X);
  for (int i = 0; i < 6; ++i) D[fmt::format("xi{}", i + 1)] = num(xi[i]);
  D["xi_min"] = r.lo_ok ? num(r.xi_min) : Json(nullptr);
  D["xi_max"] = r.hi_ok ? num(r.xi_max) : Json(nullptr);
  D["lambda_min_Kp"] = Kp_min;
  D["lambda_min_KvB^-1A"] = KvBA_min;
  D["lambda_min_KvB^-1"] = KvB_min;
  Json& notes = out.derived_notes;
  notes["gamma1"] = "delta alpha / tanh(alpha sigma), (9)";
  notes["X"] = "lambda_min(M) lambda_min(B) sech^2(d), the common term of xi1, xi2, xi4";
  notes["xi1"] =
      "read as 2 gamma1 / sqrt((lambda_min(Kp) - gamma1)(X - 4 gamma6)) (two printed lines "
      "multiplied)";
  notes["xi2"] = "as printed: 4 |lambda_min(Fd) - c1| / (X - 4 gamma2^2)";
  notes["xi4"] =
      "printed lambda_min{kv} in the denominator read as lambda_max(Kv), as in xi3 (docs)";
  if (!std::isfinite(xi[0]))
    notes["xi1_undefined"] =
        fmt::format("needs lambda_min(Kp) > gamma1 and X > 4 gamma6: X = {:.4g}, 4 gamma6 = {:.4g}",
                    X, 4 * gamma6);
  if (!std::isfinite(xi[1]))
    notes["xi2_undefined"] = fmt::format("needs X > 4 gamma2^2: X = {:.4g}, 4 gamma2^2 = {:.4g}", X,
                                         4 * gamma2 * gamma2);
  return r;
}

// (19): lambda_min(Kp) > gamma1 and xi_min < xi < xi_max.
void gain_interval_conditions(const BoundedAdaptiveOFBGains& g, const Section5& s5,
                              AdmissibilityResult& out) {
  out.conditions.push_back(
      make_condition("Kp_above_gamma1", "(19)", std::nullopt, g.Kp.minCoeff(), ">", s5.gamma1,
                     "lambda_min(Kp) dominates the residual-dynamics gain gamma1"));
  Condition lo = make_condition("xi_above_xi_min", "(19)", std::nullopt, g.xi, ">",
                                s5.lo_ok ? s5.xi_min : kNaN, "xi > xi_min = max(xi1, xi2)");
  if (!s5.lo_ok)
    lo.note = "xi_min undefined (a denominator of xi1/xi2 is not positive, see derived.notes)";
  out.conditions.push_back(lo);
  Condition hi = make_condition("xi_below_xi_max", "(19)", std::nullopt, g.xi, "<",
                                s5.hi_ok ? s5.xi_max : kNaN, "xi < xi_max = min(xi3..xi6)");
  if (!s5.hi_ok) hi.note = "xi_max undefined: xi3 needs lambda_min(Kp) > gamma1";
  out.conditions.push_back(hi);
  out.conditions.push_back(
      make_condition("xi_interval_nonempty", "(19)", std::nullopt, s5.lo_ok ? s5.xi_min : kNaN, "<",
                     s5.hi_ok ? s5.xi_max : kNaN, "some xi satisfies (19) with these gains"));
}

}  // namespace

// (18), gain part: kv_i + kp_i < tau_max_i.
std::vector<Condition> BoundedAdaptiveOFB::gain_conditions(const Vec& tau_max) const {
  std::vector<Condition> out;
  for (int i = 0; i < n_; ++i)
    out.push_back(
        make_condition("torque_gains", "(18)", i + 1, gains_.Kv(i) + gains_.Kp(i), "<", tau_max(i),
                       "kv_i + kp_i below tau_max_i (necessary for (18) whatever theta_hat)"));
  return out;
}

bool BoundedAdaptiveOFB::admissibility(const AdmissibilityContext& ctx,
                                       AdmissibilityResult& out) const {
  const BoundedAdaptiveOFBGains& g = gains_;
  out.conditions.push_back(smoothness(ctx));
  std::string theta_note;
  const double theta_hat_M = estimate_bound(ctx, g, out, theta_note);
  for (auto& c : gain_conditions(ctx.tau_max)) out.conditions.push_back(std::move(c));
  for (int i = 0; i < n_; ++i) {  // (18)
    const double lhs = ctx.Yd_row_max(i) * theta_hat_M + g.Kv(i) + g.Kp(i);
    out.conditions.push_back(make_condition(
        "torque_bound", "(18)", i + 1, lhs, "<", ctx.tau_max(i),
        "sup_t ||Yd_i|| ||theta_hat||_M + kv_i + kp_i below tau_max_i: tau never saturates",
        theta_note.empty() ? "" : "uses the default theta_max"));
  }
  gain_interval_conditions(g, section5(ctx, g, out), out);
  // (18) needs kp_i < tau_max_i and (19) needs kp_i >= lambda_min(Kp) > gamma1 >= delta alpha
  // (tanh <= 1): no gains satisfy both when some tau_max_i <= delta alpha.
  if (ctx.tau_max.minCoeff() <= ctx.delta_alpha)
    out.notes.push_back(
        fmt::format("(18) and (19) are jointly infeasible here: they need tau_max_i > kp_i > "
                    "gamma1 >= delta alpha = "
                    "2 (k1 + k2 ||qd''||_M + kC1 ||qd'||_M^2) = {:.5g} for every joint, and min "
                    "tau_max = {:.5g}; "
                    "no choice of Kp, Kv, sigma helps",
                    ctx.delta_alpha, ctx.tau_max.minCoeff()));
  out.notes.push_back(fmt::format(
      "(19) is regional: it assumes |vartheta_i| <= d = {:g} along the motion (--d), which is not "
      "checked before the run",
      ctx.d));
  return true;
}

}  // namespace armctl::control

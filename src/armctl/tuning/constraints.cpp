#include "armctl/tuning/constraints.hpp"

#include <algorithm>
#include <cmath>

#include "armctl/app/check.hpp"
#include "armctl/error.hpp"

namespace armctl::tuning {

namespace {

// The gain part of the torque condition (18): kp_i + kv_i < tau_max_i. It is necessary for (18),
// whose other term sup|Yd_i| ||theta_hat||_M is non-negative. Violation: the worst relative excess
// of a condition's value over its required bound.
// The controller states the conditions (Controller::gain_conditions); a controller without any
// (e.g. one whose gains need not stay below the limits) does not admit this constraint.
double gains_below_tau_max(const io::Scenario& sc) {
  const auto conditions = sc.controller->gain_conditions(sc.tau_max);
  if (conditions.empty())
    throw InputError(sc.file + ": tuning.constraints",
                     "gains_below_tau_max applies to controllers with gain conditions (such as "
                     "bounded_adaptive_ofb); " +
                         sc.controller->type() + " has none");
  double v = 0;
  for (const auto& c : conditions) v = std::max(v, -c.margin / std::abs(c.required));
  return v;
}

// The admissibility conditions of `armctl check` (app::check_scenario, default options), all of them
// or those of one equation. Violation: the sum over failed conditions of |margin| / max(|required|,
// 1e-9), and 1 for a condition that cannot be evaluated (NaN margin).
double admissibility(const io::Scenario& sc, const std::string& equation) {
  const auto report = app::check_scenario(sc);
  double v = 0;
  for (const auto& c : report.conditions) {
    if (c.pass || (!equation.empty() && c.equation != equation)) continue;
    v += std::isfinite(c.margin) ? std::abs(c.margin) / std::max(std::abs(c.required), 1e-9) : 1.0;
  }
  return v;
}

}  // namespace

// The registration lines, one per built-in constraint.
registry::Registry<ConstraintType>& constraints() {
  static registry::Registry<ConstraintType> r = [] {
    registry::Registry<ConstraintType> x("constraint");
    x.add({"admissible",
           "every admissibility condition (16)-(19) of armctl check holds",
           {},
           [](const io::Scenario& sc) { return admissibility(sc, ""); }});
    x.add({"condition_18",
           "the torque conditions (18) of armctl check hold (no saturation by design)",
           {},
           [](const io::Scenario& sc) { return admissibility(sc, "(18)"); }});
    x.add({"condition_19",
           "the gain conditions (19) of armctl check hold (lambda_min(Kp) > gamma1, xi_min < xi < "
           "xi_max)",
           {},
           [](const io::Scenario& sc) { return admissibility(sc, "(19)"); }});
    x.add({"gains_below_tau_max",
           "kp_i + kv_i <= tau_max_i (the gain part of the torque condition (18))",
           {},
           gains_below_tau_max});
    return x;
  }();
  return r;
}

}  // namespace armctl::tuning

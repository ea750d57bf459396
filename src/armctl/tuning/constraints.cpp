#include "armctl/tuning/constraints.hpp"

#include <algorithm>

#include "armctl/control/bounded_adaptive_ofb.hpp"
#include "armctl/error.hpp"

namespace armctl::tuning {

std::map<std::string, ConstraintDef>& constraint_registry() {
  static std::map<std::string, ConstraintDef> registry;
  return registry;
}

namespace {

// The gain part of the torque condition (18): kp_i + kv_i < tau_max_i. It is necessary for (18),
// whose other term sup|Yd_i| ||theta_hat||_M is non-negative. Violation: the worst relative excess.
double gains_below_tau_max(const io::Scenario& sc) {
  const auto* c = dynamic_cast<const control::BoundedAdaptiveOFB*>(sc.controller.get());
  if (!c) throw InputError(sc.file + ": tuning.constraints",
                           "gains_below_tau_max applies to bounded_adaptive_ofb only");
  const auto& k = c->gains();
  double v = 0;
  for (int i = 0; i < k.Kp.size(); ++i)
    v = std::max(v, (k.Kp(i) + k.Kv(i) - sc.tau_max(i)) / sc.tau_max(i));
  return v;
}

const ConstraintRegistration reg_gains{
    "gains_below_tau_max",
    {"kp_i + kv_i <= tau_max_i (the gain part of the torque condition (18))", gains_below_tau_max}};

}  // namespace
}  // namespace armctl::tuning

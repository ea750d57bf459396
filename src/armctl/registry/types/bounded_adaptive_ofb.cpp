// controller: {type: bounded_adaptive_ofb, Kp, Kv, A, B, Gamma, sigma, xi, update_law, theta_hat0}
// The paper's controller (10)-(13); docs/controllers.md.
#include "armctl/control/bounded_adaptive_ofb.hpp"
#include "armctl/registry/builtin.hpp"
#include "armctl/registry/types/projection.hpp"

namespace armctl::registry::types {

ControllerType bounded_adaptive_ofb() {
  return {
      "bounded_adaptive_ofb",
      "the paper's bounded-torque adaptive output feedback with the nonlinear velocity filter "
      "(10)-(13)",
      {list("Kp", Size::per_joint, Sign::positive, "N m", "position gain of Kp tanh(sigma e) (10)"),
       list("Kv", Size::per_joint, Sign::positive, "N m", "filter gain of Kv tanh(vartheta) (10)"),
       list("A", Size::per_joint, Sign::positive, "1/s",
            "filter rate, x' = -A tanh(vartheta) (11)"),
       list("B", Size::per_joint, Sign::positive, "1/rad", "filter input, vartheta = x + B e (12)"),
       list("Gamma", Size::per_parameter, Sign::non_negative, "SI",
            "adaptation gain (13), 0 = off"),
       number("sigma", Sign::positive, "1/rad", "slope of tanh(sigma e) (10)"),
       number("xi", Sign::positive, "rad/s", "update-law coupling (13), xi_min < xi < xi_max (19)"),
       with_default_choice(
           choice("update_law", {"closed_loop", "printed"},
                  "closed_loop: (15)/(28) with the tanh(vartheta) term; printed: (13)"),
           "closed_loop"),
       with_default(list("theta_hat0", Size::per_parameter, Sign::any, "SI", "theta_hat(0)"),
                    std::vector<double>{}),
       projection_key()},
      [](const ParameterSet& p, const ControllerContext& c) {
        control::BoundedAdaptiveOFBGains k;
        k.Kp = p.list("Kp");
        k.Kv = p.list("Kv");
        k.A = p.list("A");
        k.B = p.list("B");
        k.Gamma = p.list("Gamma");
        k.sigma = p.number("sigma");
        k.xi = p.number("xi");
        k.update_law = p.text("update_law") == "printed" ? control::UpdateLaw::printed
                                                         : control::UpdateLaw::closed_loop;
        k.theta_hat0 = p.list("theta_hat0");
        k.projection = projection_of(p.box("projection"), k.theta_hat0);
        return std::make_shared<control::BoundedAdaptiveOFB>(c.model, c.desired, std::move(k),
                                                             c.tau_max);
      }};
}

}  // namespace armctl::registry::types

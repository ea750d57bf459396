// controller: {type: slotine_li, velocity: measured, Lambda, Kd, Gamma, theta_hat0}
// Measured velocity: a reference, not output feedback; docs/controllers.md.
#include "armctl/control/slotine_li.hpp"
#include "armctl/registry/builtin.hpp"
#include "armctl/registry/types/projection.hpp"

namespace armctl::registry::types {

ControllerType slotine_li() {
  return {
      "slotine_li",
      "Slotine-Li adaptive controller with measured velocity (a reference, not output feedback)",
      // Required, so that a scenario says in words that this controller is not output feedback.
      {choice("velocity", {"measured"}, "the controller reads the measured joint velocity"),
       list("Lambda", Size::per_joint, Sign::positive, "1/s", "sliding-surface slope"),
       list("Kd", Size::per_joint, Sign::positive, "N m s/rad", "damping on the sliding variable"),
       list("Gamma", Size::per_parameter, Sign::non_negative, "SI", "adaptation gain, 0 = off"),
       with_default(list("theta_hat0", Size::per_parameter, Sign::any, "SI", "theta_hat(0)"),
                    std::vector<double>{}),
       projection_key()},
      [](const ParameterSet& p, const ControllerContext& c) {
        control::SlotineLiGains k;
        k.Lambda = p.list("Lambda");
        k.Kd = p.list("Kd");
        k.Gamma = p.list("Gamma");
        k.theta_hat0 = p.list("theta_hat0");
        k.projection = projection_of(p.box("projection"), k.theta_hat0);
        return std::make_shared<control::SlotineLi>(c.model, c.desired, std::move(k), c.tau_max);
      }};
}

}  // namespace armctl::registry::types

// controller: {type: pd_gravity, Kp, Kd, filter}: PD with exact gravity compensation
#include "armctl/control/pd_gravity.hpp"
#include "armctl/registry/builtin.hpp"

namespace armctl::registry::types {

ControllerType pd_gravity() {
  return {
      "pd_gravity",
      "PD on a dirty-derivative velocity estimate plus the model's gravity (not adaptive)",
      {list("Kp", Size::per_joint, Sign::positive, "N m/rad", "position gain"),
       list("Kd", Size::per_joint, Sign::positive, "N m s/rad", "damping gain"),
       list("filter", Size::per_joint, Sign::positive, "rad/s", "dirty-derivative bandwidth b")},
      [](const ParameterSet& p, const ControllerContext& c) {
        control::PdGravityGains k;
        k.Kp = p.list("Kp");
        k.Kd = p.list("Kd");
        k.b = p.list("filter");
        return std::make_shared<control::PdGravity>(c.model, c.desired, std::move(k), c.tau_max);
      }};
}

}  // namespace armctl::registry::types

// controller: {type: dcal_ofb, k, Gamma, theta_hat0}: filter-based DCAL output feedback
// (Burg et al. 1997 / Zhang et al. 2000 family); docs/controllers.md.
#include "armctl/control/dcal_ofb.hpp"
#include "armctl/registry/builtin.hpp"
#include "armctl/registry/types/projection.hpp"

namespace armctl::registry::types {

ControllerType dcal_ofb() {
  return {
      "dcal_ofb",
      "filter-based desired-compensation adaptive output feedback (the paper's comparison family)",
      {list("k", Size::per_joint, Sign::positive, "-", "filter and feedback gain K (D1)-(D2)"),
       list("Gamma", Size::per_parameter, Sign::non_negative, "SI",
            "adaptation gain (D3), 0 = off"),
       with_default(list("theta_hat0", Size::per_parameter, Sign::any, "SI", "theta_hat(0)"),
                    std::vector<double>{}),
       projection_key()},
      [](const ParameterSet& p, const ControllerContext& c) {
        control::DcalOFBGains k;
        k.K = p.list("k");
        k.Gamma = p.list("Gamma");
        k.theta_hat0 = p.list("theta_hat0");
        k.projection = projection_of(p.box("projection"), k.theta_hat0);
        return std::make_shared<control::DcalOFB>(c.model, c.desired, std::move(k), c.tau_max);
      }};
}

}  // namespace armctl::registry::types

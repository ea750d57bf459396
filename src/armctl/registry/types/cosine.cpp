// trajectory: {type: cosine, offset, amplitude, omega}: qd_i = offset_i + amplitude_i (1 - cos(omega_i t))
#include "armctl/trajectory/cosine.hpp"
#include "armctl/registry/builtin.hpp"

namespace armctl::registry::types {

TrajectoryType cosine() {
  return {"cosine",
          "qd_i(t) = offset_i + amplitude_i (1 - cos(omega_i t)), so qd(0) = offset",
          {in_degrees_too(list("offset", Size::per_joint, Sign::any, "rad", "offset")),
           in_degrees_too(list("amplitude", Size::per_joint, Sign::any, "rad", "amplitude")),
           list("omega", Size::per_joint, Sign::positive, "rad/s", "angular frequency")},
          [](const ParameterSet& p, int) {
            return std::make_shared<trajectory::Cosine>(p.list("offset"), p.list("amplitude"),
                                                        p.list("omega"));
          }};
}

}  // namespace armctl::registry::types

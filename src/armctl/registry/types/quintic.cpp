// trajectory: {type: quintic, q_start, q_end, t_start, duration}: rest-to-rest quintic
#include "armctl/trajectory/quintic.hpp"
#include "armctl/registry/builtin.hpp"

namespace armctl::registry::types {

TrajectoryType quintic() {
  return {"quintic",
          "rest-to-rest quintic from q_start to q_end over [t_start, t_start + duration]",
          {in_degrees_too(list("q_start", Size::per_joint, Sign::any, "rad", "start position")),
           in_degrees_too(list("q_end", Size::per_joint, Sign::any, "rad", "end position")),
           with_default(number("t_start", Sign::non_negative, "s", "start of the motion"), {0.0}),
           number("duration", Sign::positive, "s", "length of the motion")},
          [](const ParameterSet& p, int) {
            return std::make_shared<trajectory::Quintic>(p.list("q_start"), p.list("q_end"),
                                                         p.number("t_start"), p.number("duration"));
          }};
}

}  // namespace armctl::registry::types

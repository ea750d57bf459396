#include "armctl/registry/types/projection.hpp"

#include <fmt/format.h>

#include "armctl/error.hpp"

namespace armctl::registry::types {

KeySpec projection_key() {
  return parameter_box(
      "projection",
      "box projection of theta_hat: none or {theta_min, theta_max, layer (fraction of "
      "the box width; 0 = discontinuous)}");
}

control::ParameterBox projection_of(const Box& b, const ParamVec& theta_hat0) {
  control::ParameterBox box;
  if (!b.active()) return box;
  box.theta_min = b.lo;
  box.theta_max = b.hi;
  box.layer = b.layer * (b.hi - b.lo);
  for (int j = 0; j < theta_hat0.size(); ++j)
    if (theta_hat0(j) < b.lo(j) || theta_hat0(j) > b.hi(j))
      throw InputError("theta_hat0",
                       fmt::format("entry {} = {} is outside the projection box [{}, {}]", j + 1,
                                   theta_hat0(j), b.lo(j), b.hi(j)));
  return box;
}

}  // namespace armctl::registry::types

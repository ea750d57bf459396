#include "armctl/trajectory/cosine.hpp"

#include <cmath>

namespace armctl::trajectory {

Cosine::Cosine(Vec offset, Vec amplitude, Vec omega)
    : form_{std::move(offset), std::move(amplitude), std::move(omega)} {}

void Cosine::evaluate(double t, Desired& out) const {
  const int n = dof();
  out.q.resize(n);
  out.qdot.resize(n);
  out.qddot.resize(n);
  out.qdddot.resize(n);
  form_.evaluate_into(t, out.q, out.qdot, out.qddot, out.qdddot);
}

}  // namespace armctl::trajectory

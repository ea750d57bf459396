#include "armctl/trajectory/cosine.hpp"

#include <cmath>

namespace armctl::trajectory {

Cosine::Cosine(Vec offset, Vec amplitude, Vec omega)
    : offset_(std::move(offset)), amplitude_(std::move(amplitude)), omega_(std::move(omega)) {}

void Cosine::evaluate(double t, Desired& out) const {
  const int n = dof();
  out.q.resize(n);
  out.qdot.resize(n);
  out.qddot.resize(n);
  out.qdddot.resize(n);
  double s = 0, c = 0;
  for (int i = 0; i < n; ++i) {
    const double w = omega_(i), a = amplitude_(i);
    if (i == 0 || w != omega_(i - 1)) {  // joints sharing omega (the paper's) share one sincos
      s = std::sin(w * t);
      c = std::cos(w * t);
    }
    out.q(i) = offset_(i) + a * (1.0 - c);
    out.qdot(i) = a * w * s;
    out.qddot(i) = a * w * w * c;
    out.qdddot(i) = -a * w * w * w * s;
  }
}

}  // namespace armctl::trajectory

#include "armctl/model/manipulator.hpp"

#include <cmath>

#include <Eigen/Cholesky>

namespace armctl::model {

Vec Manipulator::forward_dynamics(const Vec& q, const Vec& qdot, const Vec& tau) const {
  const Mat Mq = M(q);
  const Vec rhs = tau - Vm(q, qdot) * qdot - G(q) - Fd().cwiseProduct(qdot);
  return Eigen::LLT<Mat>(Mq).solve(rhs);
}

void Manipulator::Y_and_Y_dot(const Vec& q, const Vec& qdot, const Vec& qddot, const Vec& qdddot,
                              Regressor& Y_out, Regressor& Y_dot_out) const {
  Y_out = Y(q, qdot, qddot);
  Y_dot_out = Y_dot(q, qdot, qddot, qdddot);
}

Vec Manipulator::inverse_dynamics(const Vec& q, const Vec& qdot, const Vec& qddot) const {
  return M(q) * qddot + Vm(q, qdot) * qdot + G(q) + Fd().cwiseProduct(qdot);
}

double Manipulator::kinetic_energy(const Vec& q, const Vec& qdot) const {
  return 0.5 * qdot.dot(M(q) * qdot);
}

Regressor Manipulator::Y_sl(const Vec& q, const Vec& qdot, const Vec& qr_dot,
                             const Vec& qr_ddot) const {
  const Vec zero = Vec::Zero(dof());
  const Regressor Y0 = Y(q, zero, zero);
  // c(v) = Y(q, v, 0) - Y(q, 0, 0) = Q(v) + L(v), Q quadratic (Vm(q,v) v), L linear (Fd v).
  auto c = [&](const Vec& v) -> Regressor { return Y(q, v, zero) - Y0; };
  auto Q = [&](const Vec& v) -> Regressor { return 0.5 * (c(v) + c(-v)); };
  const Vec sum = qdot + qr_dot;
  return Y(q, zero, qr_ddot) + 0.5 * (Q(sum) - Q(qdot) - Q(qr_dot)) +
         0.5 * (c(qr_dot) - c(-qr_dot));
}

Vec Manipulator::gravity_bound() const {
  const int n = dof();
  const int per_axis = n <= 2 ? 256 : n <= 3 ? 48 : 8;
  long total = 1;
  for (int i = 0; i < n; ++i) total *= per_axis;
  Vec bound = Vec::Zero(n), q(n);
  for (long k = 0; k < total; ++k) {
    long rest = k;
    for (int i = 0; i < n; ++i) {
      q(i) = -M_PI + 2.0 * M_PI * static_cast<double>(rest % per_axis) / per_axis;
      rest /= per_axis;
    }
    bound = bound.cwiseMax(G(q).cwiseAbs());
  }
  return bound;
}

}  // namespace armctl::model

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

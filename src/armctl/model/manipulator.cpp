#include "armctl/model/manipulator.hpp"

#include <cmath>

#include <Eigen/Cholesky>

#include "armctl/error.hpp"

namespace armctl::model {

std::unique_ptr<ManipulatorData> Manipulator::make_data() const {
  return std::make_unique<ManipulatorData>();
}

void Manipulator::forward_dynamics(const Vec& q, const Vec& qdot, const Vec& tau,
                                   ManipulatorData& d, Vec& qddot_out) const {
  Mat Mq, V;
  Vec g;
  M(q, d, Mq);
  Vm(q, qdot, d, V);
  G(q, d, g);
  const Vec rhs = tau - V * qdot - g - Fd().cwiseProduct(qdot);
  qddot_out = Eigen::LLT<Mat>(Mq).solve(rhs);
}

void Manipulator::forward_dynamics_arrays(const double* q, const double* qdot, const double* tau,
                                          ManipulatorData& d, double* qddot_out) const {
  const int n = dof();
  const Vec qv = Eigen::Map<const Eigen::VectorXd>(q, n);
  const Vec qdotv = Eigen::Map<const Eigen::VectorXd>(qdot, n);
  const Vec tauv = Eigen::Map<const Eigen::VectorXd>(tau, n);
  Vec qddot(n);
  forward_dynamics(qv, qdotv, tauv, d, qddot);
  for (int i = 0; i < n; ++i) qddot_out[i] = qddot(i);
}

void Manipulator::Y_and_Y_dot(const Vec& q, const Vec& qdot, const Vec& qddot, const Vec& qdddot,
                              ManipulatorData& d, Regressor& Y_out, Regressor& Y_dot_out) const {
  Y(q, qdot, qddot, d, Y_out);
  Y_dot(q, qdot, qddot, qdddot, d, Y_dot_out);
}

void Manipulator::Y_sl(const Vec& q, const Vec& qdot, const Vec& qr_dot, const Vec& qr_ddot,
                       ManipulatorData& d, Regressor& out) const {
  const Vec zero = Vec::Zero(dof());
  Regressor Y0, tmp;
  Y(q, zero, zero, d, Y0);
  // c(v) = Y(q, v, 0) - Y(q, 0, 0) = Q(v) + L(v), Q quadratic (Vm(q,v) v), L linear (Fd v).
  auto c = [&](const Vec& v) -> Regressor {
    Y(q, v, zero, d, tmp);
    return tmp - Y0;
  };
  auto Q = [&](const Vec& v) -> Regressor { return 0.5 * (c(v) + c(-v)); };
  const Vec sum = qdot + qr_dot;
  Regressor acc;
  Y(q, zero, qr_ddot, d, acc);
  out = acc + 0.5 * (Q(sum) - Q(qdot) - Q(qr_dot)) + 0.5 * (c(qr_dot) - c(-qr_dot));
}

Mat Manipulator::M(const Vec& q) const {
  Mat out;
  M(q, *make_data(), out);
  return out;
}

Mat Manipulator::Vm(const Vec& q, const Vec& qdot) const {
  Mat out;
  Vm(q, qdot, *make_data(), out);
  return out;
}

Vec Manipulator::G(const Vec& q) const {
  Vec out;
  G(q, *make_data(), out);
  return out;
}

Regressor Manipulator::Y(const Vec& q, const Vec& qdot, const Vec& qddot) const {
  Regressor out;
  Y(q, qdot, qddot, *make_data(), out);
  return out;
}

Regressor Manipulator::Y_dot(const Vec& q, const Vec& qdot, const Vec& qddot,
                             const Vec& qdddot) const {
  Regressor out;
  Y_dot(q, qdot, qddot, qdddot, *make_data(), out);
  return out;
}

void Manipulator::Y_and_Y_dot(const Vec& q, const Vec& qdot, const Vec& qddot, const Vec& qdddot,
                              Regressor& Y_out, Regressor& Y_dot_out) const {
  Y_and_Y_dot(q, qdot, qddot, qdddot, *make_data(), Y_out, Y_dot_out);
}

Regressor Manipulator::Y_sl(const Vec& q, const Vec& qdot, const Vec& qr_dot,
                            const Vec& qr_ddot) const {
  Regressor out;
  Y_sl(q, qdot, qr_dot, qr_ddot, *make_data(), out);
  return out;
}

Vec Manipulator::forward_dynamics(const Vec& q, const Vec& qdot, const Vec& tau) const {
  Vec out;
  forward_dynamics(q, qdot, tau, *make_data(), out);
  return out;
}

Vec Manipulator::inverse_dynamics(const Vec& q, const Vec& qdot, const Vec& qddot) const {
  return M(q) * qddot + Vm(q, qdot) * qdot + G(q) + Fd().cwiseProduct(qdot);
}

double Manipulator::kinetic_energy(const Vec& q, const Vec& qdot) const {
  return 0.5 * qdot.dot(M(q) * qdot);
}

Manipulator::PositionLimits Manipulator::position_limits() const {
  return {Vec::Constant(dof(), -M_PI), Vec::Constant(dof(), M_PI)};
}

Vec Manipulator::compute_gravity_bound() const { return sampled_gravity_bound(); }

Vec Manipulator::sampled_gravity_bound() const {
  const int n = dof();
  const int per_axis = n <= 2 ? 256 : n <= 3 ? 48 : 8;
  long total = 1;
  for (int i = 0; i < n; ++i) total *= per_axis;
  const auto d = make_data();
  const PositionLimits L = position_limits();  // a full turn: the ends coincide, else both ends
  Vec bound = Vec::Zero(n), q(n), g;
  for (long k = 0; k < total; ++k) {
    long rest = k;
    for (int i = 0; i < n; ++i) {
      const bool turn = L.upper(i) - L.lower(i) >= 2.0 * M_PI;
      q(i) = L.lower(i) + (L.upper(i) - L.lower(i)) * static_cast<double>(rest % per_axis) /
                              (turn ? per_axis : per_axis - 1);
      rest /= per_axis;
    }
    G(q, *d, g);
    bound = bound.cwiseMax(g.cwiseAbs());
  }
  return bound;
}

const Vec& Manipulator::gravity_bound() const {
  GravityBoundCache& c = gravity_bound_cache_;
  const std::lock_guard<std::mutex> lock(c.mutex);
  if (!c.done) {
    c.value = compute_gravity_bound();
    c.done = true;
  }
  return c.value;
}

Manipulator::GravityBoundCache& Manipulator::GravityBoundCache::operator=(
    const GravityBoundCache&) {
  const std::lock_guard<std::mutex> lock(mutex);
  done = false;
  value = Vec();
  return *this;
}

std::vector<Manipulator::PhysicalParameter> Manipulator::physical_parameters() const { return {}; }

std::shared_ptr<const Manipulator> Manipulator::with_physical_parameters(
    const std::vector<double>&) const {
  throw InputError("", "robot type " + type() + " lists no physical parameters to change");
}

std::vector<std::string> Manipulator::joint_names() const {
  std::vector<std::string> names;
  for (int i = 1; i <= dof(); ++i) names.push_back("joint" + std::to_string(i));
  return names;
}

Vec Manipulator::effort_limits() const { return Vec(); }

std::shared_ptr<const Manipulator> Manipulator::with_payload(const Payload&) const {
  throw InputError("", "robot type " + type() + " cannot carry a payload");
}

std::shared_ptr<const Manipulator> Manipulator::with_link_bodies(
    const std::vector<Payload>&) const {
  return nullptr;
}

}  // namespace armctl::model

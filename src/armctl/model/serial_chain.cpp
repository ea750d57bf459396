#include "armctl/model/serial_chain.hpp"

#include <cmath>
#include <random>

#include <fmt/format.h>
#include <Eigen/Eigenvalues>

#include "armctl/error.hpp"
#include "armctl/model/physical_validity.hpp"
#include "armctl/model/serial_chain_articulated.hpp"
#include "armctl/model/serial_chain_recursion.hpp"

namespace armctl::model {
namespace {

namespace rc = recursion;

// The recursion scratch of one thread (what SerialChain::make_data() returns).
struct SerialChainData final : ManipulatorData {
  rc::Kinematics<double> k;
  rc::Kinematics<Dual> kd;
  articulated::Workspace aba;
  planar::Workspace planar;  // the planar path's (model/serial_chain_planar.hpp)
  rc::RegressorOf<double> Yf;
  rc::JointArray<double> q, qdot, qddot, tau;
  rc::JointArray<Dual> dq, dqdot, dqddot, dtau;
  // The last Y_and_Y_dot's inputs and Y: a controller asks for Y at the same desired state right
  // after (its logged signals), which is then a copy. The dual pass's value part is the double
  // pass's expressions; it agrees with a fresh Y to round-off (a few ulps, tested).
  bool cached = false;
  rc::JointArray<double> cq, cqdot, cqddot;
  Regressor Yc;
  // Y_b = Y P_b as a column map: full regressor column -> adapted column, or -1 (set at make_data).
  std::array<int, kMaxParams> col_map;
};

bool same(const Vec& v, int n, const rc::JointArray<double>& a) {
  for (int i = 0; i < n; ++i)
    if (!(v(i) == a[i]) || std::signbit(v(i)) != std::signbit(a[i])) return false;
  return true;
}

SerialChainData& data_of(ManipulatorData& d) { return static_cast<SerialChainData&>(d); }

void load(const Vec& v, int n, rc::JointArray<double>& a) {
  for (int i = 0; i < n; ++i) a[i] = v(i);
}
void load_zero(int n, rc::JointArray<double>& a) {
  for (int i = 0; i < n; ++i) a[i] = 0.0;
}
// x + eps xdot
void load(const Vec& v, const Vec& vdot, int n, rc::JointArray<Dual>& a) {
  for (int i = 0; i < n; ++i) a[i] = Dual(v(i), vdot(i));
}

std::string full_name(int col, int n, const ExtraColumns& e) {
  static const char* const kInertial[10] = {"m",   "m*cx", "m*cy", "m*cz", "Ixx",
                                            "Ixy", "Iyy",  "Ixz",  "Iyz",  "Izz"};
  if (col < 10 * n) {
    const int link = col / 10 + 1, k = col % 10;
    if (k == 0) return fmt::format("m{}", link);
    if (k < 4) return fmt::format("m{}*c{}{}", link, "xyz"[k - 1], link);
    return fmt::format("{}{}", kInertial[k], link);
  }
  int rest = col - 10 * n;
  const char* groups[3] = {"Ia", "fv", "fc"};
  const bool on[3] = {e.armature, e.viscous, e.coulomb};
  for (int g = 0; g < 3; ++g) {
    if (!on[g]) continue;
    if (rest < n) return fmt::format("{}{}", groups[g], rest + 1);
    rest -= n;
  }
  return "?";
}

}  // namespace

SerialChain::SerialChain(ChainDescription c, ParameterSetKind kind, PlanarDetection planar)
    : c_(std::move(c)), kind_(kind), detection_(planar) {
  const int n = c_.dof();
  if (n < 1) throw InputError(c_.source, "the chain has no moving joint between its base and tip");
  if (n > kMaxDof)
    throw InputError(c_.source,
                     fmt::format("{} moving joints; at most {} are supported", n, kMaxDof));
  if (c_.num_full_params() > kMaxParams)
    throw InputError(c_.source, fmt::format("{} parameters; at most {} are supported",
                                            c_.num_full_params(), kMaxParams));
  const int p = c_.num_full_params();
  pi_full_.resize(p);
  for (int i = 0; i < n; ++i) pi_full_.segment<10>(10 * i) = c_.pi[i];
  int col = 10 * n;
  Fd_ = Vec::Zero(n);
  for (int i = 0; i < n; ++i) Fd_(i) = c_.joints[i].damping;
  if (c_.extra.armature) {
    for (int i = 0; i < n; ++i) pi_full_(col + i) = c_.joints[i].armature;
    col += n;
  }
  if (c_.extra.viscous) {
    pi_full_.segment(col, n) = Fd_;
    col += n;
  }
  if (c_.extra.coulomb)
    for (int i = 0; i < n; ++i) pi_full_(col + i) = c_.joints[i].friction;
  base_ = compute_base_parameters(c_);
  if (detection_ == PlanarDetection::on) planar_ = planar::PlanarChain::detect(c_);
  const auto full = full_param_names();
  if (kind_ == ParameterSetKind::full) {
    theta_ = pi_full_;
    names_ = full;
  } else {
    theta_ = base_.map(pi_full_);
    names_ = base_.names(full);
  }
}

std::vector<std::string> SerialChain::full_param_names() const {
  std::vector<std::string> names;
  for (int k = 0; k < c_.num_full_params(); ++k) names.push_back(full_name(k, dof(), c_.extra));
  return names;
}

std::vector<std::string> SerialChain::joint_names() const {
  std::vector<std::string> names;
  for (const auto& j : c_.joints) names.push_back(j.name);
  return names;
}

Vec SerialChain::effort_limits() const {
  Vec e(dof());
  for (int i = 0; i < dof(); ++i) {
    if (!(c_.joints[i].effort > 0)) return Vec();
    e(i) = c_.joints[i].effort;
  }
  return e;
}

std::unique_ptr<ManipulatorData> SerialChain::make_data() const {
  auto d = std::make_unique<SerialChainData>();
  d->Yf.resize(dof(), c_.num_full_params());
  d->Yc.resize(dof(), num_params());
  rc::prepare(c_, d->k), rc::prepare(c_, d->kd);
  d->col_map.fill(-1);
  for (int f = 0; f < c_.num_full_params(); ++f)
    if (kind_ == ParameterSetKind::full) d->col_map[f] = f;
  for (std::size_t k = 0; kind_ == ParameterSetKind::base && k < base_.independent.size(); ++k)
    d->col_map[base_.independent[k]] = static_cast<int>(k);
  return d;
}

void SerialChain::Y_full(const Vec& q, const Vec& qdot, const Vec& qddot, ManipulatorData& dd,
                         Regressor& Y_out) const {
  auto& d = data_of(dd);
  const int n = dof();
  if (planar_) {
    std::array<int, kMaxParams> identity;
    for (int f = 0; f < c_.num_full_params(); ++f) identity[f] = f;
    planar_->regressor(q, qdot, qddot, identity.data(), c_.num_full_params(), d.planar, Y_out);
    return;
  }
  load(q, n, d.q), load(qdot, n, d.qdot), load(qddot, n, d.qddot);
  rc::forward_pass(c_, d.q, d.qdot, d.qddot, true, d.k);
  rc::regressor(c_, d.k, d.qdot, d.qddot, d.Yf);
  Y_out = d.Yf;
}

void SerialChain::Y(const Vec& q, const Vec& qdot, const Vec& qddot, ManipulatorData& dd,
                    Regressor& Y_out) const {
  auto& d = data_of(dd);
  const int n = dof();
  if (d.cached && same(q, n, d.cq) && same(qdot, n, d.cqdot) && same(qddot, n, d.cqddot)) {
    Y_out = d.Yc;
    return;
  }
  if (planar_)
    return planar_->regressor(q, qdot, qddot, d.col_map.data(), num_params(), d.planar, Y_out);
  load(q, n, d.q), load(qdot, n, d.qdot), load(qddot, n, d.qddot);
  rc::forward_pass(c_, d.q, d.qdot, d.qddot, true, d.k);
  Y_out.setZero(n, num_params());
  rc::regressor_to(c_, d.k, d.qdot, d.qddot, d.col_map.data(),
                   [&](int i, int oc, double x) { Y_out(i, oc) = x; });
}

// One pass on q + eps qdot, qdot + eps qddot, qddot + eps qdddot: Y + eps dY/dt (exact). Only the
// adapted columns are formed, straight into Y_b = Y P_b (a column map, no product).
void SerialChain::Y_and_Y_dot(const Vec& q, const Vec& qdot, const Vec& qddot, const Vec& qdddot,
                              ManipulatorData& dd, Regressor& Y_out, Regressor& Y_dot_out) const {
  auto& d = data_of(dd);
  const int n = dof(), r = num_params();
  if (planar_) {
    planar_->regressor_and_derivative(q, qdot, qddot, qdddot, d.col_map.data(), r, d.planar, Y_out,
                                      Y_dot_out);
  } else {
    load(q, qdot, n, d.dq), load(qdot, qddot, n, d.dqdot), load(qddot, qdddot, n, d.dqddot);
    rc::forward_pass(c_, d.dq, d.dqdot, d.dqddot, true, d.kd);
    Y_out.setZero(n, r);
    Y_dot_out.setZero(n, r);
    rc::regressor_to(c_, d.kd, d.dqdot, d.dqddot, d.col_map.data(),
                     [&](int i, int oc, const Dual& x) {
                       Y_out(i, oc) = x.v;
                       Y_dot_out(i, oc) = x.d;
                     });
  }
  load(q, n, d.cq), load(qdot, n, d.cqdot), load(qddot, n, d.cqddot);
  d.Yc = Y_out;
  d.cached = true;
}

void SerialChain::Y_dot(const Vec& q, const Vec& qdot, const Vec& qddot, const Vec& qdddot,
                        ManipulatorData& dd, Regressor& Y_dot_out) const {
  auto& d = data_of(dd);
  Regressor unused;
  Y_and_Y_dot(q, qdot, qddot, qdddot, dd, unused, Y_dot_out);
  (void)d;
}

// Column j of M is the rigid-body inverse dynamics at qdot = 0, qddot = e_j, without gravity, plus
// armature on the diagonal; the placements at q are computed once for all columns.
template <typename S>
static void mass_matrix_placed(const ChainDescription& c, recursion::Kinematics<S>& k,
                               recursion::JointArray<S>& zero, recursion::JointArray<S>& e,
                               recursion::JointArray<S>& tau, int n, Mat* M_out, Mat* Mdot_out) {
  for (int i = 0; i < n; ++i) zero[i] = 0.0, e[i] = 0.0;
  for (int j = 0; j < n; ++j) {
    e[j] = 1.0;
    recursion::rnea_placed(c, zero, e, false, k, tau);
    e[j] = 0.0;
    for (int i = 0; i < n; ++i) {
      if (M_out) (*M_out)(i, j) = value_of(tau[i]);
      if (Mdot_out) (*Mdot_out)(i, j) = deriv_of(tau[i]);
    }
  }
}

void SerialChain::M(const Vec& q, ManipulatorData& dd, Mat& M_out) const {
  auto& d = data_of(dd);
  if (planar_) return planar_->mass_matrix(q, d.planar, M_out);
  const int n = dof();
  load(q, n, d.q);
  rc::placements(c_, d.q, d.k);
  M_out.resize(n, n);
  rc::mass_matrix_crba(c_, d.k, [&](int i, int j, double m) { M_out(i, j) = M_out(j, i) = m; });
  for (int i = 0; i < n; ++i) M_out(i, i) += c_.joints[i].armature;
}

void SerialChain::G(const Vec& q, ManipulatorData& dd, Vec& G_out) const {
  auto& d = data_of(dd);
  if (planar_) return planar_->gravity(q, d.planar, G_out);
  const int n = dof();
  load(q, n, d.q), load_zero(n, d.qdot), load_zero(n, d.qddot);
  rc::rnea(c_, d.q, d.qdot, d.qddot, true, d.k, d.tau);
  G_out.resize(n);
  for (int i = 0; i < n; ++i) G_out(i) = d.tau[i];
}

void SerialChain::Vm(const Vec& q, const Vec& qdot, ManipulatorData& dd, Mat& V) const {
  auto& d = data_of(dd);
  if (planar_) return planar_->coriolis(q, qdot, d.planar, V);
  const int n = dof();
  Mat Mdot(n, n), D(n, n);
  // M' = dM/dq qdot: M's columns on q + eps qdot.
  load(q, qdot, n, d.dq);
  rc::placements(c_, d.dq, d.kd);
  mass_matrix_placed(c_, d.kd, d.dqdot, d.dqddot, d.dtau, n, nullptr, &Mdot);
  for (int i = 0; i < n; ++i) d.dqdot[i] = 0.0;
  // D(:, j) = d(M(q) qdot)/dq_j: M qdot is the inverse dynamics at velocity 0, acceleration qdot.
  for (int i = 0; i < n; ++i) d.dq[i] = q(i), d.dqddot[i] = qdot(i);
  for (int j = 0; j < n; ++j) {
    d.dq[j].d = 1.0;
    rc::rnea(c_, d.dq, d.dqdot, d.dqddot, false, d.kd, d.dtau);
    d.dq[j].d = 0.0;
    for (int i = 0; i < n; ++i) D(i, j) = d.dtau[i].d;
  }
  Mdot = (0.5 * (Mdot + Mdot.transpose())).eval();
  V = 0.5 * (Mdot + D - D.transpose());
}

// qddot = M^-1 (tau - rnea(q, qdot, 0) - friction) by the articulated-body algorithm
// (model/serial_chain_articulated.hpp) on the joint forces less friction: O(n), no M and no
// factorisation; the armature enters each joint's D_i.
namespace {
struct ArrayOut {  // a plain array written as v(i)
  double* p;
  double& operator()(int i) const { return p[i]; }
};

// Friction subtracted from tau, then the placements and the three articulated-body passes: q,
// qdot and tau read in place by [i] (a Vec or a plain array), qddot written by out(i). Reading in
// place matters: a copy first read them in 16-byte pairs, which waited on the caller's just-made
// stores of them whenever those were not the same pairs.
template <class V, class Out>
void chain_forward_dynamics(const ChainDescription& c, const V& q, const V& qdot, const V& tau,
                            SerialChainData& d, Out& out) {
  for (int i = 0; i < c.dof(); ++i) {
    const ChainJoint& j = c.joints[i];
    d.tau[i] = tau[i] - j.damping * qdot[i];
    if (c.extra.coulomb) d.tau[i] -= j.friction * std::tanh(qdot[i] / c.extra.coulomb_eps);
  }
  rc::placements(c, q, d.k);
  articulated::forward_dynamics(c, d.k, qdot, d.tau, d.aba, out);
}
}  // namespace

void SerialChain::forward_dynamics(const Vec& q, const Vec& qdot, const Vec& tau,
                                   ManipulatorData& dd, Vec& qddot_out) const {
  auto& d = data_of(dd);
  if (planar_) return planar_->forward_dynamics(q, qdot, tau, d.planar, qddot_out);
  qddot_out.resize(dof());
  chain_forward_dynamics(c_, q, qdot, tau, d, qddot_out);
}

void SerialChain::forward_dynamics_arrays(const double* q, const double* qdot, const double* tau,
                                          ManipulatorData& dd, double* qddot_out) const {
  if (planar_) return Manipulator::forward_dynamics_arrays(q, qdot, tau, dd, qddot_out);
  ArrayOut out{qddot_out};
  chain_forward_dynamics(c_, q, qdot, tau, data_of(dd), out);
}

double SerialChain::potential_energy(const Vec& q) const {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  double V = 0.0;
  for (int i = 0; i < dof(); ++i) {
    const ChainJoint& j = c_.joints[i];
    Eigen::Vector3d pi_local = j.p0;
    Eigen::Matrix3d Ri = j.R0;
    if (j.kind == JointKind::revolute)
      Ri = j.R0 * rc::axis_rotation(j.axis, q(i));
    else
      pi_local += j.R0 * j.axis * q(i);
    p += R * pi_local;
    R = R * Ri;
    // -g . (m p + R h): the centre of mass m c = m p + R h in the base frame.
    V -= c_.gravity.dot(c_.pi[i](0) * p + R * c_.pi[i].segment<3>(1));
  }
  return V;
}

Manipulator::PositionLimits SerialChain::position_limits() const {
  PositionLimits L = Manipulator::position_limits();  // a full turn each
  for (int i = 0; i < dof(); ++i) {
    const ChainJoint& j = c_.joints[i];
    const bool full_turn = j.kind == JointKind::revolute && !(j.upper - j.lower < 2.0 * M_PI);
    if (!full_turn) L.lower(i) = j.lower, L.upper(i) = j.upper;  // prismatic: as given
  }
  return L;
}

Vec SerialChain::compute_gravity_bound() const {
  const int n = dof();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto d = make_data();
  Vec bound = Vec::Zero(n), q(n), g;
  const int samples = n <= 2 ? 65536 : 20000;
  for (int k = 0; k < samples; ++k) {
    for (int i = 0; i < n; ++i) {
      const ChainJoint& j = c_.joints[i];
      const double lo = j.limited() ? j.lower : -M_PI, hi = j.limited() ? j.upper : M_PI;
      q(i) = lo + (hi - lo) * u(rng);
    }
    G(q, *d, g);
    bound = bound.cwiseMax(g.cwiseAbs());
  }
  return bound;
}

std::shared_ptr<const Manipulator> SerialChain::with_payload(const Payload& payload) const {
  const int link = payload.link < 0 ? dof() - 1 : payload.link;
  if (link >= dof())
    throw InputError("",
                     fmt::format("payload link {} is not one of the {} moving links", link, dof()));
  if (!(payload.mass > 0) || !payload.com.allFinite() || !payload.inertia.allFinite())
    throw InputError("", "payload: mass must be positive and every number finite");
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(payload.inertia);
  if (es.eigenvalues().minCoeff() < 0)
    throw InputError("", "payload: inertia is not positive semi-definite");
  ChainDescription c = c_;
  c.pi[link] += inertial_parameters(payload.mass, payload.com, payload.inertia);
  return std::make_shared<SerialChain>(c, kind_, detection_);
}

std::shared_ptr<const Manipulator> SerialChain::with_link_bodies(
    const std::vector<Payload>& bodies) const {
  if (static_cast<int>(bodies.size()) != dof())
    throw InputError(c_.source,
                     fmt::format("{} link bodies expected, got {}", dof(), bodies.size()));
  ChainDescription c = c_;
  for (int k = 0; k < dof(); ++k) {
    c.pi[k] = inertial_parameters(bodies[k].mass, bodies[k].com, bodies[k].inertia);
    if (const auto why = physical_violation(c.pi[k]))
      throw InputError(c_.source, fmt::format("link {} ({}) is not a rigid body: {}", k + 1,
                                              c.joints[k].link, *why));
  }
  return std::make_shared<SerialChain>(std::move(c), kind_, detection_);
}

}  // namespace armctl::model

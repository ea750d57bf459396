#pragma once
// The URDF models of models/ and random states within their joint limits, shared by the
// serial-chain tests and the MuJoCo/KDL cross-checks.
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "armctl/model/serial_chain.hpp"
#include "armctl/model/urdf_loader.hpp"

namespace armctl::test {

inline const std::vector<std::string>& model_files() {
  static const std::vector<std::string> files = {"two_link_planar.urdf", "three_link_planar.urdf",
                                                 "puma560.urdf", "panda.urdf"};
  return files;
}

inline std::string model_path(const std::string& file) {
  return std::string(ARMCTL_SOURCE_DIR) + "/models/" + file;
}

inline std::shared_ptr<const model::SerialChain> load_model(
    const std::string& file, model::ParameterSetKind kind = model::ParameterSetKind::base) {
  return std::make_shared<model::SerialChain>(model::load_urdf(model_path(file)), kind);
}

// A test arm with prismatic joints (none of models/ has one): revolute, prismatic along a slanted
// axis, revolute about a slanted axis, prismatic; turned joint origins and inertias with products
// of inertia, viscous and Coulomb friction on every joint. For the forward-dynamics oracles.
inline const char* prismatic_arm_urdf() {
  return R"(<?xml version="1.0"?>
<robot name="rprp_test_arm">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0.05 -0.02 0.3" rpy="0.1 -0.2 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="100" velocity="2"/>
    <dynamics damping="0.3" friction="0.5"/>
  </joint>
  <link name="l1">
    <inertial><origin xyz="0.02 0.01 0.1" rpy="0.3 0.1 -0.2"/><mass value="3.0"/>
      <inertia ixx="0.05" ixy="0.004" ixz="-0.003" iyy="0.04" iyz="0.002" izz="0.03"/></inertial>
  </link>
  <joint name="j2" type="prismatic">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0.0 0.1 0.2" rpy="-0.4 0.2 0.1"/><axis xyz="0.6 0 0.8"/>
    <limit lower="-0.3" upper="0.4" effort="200" velocity="1"/>
    <dynamics damping="2.0" friction="1.5"/>
  </joint>
  <link name="l2">
    <inertial><origin xyz="-0.03 0.05 0.08" rpy="0 0.4 0.2"/><mass value="2.0"/>
      <inertia ixx="0.02" ixy="-0.002" ixz="0.001" iyy="0.025" iyz="0.003" izz="0.015"/></inertial>
  </link>
  <joint name="j3" type="revolute">
    <parent link="l2"/><child link="l3"/>
    <origin xyz="0.1 0.0 0.15" rpy="0.5 0.0 -0.3"/><axis xyz="0 0.6 0.8"/>
    <limit lower="-2.0" upper="2.0" effort="50" velocity="2"/>
    <dynamics damping="0.2" friction="0.3"/>
  </joint>
  <link name="l3">
    <inertial><origin xyz="0.15 -0.02 0.01" rpy="0.2 -0.1 0.3"/><mass value="1.5"/>
      <inertia ixx="0.004" ixy="0.0005" ixz="0.0002" iyy="0.012" iyz="-0.0003" izz="0.011"/></inertial>
  </link>
  <joint name="j4" type="prismatic">
    <parent link="l3"/><child link="l4"/>
    <origin xyz="0.3 0.02 -0.01" rpy="0 -0.3 0.2"/><axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.2" effort="100" velocity="1"/>
    <dynamics damping="1.0" friction="0.8"/>
  </joint>
  <link name="l4">
    <inertial><origin xyz="0.05 0.01 -0.02" rpy="0.1 0.2 0.3"/><mass value="0.8"/>
      <inertia ixx="0.001" ixy="0.0001" ixz="-0.0001" iyy="0.002" iyz="0.0001" izz="0.0022"/></inertial>
  </link>
</robot>
)";
}

inline std::shared_ptr<const model::SerialChain> load_prismatic_arm(
    model::ParameterSetKind kind = model::ParameterSetKind::base) {
  return std::make_shared<model::SerialChain>(
      model::parse_urdf(prismatic_arm_urdf(), "prismatic test arm"), kind);
}

struct ChainState {
  Vec q, qdot, qddot, qdddot;
};

// Angles within the joint limits (a full turn for continuous joints), speeds up to 3 rad/s,
// accelerations up to 10 rad/s^2.
class ChainStates {
 public:
  ChainStates(const model::ChainDescription& c, unsigned seed) : c_(c), rng_(seed) {}
  ChainState next() {
    const int n = c_.dof();
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    ChainState s{Vec(n), Vec(n), Vec(n), Vec(n)};
    for (int i = 0; i < n; ++i) {
      const auto& j = c_.joints[i];
      const double lo = j.limited() ? j.lower : -M_PI, hi = j.limited() ? j.upper : M_PI;
      s.q(i) = lo + (hi - lo) * 0.5 * (1.0 + u(rng_));
      s.qdot(i) = 3.0 * u(rng_);
      s.qddot(i) = 10.0 * u(rng_);
      s.qdddot(i) = 30.0 * u(rng_);
    }
    return s;
  }

 private:
  const model::ChainDescription& c_;
  std::mt19937_64 rng_;
};

// max |a - b| / (1 + max |b|).
template <typename A, typename B>
double scaled_error(const A& a, const B& b) {
  return (a - b).cwiseAbs().maxCoeff() / (1.0 + b.cwiseAbs().maxCoeff());
}

// How far two forward dynamics of `arm` may differ at (q, qdot, tau) with result x: two
// backward-stable solves of M x = b differ by ~ n eps kappa(M) |x| (the solve) plus
// n eps kappa(M) (|tau| + |bias|) / lambda_min(M) (forming b and M's entries); 100 times that,
// which is 1e-12 to 1e-9 relative on these arms, where a missing term or a wrong transform moves
// qddot by more than 1e-3 relative (serial_chain_forward_dynamics_test.cpp shows it for armature,
// friction).
inline double forward_dynamics_tolerance(const model::SerialChain& arm, const Vec& q,
                                         const Vec& qdot, const Vec& tau, const Vec& x) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Eigen::MatrixXd(arm.M(q)));
  const double lo = es.eigenvalues().minCoeff(), hi = es.eigenvalues().maxCoeff();
  const auto d = arm.make_data();
  Regressor Yf;  // the bias: the full regressor at qddot = 0 (friction columns included)
  arm.Y_full(q, qdot, Vec::Zero(arm.dof()), *d, Yf);
  const double b = tau.cwiseAbs().maxCoeff() + (Yf * arm.pi_full()).cwiseAbs().maxCoeff();
  const double eps = std::numeric_limits<double>::epsilon();
  return 100.0 * arm.dof() * eps * (hi / lo) * (x.cwiseAbs().maxCoeff() + b / lo);
}

}  // namespace armctl::test

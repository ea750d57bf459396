// SerialChain::forward_dynamics (the articulated-body algorithm,
// model/serial_chain_articulated.hpp) against two oracles on every arm of models/ and a test arm
// with prismatic joints: the previous forward dynamics re-assembled from the public M (composite
// rigid bodies, plus armature) and the Newton-Euler bias (the full regressor at qddot = 0, friction
// columns included) solved by Eigen's LDL^T, and the closed-form TwoLinkPlanar for the 2-link URDF.
// (KDL's ChainFdSolver_RNE: serial_chain_kdl_test.cpp.)
#include <algorithm>
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "armctl/model/two_link_planar.hpp"
#include "urdf_models.hpp"

namespace {

using namespace armctl;
using armctl::test::ChainStates;
using armctl::test::load_model;
using armctl::test::model_files;

std::shared_ptr<const model::SerialChain> arm_named(const std::string& name,
                                                    const Eigen::VectorXd& armature = {}) {
  auto c = name == "prismatic" ? model::parse_urdf(test::prismatic_arm_urdf(), "prismatic arm")
                               : model::load_urdf(test::model_path(name));
  if (armature.size() > 0) model::set_armature(c, armature, "armature");
  return std::make_shared<model::SerialChain>(c, model::ParameterSetKind::full);
}

// qddot = M^-1 (tau - bias) by composite rigid bodies, Newton-Euler and Eigen's LDL^T.
Vec composite_solve(const model::SerialChain& arm, const Vec& q, const Vec& qdot, const Vec& tau) {
  const auto d = arm.make_data();
  Regressor Yf;
  arm.Y_full(q, qdot, Vec::Zero(arm.dof()), *d, Yf);
  const Eigen::MatrixXd M = arm.M(q);
  return M.ldlt().solve(Eigen::VectorXd(tau - Yf * arm.pi_full()));
}

double tolerance(const model::SerialChain& arm, const Vec& q, const Vec& qdot, const Vec& tau,
                 const Vec& x) {
  return test::forward_dynamics_tolerance(arm, q, qdot, tau, x);
}

// Random states within the limits; torques of the inverse dynamics at a random acceleration, plus
// a random part up to the largest of them (so qddot is not the state's own acceleration).
struct Case {
  Vec q, qdot, tau;
};
Case random_case(const model::SerialChain& arm, ChainStates& states, std::mt19937_64& rng) {
  const auto s = states.next();
  Vec tau = arm.Y(s.q, s.qdot, s.qddot) * arm.theta();
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double scale = tau.cwiseAbs().maxCoeff();
  for (int i = 0; i < arm.dof(); ++i) tau(i) += scale * u(rng);
  return {s.q, s.qdot, tau};
}

// max over random states of |ABA - oracle| / tolerance (<= 1 passes).
double worst_ratio(const model::SerialChain& arm, unsigned seed) {
  ChainStates states(arm.description(), seed);
  std::mt19937_64 rng(seed);
  const auto d = arm.make_data();
  double worst = 0.0;
  for (int k = 0; k < 100; ++k) {
    const auto c = random_case(arm, states, rng);
    Vec qddot;
    arm.forward_dynamics(c.q, c.qdot, c.tau, *d, qddot);
    const Vec ref = composite_solve(arm, c.q, c.qdot, c.tau);
    worst = std::max(worst,
                     (qddot - ref).cwiseAbs().maxCoeff() / tolerance(arm, c.q, c.qdot, c.tau, ref));
  }
  return worst;
}

class EveryArm : public ::testing::TestWithParam<std::string> {};
std::vector<std::string> arms() {
  auto v = model_files();
  v.push_back("prismatic");
  return v;
}
INSTANTIATE_TEST_SUITE_P(Arms, EveryArm, ::testing::ValuesIn(arms()), [](const auto& info) {
  return info.param.substr(0, info.param.find('.'));
});

// Catches a wrong spatial transform order (the inertia shifted to the parent's origin before it
// is rotated into the parent's frame, or X instead of X^T), a sign of the velocity-product or bias
// terms, the joint's share U D^-1 U^T not taken out before the hand-over, and a prismatic joint's
// motion subspace taken as angular (S = (s; 0) instead of (0; s)) or along an unrotated axis.
TEST_P(EveryArm, ArticulatedBodyMatchesCompositeRigidBodySolve) {
  const auto arm = arm_named(GetParam());
  const double r = worst_ratio(*arm, 41);
  std::cout << GetParam() << ": max |ABA - CRBA solve| / tolerance " << r << "\n";
  EXPECT_LE(r, 1.0);
}

// Catches a missing armature term (D_i = S^T I^A S without the rotor inertia): with armature of
// the order of the distal links' inertia both oracles move far beyond the tolerance, and ABA must
// follow M + diag(armature).
TEST_P(EveryArm, ArmatureEntersTheJointInertia) {
  const auto plain = arm_named(GetParam());
  Eigen::VectorXd armature(plain->dof());
  for (int i = 0; i < plain->dof(); ++i) armature(i) = 0.05 / (1 + i);
  const auto arm = arm_named(GetParam(), armature);
  EXPECT_LE(worst_ratio(*arm, 42), 1.0);
  // The armature matters at these sizes: the two arms' qddot differ by far more than a tolerance.
  ChainStates states(arm->description(), 43);
  std::mt19937_64 rng(43);
  const auto c = random_case(*arm, states, rng);
  const Vec a = arm->forward_dynamics(c.q, c.qdot, c.tau);
  const Vec b = plain->forward_dynamics(c.q, c.qdot, c.tau);
  EXPECT_GT((a - b).cwiseAbs().maxCoeff(), 1e3 * tolerance(*arm, c.q, c.qdot, c.tau, a));
}

// Catches viscous or Coulomb friction left out of (or added to, with the wrong sign) the joint
// force u_i = tau_i - S^T p_i: the prismatic arm has both on every joint, and they matter.
TEST(SerialChainForwardDynamics, FrictionIsSubtractedFromTheJointForce) {
  const auto arm = arm_named("prismatic");
  ASSERT_TRUE(arm->description().extra.viscous && arm->description().extra.coulomb);
  auto frictionless = arm->description();
  for (auto& j : frictionless.joints) j.damping = j.friction = 0.0;
  frictionless.extra.viscous = frictionless.extra.coulomb = false;
  const model::SerialChain plain(frictionless, model::ParameterSetKind::full);
  EXPECT_LE(worst_ratio(*arm, 44), 1.0);
  ChainStates states(arm->description(), 45);
  std::mt19937_64 rng(45);
  const auto c = random_case(*arm, states, rng);
  const Vec a = arm->forward_dynamics(c.q, c.qdot, c.tau);
  EXPECT_GT((a - plain.forward_dynamics(c.q, c.qdot, c.tau)).cwiseAbs().maxCoeff(),
            1e3 * tolerance(*arm, c.q, c.qdot, c.tau, a));
}

// The 2-link URDF is the paper's arm: its ABA equals the closed form M^-1 (tau - Vm qdot - G) to
// round-off (kappa(M) < 100 there, so 1e-12 relative is four orders above it). Catches a gravity
// sign or direction (a_0 = -g) and the base acceleration entering the wrong pass.
TEST(SerialChainForwardDynamics, TwoLinkUrdfEqualsClosedForm) {
  const auto arm = load_model("two_link_planar.urdf");
  const model::TwoLinkPlanar ref;
  ChainStates states(arm->description(), 46);
  std::mt19937_64 rng(46);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    const auto s = states.next();
    const Vec tau = Vec(Eigen::Vector2d(150.0 * u(rng), 35.0 * u(rng)));
    const Vec a = arm->forward_dynamics(s.q, s.qdot, tau),
              b = ref.forward_dynamics(s.q, s.qdot, tau);
    ASSERT_LE(test::scaled_error(a, b), 1e-12) << "state " << k;
  }
}

// Gravity alone on a free prismatic joint whose axis is vertical: the link falls at g exactly,
// whatever the other links do. Catches a prismatic axis taken in the parent's frame instead of the
// joint's (the joint origin is turned, so the two differ) and a lost gravity component.
TEST(SerialChainForwardDynamics, VerticalSliderFallsAtG) {
  const std::string urdf = R"(<robot name="slider"><link name="base"/>
    <joint name="s" type="prismatic"><parent link="base"/><child link="l"/>
      <origin xyz="0.1 0.2 0.3" rpy="1.5707963267948966 0 0"/><axis xyz="0 1 0"/>
      <limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
    <link name="l"><inertial><origin xyz="0.1 0.05 0" rpy="0.3 0.2 0.1"/><mass value="2"/>
      <inertia ixx="0.01" ixy="0.001" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial></link>
  </robot>)";
  const model::SerialChain arm(model::parse_urdf(urdf, "slider"));
  const Vec q = Vec::Constant(1, 0.2), qdot = Vec::Constant(1, 0.7), tau = Vec::Zero(1);
  // The joint's y axis turned by +90 degrees about x is the base's z axis: a free fall of -9.81.
  EXPECT_NEAR(arm.forward_dynamics(q, qdot, tau)(0), -9.81, 1e-13);
}

}  // namespace

// The plant's stages call forward_dynamics_arrays on plain arrays: SerialChain's in-place reads,
// the base class's copy into Vecs (the planar URDF arms) and TwoLinkPlanar's closed form must
// give the Vec form's bits. Catches a
// default that passes the wrong array (qdot for q, tau for qdot: the states are random and
// distinct, so any swap changes qddot) or leaves an entry of qddot unwritten (NaN-filled first).
TEST(SerialChainForwardDynamics, ArraysFormIsTheVecFormBitForBit) {
  std::vector<std::shared_ptr<const model::Manipulator>> arms_{
      std::make_shared<model::TwoLinkPlanar>()};
  for (const auto& file : arms()) arms_.push_back(arm_named(file));
  std::mt19937_64 rng(47);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t a = 0; a < arms_.size(); ++a) {
    const auto& arm = arms_[a];
    const int n = arm->dof();
    const auto d = arm->make_data();
    for (int k = 0; k < 50; ++k) {
      Vec q(n), qdot(n), tau(n), expected(n);
      for (int i = 0; i < n; ++i) q(i) = 3 * u(rng), qdot(i) = 2 * u(rng), tau(i) = 20 * u(rng);
      arm->forward_dynamics(q, qdot, tau, *d, expected);
      double got[7];
      std::fill(got, got + 7, std::nan(""));
      arm->forward_dynamics_arrays(q.data(), qdot.data(), tau.data(), *d, got);
      for (int i = 0; i < n; ++i)
        ASSERT_EQ(std::memcmp(&got[i], &expected(i), sizeof(double)), 0)
            << "arm " << a << " joint " << i << ": " << got[i] << " vs " << expected(i);
    }
  }
}

// Cross-check of SerialChain on every URDF of models/ against Orocos KDL: the URDF is turned into a
// KDL chain here, from urdfdom's objects (not from our loader), fixed joints as KDL's Joint::None
// segments (KDL lumps them itself); then ChainIdSolver_RNE vs Y theta and ChainDynParam vs M, Vm
// qdot, G; ChainFdSolver_RNE (M by composite rigid bodies with the joints' rotor inertia, RNE bias,
// LDL^T) vs our articulated-body forward dynamics, with armature and friction, also on a test arm
// with prismatic joints; and a 2 % change of one link's mass is detected.
#include <gtest/gtest.h>

#include <urdf_parser/urdf_parser.h>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfdsolver_recursive_newton_euler.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/jntarray.hpp>

#include "urdf_models.hpp"

namespace {

using namespace armctl;
using armctl::test::ChainStates;
using armctl::test::load_model;
using armctl::test::model_files;
using armctl::test::model_path;
using armctl::test::scaled_error;

KDL::Frame frame_of(const urdf::Pose& p) {
  return KDL::Frame(
      KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
      KDL::Vector(p.position.x, p.position.y, p.position.z));
}

// The link's inertia in its own frame (KDL: expressed in the segment's tip frame = the link frame).
KDL::RigidBodyInertia inertia_of(const urdf::Link& l, double mass_scale) {
  if (!l.inertial) return KDL::RigidBodyInertia::Zero();
  const auto& i = *l.inertial;
  const KDL::Frame o = frame_of(i.origin);
  const KDL::RigidBodyInertia about_com(
      i.mass * mass_scale, KDL::Vector::Zero(),
      KDL::RotationalInertia(i.ixx, i.iyy, i.izz, i.ixy, i.ixz, i.iyz));
  return o * about_com;  // moved and turned into the link frame
}

// `scaled_link`'s mass multiplied by `mass_scale`; armature(k) (if given) as moving joint k's
// inertia (KDL adds it to M's diagonal).
KDL::Chain chain_of_model(const urdf::ModelInterfaceSharedPtr& model,
                          const std::string& scaled_link = "", double mass_scale = 1.0,
                          const Eigen::VectorXd& armature = {}) {
  KDL::Chain chain;
  int moving = 0;
  for (auto l = model->getRoot(); !l->child_links.empty();) {
    const auto& j = l->child_joints.at(0);
    const auto child = model->getLink(j->child_link_name);
    const KDL::Frame origin = frame_of(j->parent_to_joint_origin_transform);
    const KDL::Vector axis = origin.M * KDL::Vector(j->axis.x, j->axis.y, j->axis.z);
    KDL::Joint joint(j->name, KDL::Joint::None);
    const bool rotates = j->type == urdf::Joint::REVOLUTE || j->type == urdf::Joint::CONTINUOUS;
    if (rotates || j->type == urdf::Joint::PRISMATIC) {
      const double rotor = moving < armature.size() ? armature(moving) : 0.0;
      joint = KDL::Joint(j->name, origin.p, axis,
                         rotates ? KDL::Joint::RotAxis : KDL::Joint::TransAxis, 1.0, 0.0, rotor);
      ++moving;
    }
    chain.addSegment(
        KDL::Segment(child->name, joint, origin,
                     inertia_of(*child, child->name == scaled_link ? mass_scale : 1.0)));
    l = child;
  }
  return chain;
}

KDL::Chain chain_of(const std::string& path, const std::string& scaled_link = "",
                    double mass_scale = 1.0) {
  const auto model = urdf::parseURDFFile(path);
  if (!model) throw std::runtime_error("urdfdom cannot read " + path);
  return chain_of_model(model, scaled_link, mass_scale);
}

// Double-precision RNE in both (KDL in its own spatial-vector formulation): round-off ~1e-14
// relative; 1e-9 leaves margin, a 2 % change is ~1e-3.
constexpr double kRelTol = 1e-9;

double max_error(const model::SerialChain& arm, const KDL::Chain& chain, unsigned seed) {
  const int n = arm.dof();
  const KDL::Vector g(arm.description().gravity.x(), arm.description().gravity.y(),
                      arm.description().gravity.z());
  KDL::ChainIdSolver_RNE rne(chain, g);
  KDL::ChainDynParam dyn(chain, g);
  KDL::JntArray q(n), qd(n), qdd(n), tau(n), cor(n), grav(n);
  KDL::JntSpaceInertiaMatrix M(n);
  KDL::Wrenches f(chain.getNrOfSegments(), KDL::Wrench::Zero());
  ChainStates states(arm.description(), seed);
  double e = 0.0;
  for (int k = 0; k < 100; ++k) {
    const auto s = states.next();
    for (int i = 0; i < n; ++i) q(i) = s.q(i), qd(i) = s.qdot(i), qdd(i) = s.qddot(i);
    if (rne.CartToJnt(q, qd, qdd, f, tau) < 0) throw std::runtime_error("KDL RNE failed");
    dyn.JntToMass(q, M);
    dyn.JntToCoriolis(q, qd, cor);
    dyn.JntToGravity(q, grav);
    Vec t(n), c(n), gv(n);
    Mat Mk(n, n);
    for (int i = 0; i < n; ++i) {
      t(i) = tau(i), c(i) = cor(i), gv(i) = grav(i);
      for (int j = 0; j < n; ++j) Mk(i, j) = M(i, j);
    }
    e = std::max(e, scaled_error(Vec(arm.Y(s.q, s.qdot, s.qddot) * arm.theta()), t));
    e = std::max(e, scaled_error(arm.M(s.q), Mk));
    e = std::max(e, scaled_error(Vec(arm.Vm(s.q, s.qdot) * s.qdot), c));
    e = std::max(e, scaled_error(arm.G(s.q), gv));
  }
  return e;
}

class KdlUrdf : public ::testing::TestWithParam<std::string> {};
INSTANTIATE_TEST_SUITE_P(Models, KdlUrdf, ::testing::ValuesIn(model_files()), [](const auto& info) {
  return info.param.substr(0, info.param.find('.'));
});

// Catches disagreement of our URDF reading or dynamics with KDL's.
TEST_P(KdlUrdf, DynamicsMatchKdlAtRandomStates) {
  const auto arm = load_model(GetParam());
  const KDL::Chain chain = chain_of(model_path(GetParam()));
  ASSERT_EQ(static_cast<int>(chain.getNrOfJoints()), arm->dof());
  const double e = max_error(*arm, chain, 51);
  std::cout << GetParam() << ": max scaled |diff| vs KDL " << e << "\n";
  EXPECT_LE(e, kRelTol);
}

// The comparison can fail: the last moving link 2 % heavier in KDL is detected.
TEST_P(KdlUrdf, DetectsATwoPercentMassChange) {
  const auto arm = load_model(GetParam());
  const std::string last = arm->description().joints.back().link;
  const KDL::Chain chain = chain_of(model_path(GetParam()), last, 1.02);
  EXPECT_GT(max_error(*arm, chain, 52), 100 * kRelTol);
}

// Our forward dynamics (articulated bodies) against KDL's ChainFdSolver_RNE at random states and
// torques, with rotor inertia on every joint (KDL's joint inertia) and our friction subtracted from
// KDL's torque (KDL has no joint friction): the largest |difference| / tolerance (<= 1 passes).
double worst_fd_ratio(const model::SerialChain& arm, const KDL::Chain& chain, unsigned seed) {
  const int n = arm.dof();
  const auto& c = arm.description();
  KDL::ChainFdSolver_RNE fd(chain, KDL::Vector(c.gravity.x(), c.gravity.y(), c.gravity.z()));
  KDL::JntArray q(n), qd(n), tau(n), qdd(n);
  const KDL::Wrenches f(chain.getNrOfSegments(), KDL::Wrench::Zero());
  ChainStates states(c, seed);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  for (int k = 0; k < 100; ++k) {
    const auto s = states.next();
    Vec t = arm.Y(s.q, s.qdot, s.qddot) * arm.theta();  // about the state's own scale
    const double scale = t.cwiseAbs().maxCoeff();
    for (int i = 0; i < n; ++i) t(i) += scale * u(rng);
    for (int i = 0; i < n; ++i) {
      const auto& j = c.joints[i];
      q(i) = s.q(i), qd(i) = s.qdot(i);
      tau(i) = t(i) - j.damping * s.qdot(i);
      if (c.extra.coulomb) tau(i) -= j.friction * std::tanh(s.qdot(i) / c.extra.coulomb_eps);
    }
    if (fd.CartToJnt(q, qd, tau, f, qdd) < 0) throw std::runtime_error("KDL FD failed");
    const Vec ours = arm.forward_dynamics(s.q, s.qdot, t);
    Vec theirs(n);
    for (int i = 0; i < n; ++i) theirs(i) = qdd(i);
    worst = std::max(worst, (ours - theirs).cwiseAbs().maxCoeff() /
                                test::forward_dynamics_tolerance(arm, s.q, s.qdot, t, theirs));
  }
  return worst;
}

Eigen::VectorXd test_armature(int n) {
  Eigen::VectorXd a(n);
  for (int i = 0; i < n; ++i) a(i) = 0.05 / (1 + i);
  return a;
}

// Catches disagreement of the articulated-body forward dynamics with KDL's (a transform order, a
// bias sign, the armature left out of D_i).
TEST_P(KdlUrdf, ForwardDynamicsMatchesKdlChainFdSolver) {
  auto c = model::load_urdf(model_path(GetParam()));
  const Eigen::VectorXd armature = test_armature(c.dof());
  model::set_armature(c, armature, "armature");
  const model::SerialChain arm(c);
  const auto doc = urdf::parseURDFFile(model_path(GetParam()));
  const double r = worst_fd_ratio(arm, chain_of_model(doc, "", 1.0, armature), 53);
  std::cout << GetParam() << ": max |ABA - KDL FD| / tolerance " << r << "\n";
  EXPECT_LE(r, 1.0);
  // Without the armature on KDL's side the comparison fails: the test can see it.
  EXPECT_GT(worst_fd_ratio(arm, chain_of_model(doc), 54), 1e3);
}

// The same on the test arm with prismatic joints (slanted axes, friction on every joint). Catches
// a prismatic joint's axis or motion subspace wrong (KDL's TransAxis is independent of ours).
TEST(KdlPrismatic, ForwardDynamicsMatchesKdlChainFdSolver) {
  auto c = model::parse_urdf(test::prismatic_arm_urdf(), "prismatic test arm");
  const Eigen::VectorXd armature = test_armature(c.dof());
  model::set_armature(c, armature, "armature");
  const model::SerialChain arm(c);
  const auto doc = urdf::parseURDF(test::prismatic_arm_urdf());
  ASSERT_TRUE(doc);
  const double r = worst_fd_ratio(arm, chain_of_model(doc, "", 1.0, armature), 55);
  std::cout << "prismatic arm: max |ABA - KDL FD| / tolerance " << r << "\n";
  EXPECT_LE(r, 1.0);
}

}  // namespace

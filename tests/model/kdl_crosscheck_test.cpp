// Cross-check of TwoLinkPlanar (eq. 26, docs/model.md) against Orocos KDL 1.5 on a KDL::Chain of the
// same arm: M(q) vs ChainDynParam::JntToMass, Vm(q,q') q' vs JntToCoriolis (which returns C(q,q') q'),
// G vs JntToGravity, and Y theta vs ChainIdSolver_RNE (full inverse dynamics).
#include <gtest/gtest.h>

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>
#include <kdl/rigidbodyinertia.hpp>
#include <kdl/rotationalinertia.hpp>
#include <kdl/segment.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <tuple>

#include "crosscheck_util.hpp"

namespace {

using namespace armctl::crosscheck;

// The arm as a KDL chain in the x-y plane, gravity -y, joints about +z, zero configuration along +x:
// a positive angle lifts the link (angles from the horizontal), joint 2 is in link 1's tip frame (q2
// relative to link 1). KDL expresses a segment's inertia in its tip frame (the RNE and CRB solvers use
// X = joint.pose(q) * f_tip), so the COM sits at lc - l along x. KDL::RigidBodyInertia(m, oc, Ic)
// takes Ic about the COM (rigidbodyinertia.hpp: "the rotational inertia in the cog") and shifts it to
// the reference point itself (parallel axis). In-plane rotation is about z, so Izz = I; a thin rod
// along x has Iyy = Izz and a small Ixx (off-plane moments do not enter planar motion).
KDL::Chain arm_chain(const TwoLinkParams& p) {
  auto segment = [](double l, double m, double lc, double I) {
    return KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame(KDL::Vector(l, 0.0, 0.0)),
                        KDL::RigidBodyInertia(m, KDL::Vector(lc - l, 0.0, 0.0),
                                              KDL::RotationalInertia(I / 100.0, I, I)));
  };
  KDL::Chain chain;
  chain.addSegment(segment(p.l1, p.m1, p.lc1, p.I1));
  chain.addSegment(segment(p.l2, p.m2, p.lc2, p.I2));
  return chain;
}

KDL::Vector gravity(const TwoLinkParams& p) { return KDL::Vector(0.0, -p.g, 0.0); }

KDL::JntArray jnt(const Vec& v) {
  KDL::JntArray a(static_cast<unsigned>(v.size()));
  for (int i = 0; i < v.size(); ++i) a(i) = v(i);
  return a;
}
Vec vec(const KDL::JntArray& a) {
  Vec v(static_cast<int>(a.rows()));
  for (int i = 0; i < v.size(); ++i) v(i) = a(i);
  return v;
}
Mat mat(const KDL::JntSpaceInertiaMatrix& H) {
  Mat M(static_cast<int>(H.rows()), static_cast<int>(H.columns()));
  for (int i = 0; i < M.rows(); ++i)
    for (int j = 0; j < M.cols(); ++j) M(i, j) = H(i, j);
  return M;
}

struct KdlTerms {
  Mat M;
  Vec coriolis, gravity;
};

KdlTerms kdl_terms(KDL::ChainDynParam& dyn, const State& s) {
  KDL::JntSpaceInertiaMatrix H(2);
  KDL::JntArray C(2), G(2);
  const KDL::JntArray q = jnt(s.q), qdot = jnt(s.qdot);
  EXPECT_EQ(dyn.JntToMass(q, H), 0);
  EXPECT_EQ(dyn.JntToCoriolis(q, qdot, C), 0);
  EXPECT_EQ(dyn.JntToGravity(q, G), 0);
  return {mat(H), vec(C), vec(G)};
}

TEST(KdlCrosscheck, GravityAtReferenceConfigurations) {
  const TwoLinkPlanar arm;
  const KDL::Chain chain = arm_chain(arm.params());
  KDL::ChainDynParam dyn(chain, gravity(arm.params()));
  const auto& th = arm.theta();
  const double g = arm.params().g;
  State s{Vec::Zero(2), Vec::Zero(2), Vec::Zero(2), Vec::Zero(2)};
  Vec G = kdl_terms(dyn, s).gravity;  // both links horizontal: largest holding torques, positive
  EXPECT_NEAR(G(0), g * (th(3) + th(4)), kRelTol * 100.0);
  EXPECT_NEAR(G(1), g * th(4), kRelTol * 100.0);
  s.q << M_PI / 2, -M_PI / 2;  // link 1 up, link 2 horizontal
  G = kdl_terms(dyn, s).gravity;
  EXPECT_NEAR(G(0), g * th(4), kRelTol * 100.0);
  EXPECT_NEAR(G(1), g * th(4), kRelTol * 100.0);
}

TEST(KdlCrosscheck, MassCoriolisGravityAtRandomStates) {
  const TwoLinkPlanar arm;
  const KDL::Chain chain = arm_chain(arm.params());
  ASSERT_EQ(chain.getNrOfJoints(), 2u);
  KDL::ChainDynParam dyn(chain, gravity(arm.params()));
  StateGenerator gen(kSeed);
  double max_M = 0.0, max_C = 0.0, max_G = 0.0;
  for (int k = 0; k < kStates; ++k) {
    const State s = gen.next();
    const KdlTerms t = kdl_terms(dyn, s);
    const Mat M = arm.M(s.q);
    const Vec Vq = arm.Vm(s.q, s.qdot) * s.qdot;
    const Vec G = arm.G(s.q);
    const double eM = scaled_error(t.M, M), eC = scaled_error(t.coriolis, Vq),
                 eG = scaled_error(t.gravity, G);
    max_M = std::max(max_M, eM);
    max_C = std::max(max_C, eC);
    max_G = std::max(max_G, eG);
    ASSERT_LE(eM, kRelTol) << "state " << k << "\nKDL M\n" << t.M << "\nmodel M\n" << M;
    ASSERT_LE(eC, kRelTol) << "state " << k << " q = " << s.q.transpose()
                           << " qdot = " << s.qdot.transpose() << "\nKDL C q' "
                           << t.coriolis.transpose() << "\nmodel Vm q' " << Vq.transpose();
    ASSERT_LE(eG, kRelTol) << "state " << k << " q = " << s.q.transpose() << "\nKDL G "
                           << t.gravity.transpose() << "\nmodel G " << G.transpose();
  }
  std::cout << "max scaled |diff| over " << kStates << " states: M " << max_M << ", Vm q' " << max_C
            << ", G " << max_G << "\n";
  RecordProperty("max_err_M", std::to_string(max_M));
  RecordProperty("max_err_Vm_qdot", std::to_string(max_C));
  RecordProperty("max_err_G", std::to_string(max_G));
}

// Property 2 against KDL's recursive Newton-Euler: Y(q,q',q'') theta = M q'' + Vm q' + G.
TEST(KdlCrosscheck, RegressorTimesThetaMatchesRecursiveNewtonEuler) {
  const TwoLinkPlanar arm;
  const KDL::Chain chain = arm_chain(arm.params());
  KDL::ChainIdSolver_RNE rne(chain, gravity(arm.params()));
  StateGenerator gen(kSeed + 1);
  const KDL::Wrenches no_external(chain.getNrOfSegments(), KDL::Wrench::Zero());
  double max_err = 0.0;
  for (int k = 0; k < kStates; ++k) {
    const State s = gen.next();
    KDL::JntArray tau(2);
    ASSERT_EQ(rne.CartToJnt(jnt(s.q), jnt(s.qdot), jnt(s.qddot), no_external, tau), 0);
    const Vec Ytheta = arm.Y(s.q, s.qdot, s.qddot) * arm.theta();
    const double e = scaled_error(Ytheta, vec(tau));
    max_err = std::max(max_err, e);
    ASSERT_LE(e, kRelTol) << "state " << k << "\nY theta " << Ytheta.transpose() << "\nKDL RNE "
                          << vec(tau).transpose();
  }
  std::cout << "max scaled |diff| over " << kStates << " states: Y theta vs RNE " << max_err
            << "\n";
  RecordProperty("max_err_Ytheta", std::to_string(max_err));
}

// The comparison can fail: a 2% change of one physical parameter of the KDL arm (I2; lc2; m1), or
// the COM placed at +lc in the tip frame (inertia read as if in the root frame), must be detected.
TEST(KdlCrosscheck, DetectsSmallParameterChanges) {
  const TwoLinkPlanar arm;
  for (int which = 0; which < 4; ++which) {
    TwoLinkParams p;
    if (which == 0) p.I2 *= 1.02;
    if (which == 1) p.lc2 *= 1.02;
    if (which == 2) p.m1 *= 1.02;
    KDL::Chain chain = arm_chain(p);
    if (which == 3) {
      chain = KDL::Chain();
      for (auto [m, lc, I] : {std::tuple{p.m1, p.lc1, p.I1}, std::tuple{p.m2, p.lc2, p.I2}})
        chain.addSegment(
            KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame(KDL::Vector(1.0, 0.0, 0.0)),
                         KDL::RigidBodyInertia(m, KDL::Vector(lc, 0.0, 0.0),
                                               KDL::RotationalInertia(I / 100, I, I))));
    }
    KDL::ChainDynParam dyn(chain, gravity(p));
    StateGenerator gen(kSeed);
    double worst = 0.0;
    for (int k = 0; k < 20; ++k) {
      const State s = gen.next();
      const KdlTerms t = kdl_terms(dyn, s);
      worst = std::max({worst, scaled_error(t.M, arm.M(s.q)),
                        scaled_error(t.coriolis, Vec(arm.Vm(s.q, s.qdot) * s.qdot)),
                        scaled_error(t.gravity, arm.G(s.q))});
    }
    EXPECT_GT(worst, 1e3 * kRelTol) << "perturbation " << which << " went unnoticed";
  }
}

}  // namespace

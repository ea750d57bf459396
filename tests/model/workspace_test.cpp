// The model workspace (ManipulatorData): the workspace forms of an arm touch no heap once the
// workspace exists, two threads each with their own workspace compute exactly what one thread
// does, and the physical-parameter hook rebuilds the same arm.
#include <atomic>
#include <cstdlib>
#include <random>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "armctl/error.hpp"
#include "armctl/model/two_link_planar.hpp"

#include "malloc_counter.hpp"

using armctl::Mat;
using armctl::Regressor;
using armctl::Vec;
using armctl::model::Manipulator;
using armctl::model::ManipulatorData;
using armctl::model::TwoLinkParams;
using armctl::model::TwoLinkPlanar;

namespace {

// Everything the workspace forms return at one state, flattened.
std::vector<double> evaluate(const Manipulator& arm, ManipulatorData& d, const Vec& q,
                             const Vec& qdot, const Vec& qddot, const Vec& qdddot) {
  Mat M, V;
  Vec G, a;
  Regressor Y, Yd, Y2, Y2d, Ysl;
  arm.M(q, d, M);
  arm.Vm(q, qdot, d, V);
  arm.G(q, d, G);
  arm.Y(q, qdot, qddot, d, Y);
  arm.Y_dot(q, qdot, qddot, qdddot, d, Yd);
  arm.Y_and_Y_dot(q, qdot, qddot, qdddot, d, Y2, Y2d);
  arm.Y_sl(q, qdot, qddot, qdddot, d, Ysl);
  arm.forward_dynamics(q, qdot, qddot, d, a);
  std::vector<double> out;
  for (const auto* m : {&M, &V}) out.insert(out.end(), m->data(), m->data() + m->size());
  for (const auto* v : {&G, &a}) out.insert(out.end(), v->data(), v->data() + v->size());
  for (const auto* y : {&Y, &Yd, &Y2, &Y2d, &Ysl})
    out.insert(out.end(), y->data(), y->data() + y->size());
  return out;
}

// Deterministic pseudo-random states (the same sequence in every thread).
std::vector<std::vector<double>> sweep(const Manipulator& arm, ManipulatorData& d, int count) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::vector<std::vector<double>> all;
  for (int k = 0; k < count; ++k) {
    Vec q(2), qdot(2), qddot(2), qdddot(2);
    q << u(rng), u(rng);
    qdot << u(rng), u(rng);
    qddot << u(rng), u(rng);
    qdddot << u(rng), u(rng);
    all.push_back(evaluate(arm, d, q, qdot, qddot, qdddot));
  }
  return all;
}

TwoLinkParams with_friction() {
  TwoLinkParams p;
  p.fd1 = 0.7;
  p.fd2 = 0.3;
  p.friction_in_regressor = true;
  return p;
}

}  // namespace

// Catches scratch memory shared between threads (a `mutable` cache in the arm, a static buffer):
// two threads interleaving on one const arm, each with its own workspace, must reproduce the
// single-threaded results bit for bit.
TEST(Workspace, TwoThreadsComputingTheSameArmGiveIdenticalResults) {
  const TwoLinkPlanar arm(with_friction());
  const auto ref_data = arm.make_data();
  const auto reference = sweep(arm, *ref_data, 20000);
  std::vector<std::vector<double>> a, b;
  std::thread ta([&] {
    const auto d = arm.make_data();
    a = sweep(arm, *d, 20000);
  });
  std::thread tb([&] {
    const auto d = arm.make_data();
    b = sweep(arm, *d, 20000);
  });
  ta.join();
  tb.join();
  ASSERT_EQ(a.size(), reference.size());
  EXPECT_TRUE(a == reference);
  EXPECT_TRUE(b == reference);
}

// Catches a workspace form that builds a temporary workspace or a heap matrix per call (the
// plant's right-hand side and the controllers' laws call these every step).
TEST(Workspace, WorkspaceFormsDoNotAllocate) {
  const TwoLinkPlanar arm(with_friction());
  const auto d = arm.make_data();
  Vec q(2), qdot(2), qddot(2), qdddot(2), G, a;
  q << 0.3, -1.1;
  qdot << 0.5, 2.0;
  qddot << -1.0, 0.25;
  qdddot << 3.0, -2.0;
  Mat M, V;
  Regressor Y, Yd, Ysl;
  const long before = allocations.load();
  for (int k = 0; k < 100; ++k) {
    arm.M(q, *d, M);
    arm.Vm(q, qdot, *d, V);
    arm.G(q, *d, G);
    arm.Y_and_Y_dot(q, qdot, qddot, qdddot, *d, Y, Yd);
    arm.Y_sl(q, qdot, qddot, qdddot, *d, Ysl);
    arm.forward_dynamics(q, qdot, qddot, *d, a);
    // The base-class defaults (used by arms without closed forms) must not allocate either.
    arm.Manipulator::Y_sl(q, qdot, qddot, qdddot, *d, Ysl);
    arm.Manipulator::forward_dynamics(q, qdot, qddot, *d, a);
    arm.Manipulator::Y_and_Y_dot(q, qdot, qddot, qdddot, *d, Y, Yd);
  }
  EXPECT_EQ(allocations.load() - before, 0);
}

// The workspace forms and the convenience forms are the same computation.
TEST(Workspace, ConvenienceFormsEqualWorkspaceForms) {
  const TwoLinkPlanar arm(with_friction());
  const auto d = arm.make_data();
  Vec q(2), qdot(2), qddot(2);
  q << 0.3, -1.1;
  qdot << 0.5, 2.0;
  qddot << -1.0, 0.25;
  Mat M;
  Regressor Y;
  arm.M(q, *d, M);
  arm.Y(q, qdot, qddot, *d, Y);
  EXPECT_EQ(M, arm.M(q));
  EXPECT_EQ(Y, arm.Y(q, qdot, qddot));
}

// The perturbation hook: the listed values rebuild the same arm (catches a parameter written to
// the wrong field), a changed mass changes exactly the parameters that contain it, and invalid
// values are refused.
TEST(PhysicalParameters, RoundTripAndPerturbation) {
  const TwoLinkPlanar arm(with_friction());
  const auto pp = arm.physical_parameters();
  std::vector<double> values;
  for (const auto& p : pp) values.push_back(p.value);
  const auto same = arm.with_physical_parameters(values);
  EXPECT_EQ(same->theta(), arm.theta());
  EXPECT_EQ(same->Fd(), arm.Fd());
  std::size_t m1 = pp.size();
  for (std::size_t i = 0; i < pp.size(); ++i)
    if (pp[i].name == "m1") m1 = i;
  ASSERT_LT(m1, pp.size());
  EXPECT_EQ(pp[m1].unit, "kg");
  values[m1] *= 2.0;  // m1 enters theta3 = m1 lc1^2 + ... and theta4 = m1 lc1 + ...
  const auto heavier = arm.with_physical_parameters(values);
  EXPECT_EQ(heavier->theta()(0), arm.theta()(0));
  EXPECT_EQ(heavier->theta()(1), arm.theta()(1));
  EXPECT_GT(heavier->theta()(2), arm.theta()(2));
  EXPECT_GT(heavier->theta()(3), arm.theta()(3));
  EXPECT_EQ(heavier->theta()(4), arm.theta()(4));
  values[m1] = -1.0;
  EXPECT_THROW(arm.with_physical_parameters(values), armctl::InputError);
  values.pop_back();
  EXPECT_THROW(arm.with_physical_parameters(values), armctl::InputError);
}

// law(), signals() and the Y_sl regressor of the comparison controllers must not touch the heap
// (fixed-capacity Eigen types). We count malloc calls (glibc: the executable's malloc interposes;
// operator new and Eigen's dynamic storage both end in malloc).
#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "armctl/control/dcal_ofb.hpp"
#include "armctl/control/pd_gravity.hpp"
#include "armctl/control/slotine_li.hpp"
#include "closed_loop_helper.hpp"

#include "malloc_counter.hpp"

using namespace armctl;

namespace {

long allocations_during(const control::Controller& c) {
  const Vec q0 = Vec::Constant(2, -1.0), qdot = Vec::Constant(2, 0.3);
  StateVec s, s_dot;
  c.initial_state(0.0, q0, s);
  const auto md = c.make_model_data();  // set-up: the one allocation allowed
  Vec tau_cmd = Vec::Zero(2);
  SignalVec sig;
  const long before = allocations.load();
  for (int k = 0; k < 100; ++k) {
    const double t = 0.01 * k;
    c.law(t, q0, qdot, s, *md, tau_cmd, s_dot);
    c.signals(t, q0, s, *md, sig);
  }
  return allocations.load() - before;
}

}  // namespace

TEST(ComparisonControllers, LawDoesNotAllocate) {
  const auto arm = armctl::testing::paper_arm();
  const auto qd = armctl::testing::paper_trajectory();
  const Vec tau_max = armctl::testing::paper_tau_max();
  const ParamVec gamma = ParamVec::Constant(5, 1.0), th0 = ParamVec::Zero(5);
  const control::DcalOFB dcal(arm, qd, {Vec::Constant(2, 20), gamma, th0, {}}, tau_max);
  const control::SlotineLi sl(arm, qd, {Vec::Constant(2, 5), Vec::Constant(2, 40), gamma, th0, {}},
                              tau_max);
  const control::PdGravity pd(
      arm, qd, {Vec::Constant(2, 100), Vec::Constant(2, 20), Vec::Constant(2, 100)}, tau_max);
  // Sanity: the counter sees operator new and a dynamic Eigen vector.
  const long before = allocations.load();
  auto* probe = new int(3);
  asm volatile("" : : "g"(probe) : "memory");  // keep the compiler from eliding the pair
  delete probe;
  Eigen::VectorXd dynamic = Eigen::VectorXd::Ones(40);
  asm volatile("" : : "g"(dynamic.data()) : "memory");
  ASSERT_GE(allocations.load() - before, 2);
  EXPECT_EQ(allocations_during(dcal), 0);
  EXPECT_EQ(allocations_during(sl), 0);
  EXPECT_EQ(allocations_during(pd), 0);
  // The generic Y_sl (polarisation through Y) as well as the closed form.
  const Vec q = Vec::Constant(2, 0.4), v = Vec::Constant(2, 0.2);
  const auto ws = arm->make_data();  // the workspace forms: no allocation once it exists
  Regressor y, y2;
  const long b2 = allocations.load();
  arm->model::Manipulator::Y_sl(q, v, v, v, *ws, y);
  arm->Y_sl(q, v, v, v, *ws, y2);
  y += y2;
  EXPECT_EQ(allocations.load() - b2, 0);
  EXPECT_TRUE(y.allFinite());
}

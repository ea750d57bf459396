// Trajectories: every derivative against finite differences of the one below it.
#include <cstring>
#include <memory>

#include <gtest/gtest.h>

#include "armctl/trajectory/cosine.hpp"
#include "armctl/trajectory/quintic.hpp"

using armctl::Vec;
using namespace armctl::trajectory;

namespace {

void expect_consistent_derivatives(const Trajectory& tr, double t0, double t1) {
  const double h = 1e-5;
  for (double t = t0; t <= t1; t += (t1 - t0) / 97) {
    const Desired a = tr.at(t - h), b = tr.at(t + h), c = tr.at(t);
    // Central differences of smooth functions with |d^k q| <= ~10: error ~ h^2 * 10 + 1e-16/h.
    EXPECT_LT(((b.q - a.q) / (2 * h) - c.qdot).norm(), 1e-7) << "t = " << t;
    EXPECT_LT(((b.qdot - a.qdot) / (2 * h) - c.qddot).norm(), 1e-7) << "t = " << t;
    EXPECT_LT(((b.qddot - a.qddot) / (2 * h) - c.qdddot).norm(), 1e-6) << "t = " << t;
  }
}

}  // namespace

TEST(Cosine, PaperTrajectoryValues) {
  Vec off(2), amp(2), w(2);
  off << -M_PI / 2, -M_PI / 2;
  amp << 52.5 * M_PI / 180, 52.5 * M_PI / 180;
  w << 1.26, 1.26;
  const Cosine tr(off, amp, w);
  const Desired d0 = tr.at(0.0);
  EXPECT_NEAR(d0.q(0), -M_PI / 2, 1e-15);
  EXPECT_NEAR(d0.qdot(0), 0.0, 1e-15);
  // Peak at t = pi / omega: -90 + 105 = 15 degrees.
  EXPECT_NEAR(tr.at(M_PI / 1.26).q(1) * 180 / M_PI, 15.0, 1e-12);
  EXPECT_NEAR(d0.qddot(0), amp(0) * 1.26 * 1.26, 1e-12);
  EXPECT_EQ(tr.continuity(), Trajectory::kSmooth);
}

TEST(Cosine, DerivativesMatchFiniteDifferences) {
  Vec off(2), amp(2), w(2);
  off << 0.1, -0.3;
  amp << 0.9, -0.4;
  w << 1.26, 2.5;
  expect_consistent_derivatives(Cosine(off, amp, w), 0.0, 10.0);
}

// The closed form a controller's hot path takes (cosine_form()) must be evaluate() bit for bit on
// plain arrays (logs must not depend on the path), with joints sharing one omega and joints with
// their own, its joint count given at compile time or not. Catches the array form drifting from
// evaluate() (another order, a stale shared sincos); and a trajectory without a closed form must
// hand none.
TEST(Cosine, CosineFormIsEvaluateBitForBit) {
  Vec off(3), amp(3), w(3);
  off << 0.1, -0.3, 0.2;
  amp << 0.9, -0.4, 0.5;
  w << 1.26, 1.26, 2.5;
  const Cosine tr(off, amp, w);
  for (double t : {0.0, 1e-3, 0.77, 5.0, 123.456}) {
    const auto* form = tr.cosine_form();
    ASSERT_NE(form, nullptr);
    double v[4][3], u[4][3];
    form->evaluate_into(t, v[0], v[1], v[2], v[3]);
    form->evaluate_into<3>(t, u[0], u[1], u[2], u[3]);
    const Desired d = tr.at(t);
    const Vec* ref[4] = {&d.q, &d.qdot, &d.qddot, &d.qdddot};
    for (int k = 0; k < 4; ++k)
      for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(std::memcmp(&v[k][i], &(*ref[k])(i), sizeof(double)), 0) << k << " " << i;
        EXPECT_EQ(std::memcmp(&u[k][i], &(*ref[k])(i), sizeof(double)), 0) << k << " " << i;
      }
  }
  Vec q0(1), q1(1);
  q0 << 0.0;
  q1 << 1.0;
  EXPECT_EQ(Quintic(q0, q1, 0.0, 1.0).cosine_form(), nullptr);
}

TEST(Quintic, RestToRestAndHeld) {
  Vec a(2), b(2);
  a << -1.0, 0.5;
  b << 0.5, -0.25;
  const Quintic tr(a, b, 1.0, 2.0);
  const Desired start = tr.at(1.0), end = tr.at(3.0), before = tr.at(0.2), after = tr.at(5.0);
  EXPECT_LT((start.q - a).norm(), 1e-14);
  EXPECT_LT((end.q - b).norm(), 1e-14);
  for (const Desired* d : {&start, &end, &before, &after}) {
    EXPECT_LT(d->qdot.norm(), 1e-12);
    EXPECT_LT(d->qddot.norm(), 1e-12);
  }
  EXPECT_LT((before.q - a).norm(), 1e-15);
  EXPECT_LT((after.q - b).norm(), 1e-15);
  EXPECT_EQ(tr.continuity(), 2);
  // Midpoint of a symmetric quintic is the average.
  EXPECT_LT((tr.at(2.0).q - 0.5 * (a + b)).norm(), 1e-14);
  expect_consistent_derivatives(tr, 1.001, 2.999);
}

// The 2-link model: regressor identity (Property 2), Property 3, Y_dot, gravity bound, energy.
#include "armctl/model/two_link_planar.hpp"

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <boost/numeric/odeint.hpp>

using armctl::Mat;
using armctl::Vec;
using armctl::model::TwoLinkParams;
using armctl::model::TwoLinkPlanar;

namespace {

Vec random_vec(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Vec v(2);
  v << u(rng), u(rng);
  return v;
}

TwoLinkParams with_friction() {
  TwoLinkParams p;
  p.fd1 = 0.7;
  p.fd2 = 0.3;
  return p;
}

// sup |G_i| re-derived from the physical parameters (m1, m2, l1, l2, lc1, lc2, I1, I2, g, ...):
// G_1 = g (m1 lc1 + m2 l1) c1 + g m2 lc2 c12 and G_2 = g m2 lc2 c12 peak together at q = 0.
Vec exact_gravity_bound(const armctl::model::Manipulator& arm) {
  std::vector<double> v;
  for (const auto& p : arm.physical_parameters()) v.push_back(p.value);
  const double m1 = v[0], m2 = v[1], l1 = v[2], lc1 = v[4], lc2 = v[5], g = v[8];
  Vec b(2);
  b << g * (m1 * lc1 + m2 * l1 + m2 * lc2), g * m2 * lc2;
  return b;
}

}  // namespace

// Catches any term of the regressor that disagrees with M, Vm, G (the paper's misprints).
TEST(TwoLinkPlanar, RegressorTimesThetaIsInverseDynamics) {
  std::mt19937_64 rng(42);
  for (bool fr : {false, true}) {
    TwoLinkParams p = with_friction();
    p.friction_in_regressor = fr;
    const TwoLinkPlanar arm(p);
    for (int k = 0; k < 500; ++k) {
      const Vec q = random_vec(rng, M_PI), qdot = random_vec(rng, 3), qddot = random_vec(rng, 10);
      const Vec lhs = arm.Y(q, qdot, qddot) * arm.theta();
      Vec rhs = arm.M(q) * qddot + arm.Vm(q, qdot) * qdot + arm.G(q);
      if (fr) rhs += arm.Fd().cwiseProduct(qdot);
      // Both sides are sums of ~10 terms of magnitude <= 1e3: 1e-10 is a few ulps of that.
      EXPECT_LT((lhs - rhs).norm(), 1e-10) << "q = " << q.transpose();
    }
  }
}

// The fixed-array evaluator a controller's hot path takes (two_link_regressor()) must be
// Y_and_Y_dot bit for bit, every entry written (the zeros too: the arrays come in uninitialised,
// so they start as garbage here); with friction in the regressor (7 parameters) there must be
// none. Catches the evaluator's arithmetic drifting from Y_and_Y_dot, an entry left unwritten, or
// a 2 x 5 evaluator for a 7-parameter arm.
TEST(TwoLinkPlanar, FixedArrayHookIsYAndYDotBitForBit) {
  std::mt19937_64 rng(5);
  const TwoLinkPlanar arm(with_friction());
  armctl::model::ManipulatorData md;
  for (int k = 0; k < 200; ++k) {
    const Vec q = random_vec(rng, M_PI), qdot = random_vec(rng, 3), qddot = random_vec(rng, 10),
              qdddot = random_vec(rng, 30);
    double Y[2][5], Y_dot[2][5];
    for (auto* a : {&Y, &Y_dot})
      for (auto& row : *a)
        for (double& x : row) x = std::nan("");
    const auto* regressor = arm.two_link_regressor();
    ASSERT_NE(regressor, nullptr);
    regressor->Y_and_Y_dot_2x5(q.data(), qdot.data(), qddot.data(), qdddot.data(), Y, Y_dot);
    armctl::Regressor Yr, Yr_dot;
    arm.Y_and_Y_dot(q, qdot, qddot, qdddot, md, Yr, Yr_dot);
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 5; ++j) {
        EXPECT_EQ(std::memcmp(&Y[i][j], &Yr(i, j), sizeof(double)), 0) << i << j;
        EXPECT_EQ(std::memcmp(&Y_dot[i][j], &Yr_dot(i, j), sizeof(double)), 0) << i << j;
      }
  }
  TwoLinkParams p = with_friction();
  p.friction_in_regressor = true;
  EXPECT_EQ(TwoLinkPlanar(p).two_link_regressor(), nullptr);
}

// Independent of our own formulas: M from the Lagrangian of two rods, written from Table I.
TEST(TwoLinkPlanar, InertiaMatchesLagrangianFromPhysicalParameters) {
  const TwoLinkParams p;
  const TwoLinkPlanar arm(p);
  for (double q2 : {0.0, 0.4, M_PI / 2, M_PI, -2.0}) {
    Vec q(2);
    q << 0.3, q2;
    const double c2 = std::cos(q2);
    const double m11 = p.m1 * p.lc1 * p.lc1 + p.I1 +
                       p.m2 * (p.l1 * p.l1 + p.lc2 * p.lc2 + 2 * p.l1 * p.lc2 * c2) + p.I2;
    const double m12 = p.m2 * (p.lc2 * p.lc2 + p.l1 * p.lc2 * c2) + p.I2;
    const double m22 = p.m2 * p.lc2 * p.lc2 + p.I2;
    const Mat M = arm.M(q);
    EXPECT_NEAR(M(0, 0), m11, 1e-12);
    EXPECT_NEAR(M(0, 1), m12, 1e-12);
    EXPECT_NEAR(M(1, 0), m12, 1e-12);
    EXPECT_NEAR(M(1, 1), m22, 1e-12);
  }
}

// Property 3: M'(q) = Vm + Vm^T and x^T (M' - 2 Vm) x = 0. Catches a wrong Coriolis split.
TEST(TwoLinkPlanar, Property3ByFiniteDifferences) {
  std::mt19937_64 rng(7);
  const TwoLinkPlanar arm;
  for (int k = 0; k < 200; ++k) {
    const Vec q = random_vec(rng, M_PI), qdot = random_vec(rng, 3), x = random_vec(rng, 1);
    const double h = 1e-6;
    const Mat Mdot = (arm.M(q + h * qdot) - arm.M(q - h * qdot)) / (2 * h);
    const Mat V = arm.Vm(q, qdot);
    // Central differences: error O(h^2 |q'|^3) ~ 1e-11; round-off ~ 1e-16/h ~ 1e-10.
    EXPECT_LT((Mdot - (V + V.transpose())).norm(), 1e-8);
    EXPECT_NEAR(x.dot((Mdot - 2 * V) * x), 0.0, 1e-8);
  }
}

// Y_dot feeds the update law (13); a wrong entry biases theta_hat without any visible error.
TEST(TwoLinkPlanar, RegressorDerivativeMatchesFiniteDifferences) {
  std::mt19937_64 rng(3);
  for (bool fr : {false, true}) {
    TwoLinkParams p;
    p.friction_in_regressor = fr;
    const TwoLinkPlanar arm(p);
    for (int k = 0; k < 200; ++k) {
      const Vec q = random_vec(rng, M_PI), qdot = random_vec(rng, 2), qddot = random_vec(rng, 5),
                qdddot = random_vec(rng, 20);
      const double h = 1e-6;
      auto at = [&](double s) {
        return arm.Y(q + s * qdot + 0.5 * s * s * qddot + s * s * s / 6 * qdddot,
                     qdot + s * qddot + 0.5 * s * s * qdddot, qddot + s * qdddot);
      };
      const armctl::Regressor fd = (at(h) - at(-h)) / (2 * h);
      EXPECT_LT((arm.Y_dot(q, qdot, qddot, qdddot) - fd).norm(), 1e-6);
    }
  }
}

// The closed-form gravity bound must be the supremum: not below any sample, and reached.
TEST(TwoLinkPlanar, GravityBoundIsTheSupremum) {
  const TwoLinkPlanar arm;
  const Vec b = arm.gravity_bound();
  EXPECT_NEAR(b(0), 9.81 * (5.0 + 5.0 + 2.5), 1e-12);
  EXPECT_NEAR(b(1), 9.81 * 2.5, 1e-12);
  std::mt19937_64 rng(1);
  for (int k = 0; k < 2000; ++k) {
    const Vec g = arm.G(random_vec(rng, M_PI)).cwiseAbs();
    EXPECT_LE(g(0), b(0) + 1e-12);
    EXPECT_LE(g(1), b(1) + 1e-12);
  }
  // The generic grid estimate of the base class agrees to grid resolution.
  const Vec grid = arm.sampled_gravity_bound();
  EXPECT_NEAR(grid(0), b(0), 1e-9);  // the grid contains q = 0 exactly
  EXPECT_NEAR(grid(1), b(1), 1e-9);
}

// The arm keeps its own gravity bound: the kept value is a fresh computation's and the same object
// on every call, and an arm made by the perturbation hook (robust tuning's) keeps its own, not the
// original's (a cache shared between arms fails here).
TEST(TwoLinkPlanar, CachedGravityBoundIsTheArmsOwn) {
  const TwoLinkPlanar arm;
  const Vec& kept = arm.gravity_bound();
  EXPECT_EQ(kept, exact_gravity_bound(arm));  // the same sums in the same order
  EXPECT_EQ(&kept, &arm.gravity_bound());
  std::vector<double> v;
  for (const auto& p : arm.physical_parameters()) v.push_back(p.value);
  v[1] *= 2.0;  // m2
  const auto heavier = arm.with_physical_parameters(v);
  EXPECT_EQ(heavier->gravity_bound(), exact_gravity_bound(*heavier));
  EXPECT_GT(heavier->gravity_bound()(1), kept(1));
  const TwoLinkPlanar copy(arm);  // a copy computes its own, the same value
  EXPECT_EQ(copy.gravity_bound(), kept);
  EXPECT_NE(&copy.gravity_bound(), &kept);
}

// With tau = 0 and no friction the total energy is conserved; with friction it decreases.
// Catches a wrong sign or factor anywhere between M, Vm, G and the potential energy.
TEST(TwoLinkPlanar, EnergyConservedWithoutTorque) {
  namespace odeint = boost::numeric::odeint;
  for (bool friction : {false, true}) {
    const TwoLinkPlanar arm(friction ? with_friction() : TwoLinkParams{});
    using State = std::vector<double>;
    auto rhs = [&](const State& x, State& dx, double) {
      Vec q(2), qdot(2);
      q << x[0], x[1];
      qdot << x[2], x[3];
      const Vec qddot = arm.forward_dynamics(q, qdot, Vec::Zero(2));
      dx = {x[2], x[3], qddot(0), qddot(1)};
    };
    auto energy = [&](const State& x) {
      Vec q(2), qdot(2);
      q << x[0], x[1];
      qdot << x[2], x[3];
      return arm.kinetic_energy(q, qdot) + arm.potential_energy(q);
    };
    State x = {0.3, -1.0, 1.5, -2.0};
    const double E0 = energy(x);
    double previous = E0, max_drift = 0;
    bool monotone = true;
    auto obs = [&](const State& s, double) {
      const double E = energy(s);
      max_drift = std::max(max_drift, std::abs(E - E0));
      if (E > previous + 1e-9) monotone = false;
      previous = E;
    };
    odeint::integrate_const(
        odeint::make_controlled(1e-12, 1e-12, odeint::runge_kutta_dopri5<State>()), rhs, x, 0.0,
        10.0, 0.01, obs);
    if (!friction) {
      // Energy ~ 100 J; integrator tolerance 1e-12 per step over ~1e4 steps.
      EXPECT_LT(max_drift, 1e-6);
    } else {
      EXPECT_TRUE(monotone);
      EXPECT_LT(energy(x), E0 - 1.0);
    }
  }
}

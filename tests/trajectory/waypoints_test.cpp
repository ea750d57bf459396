// The waypoints trajectory (septic C^3 segments): through every waypoint at its time, continuous
// qd..qd''' at the waypoints, equal to an independent solve of each segment's Hermite conditions,
// derivatives consistent with finite differences, no overshoot, and `armctl check`'s bounds.
#include <algorithm>
#include <cmath>
#include <random>
#include <utility>

#include <gtest/gtest.h>
#include <Eigen/LU>

#include "armctl/analysis/trajectory_bounds.hpp"
#include "armctl/error.hpp"
#include "armctl/model/two_link_planar.hpp"
#include "armctl/trajectory/waypoints.hpp"

using armctl::Vec;
using armctl::trajectory::Desired;
using armctl::trajectory::Waypoints;

namespace {

// 3 joints, 6 waypoints with unequal steps, a start time > 0, a joint that turns (joint 1 at
// waypoint 3), one that pauses (joint 3 is flat on the first segment), and steep-then-shallow
// slopes (joint 2, where the velocity cap acts).
Waypoints example() {
  Eigen::MatrixXd p(6, 3);
  p << 0.0, 1.0, -0.5, 0.4, 1.2, -0.5, 1.0, 0.3, 0.2, 1.1, -0.2, 0.9, 0.2, -0.25, 0.95, 0.0, 0.5,
      0.1;
  Eigen::VectorXd t(6);
  t << 0.5, 2.0, 3.5, 6.0, 7.5, 10.0;
  return Waypoints(p, t);
}

const Eigen::VectorXd& times() {
  static const Eigen::VectorXd t = (Eigen::VectorXd(6) << 0.5, 2.0, 3.5, 6.0, 7.5, 10.0).finished();
  return t;
}

// Largest |derivative m| (m = 0..3) of any joint on a dense grid over the motion.
double sup_abs(const Waypoints& w, int m) {
  double s = 0;
  for (double t = times()(0); t <= times()(5); t += 1e-3) {
    const Desired d = w.at(t);
    const Vec* v[] = {&d.q, &d.qdot, &d.qddot, &d.qdddot};
    s = std::max(s, v[m]->cwiseAbs().maxCoeff());
  }
  return s;
}

}  // namespace

// Catches a segment looked up off by one (upper_bound) or evaluated from the wrong time origin,
// and a hold that does not rest on the end waypoints.
TEST(Waypoints, PassesThroughEveryWaypointAtItsTimeAndRestsOutside) {
  Eigen::MatrixXd p(6, 3);
  p << 0.0, 1.0, -0.5, 0.4, 1.2, -0.5, 1.0, 0.3, 0.2, 1.1, -0.2, 0.9, 0.2, -0.25, 0.95, 0.0, 0.5,
      0.1;
  const Waypoints w = example();
  for (int k = 0; k < 6; ++k)  // tau = 0 gives c0 = the waypoint exactly; the last rests on it
    EXPECT_LT((w.at(times()(k)).q - p.row(k).transpose()).norm(), 1e-14) << "waypoint " << k;
  for (double t : {-1.0, 0.0, 0.5, 10.0, 12.0, 1e9}) {
    const Desired d = w.at(t);
    EXPECT_LT((d.q - p.row(t < 5 ? 0 : 5).transpose()).norm(), 1e-15) << "t = " << t;
    EXPECT_EQ(d.qdot.norm() + d.qddot.norm() + d.qdddot.norm(), 0.0) << "t = " << t;
  }
  EXPECT_EQ(w.continuity(), 3);
  EXPECT_EQ(w.dof(), 3);
}

// One-sided limits at each waypoint (and at the ends of the motion, into the holds) agree for
// qd, qd', qd'', qd'''. Catches a wrong segment coefficient (e.g. 38 for 39 in c5 leaves
// qd''(1) != 0), a missing 1/h^k scaling, and nonzero end velocities. Tolerance: evaluated
// eps = 1e-10 s either side, the gap is <= 2 eps sup|qd^(m+1)| (~1e-10 * 1e3 here) plus rounding
// (~1e-15 relative); 1e-7 (1 + sup|qd^(m)|) is far above both and far below any real jump (the
// size of the derivative itself, >= 1e-2 on this data).
TEST(Waypoints, DerivativesUpToJerkAreContinuousAtEveryWaypoint) {
  const Waypoints w = example();
  const double eps = 1e-10;
  double scale[4];
  for (int m = 0; m < 4; ++m) scale[m] = 1.0 + sup_abs(w, m);
  for (int k = 0; k < 6; ++k) {
    const double tk = times()(k);
    const Desired l = w.at(tk - eps), r = w.at(tk + eps);
    EXPECT_LT((l.q - r.q).cwiseAbs().maxCoeff(), 1e-7 * scale[0]) << "waypoint " << k;
    EXPECT_LT((l.qdot - r.qdot).cwiseAbs().maxCoeff(), 1e-7 * scale[1]) << "waypoint " << k;
    EXPECT_LT((l.qddot - r.qddot).cwiseAbs().maxCoeff(), 1e-7 * scale[2]) << "waypoint " << k;
    EXPECT_LT((l.qdddot - r.qdddot).cwiseAbs().maxCoeff(), 1e-7 * scale[3]) << "waypoint " << k;
    // The stated knot conditions: acceleration and jerk zero, the heuristic's velocity.
    const Desired d = w.at(tk);
    EXPECT_LT(d.qddot.norm() + d.qdddot.norm(), 1e-12) << "waypoint " << k;
    if (k > 0 && k < 5) {
      EXPECT_LT((l.qdot - w.waypoint_velocities().row(k).transpose()).norm(), 1e-7 * scale[1]);
    }
  }
  EXPECT_GT(sup_abs(w, 3), 1e-2);  // the jerk is not trivially zero (the test could not fail then)
}

// Independent re-derivation: each segment solved as a plain polynomial in u = t - t_s from its 8
// Hermite conditions (q, q', q'', q''' at u = 0 and u = h, the velocities from
// waypoint_velocities(), zero acceleration and jerk) by Eigen's LU, not the closed-form inverse
// of the class. Catches a wrong entry of that inverse or a wrong derivative scaling in evaluate().
// Tolerance: the 8x8 monomial system is ill-conditioned for h = 2.5 s (cond ~1e7), so 1e-8
// relative to the derivative's scale.
TEST(Waypoints, EqualsAnIndependentSolveOfEachSegment) {
  Eigen::MatrixXd p(6, 3);
  p << 0.0, 1.0, -0.5, 0.4, 1.2, -0.5, 1.0, 0.3, 0.2, 1.1, -0.2, 0.9, 0.2, -0.25, 0.95, 0.0, 0.5,
      0.1;
  const Waypoints w = example();
  const Eigen::MatrixXd& v = w.waypoint_velocities();
  // d^m/du^m u^k at u, m = 0..3.
  auto basis = [](int m, int k, double u) {
    if (k < m) return 0.0;
    double f = 1;
    for (int i = 0; i < m; ++i) f *= k - i;
    return f * std::pow(u, k - m);
  };
  for (int s = 0; s < 5; ++s) {
    const double h = times()(s + 1) - times()(s);
    for (int j = 0; j < 3; ++j) {
      Eigen::Matrix<double, 8, 8> A;
      Eigen::Matrix<double, 8, 1> b;
      for (int m = 0; m < 4; ++m)
        for (int k = 0; k < 8; ++k) {
          A(m, k) = basis(m, k, 0.0);
          A(4 + m, k) = basis(m, k, h);
        }
      b << p(s, j), v(s, j), 0, 0, p(s + 1, j), v(s + 1, j), 0, 0;
      const Eigen::Matrix<double, 8, 1> c = A.fullPivLu().solve(b);
      for (double f : {0.13, 0.37, 0.5, 0.71, 0.94}) {
        const double u = f * h;
        const Desired d = w.at(times()(s) + u);
        const double got[4] = {d.q(j), d.qdot(j), d.qddot(j), d.qdddot(j)};
        for (int m = 0; m < 4; ++m) {
          double want = 0;
          for (int k = 0; k < 8; ++k) want += c(k) * basis(m, k, u);
          EXPECT_NEAR(got[m], want, 1e-8 * (1 + std::abs(want)))
              << "segment " << s << " joint " << j << " derivative " << m << " at u = " << u;
        }
      }
    }
  }
}

// Central differences of each derivative give the next one, on the motion and across the holds.
// Catches a derivative that is right at the knots only, or a wrong factor (2 d2, 6 d3) in the
// Horner derivatives. Tolerance: step 1e-5 s; truncation h^2/6 sup|qd^(m+3)| (~1e-10 * 1e3 here)
// plus rounding 1e-16 |qd^(m)| / h (~1e-11), and at a knot the jump of qd'''' enters as
// h |jump| (~1e-5 * 1e2 = 1e-3 for the jerk); so 1e-6 for qd', qd'' and 2e-3 for qd'''.
TEST(Waypoints, DerivativesMatchFiniteDifferences) {
  const Waypoints w = example();
  const double h = 1e-5;
  for (double t = 0.0; t <= 10.5; t += 10.5 / 301) {
    const Desired a = w.at(t - h), b = w.at(t + h), c = w.at(t);
    EXPECT_LT(((b.q - a.q) / (2 * h) - c.qdot).cwiseAbs().maxCoeff(), 1e-6) << "t = " << t;
    EXPECT_LT(((b.qdot - a.qdot) / (2 * h) - c.qddot).cwiseAbs().maxCoeff(), 1e-6) << "t = " << t;
    EXPECT_LT(((b.qddot - a.qddot) / (2 * h) - c.qdddot).cwiseAbs().maxCoeff(), 2e-3)
        << "t = " << t;
  }
}

// Every joint stays inside the range of the two waypoints of each segment, moving one way only.
// Catches the plain average (Catmull-Rom) velocity, which overshoots at a steep-then-shallow
// waypoint, and a velocity cap above 35/19 of the smaller slope (the septic's monotonicity bound).
// Also on 50 random waypoints with random spacing (seeded). Tolerance 1e-12 rad: rounding only.
TEST(Waypoints, NeverOvershootsTheRangeOfItsWaypoints) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> step(-1.0, 1.0), dt(0.2, 3.0);
  Eigen::MatrixXd p(50, 2);
  Eigen::VectorXd t(50);
  p.row(0) << 0, 0;
  t(0) = 0;
  for (int k = 1; k < 50; ++k) {
    p.row(k) << p(k - 1, 0) + step(rng), p(k - 1, 1) + (k % 3 == 0 ? 3.0 : 0.05) * step(rng);
    t(k) = t(k - 1) + dt(rng);
  }
  Eigen::MatrixXd steep(3, 1);  // slopes 10 then 0.1: the cap decides the middle velocity
  steep << 0.0, 10.0, 10.1;
  const Eigen::VectorXd t_steep = Eigen::Vector3d(0, 1, 2);
  const std::pair<Waypoints, Eigen::VectorXd> cases[] = {
      {example(), times()}, {Waypoints(p, t), t}, {Waypoints(steep, t_steep), t_steep}};
  for (const auto& [w, tt] : cases) {
    for (int s = 0; s + 1 < tt.size(); ++s) {
      const Vec a = w.at(tt(s)).q, b = w.at(tt(s + 1)).q;
      for (int i = 0; i <= 2000; ++i) {
        const Desired d = w.at(tt(s) + (tt(s + 1) - tt(s)) * i / 2000.0);
        for (int j = 0; j < w.dof(); ++j) {
          EXPECT_GE(d.q(j), std::min(a(j), b(j)) - 1e-12) << "segment " << s << " joint " << j;
          EXPECT_LE(d.q(j), std::max(a(j), b(j)) + 1e-12) << "segment " << s << " joint " << j;
          EXPECT_GE(d.qdot(j) * (b(j) - a(j)), -1e-12) << "segment " << s << " joint " << j;
        }
      }
    }
  }
  // The steep case: the harmonic mean 2 * 10 * 0.1 / 10.1 = 0.198 is above the cap 1.8 * 0.1.
  EXPECT_NEAR(cases[2].first.waypoint_velocities()(1, 0), 0.18, 1e-15);
}

// The velocity rule at interior waypoints: zero where a joint turns or pauses, the slope itself
// on a straight line, the harmonic mean between unequal slopes. Catches an arithmetic mean, a
// sign error, or a velocity at a turning point (which would overshoot the extreme waypoint).
TEST(Waypoints, InteriorVelocityRule) {
  Eigen::MatrixXd p(4, 3);
  p << 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 2.0, 0.5, 1.0, 3.0, 2.0, 3.0;
  const Waypoints w(p, Eigen::Vector4d(0, 1, 2, 4));
  const auto& v = w.waypoint_velocities();
  EXPECT_NEAR(v(1, 0), 1.0, 1e-15);                   // slopes 1 and 1
  EXPECT_NEAR(v(2, 0), 2 * 1.0 * 0.5 / 1.5, 1e-15);   // slopes 1 and 0.5: harmonic mean 2/3
  EXPECT_EQ(v(1, 1), 0.0);                            // turns (slopes 1, -0.5)
  EXPECT_EQ(v(2, 1), 0.0);                            // turns (slopes -0.5, 0.75)
  EXPECT_EQ(v(2, 2), 0.0);                            // pauses (slope 0 before)
  EXPECT_EQ(v.row(0).norm() + v.row(3).norm(), 0.0);  // at rest at both ends
}

// `armctl check`'s bounds (3)-(4) on this trajectory against a dense 10 us scan: lower estimates
// within 1e-6 relative. Catches a peak of a short septic segment missed by the 1 ms grid and its
// refinement, and a wrong derivative in the bounds (each derivative is checked on its own).
// Tolerance: the scan's own error at a smooth peak is ~(1e-5)^2 / 8 |f''| / f ~ 1e-10 relative.
TEST(Waypoints, TrajectoryBoundsOfCheckAreItsSuprema) {
  Eigen::MatrixXd p(5, 2);
  p << -1.0, 0.5, -0.2, 0.8, 0.6, -0.3, 0.7, -0.6, 0.0, 0.0;
  const Eigen::VectorXd t = (Eigen::VectorXd(5) << 0.0, 0.9, 2.0, 2.4, 4.0).finished();
  const Waypoints w(p, t);
  const armctl::model::TwoLinkPlanar arm;
  const auto b = armctl::analysis::trajectory_bounds(w, arm, 0.0, 6.0);
  double sup[3] = {0, 0, 0};
  for (double s = 0.0; s <= 6.0; s += 1e-5) {
    const Desired d = w.at(s);
    sup[0] = std::max(sup[0], d.qdot.norm());
    sup[1] = std::max(sup[1], d.qddot.norm());
    sup[2] = std::max(sup[2], d.qdddot.norm());
  }
  const double got[3] = {b.qd_dot_max, b.qd_ddot_max, b.qd_dddot_max};
  for (int m = 0; m < 3; ++m) {
    EXPECT_GT(sup[m], 0.1) << m;
    EXPECT_NEAR(got[m], sup[m], 1e-6 * sup[m]) << "derivative " << m + 1;
  }
  EXPECT_EQ(b.continuity, 3);
}

// Bad data through the C++ constructor: InputError naming the key. Catches a constructor that
// accepts equal times (a zero-length segment divides by zero) or a NaN that would reach the loop.
TEST(Waypoints, RefusesBadDataNamingTheKey) {
  auto message = [](const Eigen::MatrixXd& p, const Eigen::VectorXd& t) {
    try {
      Waypoints w(p, t);
    } catch (const armctl::InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  Eigen::MatrixXd p(3, 1);
  p << 0, 1, 2;
  EXPECT_NE(message(p, Eigen::Vector3d(0, 1, 1)).find("times[2]"), std::string::npos);
  EXPECT_NE(message(p, Eigen::Vector3d(0, 2, 1)).find("strictly increasing"), std::string::npos);
  EXPECT_NE(message(p, Eigen::Vector3d(-1, 2, 3)).find("times[0]"), std::string::npos);
  EXPECT_NE(message(p, Eigen::Vector2d(0, 1)).find("one per waypoint"), std::string::npos);
  EXPECT_NE(message(p.topRows(1), Eigen::VectorXd::Zero(1)).find("at least 2"), std::string::npos);
  Eigen::MatrixXd nan = p;
  nan(1, 0) = std::nan("");
  EXPECT_NE(message(nan, Eigen::Vector3d(0, 1, 2)).find("waypoints[1][0]"), std::string::npos);
  const int too_many = Waypoints::kMaxWaypoints + 1;
  EXPECT_NE(message(Eigen::MatrixXd::Zero(too_many, 1), Eigen::VectorXd::LinSpaced(too_many, 0, 1))
                .find("at most 1000"),
            std::string::npos);
  // The position limits: waypoint 2 of joint 1 above 1.5 rad.
  const Waypoints w(p, Eigen::Vector3d(0, 1, 2));
  Vec lo(1), hi(1);
  lo << -1.5;
  hi << 1.5;
  try {
    w.check_position_limits(lo, hi);
    ADD_FAILURE() << "a waypoint outside the limits was accepted";
  } catch (const armctl::InputError& e) {
    EXPECT_EQ(e.where(), "waypoints[2]");
  }
  hi << lo(0) + 2 * M_PI;  // a full turn: no limit
  EXPECT_NO_THROW(w.check_position_limits(lo, hi));
}

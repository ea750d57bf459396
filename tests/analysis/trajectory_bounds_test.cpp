// Trajectory bounds (3)-(4) against closed forms. Catches: a sup over too short a window, a missing
// refinement, the wrong derivative.
#include <cmath>

#include <gtest/gtest.h>

#include "armctl/analysis/trajectory_bounds.hpp"
#include "armctl/model/two_link_planar.hpp"
#include "armctl/trajectory/cosine.hpp"
#include "armctl/trajectory/quintic.hpp"

using namespace armctl;

namespace {
Vec v2(double a, double b) {
  Vec v(2);
  v << a, b;
  return v;
}
}  // namespace

TEST(TrajectoryBounds, CosineInPhase) {
  // Same omega on both joints: qd^(k) = a omega^k (sin or cos)(omega t), so the sup is ||a|| omega^k.
  const double w = 1.26;
  const Vec a = v2(0.9, -0.4);
  const trajectory::Cosine qd(v2(-1.5, 0.2), a, v2(w, w));
  const model::TwoLinkPlanar arm;
  const auto b = analysis::trajectory_bounds(qd, arm, 0.0, 10.0);
  // Dense samples every 1 ms plus NLopt: error ~1e-12; 1e-9 relative.
  EXPECT_NEAR(b.qd_dot_max, a.norm() * w, 1e-9 * a.norm() * w);
  EXPECT_NEAR(b.qd_ddot_max, a.norm() * w * w, 1e-9 * a.norm() * w * w);
  EXPECT_NEAR(b.qd_dddot_max, a.norm() * w * w * w, 1e-9 * a.norm() * w * w * w);
  EXPECT_EQ(b.continuity, trajectory::Trajectory::kSmooth);
  ASSERT_EQ(b.Yd_row_max.size(), 2);
  // Row 2 of Y contains g cos(q1+q2) and inertial terms: at least g |cos| at some instant, > 0.
  EXPECT_GT(b.Yd_row_max(1), 0.0);
}

TEST(TrajectoryBounds, QuinticPeaksAndContinuity) {
  // s = 10 u^3 - 15 u^4 + 6 u^5: peak s' = 15/8, peak |s''| = 10/sqrt(3), peak |s'''| = 60 (at the ends).
  const Vec q0 = v2(0.0, 0.5), q1 = v2(1.0, -0.3);
  const double T = 2.0, D = (q1 - q0).norm();
  const trajectory::Quintic qd(q0, q1, 0.5, T);
  const model::TwoLinkPlanar arm;
  const auto b = analysis::trajectory_bounds(qd, arm, 0.0, 3.0);
  EXPECT_NEAR(b.qd_dot_max, 15.0 / 8.0 * D / T, 1e-9);
  EXPECT_NEAR(b.qd_ddot_max, 10.0 / std::sqrt(3.0) * D / (T * T), 1e-9);
  // The jerk's sup is approached at the open ends of the motion: 1e-3 relative covers the last
  // sample spacing (the jerk falls at slope 360/T^4 there).
  EXPECT_NEAR(b.qd_dddot_max, 60.0 * D / (T * T * T), 1e-3 * 60.0 * D / (T * T * T));
  EXPECT_EQ(b.continuity, 2);
}

TEST(TrajectoryBounds, LongWindowUsesMaxSamples) {
  // Bug: over 2.15e6 s or more, ceil((t1 - t0) / dt) overflowed int (float-cast overflow, UB) and
  // `check` silently sampled the trajectory twice. A small max_samples keeps the test quick.
  const trajectory::Cosine qd(v2(-1.5, 0.2), v2(0.9, -0.4), v2(1.26, 1.26));
  const model::TwoLinkPlanar arm;
  analysis::TrajectoryBoundsOptions o;
  o.max_samples = 1001;
  const auto b = analysis::trajectory_bounds(qd, arm, 0.0, 3.0e6, o);
  EXPECT_EQ(b.samples, 1001);
}

#include "armctl/control/pd_gravity.hpp"

#include <gtest/gtest.h>

#include "closed_loop_helper.hpp"

using namespace armctl;
using armctl::testing::deg;
using armctl::testing::paper_arm;
using armctl::testing::paper_tau_max;
using armctl::testing::paper_trajectory;
using armctl::testing::run_loop;

namespace {
control::PdGravityGains gains(double kp, double kd, double b) {
  return {Vec::Constant(2, kp), Vec::Constant(2, kd), Vec::Constant(2, b)};
}
}  // namespace

// Regulation (qd constant): PD + exact G has no steady-state error; from 20 deg off it settles.
// A missing or wrong-signed gravity term leaves an offset of ~|G|/Kp ~ 0.1 rad.
TEST(PdGravity, RegulatesWithExactGravityCompensation) {
  const auto arm = paper_arm();
  Vec off(2), amp = Vec::Zero(2), w = Vec::Ones(2);
  off << -M_PI / 4, M_PI / 3;
  const auto qd = std::make_shared<trajectory::Cosine>(off, amp, w);
  const control::PdGravity c(arm, qd, gains(400, 60, 100), paper_tau_max());
  const auto end = run_loop(*arm, c, *qd, off + deg(20, -20), Vec::Zero(2), 15.0, 10.0);
  EXPECT_LT(end.max_abs_e_after, 1e-6);
}

// Tracking the paper's trajectory from zero initial error with the true G and no torque limit:
// PD has no inertial feedforward, so e is not zero but bounded by roughly
// sup |M qd'' + Vm qd'| / Kp = (~25 N m) / Kp. We check e <= 2x that bound and that it
// shrinks ~1/Kp (a missing gravity term would give ~73/Kp and fail both).
TEST(PdGravity, TracksPaperTrajectoryWithinInertialBound) {
  const auto arm = paper_arm();
  const auto qd = paper_trajectory();
  const Vec no_limit = Vec::Constant(2, 1e9);
  double sup_inertial = 0;
  for (double t = 0; t < 5.0; t += 1e-3) {
    const auto d = qd->at(t);
    sup_inertial =
        std::max(sup_inertial,
                 (arm->M(d.q) * d.qddot + arm->Vm(d.q, d.qdot) * d.qdot).cwiseAbs().maxCoeff());
  }
  double previous = 0;
  for (double kp : {2000.0, 8000.0}) {
    const control::PdGravity c(arm, qd, gains(kp, 2 * std::sqrt(kp * 15), 500), no_limit);
    const auto end = run_loop(*arm, c, *qd, qd->at(0).q, Vec::Zero(2), 10.0, 2.0);
    EXPECT_LT(end.max_abs_e_after, 2 * sup_inertial / kp) << "Kp = " << kp;
    if (previous > 0) {
      EXPECT_LT(end.max_abs_e_after, 0.5 * previous);
    }
    previous = end.max_abs_e_after;
  }
}

// The armctl plant (simulation/plant.hpp) and the `plant:` section: the nominal path keeps the
// sampled loop's arithmetic, payloads, the torque-rate limit, external torques.
#include <gtest/gtest.h>

#include <boost/numeric/odeint.hpp>

#include <cmath>
#include <vector>

#include "armctl/app/run.hpp"
#include "armctl/error.hpp"
#include "armctl/model/two_link_planar.hpp"
#include "armctl/simulation/plant.hpp"
#include "scenario_fixture.hpp"

namespace {

using namespace armctl;
using simulation::ArmctlPlant;
using simulation::Log;
using simulation::PlantEffects;

// The sampled loop as it was before plants existed (no sensor effects): the controller at each
// tick, the arm integrated by odeint's runge_kutta4 over `substeps` with the torque held. Kept
// here as the reference the nominal plant must reproduce bit for bit.
std::vector<double> reference_sampled_q(const io::Scenario& sc) {
  const auto& o = sc.simulation;
  const auto& arm = *sc.robot;
  const int n = arm.dof();
  const long ticks = std::lround(o.duration * o.rate_hz);
  const double h = 1.0 / o.rate_hz, dt = h / o.substeps;
  std::vector<double> x(2 * n);
  for (int i = 0; i < n; ++i) x[i] = sc.initial.q(i), x[n + i] = sc.initial.qdot(i);
  Vec tau = Vec::Zero(n), qddot;
  const auto ad = arm.make_data();
  auto rhs = [&](const std::vector<double>& xs, std::vector<double>& dxdt, double) {
    const Vec q = Eigen::Map<const Eigen::VectorXd>(xs.data(), n);
    const Vec qdot = Eigen::Map<const Eigen::VectorXd>(xs.data() + n, n);
    arm.forward_dynamics(q, qdot, tau, *ad, qddot);
    for (int i = 0; i < n; ++i) dxdt[i] = qdot(i), dxdt[n + i] = qddot(i);
  };
  boost::numeric::odeint::runge_kutta4<std::vector<double>> rk4;
  control::ControllerData data = sc.controller->make_data();
  std::vector<double> out;
  for (long k = 0; k <= ticks; ++k) {
    const double t = o.t0 + static_cast<double>(k) / o.rate_hz;
    const Vec q = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
    if (k == 0) sc.controller->reset(t, q, data);
    tau = sc.controller->update(t, q, data);
    for (int i = 0; i < n; ++i) out.push_back(q(i));
    if (k == ticks) break;
    for (int j = 0; j < o.substeps; ++j) rk4.do_step(rhs, x, t + j * dt, dt);
  }
  return out;
}

std::vector<double> logged_q(const Log& log) {
  std::vector<double> out;
  for (std::size_t r = 0; r < log.rows(); ++r)
    for (int i = 0; i < log.dof(); ++i) out.push_back(log.at(r, log.col_q(i)));
  return out;
}

io::Scenario sampled(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> sets{"simulation.duration=2"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return fixture::build_with(fixture::paper_doc("paper-tuned-sampled.yaml"), sets);
}

Log run_plant(const io::Scenario& sc, const simulation::Plant& plant) {
  return simulation::simulate(plant, *sc.controller, *sc.trajectory, sc.initial, sc.simulation);
}

// Catches: the plant refactor changing the sampled loop's arithmetic or columns when there is no
// plant section (committed scenarios' logs would change). Bitwise: the same operations in order.
TEST(ArmctlPlant, WithoutPlantSectionTheSampledLoopIsUnchanged) {
  for (const std::string substeps : {"1", "3"}) {
    const auto sc = sampled({"simulation.substeps=" + substeps});
    ASSERT_FALSE(sc.plant);
    const auto r = app::run_scenario(sc);
    EXPECT_EQ(logged_q(r.log), reference_sampled_q(sc)) << "substeps " << substeps;
    EXPECT_EQ(r.log.col("tau_ext1"), -1);
    EXPECT_FALSE(sc.resolved.contains("plant"));
  }
}

// Catches: the payload path (switch, second workspace, effects branch) adding anything when the
// payload weighs nothing. Bitwise: merging 0 kg leaves m, lc and I exactly as they were.
TEST(ArmctlPlant, ZeroMassPayloadChangesNothing) {
  const auto sc = sampled();
  const auto base = app::run_scenario(sc);
  const auto with = sampled({"plant.payload={mass: 0, com: [1, 0, 0], link: 1, t_attach: 0.5}"});
  ASSERT_TRUE(with.plant);
  const auto r = app::run_scenario(with);
  EXPECT_EQ(logged_q(r.log), logged_q(base.log));
  EXPECT_GE(r.log.col("tau_ext1"), 0);  // a plant section adds the external-torque columns
}

// Catches: a wrong parallel-axis term, the payload on the wrong link or in the wrong frame, and a
// payload at t = 0 not acting from the first step. The hand merge: 5 kg rod (lc 0.5, I 5/12) plus
// 1 kg at x = 1 with its own moment 0.02: m = 6, lc = (2.5 + 1)/6, I = 5/12 + 5 (0.5 - lc)^2 +
// 0.02 + 1 (1 - lc)^2. Tolerance 1e-9 rad: the two parameter sets differ by round-off (1e-16) and
// the loop's 2 s sensitivity to its parameters stays far below 1e7.
TEST(ArmctlPlant, PayloadAtZeroEqualsTheHandMergedArm) {
  const auto sc = sampled(
      {"plant.payload={mass: 1, com: [1, 0, 0], inertia: [0, 0.02, 0], link: 1, t_attach: 0}"});
  model::TwoLinkParams p;
  p.m2 = 6.0;
  p.lc2 = 3.5 / 6.0;
  p.I2 = 5.0 / 12.0 + 5.0 * (0.5 - p.lc2) * (0.5 - p.lc2) + 0.02 + (1.0 - p.lc2) * (1.0 - p.lc2);
  const ArmctlPlant merged(std::make_shared<model::TwoLinkPlanar>(p), 1);
  const auto a = logged_q(app::run_scenario(sc).log), b = logged_q(run_plant(sc, merged));
  ASSERT_EQ(a.size(), b.size());
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  EXPECT_LT(worst, 1e-9);
  // And the payload matters: the nominal run differs by far more.
  const auto c = logged_q(app::run_scenario(sampled()).log);
  double diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff = std::max(diff, std::abs(a[i] - c[i]));
  EXPECT_GT(diff, 1e-4);
}

// Catches: a payload this planar model cannot represent silently dropped or mis-placed.
TEST(ArmctlPlant, OffAxisPayloadIsRefusedWithItsNumbers) {
  const model::TwoLinkPlanar arm;
  model::Payload pl;
  pl.mass = 1.0;
  pl.com << 1.0, 0.25, 0.0;
  try {
    arm.with_payload(pl);
    FAIL() << "off-plane payload accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("(1, 0.25, 0)"), std::string::npos) << e.what();
  }
  pl.com << 1.0, 0.0, 0.0;
  pl.link = 2;
  EXPECT_THROW(arm.with_payload(pl), InputError);
  try {
    sampled({"plant.payload={mass: 1, com: [0.5, 0, 0.1]}"});
    FAIL() << "scenario with an off-axis payload accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("test: plant.payload"), std::string::npos) << e.what();
  }
}

// Catches: the rate limit not applied, applied to the wrong previous torque, or applied when the
// command moves slowly enough. Rates 2000 and 500 N m/s bind in the first transient of this run.
TEST(ArmctlPlant, TorqueRateLimitIsNeverExceededAndIsTheClampWithinTheRate) {
  const auto sc = sampled({"plant.torque_rate_max=[2000, 500]"});
  const auto log = app::run_scenario(sc).log;
  const double h = 1.0 / sc.simulation.rate_hz;
  const double rate[2] = {2000.0, 500.0};
  int limited = 0, within = 0;
  for (std::size_t r = 1; r < log.rows(); ++r)
    for (int i = 0; i < 2; ++i) {
      const double prev = log.at(r - 1, log.col_tau(i)), applied = log.at(r, log.col_tau(i));
      const double cmd = log.at(r, log.col_tau_cmd(i));
      const double clamp = std::clamp(cmd, -sc.tau_max(i), sc.tau_max(i));
      // 1e-9 N m: the limit is one clamp of prev +- rate h (round-off ~1e-13 at 150 N m).
      EXPECT_LE(std::abs(applied - prev), rate[i] * h + 1e-9) << "row " << r << " joint " << i;
      if (std::abs(clamp - prev) <= rate[i] * h) {
        EXPECT_EQ(applied, clamp) << "row " << r << " joint " << i;
        ++within;
      } else {
        ++limited;
      }
    }
  EXPECT_GT(limited, 0) << "the limit never bound: the test would prove nothing";
  EXPECT_GT(within, 0);
}

// Catches: a sign or hold error of the external torque: a step disturbance d is the same as
// adding d to the motor torque (both held over the period), so the two states agree bitwise.
TEST(ArmctlPlant, StepDisturbanceActsAsAddedJointTorque) {
  const auto arm = std::make_shared<model::TwoLinkPlanar>();
  PlantEffects fx;
  fx.disturbance.type = simulation::Disturbance::Type::step;
  fx.disturbance.amplitude = Vec::Constant(2, 0.0);
  fx.disturbance.amplitude << 3.0, -1.5;
  const ArmctlPlant disturbed(arm, 4, fx), plain(arm, 4);
  auto a = disturbed.make_data(), b = plain.make_data();
  const Vec q0 = Vec::Constant(2, 0.3), v0 = Vec::Zero(2);
  disturbed.reset(0, q0, v0, *a);
  plain.reset(0, q0, v0, *b);
  Vec tau(2);
  tau << 10.0, 2.0;
  for (int k = 0; k < 100; ++k) {
    ASSERT_TRUE(disturbed.step(k * 1e-3, 1e-3, tau, *a).empty());
    ASSERT_TRUE(plain.step(k * 1e-3, 1e-3, tau + fx.disturbance.amplitude, *b).empty());
  }
  EXPECT_LT((a->q - b->q).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_EQ(a->tau_ext, fx.disturbance.amplitude);
}

// Catches: friction that pushes along the motion (a sign error) or ignores t_start: with zero
// torque from rest the arm falls; friction starting at once must remove energy.
TEST(ArmctlPlant, FrictionOpposesMotionFromItsStart) {
  const auto arm = std::make_shared<model::TwoLinkPlanar>();
  PlantEffects fx;
  fx.friction.viscous = Vec::Constant(2, 2.0);
  fx.friction.coulomb = Vec::Constant(2, 1.0);
  const ArmctlPlant rough(arm, 4, fx), smooth(arm, 4);
  auto a = rough.make_data(), b = smooth.make_data();
  const Vec q0 = Vec::Zero(2), v0 = Vec::Zero(2), tau = Vec::Zero(2);
  rough.reset(0, q0, v0, *a);
  smooth.reset(0, q0, v0, *b);
  for (int k = 0; k < 500; ++k) {
    rough.step(k * 1e-3, 1e-3, tau, *a);
    smooth.step(k * 1e-3, 1e-3, tau, *b);
  }
  const double Ea = arm->kinetic_energy(a->q, a->qdot) + arm->potential_energy(a->q);
  const double Eb = arm->kinetic_energy(b->q, b->qdot) + arm->potential_energy(b->q);
  EXPECT_LT(Ea, Eb - 1.0);  // J; the frictionless arm keeps its energy (RK4 drift ~1e-6 J)
  EXPECT_NEAR(Eb, arm->potential_energy(q0), 1e-4);
}

// Catches: noise that is not repeatable, or not held over `hold`.
TEST(Disturbance, NoiseIsRepeatableAndHeld) {
  simulation::Disturbance d;
  d.type = simulation::Disturbance::Type::noise;
  d.amplitude = Vec::Constant(2, 1.0);
  d.hold = 0.01;
  Vec a(2), b(2), c(2);
  d.evaluate(0.1234, a);
  d.evaluate(0.1234, b);
  d.evaluate(0.1271, c);  // the same hold interval
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, c);
  d.evaluate(0.1334, c);
  EXPECT_NE(a, c);
  EXPECT_NE(a(0), a(1));
}

}  // namespace

// The MuJoCo plant on the Franka Panda (models/panda.urdf through MuJoCo's own URDF importer)
// against our plant on the same URDF: open loop, closed loop (panda-paper-tuned-mujoco.yaml), and
// that each comparison fails for a 1 % change of one link's mass.
//
// The two engines do not evaluate exactly the same numbers: MuJoCo stores each body's inertia in
// principal axes found by its own eigensolver, which for the Panda's non-diagonal tensors
// reproduces the URDF tensor only to 6.5e-7 relative at worst (link 1; the other links 1e-11 to
// 8e-8; bounded by 1e-5 in tests/model/serial_chain_mujoco_test.cpp), so the dynamics differ by up
// to ~1e-6 relative, not by round-off (~1e-15). The tolerances below are that relative error
// times the sensitivity of q to it over the horizon; a 1 % mass change is 1e-2 relative, 1e4 times
// more.
#include <gtest/gtest.h>

#include <mujoco/mujoco.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "armctl/app/run.hpp"
#include "armctl/model/payload.hpp"
#include "armctl/simulation/plant.hpp"
#include "armctl/simulation/plant_mujoco.hpp"
#include "scenario_fixture.hpp"
#include "test_support.hpp"

namespace {

using namespace armctl;
namespace fs = std::filesystem;

const std::string kUrdf = std::string(ARMCTL_SOURCE_DIR) + "/models/panda.urdf";

// panda.urdf with link 4's mass 1 % higher (the heaviest link after link 1), in a scratch file.
std::string heavier_link4() {
  std::string x = test::slurp(kUrdf);
  const std::string from = "<mass value=\"3.587895\"/>";
  const auto at = x.find(from);
  if (at == std::string::npos) throw std::runtime_error("panda.urdf: link 4's mass not found");
  x.replace(at, from.size(), "<mass value=\"" + std::to_string(3.587895 * 1.01) + "\"/>");
  const fs::path dir = test::scratch_dir("panda-heavy");
  fs::create_directories(dir);
  std::ofstream(dir / "panda.urdf") << x;
  return (dir / "panda.urdf").string();
}

struct OpenLoop {
  double q = 0, qdot = 0, travel = 0;  // max |dq|, max |dqdot|, max |q - q0| of plant b
};

io::Scenario panda() { return io::load_scenario(fixture::scenario_path("panda-paper-tuned.yaml")); }

// The same torque profile on plants a and b, 0.5 s at 1 kHz, both RK4 at 0.1 ms with the torque
// held over each period: gravity at q0 (so the arm does not simply fall) plus a sine per joint of
// M_ii(q0) times 2 rad/s^2, so every joint, heavy or light, moves. The arm drifts away from q0,
// where the held gravity torque no longer balances it, and falls ever faster: 0.43 rad after
// 0.5 s, 2.4 rad after 0.7 s, when the two runs part chaotically; so the horizon is 0.5 s.
OpenLoop open_loop(const simulation::Plant& pa, const simulation::Plant& pb) {
  const auto sc = panda();
  auto a = pa.make_data(), b = pb.make_data();
  const Vec q0 = sc.initial.q, v0 = Vec::Zero(7);
  auto arm_data = sc.robot->make_data();
  Vec g0(7), tau(7);
  Mat M0(7, 7);
  sc.robot->G(q0, *arm_data, g0);
  sc.robot->M(q0, *arm_data, M0);
  pa.reset(0, q0, v0, *a);
  pb.reset(0, q0, v0, *b);
  OpenLoop r;
  for (int k = 0; k < 500; ++k) {
    const double t = k * 1e-3;
    for (int i = 0; i < 7; ++i) tau(i) = g0(i) + 2.0 * M0(i, i) * std::sin((2.0 + 0.7 * i) * t + i);
    if (!pa.step(t, 1e-3, tau, *a).empty() || !pb.step(t, 1e-3, tau, *b).empty())
      throw std::runtime_error("a plant failed");
    r.q = std::max(r.q, (a->q - b->q).cwiseAbs().maxCoeff());
    r.qdot = std::max(r.qdot, (a->qdot - b->qdot).cwiseAbs().maxCoeff());
    r.travel = std::max(r.travel, (b->q - q0).cwiseAbs().maxCoeff());
  }
  return r;
}

// MuJoCo on `file` against our plant on the Panda, with the same effects.
OpenLoop open_loop(const std::string& file, const simulation::PlantEffects& fx = {}) {
  const auto sc = panda();
  const simulation::MujocoPlant mj(file, sc.robot->joint_names(), 1e-4, 10, fx, "test");
  const simulation::ArmctlPlant ours(sc.robot, 10, fx);
  return open_loop(mj, ours);
}

// Catches a frame, sign or unit error between the engines (an axis, an rpy convention, an inertia
// about the wrong point or in the wrong frame, gravity on the wrong axis, degrees for radians), or
// MuJoCo importing the URDF differently (a fixed joint kept as a joint, damping or armature added).
// Tolerance: the ~1e-6 relative difference of the dynamics (above) times the travel (0.43 rad) and
// an open-loop amplification of a few over 0.5 s: 1e-6 rad, 1e-5 rad/s. Measured (development
// machine): 2.9e-8 rad, 3.4e-7 rad/s; the 1 % heavier link 4 gives 3.8e-2 rad (asserted below).
TEST(MujocoPanda, OpenLoopAgreesWithArmctlAndSeesAOnePercentMassChange) {
  const OpenLoop same = open_loop(kUrdf);
  std::cout << "Panda open loop, MuJoCo vs armctl plant: max |dq| = " << same.q
            << " rad, max |dqdot| = " << same.qdot << " rad/s, travel " << same.travel << " rad\n";
  EXPECT_LT(same.q, 1e-6);
  EXPECT_LT(same.qdot, 1e-5);
  EXPECT_GT(same.travel, 0.2);  // the arm really moved
  const OpenLoop heavy = open_loop(heavier_link4());
  std::cout << "  with link 4 1 % heavier in MuJoCo: max |dq| = " << heavy.q << " rad\n";
  EXPECT_GT(heavy.q, 1e3 * 1e-6);  // the comparison can fail: far outside the tolerance
}

// max |q_mj - q_ours| and max |qdot_mj - qdot_ours| over two runs' logs (rows at the same instants).
std::pair<double, double> log_difference(const app::RunResult& a, const app::RunResult& b) {
  EXPECT_EQ(a.log.rows(), b.log.rows());
  double dq = 0, dv = 0;
  for (std::size_t r = 0; r < std::min(a.log.rows(), b.log.rows()); ++r)
    for (int i = 0; i < 7; ++i) {
      dq = std::max(dq, std::abs(a.log.at(r, a.log.col_q(i)) - b.log.at(r, b.log.col_q(i))));
      dv = std::max(dv, std::abs(a.log.at(r, a.log.col_qdot(i)) - b.log.at(r, b.log.col_qdot(i))));
    }
  return {dq, dv};
}

// The shipped scenario on a short, non-chattering horizon: 2 s, encoder off. With the 16-bit
// encoder a 1e-9 rad difference sooner or later flips one count (9.6e-5 rad), a torque step of
// Kp tanh(sigma * count) that no tolerance short of the chatter itself covers, and the relay-like
// loop then amplifies it (the 20 s runs differ by ~1e-3 rad: docs/simulation.md). Without it the
// loop is smooth and stable, so the ~1e-6 relative dynamics difference gives q differences of about
// 1e-6 times the tracking error's sensitivity to the plant; 1e-6 rad and 1e-4 rad/s (measured:
// 4.9e-8 rad, 1.1e-5 rad/s) sit below the 1 % mass change's effect (1.3e-3 rad, asserted). Also catches the
// controller reading the wrong MuJoCo state (a joint permutation, qvel for qpos), the torque
// applied a period late, and the log's qdot columns not being MuJoCo's qvel (zeros, the desired
// velocity, or a finite difference of q would differ by far more than 1e-4 rad/s).
TEST(MujocoPanda, ClosedLoopAgreesWithArmctlAndSeesAOnePercentMassChange) {
  const std::vector<std::string> sets{"sensor.counts_per_rev=0", "simulation.duration=2"};
  auto with = [&](std::vector<std::string> more) {
    more.insert(more.end(), sets.begin(), sets.end());
    return more;
  };
  const auto mj = io::load_scenario(fixture::scenario_path("panda-paper-tuned-mujoco.yaml"), sets);
  ASSERT_TRUE(mj.plant);
  EXPECT_EQ(mj.plant->engine(), "mujoco");
  const auto ours = io::load_scenario(fixture::scenario_path("panda-paper-tuned.yaml"),
                                      with({"simulation.substeps=10"}));
  const auto a = app::run_scenario(mj), b = app::run_scenario(ours);
  ASSERT_EQ(a.log.status, simulation::Status::ok) << a.log.message;
  const auto [dq, dv] = log_difference(a, b);
  std::cout << "Panda closed loop (2 s, no encoder), MuJoCo vs armctl plant: max |dq| = " << dq
            << " rad, max |dqdot| = " << dv << " rad/s\n";
  EXPECT_LT(dq, 1e-6);
  EXPECT_LT(dv, 1e-4);
  const auto heavy = io::load_scenario(fixture::scenario_path("panda-paper-tuned-mujoco.yaml"),
                                       with({"plant.model=" + heavier_link4()}));
  const auto c = app::run_scenario(heavy);
  ASSERT_EQ(c.log.status, simulation::Status::ok) << c.log.message;
  const double dq_heavy = log_difference(c, b).first;
  std::cout << "  with link 4 1 % heavier in MuJoCo: max |dq| = " << dq_heavy << " rad\n";
  EXPECT_GT(dq_heavy, 1e-6);
}

// The shipped 20 s run never reaches a joint limit, so MuJoCo's imported limits (the URDF's
// <limit lower upper>, which MuJoCo turns into constraints that our plant does not have) never
// act and the plant stays the model. Catches a scenario change that drives a joint to its stop,
// where MuJoCo's plant would silently differ from ours. Also checks the import itself: 7 hinges,
// no geoms (no contacts), no damping, frictionloss or armature.
TEST(MujocoPanda, ImportedModelHasNoContactsNoFrictionAndTheRunStaysInsideTheLimits) {
  char error[1000] = "";
  mjModel* m = mj_loadXML(kUrdf.c_str(), nullptr, error, sizeof(error));
  ASSERT_TRUE(m) << error;
  EXPECT_EQ(m->nv, 7);
  EXPECT_EQ(m->ngeom, 0);
  for (int i = 0; i < m->nv; ++i) {
    EXPECT_EQ(m->dof_damping[i], 0.0);
    EXPECT_EQ(m->dof_frictionloss[i], 0.0);
    EXPECT_EQ(m->dof_armature[i], 0.0);
  }
  const auto r =
      app::run_scenario(io::load_scenario(fixture::scenario_path("panda-paper-tuned-mujoco.yaml")));
  ASSERT_EQ(r.log.status, simulation::Status::ok) << r.log.message;
  double margin = INFINITY;
  for (std::size_t row = 0; row < r.log.rows(); ++row)
    for (int i = 0; i < 7; ++i) {
      ASSERT_TRUE(m->jnt_limited[i]);
      const double q = r.log.at(row, r.log.col_q(i));
      margin = std::min({margin, q - m->jnt_range[2 * i], m->jnt_range[2 * i + 1] - q});
    }
  mj_deleteModel(m);
  std::cout << "Panda on MuJoCo, 20 s: closest approach to a joint limit " << margin << " rad\n";
  EXPECT_GT(margin, 0.0);
}

// plant.friction on the MuJoCo plant (passive force through mjcb_passive at every RK4 stage's
// qvel) against the same law in our plant (at every RK4 stage of odeint's runge_kutta4). Catches
// friction missing, with the wrong sign, on the wrong joint, evaluated at a stale velocity, or
// leaking into a plant without friction. Tolerance as the open loop above (the same ~1e-6
// relative dynamics difference); friction itself moves the arm by ~1e-2 rad (asserted), and a
// 10 % different viscous coefficient on the MuJoCo side is seen (asserted).
TEST(MujocoPanda, FrictionAgreesWithArmctl) {
  simulation::PlantEffects fx;
  fx.friction.viscous = Vec::Constant(7, 2.0);
  fx.friction.coulomb = Vec::Constant(7, 0.5);
  fx.friction.coulomb_velocity = 0.05;
  const OpenLoop r = open_loop(kUrdf, fx);
  std::cout << "Panda open loop with friction, MuJoCo vs armctl plant: max |dq| = " << r.q
            << " rad, max |dqdot| = " << r.qdot << " rad/s\n";
  EXPECT_LT(r.q, 1e-6);
  EXPECT_LT(r.qdot, 1e-5);
  const auto sc = panda();
  const simulation::MujocoPlant with(kUrdf, sc.robot->joint_names(), 1e-4, 10, fx, "test");
  const simulation::MujocoPlant without(kUrdf, sc.robot->joint_names(), 1e-4, 10, {}, "test");
  const double effect = open_loop(with, without).q;
  simulation::PlantEffects other = fx;
  other.friction.viscous(3) *= 1.1;
  const simulation::MujocoPlant off(kUrdf, sc.robot->joint_names(), 1e-4, 10, other, "test");
  const simulation::ArmctlPlant ours(sc.robot, 10, fx);
  const double wrong = open_loop(off, ours).q;
  std::cout << "  friction's own effect " << effect << " rad; joint 4 viscous 10 % off: " << wrong
            << " rad\n";
  EXPECT_GT(effect, 1e-3);
  EXPECT_GT(wrong, 1e-5);
}

// A payload off the axis of link 7 (mass, com and inertia in link 7's URDF frame).
model::Payload tool() {
  model::Payload p;
  p.mass = 1.5;
  p.com = Eigen::Vector3d(0.03, -0.02, 0.12);
  p.inertia = Eigen::Vector3d(0.004, 0.003, 0.002).asDiagonal();
  return p;
}

// panda.urdf with the tool as its own link fixed to link 7 (MuJoCo fuses it into link 7 with its
// own code): the model file with the payload merged, written independently of merge_payload().
std::string panda_with_tool() {
  std::string x = test::slurp(kUrdf);
  const std::string link =
      "  <link name=\"tool\">\n    <inertial>\n      <origin xyz=\"0.03 -0.02 0.12\" rpy=\"0 0 "
      "0\"/>\n"
      "      <mass value=\"1.5\"/>\n      <inertia ixx=\"0.004\" ixy=\"0\" ixz=\"0\" iyy=\"0.003\" "
      "iyz=\"0\" izz=\"0.002\"/>\n    </inertial>\n  </link>\n  <joint name=\"tool_joint\" "
      "type=\"fixed\">\n    <parent link=\"panda_link7\"/>\n    <child link=\"tool\"/>\n  "
      "</joint>\n";
  x.insert(x.rfind("</robot>"), link);
  const fs::path dir = test::scratch_dir("panda-tool");
  fs::create_directories(dir);
  std::ofstream(dir / "panda.urdf") << x;
  return (dir / "panda.urdf").string();
}

// plant.payload on the MuJoCo plant. At t = 0 it must equal MuJoCo on the URDF with the tool as a
// fixed link (catches a wrong parallel-axis shift, com or inertia in the wrong frame, a reflected
// principal frame, body_subtreemass left stale, the wrong body): both are MuJoCo, differing only in
// how the merged inertia was formed, so the difference is the principal-axis round-trip (the
// 1e-6 relative of the file header) times the sensitivity: 1e-6 rad. Attached at 0.25 s it must
// equal our plant switching to robot.with_payload() at 0.25 s (catches the switch at the wrong
// time, or the two engines reading the payload's frame differently), to the open-loop tolerance.
TEST(MujocoPanda, PayloadEqualsTheMergedModelFileAndOurPlant) {
  const auto sc = panda();
  const auto names = sc.robot->joint_names();
  const simulation::MujocoPlant carried(kUrdf, names, 1e-4, 10, {}, "test", tool(), 0.0);
  const simulation::MujocoPlant merged(panda_with_tool(), names, 1e-4, 10, {}, "test");
  const simulation::MujocoPlant bare(kUrdf, names, 1e-4, 10, {}, "test");
  const OpenLoop file = open_loop(carried, merged);
  const double effect = open_loop(carried, bare).q;
  const simulation::MujocoPlant later(kUrdf, names, 1e-4, 10, {}, "test", tool(), 0.25);
  const simulation::ArmctlPlant ours(sc.robot, 10, {}, sc.robot->with_payload(tool()), 0.25);
  const OpenLoop engines = open_loop(later, ours);
  std::cout << "Panda payload: MuJoCo plant vs merged file max |dq| = " << file.q
            << " rad; attached at 0.25 s, MuJoCo vs armctl plant " << engines.q
            << " rad; the payload's own effect " << effect << " rad\n";
  EXPECT_LT(file.q, 1e-6);
  EXPECT_LT(engines.q, 1e-6);
  EXPECT_GT(effect, 1e-3);
}

}  // namespace

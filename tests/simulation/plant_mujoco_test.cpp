// The MuJoCo plant (simulation/plant_mujoco.hpp) against our own: open loop and closed loop, and
// its bad-input errors through `armctl run` (exit 2, file and key named, nothing written).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "armctl/app/run.hpp"
#include "armctl/model/two_link_planar.hpp"
#include "armctl/simulation/plant.hpp"
#include "armctl/simulation/plant_mujoco.hpp"
#include "scenario_fixture.hpp"
#include "test_support.hpp"

namespace {

using namespace armctl;
namespace fs = std::filesystem;

const std::string kModel = std::string(ARMCTL_SOURCE_DIR) + "/models/two_link_planar.xml";

// Catches a frame, sign or unit error in either engine (a mirrored hinge axis, gravity on the
// wrong axis, q2 absolute instead of relative, an inertia about the wrong point): the same
// torque profile, no controller, from the hanging arm. Both are RK4 at 0.1 ms with the torque held
// over each 1 ms period, so they differ only by the round-off of two different evaluations of
// the same dynamics (~1e-15 per step); near the stable hanging equilibrium that does not grow, and
// 1e-9 rad / 1e-8 rad/s (measured: 4e-14 rad, 2e-13 rad/s) leaves four orders of margin while any
// modelling error shows at 1e-3.
TEST(MujocoPlant, AgreesWithArmctlOnAnOpenLoopTorqueProfile) {
  const simulation::MujocoPlant mj(kModel, {"joint1", "joint2"}, 1e-4, 10, {}, "test");
  const simulation::ArmctlPlant ours(std::make_shared<model::TwoLinkPlanar>(), 10);
  auto a = mj.make_data(), b = ours.make_data();
  Vec q0(2), v0 = Vec::Zero(2), tau(2);
  q0 << -M_PI / 2 + 0.3, 0.4;
  mj.reset(0, q0, v0, *a);
  ours.reset(0, q0, v0, *b);
  double worst_q = 0, worst_v = 0, travel = 0;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * 1e-3;
    tau << 20.0 * std::sin(2.0 * t), 4.0 * std::cos(3.0 * t);
    ASSERT_TRUE(mj.step(t, 1e-3, tau, *a).empty());
    ASSERT_TRUE(ours.step(t, 1e-3, tau, *b).empty());
    worst_q = std::max(worst_q, (a->q - b->q).cwiseAbs().maxCoeff());
    worst_v = std::max(worst_v, (a->qdot - b->qdot).cwiseAbs().maxCoeff());
    travel = std::max(travel, (b->q - q0).cwiseAbs().maxCoeff());
  }
  std::cout << "open loop, MuJoCo vs armctl plant: max |dq| = " << worst_q
            << " rad, max |dqdot| = " << worst_v << " rad/s\n";
  EXPECT_LT(worst_q, 1e-9);
  EXPECT_LT(worst_v, 1e-8);
  EXPECT_GT(travel, 0.3);  // the arm really moved (a test of a resting arm would prove nothing)
}

// The shipped cross-engine check: paper-tuned-mujoco.yaml against the same design on our plant
// at the same 10 substeps. Catches what the open-loop test cannot: the controller reading the
// wrong MuJoCo state (qvel for qpos, a joint permutation) or the torque applied a period late.
// The closed loop is exponentially stable, so round-off differences stay round-off times the
// loop's sensitivity; 1e-8 rad over 20 s (measured: 2.6e-14 rad) is far below the 1e-3 rad band.
TEST(MujocoPlant, ClosedLoopAgreesWithArmctl) {
  const auto mj = io::load_scenario(fixture::scenario_path("paper-tuned-mujoco.yaml"));
  ASSERT_TRUE(mj.plant);
  EXPECT_EQ(mj.plant->engine(), "mujoco");
  const auto ours = io::load_scenario(fixture::scenario_path("paper-tuned-sampled.yaml"),
                                      {"simulation.substeps=10"});
  const auto a = app::run_scenario(mj), b = app::run_scenario(ours);
  ASSERT_EQ(a.log.status, simulation::Status::ok) << a.log.message;
  ASSERT_EQ(a.log.rows(), b.log.rows());
  double worst = 0;
  for (std::size_t r = 0; r < a.log.rows(); ++r)
    for (int i = 0; i < 2; ++i)
      worst = std::max(worst, std::abs(a.log.at(r, a.log.col_q(i)) - b.log.at(r, b.log.col_q(i))));
  EXPECT_LT(worst, 1e-8);
  std::cout << "closed loop, MuJoCo vs armctl plant: max |dq| = " << worst << " rad\n";
}

// plant.payload and plant.friction read for engine mujoco (the mismatch scenarios, 20 s, payload
// or friction from t = 8 s) against the same scenarios on our plant at the same 0.1 ms step.
// Catches the reader dropping or refusing either for MuJoCo, and the 2-link MJCF's body frame
// differing from two_link_planar's link frame (com along x, Iyy in plane). The closed loop is
// stable and both plants evaluate the same numbers up to round-off (the 2-link MJCF's inertia is
// diagonal, so no principal-axis round trip): 1e-8 rad as above (measured: 2.6e-14 rad), while the
// payload or friction itself moves q by 1e-4 rad or more (asserted).
TEST(MujocoPlant, PayloadAndFrictionScenariosAgreeWithArmctl) {
  for (const char* name : {"mismatch-payload.yaml", "mismatch-friction.yaml"}) {
    const auto mj =
        io::load_scenario(fixture::scenario_path(name),
                          {"plant.engine=mujoco", "plant.model=../models/two_link_planar.xml"});
    const auto ours = io::load_scenario(fixture::scenario_path(name), {"plant.timestep=0.0001"});
    const auto nominal = io::load_scenario(fixture::scenario_path("paper-tuned-mujoco.yaml"));
    const auto a = app::run_scenario(mj), b = app::run_scenario(ours),
               c = app::run_scenario(nominal);
    ASSERT_EQ(a.log.status, simulation::Status::ok) << a.log.message;
    ASSERT_EQ(a.log.rows(), b.log.rows());
    double worst = 0, effect = 0;
    for (std::size_t r = 0; r < a.log.rows(); ++r)
      for (int i = 0; i < 2; ++i) {
        worst =
            std::max(worst, std::abs(a.log.at(r, a.log.col_q(i)) - b.log.at(r, b.log.col_q(i))));
        effect =
            std::max(effect, std::abs(a.log.at(r, a.log.col_q(i)) - c.log.at(r, c.log.col_q(i))));
      }
    std::cout << name << " on MuJoCo vs armctl plant: max |dq| = " << worst << " rad; the effect "
              << effect << " rad\n";
    EXPECT_LT(worst, 1e-8) << name;
    EXPECT_GT(effect, 1e-4) << name;
  }
}

// A scenario file next to a model file, run through the CLI; returns the CLI's result.
struct BadRun {
  test::CliResult result;
  fs::path out;
};
BadRun run_with(const std::string& name, const std::string& plant_yaml, const std::string& mjcf,
                const std::string& extra = "") {
  const fs::path dir = test::scratch_dir("plant-" + name);
  fs::create_directories(dir);
  if (!mjcf.empty()) std::ofstream(dir / "arm.xml") << mjcf;
  YAML::Node doc = fixture::paper_doc("paper-tuned-sampled.yaml");
  doc["plant"] = YAML::Load(plant_yaml);
  std::ofstream(dir / "s.yaml") << doc;
  const fs::path out = dir / "out";
  return {
      test::run_armctl("run " + (dir / "s.yaml").string() + " --out " + out.string() + " " + extra),
      out};
}

std::string renamed_model() {
  std::string x = test::slurp(kModel);
  x.replace(x.find("\"joint2\""), 8, "\"elbow\"");
  return x;
}

// Catches: a bad plant accepted (a run on the wrong arm), an error without file and key, and
// output written before the error.
TEST(MujocoPlant, BadInputExitsTwoNamingFileAndKeyWithNothingWritten) {
  struct Case {
    std::string name, plant, mjcf, extra, expect;
  };
  const std::vector<Case> cases{
      {"names", "{engine: mujoco, model: arm.xml}", renamed_model(), "", "s.yaml: plant.model: "},
      {"missing", "{engine: mujoco, model: nowhere.xml}", "", "", "s.yaml: plant.model: "},
      {"broken", "{engine: mujoco, model: arm.xml}",
       "<mujoco><worldbody><body></worldbody></mujoco>", "", "s.yaml: plant.model: "},
      {"continuous", "{engine: mujoco, model: arm.xml}", test::slurp(kModel),
       "--set simulation.mode=continuous", "s.yaml: simulation.mode: "},
      {"timestep", "{engine: mujoco, model: arm.xml, timestep: 0.0003}", test::slurp(kModel), "",
       "s.yaml: plant.timestep: "},
  };
  for (const auto& c : cases) {
    const auto r = run_with(c.name, c.plant, c.mjcf, c.extra);
    EXPECT_EQ(r.result.code, 2) << c.name << ": " << r.result.output;
    EXPECT_NE(r.result.output.find(c.expect), std::string::npos)
        << c.name << ": " << r.result.output;
    EXPECT_FALSE(fs::exists(r.out)) << c.name;
  }
  const auto names = run_with("names2", "{engine: mujoco, model: arm.xml}", renamed_model());
  EXPECT_NE(names.result.output.find("'elbow'"), std::string::npos) << names.result.output;
  EXPECT_NE(names.result.output.find("'joint2'"), std::string::npos) << names.result.output;
}

// Catches: a MuJoCo failure (it resets the state and carries on) passed off as a good run. An arm
// of 1e-9 kg links with 1e-10 kg m^2 driven by 150 N m has |qacc| > 1e10, MuJoCo's bad-qacc threshold:
// the run must stop as diverged (exit 3) with MuJoCo's own words.
TEST(MujocoPlant, MujocoWarningEndsTheRunAsDiverged) {
  std::string x = test::slurp(kModel);
  for (const char* from : {"mass=\"10\"", "mass=\"5\""})
    x.replace(x.find(from), std::strlen(from), "mass=\"1e-9\"");
  for (const char* from : {"0.008333333333333333 0.8333333333333334 0.8333333333333334",
                           "0.004166666666666667 0.4166666666666667 0.4166666666666667"})
    x.replace(x.find(from), std::strlen(from), "1e-10 1e-10 1e-10");
  const fs::path dir = test::scratch_dir("plant-diverge");
  fs::create_directories(dir);
  std::ofstream(dir / "light.xml") << x;
  const simulation::MujocoPlant mj((dir / "light.xml").string(), {"joint1", "joint2"}, 1e-4, 10, {},
                                   "test");
  auto d = mj.make_data();
  mj.reset(0, Vec::Zero(2), Vec::Zero(2), *d);
  const std::string why = mj.step(0, 1e-3, Vec::Constant(2, 150.0), *d);
  EXPECT_NE(why.find("MuJoCo"), std::string::npos) << why;
  const auto r = run_with("diverge", "{engine: mujoco, model: arm.xml}", x,
                          "--set limits.tau_max=[150,35] --set robot.m=[10,5]");
  EXPECT_EQ(r.result.code, 3) << r.result.output;
}

}  // namespace

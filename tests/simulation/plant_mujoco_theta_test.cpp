// MujocoPlant::final_theta(): the MuJoCo plant's own bodies (payload merged by MuJoCo's model, not
// by our arm) in the controller model's theta, against ArmctlPlant's (the robot's with_payload())
// for the same payload. The two share no code on the way: MuJoCo's URDF importer and principal-axis
// inertia plus our merge into the mjModel on one side, our URDF loader and the payload's inertial
// parameters added to the link's on the other.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>

#include "armctl/app/run.hpp"
#include "armctl/model/payload.hpp"
#include "armctl/simulation/plant.hpp"
#include "armctl/simulation/plant_mujoco.hpp"
#include "scenario_fixture.hpp"

namespace {

using namespace armctl;

const std::string kModels = std::string(ARMCTL_SOURCE_DIR) + "/models/";

// MuJoCo keeps each body's inertia in principal axes from its own eigensolver, which reproduces
// the Panda's URDF tensors to 6.5e-7 relative at worst (bounded by 1e-5 in
// tests/model/serial_chain_mujoco_test.cpp); the tensors are at most 0.1 kg m^2 and every base
// parameter is a sum of a few entries times lengths under 1 m, so 1e-5 absolute bounds their
// difference (measured: 2.7e-8). The 2 kg payload moves theta by 0.77 in its largest entry, 1000
// times the tolerance and more (checked below, so the comparison can fail).
constexpr double kPandaTol = 1e-5;

model::Payload flange_payload() {  // scenarios/panda-mismatch-payload.yaml's
  model::Payload p;
  p.mass = 2.0;
  p.com = Eigen::Vector3d(0, 0, 0.107);
  p.inertia = Eigen::Matrix3d::Identity() * (2.0 * 0.1 * 0.1 / 6.0);
  p.link = -1;
  return p;
}

io::Scenario panda() { return io::load_scenario(fixture::scenario_path("panda-paper-tuned.yaml")); }

double max_abs_diff(const ParamVec& a, const ParamVec& b) { return (a - b).cwiseAbs().maxCoeff(); }

// Catches: the MuJoCo plant reporting no theta (the parameter error absent), bodies taken in the
// wrong frame (body_inertia used without its body_iquat rotation), or a payload left out of the
// reported theta.
TEST(PlantMujocoTheta, PandaWithPayloadMatchesOurPlantWithTheSamePayload) {
  const auto sc = panda();
  const auto payload = flange_payload();
  const simulation::MujocoPlant mj(kModels + "panda.urdf", sc.robot->joint_names(), 1e-4, 10, {},
                                   "test", payload, 8.0, sc.robot.get());
  const simulation::ArmctlPlant ours(sc.robot, 10, {}, sc.robot->with_payload(payload), 8.0);
  const auto a = mj.final_theta(), b = ours.final_theta();
  ASSERT_TRUE(a.has_value()) << "the MuJoCo plant reports no theta";
  ASSERT_TRUE(b.has_value());
  ASSERT_EQ(a->size(), b->size());
  std::cout << "Panda, 2 kg at the flange: max |theta_mujoco - theta_ours| = "
            << max_abs_diff(*a, *b)
            << ", max |theta_loaded - theta_nominal| = " << max_abs_diff(*b, sc.robot->theta())
            << "\n";
  EXPECT_LE(max_abs_diff(*a, *b), kPandaTol);
  // The payload is visible at this tolerance: the nominal theta is far from both.
  EXPECT_GT(max_abs_diff(*b, sc.robot->theta()), 1000 * kPandaTol);
}

// Catches: a nominal MuJoCo plant whose theta is not the robot's (joints matched to the wrong
// bodies, a fused flange counted twice).
TEST(PlantMujocoTheta, PandaWithoutPayloadIsTheRobotsTheta) {
  const auto sc = panda();
  const simulation::MujocoPlant mj(kModels + "panda.urdf", sc.robot->joint_names(), 1e-4, 10, {},
                                   "test", std::nullopt, 0.0, sc.robot.get());
  ASSERT_TRUE(mj.final_theta().has_value());
  std::cout << "Panda, nominal: max |theta_mujoco - theta_robot| = "
            << max_abs_diff(*mj.final_theta(), sc.robot->theta()) << "\n";
  EXPECT_LE(max_abs_diff(*mj.final_theta(), sc.robot->theta()), kPandaTol);
}

// The 2-link arm (models/two_link_planar.xml, diagonal inertias given in the file: no eigensolver
// in the way, so only round-off of the payload merge, ~1e-15 of theta ~ 10). Catches the planar
// mapping (lc = com x, I = the in-plane moment inertia(1,1)) taking the wrong axis.
TEST(PlantMujocoTheta, TwoLinkWithTipPayloadMatchesOurPlant) {
  const auto sc = io::load_scenario(fixture::scenario_path("paper-tuned-sampled.yaml"));
  model::Payload p;
  p.mass = 1.0;
  p.com = Eigen::Vector3d(1, 0, 0);
  p.inertia = Eigen::Vector3d(0.01, 0.02, 0.03).asDiagonal();
  const simulation::MujocoPlant mj(kModels + "two_link_planar.xml", sc.robot->joint_names(), 1e-4,
                                   10, {}, "test", p, 8.0, sc.robot.get());
  const simulation::ArmctlPlant ours(sc.robot, 10, {}, sc.robot->with_payload(p), 8.0);
  ASSERT_TRUE(mj.final_theta().has_value());
  std::cout << "2-link, 1 kg at the tip: max |theta_mujoco - theta_ours| = "
            << max_abs_diff(*mj.final_theta(), *ours.final_theta()) << "\n";
  EXPECT_LE(max_abs_diff(*mj.final_theta(), *ours.final_theta()), 1e-12);
  EXPECT_GT(max_abs_diff(*ours.final_theta(), sc.robot->theta()), 0.5);
}

// Catches the plant section building the MuJoCo plant without the robot (final_theta() empty, so
// the run falls back to the nominal robot's theta) and the run not comparing theta_hat with the
// plant's: a MuJoCo run carrying a payload reports ||theta - theta_hat(T)|| against the loaded
// arm's theta (our with_payload() as the oracle), not the nominal one.
TEST(PlantMujocoTheta, MujocoPayloadRunReportsTheLoadedParameterError) {
  const auto sc = io::load_scenario(
      fixture::scenario_path("paper-tuned-mujoco.yaml"),
      {"simulation.duration=0.2", "plant.payload={mass: 1, com: [1, 0, 0], t_attach: 0.1}"});
  model::Payload p;
  p.mass = 1.0;
  p.com = Eigen::Vector3d(1, 0, 0);
  const ParamVec loaded = sc.robot->with_payload(p)->theta();
  const auto r = app::run_scenario(sc);
  ASSERT_TRUE(r.metrics.param_error.has_value());
  const int c = r.log.col_channel("theta_hat");
  auto distance = [&](const ParamVec& theta) {
    double s = 0;
    for (int k = 0; k < theta.size(); ++k) {
      const double d = theta(k) - r.log.at(r.log.rows() - 1, c + k);
      s += d * d;
    }
    return std::sqrt(s);
  };
  // 1e-12 relative: the two thetas agree to 1e-12 (the test above), the sums to round-off.
  EXPECT_NEAR(*r.metrics.param_error, distance(loaded), 1e-12 * loaded.norm());
  EXPECT_GT(std::abs(*r.metrics.param_error - distance(sc.robot->theta())), 0.1);
}

}  // namespace

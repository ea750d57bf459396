// The paper's controller on arms read from a URDF (robot type `urdf`, n joints, base parameters):
// the closed loop of a 3-joint arm from zero initial error, the integrated velocity-free update
// law (13) against its derivative form on the URDF arms, and the fused logged signals on 6 and 7
// joints.
#include <cstring>
#include <random>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>
#include <boost/numeric/odeint.hpp>

#include "armctl/app/run.hpp"
#include "armctl/control/bounded_adaptive_ofb.hpp"
#include "armctl/model/serial_chain.hpp"
#include "armctl/model/urdf_loader.hpp"
#include "armctl/trajectory/cosine.hpp"
#include "fused_signals.hpp"
#include "scenario_fixture.hpp"
#include "test_support.hpp"
#include "update_law_forms.hpp"

using namespace armctl;

namespace {

// A 3-joint scenario on models/three_link_planar.urdf (efforts 60, 25, 8 N m; 9 base parameters):
// every joint swings 60 deg at 1.26 rad/s, started on the trajectory (q(0) = qd(0), q'(0) = qd'(0)
// = 0), theta_hat(0) = 0. Gains: Kp close to the efforts minus the gravity torques (31, 9.3, 1.5
// N m), sigma = 5000 (stiffness Kp sigma >= 3e4 N m/rad), a slow adaptation (Gamma = 0.01).
// Measured: max |e| after 6 s = 3.0e-4 / 4.2e-4 / 5.9e-4 rad, no saturation.
YAML::Node three_link_doc() {
  YAML::Node doc = YAML::Load(R"(
name: three-link-zero-error
robot: {type: urdf}
trajectory: {type: cosine, offset_deg: [-60, 20, 10], amplitude_deg: [30, 30, 30], omega: [1.26, 1.26, 1.26]}
controller:
  type: bounded_adaptive_ofb
  Kp: [45, 18, 6]
  Kv: [5, 3, 1]
  A: [10, 10, 10]
  B: [10, 10, 10]
  Gamma: [0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01]
  sigma: 5000
  xi: 0.04
  update_law: closed_loop
  theta_hat0: [0, 0, 0, 0, 0, 0, 0, 0, 0]
limits: {}
initial: {q_deg: [-60, 20, 10]}
simulation: {mode: continuous, duration: 10, settle_after: 6, settle_band: 0.001}
)");
  doc["robot"]["file"] = std::string(ARMCTL_SOURCE_DIR) + "/models/three_link_planar.urdf";
  return doc;
}

const control::BoundedAdaptiveOFB& ofb(const io::Scenario& sc) {
  return dynamic_cast<const control::BoundedAdaptiveOFB&>(*sc.controller);
}

}  // namespace

// The 3-joint counterpart of Simulator.PaperZeroErrorTracksWithinTheBand: a measurement, not a
// tuned figure. Catches a controller, regressor or simulator that is right for 2 joints only (a
// joint loop bounded by 2, base-parameter columns mapped to the wrong joint, the third joint's
// torque or limit dropped): any of them leaves the third joint untracked by far more than 1e-3 rad.
TEST(BoundedAdaptiveOfbUrdf, ThreeJointArmFromZeroErrorStaysInTheBand) {
  const auto sc = fixture::build_with(three_link_doc(), {});
  ASSERT_EQ(sc.robot->dof(), 3);
  ASSERT_EQ(sc.robot->num_params(), 9);
  const auto run = app::run_scenario(sc);
  ASSERT_EQ(run.log.status, simulation::Status::ok) << run.log.message;
  ASSERT_EQ(run.metrics.joints.size(), 3u);
  for (const auto& j : run.metrics.joints) EXPECT_LE(j.max_abs_e_after, 1e-3);
  EXPECT_TRUE(run.metrics.within_band_after);
  // The adaptation runs (theta_hat leaves 0), so the band is not the feedback alone with Gamma = 0.
  const int th = run.log.col_channel("theta_hat");
  ASSERT_GE(th, 0);
  double moved = 0;
  for (int i = 0; i < 9; ++i)
    moved = std::max(moved, std::abs(run.log.at(run.log.rows() - 1, th + i)));
  EXPECT_GT(moved, 1e-4);
}

// On the URDF arms, theta_hat from the velocity-free form (13) (integrated by parts, using Yd')
// equals the derivative form theta_hat' = Gamma Yd^T (e' + xi (...)) integrated with the true
// velocity, as BoundedAdaptiveOFB.IntegratedUpdateLawMatchesDerivativeForm checks on the closed-form
// arm. Catches a wrong Y_dot of the serial chain (the dual-number pass) or a wrong base-parameter
// selection of Y_dot: the two integrals then drift apart by far more than the tolerance.
TEST(BoundedAdaptiveOfbUrdf, IntegratedUpdateLawMatchesDerivativeForm) {
  for (const char* law : {"closed_loop", "printed"}) {
    // Off the trajectory (e(0) != 0), faster adaptation, a softer position term: theta_hat moves.
    const auto sc = fixture::build_with(
        three_link_doc(), {"controller.sigma=40", "controller.Kp=[40,15,5]",
                           std::string("controller.update_law=") + law,
                           "controller.Gamma=[1,1,1,1,1,1,1,1,1]", "initial.q_deg=[-55,15,14]"});
    const auto f = test::update_law_forms(sc, ofb(sc), 3.0);
    const double scale = f.derivative_form.cwiseAbs().maxCoeff();
    ASSERT_GT(scale, 0.1)
        << "adaptation must actually move theta_hat for this test to mean anything";
    for (int i = 0; i < f.integrated.size(); ++i)
      // Both are integrals of the same quantity at tolerance 1e-11 over 3 s (as the 2-link test).
      EXPECT_NEAR(f.integrated(i), f.derivative_form(i), 1e-6 * std::max(1.0, scale))
          << law << " theta_hat" << i + 1;
  }
}

// On more than two joints a logged sample's signals are formed from the Yd of the update's own
// Y_and_Y_dot (no second Y). They must be signals() at the same (t, q, s) bit for bit, on the
// Panda (43 base parameters) and the PUMA 560. Catches signals formed from a Yd other than Y's
// (e.g. an arm whose Y_and_Y_dot rounds Y differently from Y, or a Yd of another state).
TEST(BoundedAdaptiveOfbUrdf, FusedSignalsAreSignalsBitForBitOnSevenAndSixJoints) {
  for (const char* file : {"panda.urdf", "puma560.urdf"}) {
    const auto arm = std::make_shared<model::SerialChain>(
        model::load_urdf(std::string(ARMCTL_SOURCE_DIR) + "/models/" + file));
    const int n = arm->dof(), r = arm->num_params();
    ASSERT_GT(n, 2) << file;
    const Vec offset = Vec::Constant(n, 0.4), amplitude = Vec::Constant(n, 0.3);
    const auto qd = std::make_shared<trajectory::Cosine>(offset, amplitude, Vec::Constant(n, 1.26));
    control::BoundedAdaptiveOFBGains g;
    g.Kp = Vec::Constant(n, 10.0), g.Kv = Vec::Constant(n, 5.0);
    g.A = Vec::Constant(n, 50.0), g.B = Vec::Constant(n, 50.0);
    g.Gamma = ParamVec::Constant(r, 0.5), g.theta_hat0 = arm->theta();
    g.sigma = 20.0;
    const control::BoundedAdaptiveOFB c(arm, qd, g, Vec::Constant(n, 50.0));
    test::expect_fused_signals_are_signals(c, offset, 5, 100, 0.02, file);
  }
}

// The registry: a type registered by a library user (here: the test) is found by name, listed
// with its keys, built from a scenario file and from a ParameterSet made in C++, and its keys are
// checked with errors that name the key.
#include "armctl/registry/registry.hpp"

#include <gtest/gtest.h>

#include "armctl/control/pd_gravity.hpp"
#include "armctl/error.hpp"
#include "armctl/io/scenario.hpp"
#include "scenario_fixture.hpp"

using namespace armctl;

namespace {

// A new controller type: PD + gravity with one gain for every joint.
registry::ControllerType shared_pd() {
  return {
      "pd_gravity_shared",
      "pd_gravity with one Kp, Kd and filter for all joints",
      {registry::number("Kp", registry::Sign::positive, "N m/rad", "position gain"),
       registry::number("Kd", registry::Sign::positive, "N m s/rad", "damping gain"),
       registry::with_default(
           registry::number("filter", registry::Sign::positive, "rad/s", "derivative bandwidth"),
           {50.0})},
      [](const registry::ParameterSet& p, const registry::ControllerContext& c) {
        const int n = c.model->dof();
        control::PdGravityGains k;
        k.Kp = Vec::Constant(n, p.number("Kp"));
        k.Kd = Vec::Constant(n, p.number("Kd"));
        k.b = Vec::Constant(n, p.number("filter"));
        return std::make_shared<control::PdGravity>(c.model, c.desired, std::move(k), c.tau_max);
      }};
}

YAML::Node shared_pd_doc() {
  YAML::Node doc = fixture::paper_doc();
  doc["controller"] = YAML::Load("{type: pd_gravity_shared, Kp: 100, Kd: 20}");
  return doc;
}

}  // namespace

// Catches: a registration that the scenario reader does not see (a second, private table), or
// defaults that are not filled in.
TEST(Registry, TypeRegisteredInATestIsFoundAndBuiltFromAScenario) {
  registry::controllers().add(shared_pd());
  ASSERT_NE(registry::controllers().get("pd_gravity_shared"), nullptr);
  const io::Scenario sc = io::build_scenario(shared_pd_doc(), "test");
  EXPECT_EQ(sc.controller->type(), "pd_gravity");
  EXPECT_EQ(sc.resolved["controller"]["filter"].get<double>(), 50.0);  // the default, recorded
  const auto* pd = dynamic_cast<const control::PdGravity*>(sc.controller.get());  // test only
  ASSERT_NE(pd, nullptr);
  EXPECT_EQ(pd->gains().Kp, Vec::Constant(2, 100.0));
  EXPECT_NE(registry::describe_types().find("pd_gravity_shared"), std::string::npos);
}

// Catches: a C++-built parameter set that skips the checks the YAML reader makes.
TEST(Registry, BuildsFromAParameterSetAndChecksIt) {
  registry::controllers().add(shared_pd());
  const io::Scenario sc = io::build_scenario(shared_pd_doc(), "test");
  const registry::ControllerContext ctx{sc.robot, sc.trajectory, sc.tau_max};
  registry::ParameterSet p;
  p.set("Kp", 100.0).set("Kd", 20.0);
  const auto c = registry::build_controller("pd_gravity_shared", p, ctx);
  EXPECT_EQ(c->dof(), 2);
  p.set("Kd", -1.0);
  EXPECT_THROW(registry::build_controller("pd_gravity_shared", p, ctx), InputError);
  p.set("Kd", 20.0).set("Kdd", 1.0);
  try {
    registry::build_controller("pd_gravity_shared", p, ctx);
    FAIL() << "unknown key accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'Kd'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(registry::build_controller("pd_gravity_sharde", {}, ctx), InputError);
}

// Catches: an entry whose keys do not match what the scenario reader reads (the listing is
// what --help and the docs show).
TEST(Registry, BuiltInControllersListTheirKeys) {
  const auto* e = registry::controllers().get("bounded_adaptive_ofb");
  ASSERT_NE(e, nullptr);
  std::vector<std::string> names;
  for (const auto& k : e->keys) names.push_back(k.name);
  EXPECT_EQ(names, (std::vector<std::string>{"Kp", "Kv", "A", "B", "Gamma", "sigma", "xi",
                                             "update_law", "theta_hat0", "projection"}));
  const io::Scenario sc = io::load_scenario(fixture::scenario_path("paper.yaml"));
  std::vector<std::string> resolved;
  for (auto it = sc.resolved["controller"].begin(); it != sc.resolved["controller"].end(); ++it)
    if (it.key() != "type") resolved.push_back(it.key());
  EXPECT_EQ(resolved, names);
}

// Catches: a trajectory built in C++ for an arm skipping the position-limit check the scenario
// reader makes (a desired path through a joint's end stop would reach the controller unflagged).
TEST(Registry, TrajectoryBuiltForAnArmIsCheckedAgainstItsLimits) {
  registry::ParameterSet robot;
  robot.set("file", std::string(ARMCTL_SOURCE_DIR) + "/models/panda.urdf");
  const auto arm = registry::build_robot("urdf", robot);
  Eigen::MatrixXd points = Eigen::MatrixXd::Zero(2, 7);
  points(1, 3) = -1.0;  // joint 4 of the Panda: [-3.0718, -0.0698] rad
  registry::ParameterSet p;
  p.set("waypoints", points);
  p.set("times", Eigen::VectorXd(Eigen::VectorXd::LinSpaced(2, 0.0, 2.0)));
  // Waypoint 0 has joint 4 at 0 rad, outside its range.
  try {
    (void)registry::build_trajectory("waypoints", p, *arm);
    ADD_FAILURE() << "a waypoint outside the limits was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("waypoints[0]: joint 4"), std::string::npos) << e.what();
  }
  points(0, 3) = -1.5;
  p.set("waypoints", points);
  EXPECT_NO_THROW((void)registry::build_trajectory("waypoints", p, *arm));
}

// Scenario reader: values, units, overrides, and one clear error per kind of bad input.
#include "armctl/io/scenario.hpp"

#include <gtest/gtest.h>

#include "armctl/control/bounded_adaptive_ofb.hpp"
#include "armctl/error.hpp"
#include "scenario_fixture.hpp"

using namespace armctl;

namespace {

// Expects InputError whose message contains every fragment.
void expect_error(const std::vector<std::string>& sets, const std::vector<std::string>& fragments,
                  const std::string& file = "paper.yaml") {
  try {
    fixture::build_with(fixture::paper_doc(file), sets);
    ADD_FAILURE() << "no error for " << ::testing::PrintToString(sets);
  } catch (const InputError& e) {
    for (const auto& f : fragments)
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos)
          << "message '" << e.what() << "' lacks '" << f << "'";
  }
}

}  // namespace

TEST(Scenario, PaperFileAsPrinted) {
  const auto sc = io::load_scenario(fixture::scenario_path("paper.yaml"));
  const auto& c = dynamic_cast<const control::BoundedAdaptiveOFB&>(*sc.controller);
  EXPECT_EQ(c.gains().Kp, (Vec(2) << 240, 240).finished());
  EXPECT_EQ(c.gains().Kv, (Vec(2) << 10, 10).finished());
  EXPECT_EQ(c.gains().sigma, 6620);
  EXPECT_EQ(c.gains().xi, 0.04);
  EXPECT_EQ(c.gains().Gamma, (ParamVec(5) << 1.2, 3.36, 7.44, 19.33, 2.42).finished());
  EXPECT_EQ(sc.tau_max, (Vec(2) << 150, 35).finished());
  EXPECT_NEAR(sc.initial.q(0), -M_PI / 2, 1e-15);  // q_deg converted to rad
  EXPECT_NEAR(sc.initial.q(1), M_PI / 6, 1e-15);
  EXPECT_EQ(sc.simulation.duration, 20.0);
  EXPECT_EQ(sc.metrics.settle_after, 6.0);
  // The resolved scenario records the value used, in rad, defaults included.
  EXPECT_NEAR(sc.resolved["initial"]["q"][1].get<double>(), M_PI / 6, 1e-15);
  EXPECT_EQ(sc.resolved["simulation"]["rate_hz"].get<double>(), 1000.0);
  EXPECT_EQ(sc.resolved["controller"]["update_law"].get<std::string>(), "closed_loop");
}

TEST(Scenario, OverridesReplaceValuesAndAngleUnits) {
  const auto sc =
      fixture::build_with(fixture::paper_doc(),
                          {"controller.sigma=100", "controller.Kp=[50,20]", "initial.q=[0.1,0.2]"});
  const auto& c = dynamic_cast<const control::BoundedAdaptiveOFB&>(*sc.controller);
  EXPECT_EQ(c.gains().sigma, 100);
  EXPECT_EQ(c.gains().Kp, (Vec(2) << 50, 20).finished());
  EXPECT_EQ(sc.initial.q, (Vec(2) << 0.1, 0.2).finished());  // q replaced q_deg
}

TEST(Scenario, UnknownKeyGetsDidYouMean) {
  expect_error({"controller.sigmaa=3"},
               {"controller.sigmaa", "unknown key", "did you mean 'sigma'"}, "paper.yaml");
  expect_error({"simulaton.duration=3"}, {"simulaton", "did you mean 'simulation'"});
}

TEST(Scenario, MissingKey) {
  auto doc = fixture::paper_doc();
  doc["controller"].remove("Kv");
  try {
    io::build_scenario(doc, "x.yaml");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("x.yaml: controller.Kv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos) << e.what();
  }
}

TEST(Scenario, WrongListLength) {
  expect_error({"controller.Kp=[1,2,3]"},
               {"controller.Kp", "expected 2 entries, got 3 (one per joint)"});
  expect_error({"controller.Gamma=[1,2]"}, {"controller.Gamma", "expected 5 entries"});
  expect_error({"limits.tau_max=150"}, {"limits.tau_max", "expected a list of 2 numbers"});
}

TEST(Scenario, NonFiniteAndNonNumeric) {
  expect_error({"controller.sigma=.nan"}, {"controller.sigma", "finite"});
  expect_error({"controller.Kp=[.inf,1]"}, {"controller.Kp[0]", "finite"});
  expect_error({"controller.xi=abc"}, {"controller.xi", "expected a number, got 'abc'"});
}

TEST(Scenario, NonPositiveGains) {
  expect_error({"controller.Kv=[10,0]"}, {"controller.Kv[1]", "positive"});
  // Gamma = 0 is adaptation off (the mismatch scenarios' fixed-model runs); negative is refused.
  expect_error({"controller.Gamma=[1,1,-1,1,1]"}, {"controller.Gamma[2]", "non-negative"});
  expect_error({"controller.sigma=0"}, {"controller.sigma", "positive"});
}

TEST(Scenario, TorqueLimitMustExceedGravity) {
  // sup |G_2| = 9.81 * 2.5 = 24.525 N m.
  expect_error({"limits.tau_max=[150,24]"}, {"limits.tau_max", "joint 2", "sup |G_2(q)| = 24.525"});
  EXPECT_NO_THROW(fixture::build_with(fixture::paper_doc(), {"limits.tau_max=[150,24.6]"}));
}

TEST(Scenario, BadChoicesAndBothUnits) {
  expect_error({"controller.update_law=closedloop"}, {"update_law", "did you mean 'closed_loop'"});
  expect_error({"controller.type=bounded_adaptive"}, {"controller.type", "bounded_adaptive_ofb"});
  expect_error({"simulation.mode=discrete"}, {"simulation.mode", "continuous, sampled"});
  auto doc = fixture::paper_doc();
  doc["initial"]["q"] = YAML::Load("[0, 0]");
  try {
    io::build_scenario(doc, "x.yaml");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("both"), std::string::npos) << e.what();
  }
}

TEST(Scenario, MalformedOverridesAndFiles) {
  YAML::Node doc = fixture::paper_doc();
  EXPECT_THROW(io::apply_override(doc, "controller.sigma"), InputError);
  EXPECT_THROW(io::apply_override(doc, "controller..sigma=1"), InputError);
  EXPECT_THROW(io::apply_override(doc, "controller.Kp.x=1"), InputError);  // Kp is a list
  EXPECT_THROW(io::load_scenario("/nonexistent/armctl.yaml"), InputError);
}

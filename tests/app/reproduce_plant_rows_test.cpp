// The plant rows of `armctl reproduce` (the mismatch rows of app::reproduction_scenarios and the
// --arms rows of app::arm_plant_scenarios, data in claims.cpp) against the shipped files: each is
// there, the mismatch runs change the plant after the settling window, and each `-fixed` run is
// its adaptive partner with adaptation off (Gamma = 0, theta_hat held at the nominal arm's theta)
// and nothing else changed.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "armctl/app/claims.hpp"
#include "armctl/app/mismatch.hpp"
#include "scenario_fixture.hpp"

namespace {

using namespace armctl;

std::vector<app::ReproScenario> plant_rows() {
  std::vector<app::ReproScenario> out = app::arm_plant_scenarios();
  for (const auto& s : app::reproduction_scenarios())
    if (s.role == "mismatch") out.push_back(s);
  return out;
}

// Catches a row listed but not shipped (reproduce would skip it as absent), a mismatch scenario
// whose change is not time-switched (nothing to measure) or falls inside the settling window.
TEST(ReproducePlantRows, ShippedAndChangedAfterSettling) {
  for (const auto& spec : plant_rows()) {
    SCOPED_TRACE(spec.file);
    const std::string path = fixture::scenario_path(spec.file);
    ASSERT_TRUE(std::filesystem::exists(path));
    const auto sc = io::load_scenario(path);
    ASSERT_TRUE(sc.plant);
    EXPECT_FALSE(sc.plant->nominal());
    if (spec.role != "mismatch") continue;
    const auto tc = app::change_time(sc);
    ASSERT_TRUE(tc.has_value());
    EXPECT_GT(*tc, sc.metrics.settle_after);
    EXPECT_LT(*tc, sc.simulation.duration);
  }
}

// Catches a `-fixed` file that still adapts, holds theta_hat other than the nominal arm's theta
// (then "adaptation off" is also "wrong model"), or differs from its partner in more than that.
TEST(ReproducePlantRows, FixedIsThePartnerWithAdaptationOff) {
  int pairs = 0;
  for (const auto& spec : plant_rows()) {
    const std::string& f = spec.file;
    if (f.size() < 11 || f.substr(f.size() - 11) != "-fixed.yaml") continue;
    SCOPED_TRACE(f);
    const auto fixed = io::load_scenario(fixture::scenario_path(f));
    const auto on = io::load_scenario(fixture::scenario_path(f.substr(0, f.size() - 11) + ".yaml"));
    for (const auto& g : fixed.resolved["controller"]["Gamma"]) EXPECT_EQ(g.get<double>(), 0.0);
    const auto& th = fixed.resolved["controller"]["theta_hat0"];
    const ParamVec& theta = fixed.robot->theta();
    ASSERT_EQ(static_cast<int>(th.size()), theta.size());
    for (int k = 0; k < theta.size(); ++k)  // written with 17 digits: the double itself
      EXPECT_EQ(th[k].get<double>(), theta(k)) << "theta_hat0[" << k << "]";
    Json a = fixed.resolved, b = on.resolved;
    for (Json* j : {&a, &b}) {
      j->erase("name");
      j->erase("description");
      (*j)["controller"].erase("Gamma");
      (*j)["controller"].erase("theta_hat0");
    }
    EXPECT_EQ(a, b) << "the pair differs in more than adaptation";
    EXPECT_NE(on.resolved["controller"]["Gamma"][0].get<double>(), 0.0);
    ++pairs;
  }
  EXPECT_EQ(pairs, 6);  // payload, friction, disturbance; the 2-link arm and the Panda
}

}  // namespace

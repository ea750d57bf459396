// Every committed 2-link scenario whose controller adapts nothing (pd_gravity, or Gamma = 0 with
// theta_hat0 = 0) gives the same closed loop when its closed-form arm (two_link_planar) is swapped
// for the same arm read from models/two_link_planar.urdf (robot type `urdf`).
#include <filesystem>
#include <iostream>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "armctl/app/run.hpp"
#include "armctl/io/scenario.hpp"
#include "scenario_fixture.hpp"

namespace fs = std::filesystem;
using namespace armctl;

namespace {

bool all_zero(const YAML::Node& list) {
  if (!list) return true;  // theta_hat0 defaults to zeros
  for (const auto& v : list)
    if (v.as<double>() != 0.0) return false;
  return true;
}

// pd_gravity, or an adaptive law with Gamma = 0 and theta_hat(0) = 0 (no parameter enters at all).
bool adapts_nothing(const YAML::Node& c) {
  const auto type = c["type"].as<std::string>();
  if (type == "pd_gravity") return true;
  return c["Gamma"] && all_zero(c["Gamma"]) && all_zero(c["theta_hat0"]);
}

// The URDF describes the Table I arm (m = 10, 5; l = 1, 1; lc = 0.5, 0.5; I = m l^2 / 12; g = 9.81,
// no friction); a scenario with another arm is not the same plant and is left out (printed).
bool is_table_one_arm(const YAML::Node& r) {
  auto same = [&](const char* key, std::vector<double> want) {
    if (!r[key]) return true;  // the defaults are Table I
    const auto v = r[key].as<std::vector<double>>();
    if (v.size() != want.size()) return false;
    for (std::size_t i = 0; i < v.size(); ++i)
      if (std::abs(v[i] - want[i]) > 1e-12 * std::abs(want[i])) return false;
    return true;
  };
  const bool friction = r["friction"] && !all_zero(r["friction"]);
  return same("m", {10, 5}) && same("l", {1, 1}) && same("lc", {0.5, 0.5}) &&
         same("I", {10.0 / 12, 5.0 / 12}) && (!r["g"] || r["g"].as<double>() == 9.81) &&
         !friction && !r["friction_in_regressor"];
}

YAML::Node with_urdf_arm(YAML::Node doc, int base_params) {
  YAML::Node d = YAML::Clone(doc);
  YAML::Node robot(YAML::NodeType::Map);
  robot["type"] = "urdf";
  robot["file"] = std::string(ARMCTL_SOURCE_DIR) + "/models/two_link_planar.urdf";
  d["robot"] = robot;
  YAML::Node c = d["controller"];
  if (c["Gamma"]) c["Gamma"] = std::vector<double>(base_params, 0.0);
  if (c["theta_hat0"]) c["theta_hat0"] = std::vector<double>(base_params, 0.0);
  return d;
}

}  // namespace

// The two arm types agree to ~1e-15 relative in their dynamics (TwoLinkUrdf.EqualsClosedFormTwoLinkPlanar);
// through a closed loop the difference grows only by the loop's sensitivity. Continuous runs are
// tightened to rtol = 1e-12, atol = 1e-14 (at the scenarios' 1e-8 the adaptive step sequence reacts
// to round-off and the runs differ by the integration error, 3e-7 rad); sampled runs take the same
// fixed steps. 1e-9 rad then separates round-off from a modelling difference (a 1e-6 relative change
// of one link parameter moves q by more than 1e-9 rad). Catches: a URDF arm that is not the paper's
// arm (frames, angle origin, centre of mass, inertia about the wrong point, gravity direction), a
// `urdf` robot that drops a scenario key (limits, sensor, simulation settings) the closed form keeps.
TEST(UrdfTwoLinkScenarios, NonAdaptingScenariosGiveTheSameClosedLoopOnTheUrdfArm) {
  const int base_params =
      io::load_scenario(fixture::scenario_path("urdf-two-link-paper.yaml")).robot->num_params();
  int compared = 0;
  for (const auto& entry : fs::directory_iterator(std::string(ARMCTL_SOURCE_DIR) + "/scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    const YAML::Node doc = YAML::LoadFile(entry.path().string());
    if (doc["robot"]["type"].as<std::string>() != "two_link_planar" ||
        !adapts_nothing(doc["controller"]))
      continue;
    const std::string name = entry.path().filename().string();
    if (!is_table_one_arm(doc["robot"]) || doc["plant"]) {
      std::cout << name << ": another arm or a separate plant, not compared\n";
      continue;
    }
    std::vector<std::string> sets;
    const bool sampled = doc["simulation"] && doc["simulation"]["mode"] &&
                         doc["simulation"]["mode"].as<std::string>() == "sampled";
    if (!sampled) sets = {"simulation.rtol=1e-12", "simulation.atol=1e-14"};
    const auto closed = fixture::build_with(doc, sets);
    const auto urdf = fixture::build_with(with_urdf_arm(doc, base_params), sets);
    ASSERT_EQ(urdf.robot->type(), "urdf") << name;
    const auto ra = app::run_scenario(closed), rb = app::run_scenario(urdf);
    ASSERT_EQ(ra.log.status, rb.log.status) << name;
    ASSERT_EQ(ra.log.rows(), rb.log.rows()) << name;
    double worst = 0.0;
    for (std::size_t r = 0; r < ra.log.rows(); ++r)
      for (int i = 0; i < 2; ++i)
        worst = std::max(worst,
                         std::abs(ra.log.at(r, ra.log.col_q(i)) - rb.log.at(r, rb.log.col_q(i))));
    std::cout << name << ": max |q_urdf - q_closed_form| = " << worst << " rad over "
              << ra.log.rows() << " rows\n";
    EXPECT_LE(worst, 1e-9) << name;
    ++compared;
  }
  // compare-pd-gravity.yaml at least; a filter that matches nothing would make this test empty.
  EXPECT_GE(compared, 1);
}

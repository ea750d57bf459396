// `armctl model`: the report of a URDF arm (counts, base combinations, gravity bound beside the
// efforts, M/G/tau at a state), from a URDF or a scenario, and exit 2 on bad input.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "armctl/model/two_link_planar.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

using armctl::test::run_armctl;

std::string src(const std::string& rel) { return std::string(ARMCTL_SOURCE_DIR) + "/" + rel; }

nlohmann::json report(const std::string& args, const std::string& name) {
  const fs::path out = fs::temp_directory_path() / ("armctl-model-test-" + name + ".json");
  fs::remove(out);
  const auto r = run_armctl("model " + args + " --json " + out.string());
  EXPECT_EQ(r.code, 0) << r.output;
  std::ifstream in(out);
  return nlohmann::json::parse(in);
}

// The 2-link URDF through the scenario: M, G and tau at a state equal the closed-form arm's (catches
// a report that evaluates another state or gravity, or a wrong relative path), and the gravity
// bound is the closed form's g (theta4 + theta5), g theta5 (122.625, 24.525 N m) from below.
TEST(CliModel, TwoLinkFromScenarioMatchesClosedForm) {
  const auto j = report(src("scenarios/urdf-two-link-pd-gravity.yaml") +
                            " --q '[0.3, -0.2]' --qdot '[0.1, 0.2]' --qddot '[1, 2]'",
                        "two");
  EXPECT_EQ(j["parameters"]["full"], 20);
  EXPECT_EQ(j["parameters"]["base"], 6);
  EXPECT_EQ(j["parameters"]["base_inertial"], 6);
  const armctl::model::TwoLinkPlanar ref;
  armctl::Vec q(2), qd(2), qdd(2);
  q << 0.3, -0.2;
  qd << 0.1, 0.2;
  qdd << 1, 2;
  const auto M = ref.M(q);
  const auto tau = ref.inverse_dynamics(q, qd, qdd);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(j["tau"][i].get<double>(), tau(i), 1e-10);
    EXPECT_NEAR(j["G"][i].get<double>(), ref.G(q)(i), 1e-10);
    for (int k = 0; k < 2; ++k) EXPECT_NEAR(j["M"][i][k].get<double>(), M(i, k), 1e-10);
  }
  // A lower estimate, but refined: within 1e-6 of the true supremum.
  EXPECT_LE(j["joints"][0]["gravity_bound"].get<double>(), 122.625 + 1e-9);
  EXPECT_NEAR(j["joints"][0]["gravity_bound"].get<double>(), 122.625, 1e-6);
  EXPECT_NEAR(j["joints"][1]["gravity_bound"].get<double>(), 24.525, 1e-6);
  EXPECT_EQ(j["joints"][0]["effort"], 150.0);
}

// The Panda: 70 full parameters and 43 base ones (the QR's count, stable over states and seeds in
// serial_chain_test): catches the report counting another set than the model adapts.
TEST(CliModel, PandaCounts) {
  const auto j = report(src("models/panda.urdf"), "panda");
  EXPECT_EQ(j["dof"], 7);
  EXPECT_EQ(j["parameters"]["full"], 70);
  EXPECT_EQ(j["parameters"]["base"], 43);
  EXPECT_EQ(j["base_combinations"].size(), 43u);
}

// Bad input: exit 2 with the file or option named, no JSON written.
TEST(CliModel, BadInputExitsTwo) {
  const fs::path out = fs::temp_directory_path() / "armctl-model-test-bad.json";
  fs::remove(out);
  auto r = run_armctl("model no/such.urdf --json " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("no/such.urdf: cannot open the URDF file"), std::string::npos)
      << r.output;
  r = run_armctl("model " + src("models/panda.urdf") + " --q '[1, 2]' --json " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--q: expected 7 entries"), std::string::npos) << r.output;
  r = run_armctl("model " + src("scenarios/paper.yaml") + " --json " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("robot.type"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

// A scenario's robot.armature reaches the report: one Ia column per joint (60 + 6 full parameters),
// M(q) gains diag(armature) against the same scenario without it, and a scenario that yaml-cpp
// cannot parse is refused by the strict reader (exit 2), not by a crash. Catches `armctl model`
// reading the URDF alone and ignoring the scenario's robot keys.
TEST(CliModel, ScenarioArmatureIsReported) {
  const fs::path dir = fs::temp_directory_path() / "armctl-model-armature";
  fs::create_directories(dir);
  auto scenario = [&](const std::string& name, const std::string& extra) {
    const fs::path p = dir / name;
    std::ofstream(p) << "name: x\nrobot: {type: urdf, file: " << src("models/puma560.urdf") << extra
                     << "}\n";
    return p.string();
  };
  const std::string with =
      scenario("with.yaml", ", armature: [0.784, 2.325, 0.577, 0.191, 0.171, 0.194]");
  const std::string without = scenario("without.yaml", "");
  const std::string state = " --q '[0.1, 0.2, 0.3, 0.4, 0.5, 0.6]'";
  const auto a = report(with + state, "with"), b = report(without + state, "without");
  EXPECT_EQ(a["parameters"]["full"], 66);
  EXPECT_EQ(b["parameters"]["full"], 60);
  const double armature[6] = {0.784, 2.325, 0.577, 0.191, 0.171, 0.194};
  for (int i = 0; i < 6; ++i)
    for (int k = 0; k < 6; ++k)  // the same arithmetic plus one addition on the diagonal
      EXPECT_NEAR(a["M"][i][k].get<double>() - b["M"][i][k].get<double>(),
                  i == k ? armature[i] : 0.0, 1e-12);
  std::ofstream(dir / "bad.yaml") << ", 2]";
  const auto r = run_armctl("model " + (dir / "bad.yaml").string());
  EXPECT_EQ(r.code, 2) << r.output;
}

}  // namespace

// The `urdf` robot type in scenarios: the file relative to the scenario, limits.tau_max from the
// URDF efforts (stated in the resolved scenario), the closed loop on the 2-link URDF equal to the
// closed-form arm's, and bad URDFs refused naming the file and the link (exit 2, nothing written).
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "armctl/app/run.hpp"
#include "armctl/error.hpp"
#include "armctl/io/scenario.hpp"
#include "armctl/model/serial_chain.hpp"
#include "armctl/model/urdf_loader.hpp"
#include "scenario_fixture.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

using namespace armctl;

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string model_file(const std::string& name) {
  return std::string(ARMCTL_SOURCE_DIR) + "/models/" + name;
}

// The serial-chain model of the same arm gives the same closed loop as the closed form. The two
// dynamics agree to ~1e-15 relative, but the adaptive integrator's step sequence reacts to
// round-off, so the runs differ by the integration error: 3e-7 rad at the scenarios' rtol = 1e-8.
// With rtol = 1e-12, atol = 1e-14 that error is ~1e-11 rad and 1e-9 rad is a sharp test. Catches any
// modelling difference (a 1e-6 relative change of a parameter moves q by more than 1e-9 rad).
TEST(UrdfType, PdGravityClosedLoopEqualsClosedFormArm) {
  const std::vector<std::string> tight = {"simulation.rtol=1e-12", "simulation.atol=1e-14"};
  const auto a = io::load_scenario(fixture::scenario_path("urdf-two-link-pd-gravity.yaml"), tight);
  const auto b = io::load_scenario(fixture::scenario_path("compare-pd-gravity.yaml"), tight);
  ASSERT_EQ(a.robot->type(), "urdf");
  ASSERT_EQ(b.robot->type(), "two_link_planar");
  const auto ra = app::run_scenario(a), rb = app::run_scenario(b);
  ASSERT_EQ(ra.log.rows(), rb.log.rows());
  double worst = 0.0;
  for (std::size_t r = 0; r < ra.log.rows(); ++r)
    for (int i = 0; i < 2; ++i)
      worst =
          std::max(worst, std::abs(ra.log.at(r, ra.log.col_q(i)) - rb.log.at(r, rb.log.col_q(i))));
  std::cout << "max |q_urdf - q_closed_form| over the run: " << worst << " rad\n";
  EXPECT_LE(worst, 1e-9);
}

// tau_max omitted: the URDF efforts (150, 35) are used and the resolved scenario says where from.
TEST(UrdfType, TauMaxDefaultsToUrdfEffortsAndSaysSo) {
  const auto sc = io::load_scenario(fixture::scenario_path("urdf-two-link-pd-gravity.yaml"));
  EXPECT_EQ(sc.tau_max(0), 150.0);
  EXPECT_EQ(sc.tau_max(1), 35.0);
  EXPECT_EQ(sc.resolved["limits"]["tau_max"][0], 150.0);
  EXPECT_NE(sc.resolved["limits"]["tau_max_from"].get<std::string>().find("robot"),
            std::string::npos);
  // Given explicitly, the scenario's value wins.
  const auto sc2 = io::load_scenario(fixture::scenario_path("urdf-two-link-pd-gravity.yaml"),
                                     {"limits.tau_max=[140, 30]"});
  EXPECT_EQ(sc2.tau_max(0), 140.0);
  EXPECT_FALSE(sc2.resolved["limits"].contains("tau_max_from"));
}

// The adaptive law runs on the URDF arm with its base parameters.
TEST(UrdfType, BoundedAdaptiveOfbRunsOnTheUrdfArm) {
  const auto sc = io::load_scenario(fixture::scenario_path("urdf-two-link-paper.yaml"),
                                    {"simulation.duration=3"});
  const auto r = app::run_scenario(sc);
  EXPECT_EQ(r.log.status, simulation::Status::ok) << r.log.message;
}

struct BadCase {
  const char* what;
  std::string xml;
  const char* expect;  // in the message, besides the file name
};

std::string two_link() { return read(model_file("two_link_planar.urdf")); }

std::vector<BadCase> bad_cases() {
  std::vector<BadCase> v;
  v.push_back({"not XML", "this is not xml", "not an XML document"});
  v.push_back({"not a URDF", "<robot name=\"x\"><link name=\"a\"></robot>", "not a valid URDF"});
  std::string no_inertial = std::regex_replace(
      two_link(), std::regex("<link name=\"link2\">[\\s\\S]*?</link>"), "<link name=\"link2\"/>");
  v.push_back({"no inertial on a moving link", no_inertial, "link 'link2'"});
  std::string branching =
      std::regex_replace(two_link(), std::regex("</robot>"),
                         "<joint name=\"b\" type=\"continuous\"><parent link=\"link1\"/>"
                         "<child link=\"side\"/><axis xyz=\"0 0 1\"/></joint>"
                         "<link name=\"side\"/></robot>");
  v.push_back({"a branching chain", branching, "link 'link1' branches into"});
  // The PUMA 560 as published: link 3's moments 0.066, 0.086, 0.0125 (triangle inequality fails).
  std::string puma = read(model_file("puma560.urdf"));
  puma = std::regex_replace(puma, std::regex("ixx=\"0.076\""), "ixx=\"0.066\"");
  puma = std::regex_replace(puma, std::regex("izz=\"0.0225\""), "izz=\"0.0125\"");
  v.push_back({"the published PUMA 560", puma, "link 'link3': not a rigid body"});
  std::string zero_mass =
      std::regex_replace(read(model_file("puma560.urdf")), std::regex("<mass value=\"1.0\"/>"),
                         "<mass value=\"0.0\"/>");
  v.push_back({"a link of zero mass", zero_mass,
               "link 'link1': not a rigid body (links fixed to it included): mass 0"});
  return v;
}

// Catches errors that do not say which file and link, and invalid bodies let through.
TEST(UrdfType, BadUrdfsAreRefusedNamingFileAndLink) {
  for (const auto& c : bad_cases()) {
    try {
      model::parse_urdf(c.xml, "bad.urdf");
      ADD_FAILURE() << c.what << ": accepted";
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("bad.urdf"), std::string::npos) << c.what << ": " << m;
      EXPECT_NE(m.find(c.expect), std::string::npos) << c.what << ": " << m;
    }
  }
  // The PUMA's message carries the numbers of the violated inequality.
  try {
    model::parse_urdf(bad_cases()[4].xml, "puma.urdf");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("0.0125 + 0.066 = 0.0785 < 0.086"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(model::load_urdf("no/such/file.urdf"), InputError);
}

// From the command line: exit 2, the URDF file and the link named, no run directory written.
TEST(UrdfType, RunWithBadUrdfExitsTwoAndWritesNothing) {
  const fs::path dir = fs::temp_directory_path() / "armctl-urdf-type-test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "bad.urdf") << bad_cases()[4].xml;
  std::string sc = read(fixture::scenario_path("urdf-two-link-pd-gravity.yaml"));
  sc = std::regex_replace(sc, std::regex("file: ../models/two_link_planar.urdf"), "file: bad.urdf");
  std::ofstream(dir / "s.yaml") << sc;
  const auto r =
      test::run_armctl("run " + (dir / "s.yaml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.urdf: link 'link3'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  // A missing file, relative to the scenario's directory.
  sc = std::regex_replace(sc, std::regex("file: bad.urdf"), "file: missing.urdf");
  std::ofstream(dir / "s.yaml") << sc;
  const auto r2 =
      test::run_armctl("run " + (dir / "s.yaml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r2.code, 2) << r2.output;
  EXPECT_NE(r2.output.find((dir / "missing.urdf").string() + ": cannot open the URDF file"),
            std::string::npos)
      << r2.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// A 7-joint arm's scenario with lists of the wrong length: exit 2 naming the key, the expected and
// the given length and what the length follows, nothing written. Catches a list silently truncated
// or padded to the joint count, or a Gamma of the full parameter count (70) accepted for an arm that
// adapts its 43 base parameters.
TEST(UrdfType, ListLengthsOfASevenJointArmAreChecked) {
  const fs::path dir = fs::temp_directory_path() / "armctl-urdf-sizes-test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto list = [](int n, const std::string& v) {
    std::string s = "[";
    for (int i = 0; i < n; ++i) s += (i ? ", " : "") + v;
    return s + "]";
  };
  std::ofstream(dir / "s.yaml")
      << "name: panda-sizes\nrobot: {type: urdf, file: " << model_file("panda.urdf") << "}\n"
      << "trajectory: {type: cosine, offset_deg: [0, 0, 0, -90, 0, 100, 0], amplitude_deg: "
      << list(7, "20") << ", omega: " << list(7, "1") << "}\n"
      << "controller: {type: bounded_adaptive_ofb, Kp: " << list(7, "10")
      << ", Kv: " << list(7, "5") << ", A: " << list(7, "10") << ", B: " << list(7, "10")
      << ", Gamma: " << list(43, "0.1") << ", sigma: 10, xi: 1}\n"
      << "initial: {q_deg: [0, 0, 0, -90, 0, 100, 0]}\n"
      << "simulation: {mode: sampled, duration: 0.01}\n";
  const std::string run = "run " + (dir / "s.yaml").string() + " --out " + (dir / "out").string();
  const auto ok = test::run_armctl(run);
  ASSERT_EQ(ok.code, 0) << ok.output;  // the scenario itself is valid
  fs::remove_all(dir / "out");
  const struct {
    std::string set, message;
  } cases[] = {
      {"controller.Kp=[10,10]", "controller.Kp: expected 7 entries, got 2 (one per joint)"},
      {"controller.Gamma=" + list(70, "0.1"),
       "controller.Gamma: expected 43 entries, got 70 (one per model parameter"},
      {"robot.parameters=full",
       "controller.Gamma: expected 70 entries, got 43 (one per model parameter"},
      {"trajectory.omega=[1,1,1]", "trajectory.omega: expected 7 entries, got 3"},
      {"initial.q_deg=[0,0]", "initial.q_deg: expected 7 entries, got 2"},
  };
  for (const auto& c : cases) {
    const auto r = test::run_armctl(run + " --set '" + c.set + "'");
    EXPECT_EQ(r.code, 2) << c.set << ": " << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.set << ": " << r.output;
    EXPECT_FALSE(fs::exists(dir / "out")) << c.set;
  }
}

// robot.armature: one entry per joint of the URDF, checked once the URDF is read (the joint count
// comes from the file), exit 2 naming the scenario and the key. Catches an armature list silently
// cut to the joint count or applied to the wrong joints.
TEST(UrdfType, ArmatureIsPerJointOfTheUrdf) {
  const fs::path dir = fs::temp_directory_path() / "armctl-urdf-armature-test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string sc = read(fixture::scenario_path("urdf-two-link-pd-gravity.yaml"));
  sc = std::regex_replace(
      sc, std::regex("file: ../models/two_link_planar.urdf"),
      "file: " + model_file("two_link_planar.urdf") + "\n  armature: [0.5, 0.25]");
  std::ofstream(dir / "s.yaml") << sc;
  const auto s = io::load_scenario((dir / "s.yaml").string());
  const auto ref = io::load_scenario(fixture::scenario_path("urdf-two-link-pd-gravity.yaml"));
  Vec q(2), qddot(2);
  q << 0.3, -0.4;
  qddot << 1.0, 2.0;
  const Mat dM = s.robot->M(q) - ref.robot->M(q);
  EXPECT_NEAR(dM(0, 0), 0.5, 1e-12);
  EXPECT_NEAR(dM(1, 1), 0.25, 1e-12);
  EXPECT_NEAR(dM(0, 1), 0.0, 1e-12);
  const Vec z = Vec::Zero(2);
  EXPECT_LE((s.robot->Y(q, z, qddot) * s.robot->theta() -
             ref.robot->Y(q, z, qddot) * ref.robot->theta() - Vec((Vec(2) << 0.5, 0.5).finished()))
                .norm(),
            1e-10);
  std::ofstream(dir / "s.yaml") << std::regex_replace(sc, std::regex("armature: \\[0.5, 0.25\\]"),
                                                      "armature: [0.5]");
  const auto r =
      test::run_armctl("run " + (dir / "s.yaml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("s.yaml: robot.armature: expected 2 entries, got 1"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  std::ofstream(dir / "s.yaml") << std::regex_replace(sc, std::regex("armature: \\[0.5, 0.25\\]"),
                                                      "armature: [0.5, -1]");
  const auto r2 =
      test::run_armctl("run " + (dir / "s.yaml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r2.code, 2) << r2.output;
  EXPECT_NE(r2.output.find("robot.armature[1]"), std::string::npos) << r2.output;
}

}  // namespace

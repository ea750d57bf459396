// armctl check: conditions (16)-(19) on built scenarios and the printed one, JSON format, exit codes.
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "armctl/app/check.hpp"
#include "armctl/io/scenario.hpp"

using namespace armctl;

namespace {

const std::string kSrc = ARMCTL_SOURCE_DIR;
const std::string kPaper = kSrc + "/scenarios/paper.yaml";
const std::string kAdmissible = kSrc + "/scenarios/admissible-example.yaml";

int run_cli(const std::string& args) {
  const int status =
      std::system((std::string(ARMCTL_BINARY) + " " + args + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Json read_json(const std::string& path) {
  std::ifstream in(path);
  return Json::parse(in);
}

const analysis::Condition* find(const analysis::AdmissibilityReport& r, const std::string& name,
                                int joint = 0) {
  for (const auto& c : r.conditions)
    if (c.name == name && (joint == 0 || (c.joint && *c.joint == joint))) return &c;
  return nullptr;
}

}  // namespace

TEST(Admissibility, ConstantsDoNotDependOnTheTrajectory) {
  const auto a = app::check_scenario(io::load_scenario(kPaper));
  const auto b = app::check_scenario(
      io::load_scenario(kPaper, {"trajectory.amplitude_deg=[10, 70]", "trajectory.omega=[0.3, 2.0]",
                                 "trajectory.offset_deg=[20, -5]"}));
  EXPECT_NE(a.trajectory.qd_dot_max, b.trajectory.qd_dot_max);  // the change took effect
  const auto& x = a.constants;
  const auto& y = b.constants;
  EXPECT_EQ(x.lambda_min_M.value, y.lambda_min_M.value);
  EXPECT_EQ(x.lambda_max_M.value, y.lambda_max_M.value);
  EXPECT_EQ(x.kM.value, y.kM.value);
  EXPECT_EQ(x.kC1.value, y.kC1.value);
  EXPECT_EQ(x.kC2.value, y.kC2.value);
  EXPECT_EQ(x.kG.value, y.kG.value);
  EXPECT_EQ(x.k1.value, y.k1.value);
  EXPECT_EQ(x.k2.value, y.k2.value);
}

TEST(Admissibility, PrintedScenarioFailsTorqueCondition18) {
  const auto r = app::check_scenario(io::load_scenario(kPaper));
  for (int j : {1, 2}) {
    const auto* g = find(r, "torque_gains", j);
    ASSERT_NE(g, nullptr);
    EXPECT_DOUBLE_EQ(g->value, 250.0);  // kv + kp = 10 + 240
    EXPECT_FALSE(g->pass);
    const auto* t = find(r, "torque_bound", j);
    ASSERT_NE(t, nullptr);
    EXPECT_FALSE(t->pass);
    EXPECT_GT(t->value, 250.0);
    EXPECT_LT(t->margin, 0.0);
  }
  EXPECT_DOUBLE_EQ(find(r, "torque_gains", 1)->required, 150.0);
  EXPECT_DOUBLE_EQ(find(r, "torque_gains", 2)->required, 35.0);
  EXPECT_TRUE(find(r, "gravity", 1)->pass);
  // q(0) = (-90, 30) deg, qd(0) = (-90, -90) deg
  EXPECT_FALSE(find(r, "zero_initial_error")->pass);
  EXPECT_FALSE(r.all_pass());
  // Started on the trajectory, the premise of (17) holds.
  const auto z = app::check_scenario(io::load_scenario(kSrc + "/scenarios/paper-zero-error.yaml"));
  EXPECT_TRUE(find(z, "zero_initial_error")->pass);
  EXPECT_FALSE(find(z, "torque_bound", 2)->pass);
}

TEST(Admissibility, BuiltScenarioPassesEveryCondition) {
  const auto r = app::check_scenario(io::load_scenario(kAdmissible));
  for (const auto& c : r.conditions) EXPECT_TRUE(c.pass) << c.name << " " << c.equation;
  EXPECT_TRUE(r.all_pass());
  EXPECT_TRUE(r.controller_conditions);
  // Taking xi outside (xi_min, xi_max) must fail (19), on either side.
  EXPECT_FALSE(
      app::check_scenario(io::load_scenario(kAdmissible, {"controller.xi=0.001"})).all_pass());
  EXPECT_FALSE(
      app::check_scenario(io::load_scenario(kAdmissible, {"controller.xi=0.01"})).all_pass());
  // Lower tau_max below the (18) bound: only (18) fails.
  const auto low =
      app::check_scenario(io::load_scenario(kAdmissible, {"limits.tau_max=[600100, 700000]"}));
  EXPECT_FALSE(find(low, "torque_bound", 1)->pass);
  EXPECT_TRUE(find(low, "torque_bound", 2)->pass);
  EXPECT_TRUE(find(low, "torque_gains", 1)->pass);
}

TEST(Admissibility, QuinticIsOnlyC2) {
  YAML::Node doc = YAML::LoadFile(kAdmissible);
  YAML::Node t(YAML::NodeType::Map);
  t["type"] = "quintic";
  t["q_start"] = std::vector<double>{-1.0, 0.5};
  t["q_end"] = std::vector<double>{-0.8, 0.7};
  t["duration"] = 1.5;
  doc["trajectory"] = t;
  const auto r = app::check_scenario(io::build_scenario(doc, "quintic"));
  const auto* c = find(r, "trajectory_C3");
  ASSERT_NE(c, nullptr);
  EXPECT_FALSE(c->pass);
  EXPECT_DOUBLE_EQ(c->value, 2.0);
  EXPECT_NE(c->note.find("C2"), std::string::npos);
}

TEST(Admissibility, OtherControllersGetOnlyControllerIndependentConditions) {
  const io::Scenario sc = io::load_scenario(kPaper);
  analysis::AdmissibilityInput in;
  in.arm = sc.robot.get();
  in.desired = sc.trajectory.get();
  in.controller = nullptr;  // stands for any controller that is not bounded_adaptive_ofb
  in.tau_max = sc.tau_max;
  in.q0 = sc.initial.q;
  in.qdot0 = sc.initial.qdot;
  in.duration = 20;
  const auto r = analysis::check_admissibility(in);
  EXPECT_FALSE(r.controller_conditions);
  ASSERT_EQ(r.conditions.size(), 2u);
  for (const auto& c : r.conditions) EXPECT_EQ(c.equation, "(16)");
  EXPECT_TRUE(r.all_pass());
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes[0].find("only the controller-independent"), std::string::npos);
}

TEST(CheckCli, ExitCodesAndJson) {
  const std::string dir = ::testing::TempDir();
  EXPECT_EQ(run_cli("check " + kPaper + " --json " + dir + "/paper-check.json"), 1);
  EXPECT_EQ(run_cli("check " + kAdmissible + " --json " + dir + "/adm-check.json"), 0);
  const Json p = read_json(dir + "/paper-check.json");
  for (const char* k : {"lambda_min_M", "lambda_max_M", "kM", "kC1", "kC2", "kG", "k1", "k2"})
    EXPECT_TRUE(p["constants"][k].is_number()) << k;
  for (const char* k : {"qd_dot_max", "qd_ddot_max", "qd_dddot_max"})
    EXPECT_TRUE(p["trajectory"][k].is_number()) << k;
  for (const char* k : {"delta", "alpha", "c1", "gamma1", "gamma2", "gamma3", "gamma4", "gamma5",
                        "gamma6", "xi1", "xi2", "xi3", "xi4", "xi5", "xi6"})
    EXPECT_TRUE(p["derived"].contains(k)) << k;
  bool saw18 = false;
  for (const auto& c : p["conditions"]) {
    for (const char* k :
         {"name", "equation", "joint", "value", "required", "margin", "pass", "note"})
      EXPECT_TRUE(c.contains(k)) << k;
    if (c["name"] == "torque_bound") {
      saw18 = true;
      EXPECT_EQ(c["equation"], "(18)");
      EXPECT_FALSE(c["pass"].get<bool>());
    }
  }
  EXPECT_TRUE(saw18);
  EXPECT_TRUE(read_json(dir + "/adm-check.json")["all_pass"].get<bool>());
}

TEST(CheckCli, BadInputExits2) {
  EXPECT_EQ(run_cli("check " + kSrc + "/scenarios/does-not-exist.yaml"), 2);
  EXPECT_EQ(run_cli("check " + kPaper + " --d -1"), 2);
  EXPECT_EQ(run_cli("check " + kPaper + " --set controller.Kpp=[1,1]"), 2);
  // needs r = 5 entries
  EXPECT_EQ(run_cli("check " + kPaper + " --set limits.theta_max=[1,2]"), 2);
  EXPECT_EQ(run_cli("check"), 2);
}

// Property 4 / (9): ||res(e, e')|| <= c1 ||e'|| + gamma1 ||tanh(sigma e)|| for all e, e' along qd, with
// the constants check derives. Catches a wrong delta, alpha or c1 (e.g. ||qd'|| where ||qd''|| belongs).
TEST(Admissibility, ResidualBound9HoldsOnSamples) {
  for (const char* sigma : {"0.3", "3", "6620"}) {
    const io::Scenario sc = io::load_scenario(kPaper, {std::string("controller.sigma=") + sigma});
    const auto r = app::check_scenario(sc);
    const double c1 = r.derived["c1"].get<double>(), gamma1 = r.derived["gamma1"].get<double>();
    const double s = std::stod(sigma);
    const model::Manipulator& arm = *sc.robot;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> ut(0, 20), ue(-M_PI, M_PI), uv(-5, 5), us(-3, 3);
    double worst = 0;  // max of ||res|| / bound
    for (int k = 0; k < 20000; ++k) {
      const auto d = sc.trajectory->at(ut(rng));
      Vec e(2), ed(2);
      const double scale = std::pow(10.0, us(rng));  // errors from 1e-3 to 1e3 of the range
      e << ue(rng) * std::min(1.0, scale), ue(rng) * std::min(1.0, scale);
      ed << uv(rng) * scale, uv(rng) * scale;
      const Vec q = d.q - e, qdot = d.qdot - ed;
      const Vec res = (arm.M(d.q) - arm.M(q)) * d.qddot +
                      (arm.Vm(d.q, d.qdot) - arm.Vm(q, qdot)) * d.qdot + arm.G(d.q) - arm.G(q);
      const double bound = c1 * ed.norm() + gamma1 * tanh_of(s * e).norm();
      worst = std::max(worst, res.norm() / bound);
    }
    // The constants are exact to ~1e-9 here (model_constants_test): 1e-6 covers them and round-off.
    RecordProperty(std::string("worst_ratio_sigma_") + sigma, std::to_string(worst));
    EXPECT_LE(worst, 1.0 + 1e-6) << "sigma " << sigma;
    EXPECT_GT(worst, 0.05) << "sigma " << sigma;  // the samples reach a sizeable part of the bound
  }
}

TEST(RunCli, WarnsWhenAConditionFailsButRuns) {
  const std::string dir = ::testing::TempDir();
  const std::string err = dir + "/run-warn.txt";
  const int status =
      std::system((std::string(ARMCTL_BINARY) + " run " + kPaper +
                   " --set simulation.duration=0.2 --quiet --out " + dir + "/run-paper 2> " + err)
                      .c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  const std::string text = read_text(err);
  EXPECT_NE(text.find("warning: outside the paper's guarantees, fails"), std::string::npos) << text;
  EXPECT_EQ(text.find("quick"), std::string::npos) << text;  // 2 joints: the full estimate
  EXPECT_NE(text.find("(18) torque_bound joint 1"), std::string::npos) << text;
  std::ifstream summary(dir + "/run-paper/summary.json");
  EXPECT_TRUE(summary.good());

  const int ok =
      std::system((std::string(ARMCTL_BINARY) + " run " + kAdmissible +
                   " --set simulation.duration=0.01 --quiet --out " + dir + "/run-adm 2> " + err)
                      .c_str());
  ASSERT_TRUE(WIFEXITED(ok));
  EXPECT_EQ(WEXITSTATUS(ok), 0);
  EXPECT_EQ(read_text(err).find("warning"), std::string::npos) << read_text(err);
}

// Catches: a 3+ joint run warning from an estimate other than `check --quick`'s (the full one, or
// budgets that differ between the two), a warning that does not say it is the quick one, and a
// --quick flag that is not wired (its JSON must show no refinement anywhere).
TEST(RunCli, SevenJointWarningIsTheQuickEstimate) {
  const std::string dir = ::testing::TempDir();
  const std::string scen = kSrc + "/scenarios/panda-paper-tuned.yaml";
  const std::string err = dir + "/run-panda-warn.txt";
  const int status =
      std::system(("ARMCTL_CACHE_DIR=off " + std::string(ARMCTL_BINARY) + " run " + scen +
                   " --set simulation.duration=0.05 --quiet --out " + dir + "/run-panda 2> " + err)
                      .c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  const io::Scenario sc = io::load_scenario(scen, {"simulation.duration=0.05"});
  const std::string fails =
      analysis::failure_summary(app::check_scenario(sc, analysis::quick_options(sc.robot->dof())));
  ASSERT_FALSE(fails.empty());
  EXPECT_EQ(read_text(err),
            "armctl: warning: outside the paper's guarantees by a quick estimate, "
            "fails " +
                fails + " (the full estimate: armctl check)\n");
  const std::string json = dir + "/panda-quick.json";
  EXPECT_EQ(run_cli("check " + scen + " --set simulation.duration=0.05 --quick --json " + json), 1);
  const Json est = read_json(json)["constants"]["estimation"];
  ASSERT_FALSE(est.empty());
  for (const auto& [name, e] : est.items()) EXPECT_EQ(e["refined_starts"], 0) << name;
}

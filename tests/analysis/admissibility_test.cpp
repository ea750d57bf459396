// armctl check: conditions (16)-(19) on built scenarios and the printed one, JSON format, exit codes.
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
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
  const app::WarningReport w =
      app::warning_report(io::load_scenario(kPaper, {"simulation.duration=0.2"}), "");
  EXPECT_FALSE(w.fallback);  // far from every edge: the 16 x 16 grid of warning_options
  EXPECT_NE(w.estimate.find("an estimate from 256 q samples"), std::string::npos) << w.estimate;
  EXPECT_EQ(text, "armctl: warning: outside the paper's guarantees by " + w.estimate + ", fails " +
                      analysis::failure_summary(w.report) + " (the full estimate: armctl check)\n");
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

// Catches: a 3+ joint run warning from an estimate other than app::warning_report's, a warning
// that does not say from how many samples it is, and a --quick flag that is not wired (its JSON
// must show no refinement anywhere).
TEST(RunCli, SevenJointWarningIsTheWarningsEstimate) {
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
  const app::WarningReport w = app::warning_report(sc, "");
  const std::string fails = analysis::failure_summary(w.report);
  ASSERT_FALSE(fails.empty());
  EXPECT_NE(w.estimate.find(w.fallback ? "512 q samples" : "128 q samples"), std::string::npos)
      << w.estimate;
  EXPECT_EQ(read_text(err), "armctl: warning: outside the paper's guarantees by " + w.estimate +
                                ", fails " + fails + " (the full estimate: armctl check)\n");
  const std::string json = dir + "/panda-quick.json";
  EXPECT_EQ(run_cli("check " + scen + " --set simulation.duration=0.05 --quick --json " + json), 1);
  const Json est = read_json(json)["constants"]["estimation"];
  ASSERT_FALSE(est.empty());
  for (const auto& [name, e] : est.items()) EXPECT_EQ(e["refined_starts"], 0) << name;
}

namespace {

// Every condition's verdict of a against b, as "label: pass/FAIL vs pass/FAIL" lines (empty: equal).
std::string verdict_differences(const analysis::AdmissibilityReport& a,
                                const analysis::AdmissibilityReport& b) {
  std::string out;
  if (a.conditions.size() != b.conditions.size()) return "different condition lists";
  for (std::size_t i = 0; i < a.conditions.size(); ++i)
    if (a.conditions[i].pass != b.conditions[i].pass)
      out += a.conditions[i].equation + " " + a.conditions[i].name + "\n";
  return out;
}

}  // namespace

// Catches: a cheap estimate of run's warning whose verdicts differ from check's on the 2-link arm
// (closed form) and the 2-link URDF arm (serial chain): e.g. a constant, sup|G_i| or a trajectory
// bound of the cheap path scaled so that a condition flips, or budgets so coarse that the grid
// misses the extremum. The cheap report is taken before its fallback, and none of these scenarios
// is near an edge (warning_slack: 1 %), so the fallback cannot mask a difference. The last two
// cases put (16) 3 % above sup|G_i| on both arms, where a cheap sup|G_i| 3 % too high (or a
// Yd row norm, through (18) with tau_max just above its value) changes a verdict.
TEST(WarningEstimate, VerdictsEqualChecksOnTheTwoLinkAndUrdfArms) {
  auto near_gravity = [](const std::string& file) {
    const io::Scenario sc = io::load_scenario(kSrc + "/scenarios/" + file);
    const Vec g = app::check_scenario(sc).gravity_sup * 1.03;
    return std::vector<std::string>{fmt::format("limits.tau_max=[{:.17g}, {:.17g}]", g(0), g(1))};
  };
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"paper.yaml", {}},
      {"paper-zero-error.yaml", {}},
      {"paper-tuned.yaml", {}},
      {"admissible-example.yaml", {}},
      {"urdf-two-link-paper.yaml", {}},
      {"paper.yaml", near_gravity("paper.yaml")},
      {"urdf-two-link-paper.yaml", near_gravity("urdf-two-link-paper.yaml")}};
  for (const auto& [file, set] : cases) {
    const io::Scenario sc = io::load_scenario(kSrc + "/scenarios/" + file, set);
    const app::WarningReport w = app::warning_report(sc, "", {}, false);
    const analysis::AdmissibilityReport full = app::check_scenario(sc);
    EXPECT_FALSE(w.near_edge) << file;
    EXPECT_EQ(verdict_differences(w.report, full), "") << file;
    EXPECT_LT(w.report.constants.kC2.samples, full.constants.kC2.samples) << file;  // cheaper
  }
}

// Catches: a fallback that does not happen near an edge. (16) of joint 1 with tau_max 1.005
// sup|G_1|, within the 1 % slack of 2 joints, must send the warning to check's own estimate (2
// joints: the full one).
TEST(WarningEstimate, NearAnEdgeTheWarningTakesChecksEstimate) {
  const io::Scenario sc0 = io::load_scenario(kPaper);
  const double g1 = app::check_scenario(sc0).gravity_sup(0);
  const io::Scenario sc =
      io::load_scenario(kPaper, {fmt::format("limits.tau_max=[{:.17g}, 35]", 1.005 * g1)});
  const app::WarningReport w = app::warning_report(sc, "");
  EXPECT_TRUE(w.near_edge);
  EXPECT_TRUE(w.fallback);
  const analysis::AdmissibilityReport full = app::check_scenario(sc);
  EXPECT_EQ(w.report.constants.kC2.value, full.constants.kC2.value);
  EXPECT_EQ(analysis::failure_summary(w.report), analysis::failure_summary(full));
  EXPECT_NE(w.estimate.find("2304 q samples"), std::string::npos) << w.estimate;
}

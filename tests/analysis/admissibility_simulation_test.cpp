// Condition (18) against simulation: scenarios that satisfy (18), with the premises of the bound
// (17) (theta_max >= |theta|, e(0) = e'(0) = 0), never command a torque above tau_max.
// Randomised (fixed seed) over trajectories, gains, Gamma and theta_hat(0); tau_max is set 5 % above
// the (18) bound. (19) is not imposed: scenarios satisfying it need gains of ~1e5 (see
// scenarios/admissible-example.yaml) and are too stiff for a fast test; so this also tests whether
// the (17) bound on ||theta_hat(t)|| holds outside (19) on these runs.
// Catches: a (18) bound that forgets kv + kp, uses the wrong row or norm of Yd, under-estimates
// sup_t ||Yd_i|| or ||theta_hat||_M.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "armctl/app/check.hpp"
#include "armctl/app/run.hpp"
#include "armctl/io/scenario.hpp"

using namespace armctl;

namespace {

double u(std::mt19937& rng, double a, double b) {
  return std::uniform_real_distribution<double>(a, b)(rng);
}

YAML::Node random_scenario(std::mt19937& rng, const std::vector<double>& tau_max) {
  YAML::Node doc =
      YAML::LoadFile(std::string(ARMCTL_SOURCE_DIR) + "/scenarios/paper-zero-error.yaml");
  const double theta[5] = {5.0 / 12 + 1.25, 2.5, 2.5 + 5 + 10.0 / 12, 10, 2.5};  // Table I arm
  std::vector<double> off = {u(rng, -1.5, 1.5), u(rng, -1.5, 1.5)};
  YAML::Node t(YAML::NodeType::Map);
  t["type"] = "cosine";
  t["offset"] = off;
  t["amplitude"] = std::vector<double>{u(rng, 0.05, 0.5), u(rng, -0.5, 0.5)};
  t["omega"] = std::vector<double>{u(rng, 0.3, 1.5), u(rng, 0.3, 1.5)};
  doc["trajectory"] = t;
  YAML::Node c = doc["controller"];
  c["Kp"] = std::vector<double>{u(rng, 20, 150), u(rng, 20, 150)};
  c["Kv"] = std::vector<double>{u(rng, 5, 50), u(rng, 5, 50)};
  c["A"] = std::vector<double>{u(rng, 5, 30), u(rng, 5, 30)};
  c["B"] = std::vector<double>{u(rng, 5, 30), u(rng, 5, 30)};
  c["sigma"] = u(rng, 1, 30);
  c["xi"] = u(rng, 0.01, 0.1);
  std::vector<double> gamma, tmax, th0;
  for (double th : theta) {
    gamma.push_back(u(rng, 0.5, 5));
    tmax.push_back(th * u(rng, 1.05, 1.5));
    th0.push_back(tmax.back() * u(rng, 0, 1));
  }
  c["Gamma"] = gamma;
  c["theta_hat0"] = th0;
  doc["limits"]["tau_max"] = tau_max;
  doc["limits"]["theta_max"] = tmax;
  doc["initial"].remove("q_deg");
  doc["initial"]["q"] = off;  // qd(0) = offset: e(0) = 0, and qd'(0) = 0 = q'(0)
  doc["simulation"]["duration"] = 2.0;
  doc["simulation"]["rtol"] = 1e-7;
  doc["simulation"]["atol"] = 1e-9;
  doc["simulation"]["settle_after"] = 1.0;
  return doc;
}

}  // namespace

TEST(AdmissibilitySimulation, Condition18MeansNoSaturation) {
  std::mt19937 rng(20240604);
  int checked = 0;
  for (int k = 0; k < 10; ++k) {
    std::mt19937 rng_copy = rng;
    // The (18) bound does not depend on tau_max: read it with a huge limit, then set tau_max above it.
    const io::Scenario probe = io::build_scenario(random_scenario(rng, {1e6, 1e6}), "probe");
    const auto pr = app::check_scenario(probe);
    std::vector<double> tau_max;
    for (const auto& c : pr.conditions)
      if (c.name == "torque_bound") tau_max.push_back(1.05 * c.value);
    ASSERT_EQ(tau_max.size(), 2u);
    const io::Scenario sc = io::build_scenario(random_scenario(rng_copy, tau_max), "run");
    const auto r = app::check_scenario(sc);
    for (const auto& c : r.conditions) {
      if (c.equation == "(16)" || c.equation == "(17)" || c.equation == "(18)") {
        ASSERT_TRUE(c.pass) << "run " << k << ": " << c.name;
      }
    }

    const io::RunResult run = app::run_scenario(sc);
    ASSERT_EQ(run.log.status, simulation::Status::ok) << "run " << k << ": " << run.log.message;
    const double theta_hat_M = r.derived["theta_hat_M"].get<double>();
    const int th_col = run.log.col_channel("theta_hat");
    ASSERT_GE(th_col, 0);
    double peak_ratio = 0, peak_theta = 0;
    for (std::size_t row = 0; row < run.log.rows(); ++row) {
      for (int i = 0; i < 2; ++i)
        peak_ratio =
            std::max(peak_ratio, std::abs(run.log.at(row, run.log.col_tau_cmd(i))) / tau_max[i]);
      double s = 0;
      for (int p = 0; p < 5; ++p) s += std::pow(run.log.at(row, th_col + p), 2);
      peak_theta = std::max(peak_theta, std::sqrt(s));
    }
    EXPECT_LE(peak_ratio, 1.0) << "run " << k << ": |tau_cmd| / tau_max";
    EXPECT_LE(peak_theta, theta_hat_M) << "run " << k << ": ||theta_hat(t)|| vs (17)";
    RecordProperty("run" + std::to_string(k),
                   std::to_string(peak_ratio) + " " + std::to_string(peak_theta / theta_hat_M));
    ++checked;
    rng = rng_copy;
  }
  EXPECT_EQ(checked, 10);
}

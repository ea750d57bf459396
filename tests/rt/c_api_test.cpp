// The C interface: error codes and messages instead of exceptions, and the same torques as the
// C++ rt::Controller it wraps.
#include "armctl/c_api.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "armctl/rt/controller.hpp"
#include "scenario_fixture.hpp"
#include "test_support.hpp"

using namespace armctl;

// Catches a C wrapper that reorders or drops overrides, or passes the wrong arrays: it must give
// the C++ controller's torques and signals exactly.
TEST(CApi, StepsLikeTheCppController) {
  const std::string path = fixture::scenario_path("paper.yaml");
  const char* sets[] = {"controller.Kp=[200,30]"};
  armctl_controller* c = nullptr;
  ASSERT_EQ(armctl_controller_create_from_file(path.c_str(), sets, 1, &c), ARMCTL_OK)
      << armctl_last_error();
  ASSERT_EQ(armctl_controller_dof(c), 2);
  EXPECT_EQ(armctl_controller_admissible(c), 0);
  auto cpp = rt::Controller::from_scenario(io::load_scenario(path, {sets[0]}));
  double q[2] = {-M_PI / 2, M_PI / 6}, tau[2];
  Vec qv = Eigen::Map<Vec>(q, 2), tv(2);
  ASSERT_EQ(armctl_controller_reset(c, 0.0, q), 0u);
  cpp.reset(0.0, qv);
  for (int k = 0; k < 200; ++k) {
    q[0] += 1e-3;
    qv(0) = q[0];
    const uint32_t s = armctl_controller_step(c, k * 1e-3, q, tau);
    const rt::Status sc = cpp.step(k * 1e-3, qv, tv);
    ASSERT_EQ(s, sc.flags);
    ASSERT_EQ(tau[0], tv(0));
    ASSERT_EQ(tau[1], tv(1));
  }
  double sig[16];
  const int m = armctl_controller_signals(c, sig, 16);
  ASSERT_EQ(m, 7);  // theta_hat (5) and vartheta (2)
  for (int i = 0; i < m; ++i) EXPECT_EQ(sig[i], cpp.signals()(i));
  EXPECT_EQ(armctl_controller_signals(c, nullptr, 0), 7);
  q[1] = NAN;
  EXPECT_TRUE(armctl_controller_step(c, 1.0, q, tau) & ARMCTL_STATUS_HELD_NONFINITE_INPUT);
  EXPECT_EQ(tau[0], tv(0));  // held
  armctl_controller_destroy(c);
}

// Catches exceptions crossing the C boundary and messages that do not name the file and key.
TEST(CApi, BadInputGivesACodeAndAMessageNamingTheKey) {
  armctl_controller* c = nullptr;
  EXPECT_EQ(armctl_controller_create_from_file("/nonexistent/x.yaml", nullptr, 0, &c),
            ARMCTL_ERROR_INPUT);
  EXPECT_NE(std::string(armctl_last_error()).find("/nonexistent/x.yaml"), std::string::npos);
  EXPECT_EQ(c, nullptr);

  YAML::Node doc = fixture::paper_doc();
  doc["controller"]["Kp"] = std::vector<double>{1, 2, 3};
  const std::string yaml = YAML::Dump(doc);
  EXPECT_EQ(armctl_controller_create_from_string(yaml.c_str(), "inline.yaml", &c),
            ARMCTL_ERROR_INPUT);
  const std::string msg = armctl_last_error();
  EXPECT_NE(msg.find("inline.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("controller.Kp"), std::string::npos) << msg;
  EXPECT_EQ(armctl_controller_create_from_string("a: [1, 2", nullptr, &c), ARMCTL_ERROR_INPUT);
  EXPECT_EQ(armctl_controller_create_from_string(nullptr, nullptr, &c), ARMCTL_ERROR_ARGUMENT);
  EXPECT_EQ(armctl_controller_create_from_file("x", nullptr, 0, nullptr), ARMCTL_ERROR_ARGUMENT);
  EXPECT_EQ(c, nullptr);
  EXPECT_EQ(armctl_controller_step(nullptr, 0.0, nullptr, nullptr),
            (uint32_t)ARMCTL_STATUS_HELD_ARGUMENT);
  EXPECT_EQ(armctl_controller_dof(nullptr), 0);
  armctl_controller_destroy(nullptr);
  EXPECT_STREQ(armctl_version(), "0.2.0");
}

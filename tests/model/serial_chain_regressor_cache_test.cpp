// SerialChain::Y reuses the Y of the last Y_and_Y_dot on the same workspace when asked at the
// same (q, qdot, qddot) (the controller's logged signals right after its update). Catches a cache
// that returns another Y than a fresh pass would (beyond round-off) and a stale cache (a Y of
// other inputs).
#include <gtest/gtest.h>
#include <algorithm>
#include <cstdio>

#include "urdf_models.hpp"

namespace {

using namespace armctl;

TEST(SerialChainRegressorCache, ReusedYAgreesWithAFreshPass) {
  double worst = 0.0;
  for (const auto& file : test::model_files()) {
    for (auto kind : {model::ParameterSetKind::base, model::ParameterSetKind::full}) {
      const auto arm = test::load_model(file, kind);
      test::ChainStates states(arm->description(), 11);
      const auto warm = arm->make_data(), fresh = arm->make_data();
      for (int k = 0; k < 20; ++k) {
        const auto s = states.next();
        Regressor Y, Yd, Y_reused, Y_fresh;
        arm->Y_and_Y_dot(s.q, s.qdot, s.qddot, s.qdddot, *warm, Y, Yd);
        arm->Y(s.q, s.qdot, s.qddot, *warm, Y_reused);
        arm->Y(s.q, s.qdot, s.qddot, *fresh, Y_fresh);
        // Exact: the logs of URDF scenarios must not change by reusing it.
        // The reuse is exactly the update's Y; against a fresh double pass it agrees to
        // round-off: the dual pass's value part is the same expressions, but Eigen evaluates the
        // double 3x3 products in another order (observed: bit-identical on the planar arms, a few
        // ulps on the Puma and Panda). 1e-14 of the largest entry is ~50 ulps; a wrong or stale
        // entry is off by O(1).
        ASSERT_EQ(Y_reused, Y) << file;
        ASSERT_LE(test::scaled_error(Y_reused, Y_fresh), 1e-14) << file;
        worst = std::max(worst, test::scaled_error(Y_reused, Y_fresh));
      }
    }
  }
  std::printf("largest scaled difference of a reused Y from a fresh pass: %.3g\n", worst);
}

TEST(SerialChainRegressorCache, OtherInputsAreNotServedFromTheCache) {
  for (const auto& file : test::model_files()) {
    const auto arm = test::load_model(file);
    test::ChainStates states(arm->description(), 12);
    const auto d = arm->make_data(), fresh = arm->make_data();
    const auto s = states.next();
    Regressor Y, Yd;
    arm->Y_and_Y_dot(s.q, s.qdot, s.qddot, s.qdddot, *d, Y, Yd);
    // Each argument changed alone (the last joint: a key that compares only a prefix fails).
    const int last = arm->dof() - 1;
    for (int which = 0; which < 3; ++which) {
      Vec q = s.q, qdot = s.qdot, qddot = s.qddot;
      (which == 0 ? q : which == 1 ? qdot : qddot)(last) += 0.25;
      Regressor a, b;
      arm->Y(q, qdot, qddot, *d, a);
      arm->Y(q, qdot, qddot, *fresh, b);
      EXPECT_EQ(a, b) << file << " argument " << which;
      EXPECT_NE(a, Y) << file << " argument " << which;
    }
  }
}

}  // namespace

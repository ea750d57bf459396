// The workspace forms of SerialChain touch no heap once make_data() has run (controllers call Y,
// Y_dot and the plant calls forward_dynamics every step). Catches a dynamic-size temporary (a
// MatrixXd, a std::vector) slipped into the recursion, the base-parameter selection or Vm.
#include <gtest/gtest.h>

#include "malloc_counter.hpp"
#include "urdf_models.hpp"

namespace {

using namespace armctl;

TEST(SerialChainNoAllocation, WorkspaceFormsAllocateNothing) {
  for (const auto& file : test::model_files()) {
    for (auto kind : {model::ParameterSetKind::base, model::ParameterSetKind::full}) {
      const auto arm = test::load_model(file, kind);
      const auto d = arm->make_data();
      test::ChainStates states(arm->description(), 3);
      const auto s = states.next();
      Regressor Y, Yd, Ysl;
      Mat M, V;
      Vec g, qddot;
      // Outputs sized once (their storage is inline anyway).
      arm->Y(s.q, s.qdot, s.qddot, *d, Y);
      const long before = allocations.load();
      for (int k = 0; k < 10; ++k) {
        arm->Y(s.q, s.qdot, s.qddot, *d, Y);
        arm->Y_dot(s.q, s.qdot, s.qddot, s.qdddot, *d, Yd);
        arm->Y_and_Y_dot(s.q, s.qdot, s.qddot, s.qdddot, *d, Y, Yd);
        arm->Y_sl(s.q, s.qdot, s.qddot, s.qdddot, *d, Ysl);
        arm->M(s.q, *d, M);
        arm->Vm(s.q, s.qdot, *d, V);
        arm->G(s.q, *d, g);
        arm->forward_dynamics(s.q, s.qdot, s.qddot, *d, qddot);
      }
      EXPECT_EQ(allocations.load() - before, 0) << file;
    }
  }
}

}  // namespace

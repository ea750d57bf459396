// The workspace forms of SerialChain touch no heap once make_data() has run (controllers call Y,
// Y_dot and the plant calls forward_dynamics, or its arrays form, every step). Catches a dynamic-size temporary (a
// MatrixXd, a std::vector) slipped into the recursion, the base-parameter selection, Vm or the
// articulated-body passes (their workspace lives in the data object).
#include <gtest/gtest.h>

#include "malloc_counter.hpp"
#include "urdf_models.hpp"

namespace {

using namespace armctl;

// Every arm of models/, and the test arm with prismatic joints, friction and armature (every branch
// of the articulated-body passes and of the friction terms).
std::shared_ptr<const model::SerialChain> arm_of(const std::string& file,
                                                 model::ParameterSetKind kind) {
  if (file != "prismatic") return test::load_model(file, kind);
  auto c = model::parse_urdf(test::prismatic_arm_urdf(), "prismatic test arm");
  model::set_armature(c, Eigen::VectorXd::Constant(c.dof(), 0.01), "armature");
  return std::make_shared<model::SerialChain>(c, kind);
}

TEST(SerialChainNoAllocation, WorkspaceFormsAllocateNothing) {
  auto files = test::model_files();
  files.push_back("prismatic");
  for (const auto& file : files) {
    for (auto kind : {model::ParameterSetKind::base, model::ParameterSetKind::full}) {
      const auto arm = arm_of(file, kind);
      const auto d = arm->make_data();
      test::ChainStates states(arm->description(), 3);
      const auto s = states.next();
      Regressor Y, Yd, Ysl;
      Mat M, V;
      Vec g, qddot;
      double out[7];  // the plant's arrays form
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
        arm->forward_dynamics_arrays(s.q.data(), s.qdot.data(), s.qddot.data(), *d, out);
      }
      EXPECT_EQ(allocations.load() - before, 0) << file;
    }
  }
}

}  // namespace

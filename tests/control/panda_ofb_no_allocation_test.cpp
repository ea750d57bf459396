// The paper's controller on the 7-joint Panda (models/panda.urdf, 43 base parameters): update()
// and signals() touch no heap after make_data(), as on the 2-link arm (bounded_adaptive_ofb_test).
// Catches a dynamic-size temporary in the serial chain's regressor pass, its base-column map or the
// regressor cache that only shows at 7 joints / 43 parameters (sizes the 2-link test never reaches).
#include <gtest/gtest.h>

#include "armctl/control/bounded_adaptive_ofb.hpp"
#include "armctl/model/serial_chain.hpp"
#include "armctl/model/urdf_loader.hpp"
#include "armctl/trajectory/cosine.hpp"

#include "malloc_counter.hpp"

using namespace armctl;

TEST(PandaBoundedAdaptiveOFB, UpdateAndSignalsDoNotAllocate) {
  const auto arm = std::make_shared<model::SerialChain>(
      model::load_urdf(std::string(ARMCTL_SOURCE_DIR) + "/models/panda.urdf"));
  ASSERT_EQ(arm->dof(), 7);
  ASSERT_EQ(arm->num_params(), 43);
  Vec offset(7), amplitude = Vec::Constant(7, 0.3), omega = Vec::Constant(7, 1.26);
  offset << 0.0, -0.5, 0.0, -2.0, 0.0, 1.6, 0.8;
  const auto qd = std::make_shared<trajectory::Cosine>(offset, amplitude, omega);
  control::BoundedAdaptiveOFBGains g;
  g.Kp = Vec::Constant(7, 10.0), g.Kv = Vec::Constant(7, 5.0);
  g.A = Vec::Constant(7, 50.0), g.B = Vec::Constant(7, 50.0);
  g.Gamma = ParamVec::Constant(43, 0.01), g.theta_hat0 = arm->theta();
  g.sigma = 20.0;
  const control::BoundedAdaptiveOFB c(arm, qd, g, Vec::Constant(7, 87.0));
  control::ControllerData d = c.make_data();
  Vec q = offset;
  c.reset(0.0, q, d);
  SignalVec sig;
  c.update(0.0, q, d);  // warm-up outside the counted region
  c.signals(0.0, q, d.s, *d.model_data, sig);
  const long before = allocations.load();
  for (int k = 1; k <= 200; ++k) {
    q(3) += 1e-4;
    const double t = k * 1e-3;
    c.update(t, q, d);
    c.signals(t, q, d.s, *d.model_data, sig);
  }
  EXPECT_EQ(allocations.load() - before, 0);
  EXPECT_TRUE(d.tau.allFinite());
  EXPECT_EQ(sig.size(), 43 + 7);
}

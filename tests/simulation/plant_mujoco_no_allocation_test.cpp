// The MuJoCo plant's step() touches no heap after make_data(), with every effect on: friction
// (the passive-force hook), a payload switched on mid-run (the second mjModel), and a
// disturbance. Catches a temporary Eigen vector in the friction hook or a per-step mjData.
#include <gtest/gtest.h>

#include <string>

#include "armctl/simulation/plant_mujoco.hpp"

#include "malloc_counter.hpp"

using namespace armctl;

TEST(MujocoPlantNoAllocation, StepWithFrictionPayloadAndDisturbanceDoesNotAllocate) {
  simulation::PlantEffects fx;
  fx.friction.viscous = Vec::Constant(7, 2.0);
  fx.friction.coulomb = Vec::Constant(7, 0.5);
  fx.disturbance.type = simulation::Disturbance::Type::sine;
  fx.disturbance.amplitude = Vec::Constant(7, 0.1);
  model::Payload p;
  p.mass = 1.0;
  p.com = Eigen::Vector3d(0.0, 0.0, 0.1);
  const std::vector<std::string> names{"panda_joint1", "panda_joint2", "panda_joint3",
                                       "panda_joint4", "panda_joint5", "panda_joint6",
                                       "panda_joint7"};
  const simulation::MujocoPlant mj(std::string(ARMCTL_SOURCE_DIR) + "/models/panda.urdf", names,
                                   1e-4, 10, fx, "test", p, 0.05);
  auto d = mj.make_data();
  Vec q(7), tau = Vec::Constant(7, 1.0);
  q << 0.0, -0.5, 0.0, -2.0, 0.0, 1.6, 0.8;
  mj.reset(0.0, q, Vec::Zero(7), *d);
  ASSERT_TRUE(mj.step(0.0, 1e-3, tau, *d).empty());  // warm-up outside the counted region
  const long before = allocations.load();
  for (int k = 1; k <= 100; ++k)
    ASSERT_TRUE(mj.step(k * 1e-3, 1e-3, tau, *d).empty());  // attaches at 0.05 s
  EXPECT_EQ(allocations.load() - before, 0);
  EXPECT_TRUE(d->q.allFinite());
}

// The admissibility computations' stop request (ConstantsOptions::stop,
// TrajectoryBoundsOptions::stop): armctl check's long loops end with armctl::Interrupted.
#include <atomic>

#include <gtest/gtest.h>

#include "armctl/analysis/admissibility.hpp"
#include "armctl/error.hpp"
#include "scenario_fixture.hpp"

using namespace armctl;

// Bug caught: the model-constant sampling, its refinement or the trajectory sampling not looking
// at the flag (Ctrl-C in Python's check() would wait for the whole computation), or an unset flag
// changing the numbers.
TEST(AnalysisStop, SetFlagInterruptsUnsetFlagChangesNothing) {
  const auto sc = fixture::build_with(fixture::paper_doc("paper.yaml"), {});
  std::atomic<bool> set{true}, unset{false};
  analysis::ConstantsOptions c;
  c.stop = &set;
  EXPECT_THROW(analysis::model_constants(*sc.robot, c), Interrupted);
  EXPECT_THROW(analysis::gravity_component_sup(*sc.robot, c), Interrupted);
  analysis::TrajectoryBoundsOptions t;
  t.stop = &set;
  EXPECT_THROW(analysis::trajectory_bounds(*sc.trajectory, *sc.robot, 0.0, 20.0, t), Interrupted);

  c.stop = &unset;
  t.stop = &unset;
  const auto with = analysis::model_constants(*sc.robot, c);
  const auto without = analysis::model_constants(*sc.robot);
  EXPECT_EQ(with.kC2.value, without.kC2.value);
  EXPECT_EQ(with.lambda_min_M.value, without.lambda_min_M.value);
  EXPECT_EQ(analysis::trajectory_bounds(*sc.trajectory, *sc.robot, 0.0, 20.0, t).Yd_row_max,
            analysis::trajectory_bounds(*sc.trajectory, *sc.robot, 0.0, 20.0).Yd_row_max);
}

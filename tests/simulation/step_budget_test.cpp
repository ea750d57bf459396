// simulation.max_steps bounds the whole run's solver steps (bug: odeint's checker restarted at
// every log instant, so a stiff run took 42 M steps against a budget of 5 M and ended "ok").
#include <gtest/gtest.h>

#include "armctl/app/run.hpp"
#include "scenario_fixture.hpp"

using armctl::fixture::build_with;
using armctl::fixture::paper_doc;

namespace {
armctl::io::RunResult run_with(const std::vector<std::string>& sets) {
  const auto sc = build_with(paper_doc(), sets);
  return armctl::app::run_scenario(sc);
}
}  // namespace

TEST(StepBudget, Dopri5BudgetIsForTheWholeRun) {
  // The paper's run takes over 1000 solver steps in 2 s, but only a few per 1 ms log interval
  // (2000 intervals): a per-interval budget of 500 never triggers, a whole-run one must.
  const auto free_run = run_with({"simulation.duration=2"});
  ASSERT_EQ(free_run.log.status, armctl::simulation::Status::ok);
  ASSERT_GT(free_run.stats.steps, 1000);
  const auto r = run_with({"simulation.duration=2", "simulation.max_steps=500"});
  EXPECT_EQ(r.log.status, armctl::simulation::Status::diverged);
  EXPECT_NE(r.log.message.find("simulation.max_steps = 500"), std::string::npos) << r.log.message;
  EXPECT_GT(r.stats.steps, 250);  // it stopped at the budget, not at once
  EXPECT_LE(r.stats.steps, 501);
  EXPECT_LT(r.log.rows(), free_run.log.rows());
}

TEST(StepBudget, CvodeBudgetIsForTheWholeRun) {  // CVodeSetMaxNumSteps is per call, likewise
  const auto free_run = run_with({"simulation.duration=1", "simulation.integrator=cvode_bdf"});
  ASSERT_EQ(free_run.log.status, armctl::simulation::Status::ok);
  const long budget = free_run.stats.steps / 2;
  ASSERT_GT(budget, 10);
  const auto r = run_with({"simulation.duration=1", "simulation.integrator=cvode_bdf",
                           "simulation.max_steps=" + std::to_string(budget)});
  EXPECT_EQ(r.log.status, armctl::simulation::Status::diverged);
  EXPECT_NE(r.log.message.find("simulation.max_steps"), std::string::npos) << r.log.message;
  EXPECT_LE(r.stats.steps, budget + 1);
}

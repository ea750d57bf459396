// The simulator's cooperative stop (simulation::StopFlag): a flag set while the loop runs ends the
// run with armctl::Interrupted at the next control sample or accepted solver step, without end().
#include <atomic>
#include <string>

#include <gtest/gtest.h>

#include "armctl/error.hpp"
#include "armctl/simulation/simulator.hpp"
#include "scenario_fixture.hpp"

using namespace armctl;

namespace {

// Sets the flag when row number `at` (from 1) arrives; counts the rows and the end() calls.
class StopAtRow final : public simulation::LogSink {
 public:
  StopAtRow(std::atomic<bool>& flag, std::size_t at) : flag_(flag), at_(at) {}
  void begin(const simulation::LogLayout&, std::size_t) override {}
  void row(const double*) override {
    if (++rows == at_) flag_ = true;
  }
  void end(const simulation::LogEnd&) override { ++ends; }
  std::size_t rows = 0;
  int ends = 0;

 private:
  std::atomic<bool>& flag_;
  std::size_t at_;
};

struct Stopped {
  std::size_t rows = 0;
  int ends = 0;
  std::string message;  // empty: the run was not interrupted
};

// The paper's loop (20 s: 20001 rows if nothing stops it) with the flag set at row `at`
// (0: set before the run).
Stopped run_stopping_at(const std::vector<std::string>& sets, std::size_t at) {
  const auto sc = fixture::build_with(fixture::paper_doc("paper-zero-error.yaml"), sets);
  std::atomic<bool> flag{at == 0};
  StopAtRow sink(flag, at);
  Stopped out;
  try {
    simulation::simulate_into(*sc.robot, *sc.controller, *sc.trajectory, sc.initial, sc.simulation,
                              sc.sensor, sink, nullptr, &flag);
  } catch (const Interrupted& e) {
    out.message = e.what();
  }
  out.rows = sink.rows;
  out.ends = sink.ends;
  return out;
}

}  // namespace

// Bug caught: the sampled loop not polling the flag at every sample (a poll only at the start or
// the end, or every N samples): the row after the one that set it must not be logged.
TEST(SimulatorStop, SampledModeStopsAtTheNextSample) {
  const Stopped s = run_stopping_at({"simulation.mode=sampled"}, 100);
  EXPECT_EQ(s.rows, 100u);  // rows at t = 0 .. 0.099 s; the sample at 0.1 s polls first
  EXPECT_EQ(s.ends, 0);     // an interrupted run is not a finished log
  EXPECT_NE(s.message.find("interrupted at t = 0.1 s"), std::string::npos) << s.message;
}

// Bug caught: the continuous loop polling only between log instants or not at all, for either
// solver. CVODE's steps are at most log_dt (1 ms) long, so it stops within one row; dopri5's
// accepted steps on this loop at rtol 1e-8 are far below the 10 ms (10 rows) allowed here.
TEST(SimulatorStop, ContinuousModeStopsAtTheNextAcceptedStep) {
  for (const char* integrator : {"dopri5", "cvode_bdf"}) {
    SCOPED_TRACE(integrator);
    const Stopped s = run_stopping_at({std::string("simulation.integrator=") + integrator}, 100);
    EXPECT_GE(s.rows, 100u);
    EXPECT_LE(s.rows, std::string(integrator) == "cvode_bdf" ? 102u : 110u);
    EXPECT_EQ(s.ends, 0);
    EXPECT_NE(s.message.find("interrupted at t = "), std::string::npos) << s.message;
  }
}

// Bug caught: a flag already set when the run starts being ignored until the first log instant
// or cleared by the simulator (a caller's stop request must not be lost).
TEST(SimulatorStop, FlagSetBeforeTheRunStopsItAtOnce) {
  for (const char* mode : {"simulation.mode=sampled", "simulation.integrator=dopri5",
                           "simulation.integrator=cvode_bdf"}) {
    SCOPED_TRACE(mode);
    const Stopped s = run_stopping_at({mode}, 0);
    EXPECT_LE(s.rows, 1u);  // CVODE logs t0 before its first step
    EXPECT_FALSE(s.message.empty());
  }
}

// The sampled loop's compile-time 2-link form against its general form, and the in-memory log's
// row store against rows handed over one by one: the same bits, the same end of the run.
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "armctl/simulation/plant.hpp"
#include "armctl/simulation/simulator.hpp"
#include "scenario_fixture.hpp"

using namespace armctl;

namespace {

using simulation::Log;

// 2 s of the tuned sampled loop with `sets` applied.
io::Scenario sampled(const std::vector<std::string>& sets) {
  std::vector<std::string> all{"simulation.duration=2"};
  all.insert(all.end(), sets.begin(), sets.end());
  return fixture::build_with(fixture::paper_doc("paper-tuned-sampled.yaml"), all);
}

// The scenario's plant, or the nominal arm as a plant (what simulate_into makes of it).
std::shared_ptr<const simulation::Plant> plant_of(const io::Scenario& sc) {
  if (sc.plant) return sc.plant;
  return std::make_shared<simulation::ArmctlPlant>(sc.robot, sc.simulation.substeps);
}

struct LoopRun {
  Log log;
  simulation::RunStats stats;
};

LoopRun fixed_form(const io::Scenario& sc) {
  LoopRun r;
  simulation::simulate_into(*plant_of(sc), *sc.controller, *sc.trajectory, sc.initial,
                            sc.simulation, sc.sensor, r.log, &r.stats);
  return r;
}

LoopRun general_form(const io::Scenario& sc) {
  LoopRun r;
  simulation::detail::simulate_into_general(*plant_of(sc), *sc.controller, *sc.trajectory,
                                            sc.initial, sc.simulation, sc.sensor, r.log, &r.stats);
  return r;
}

// Rows handed to the log through row() (a tee has no row store of its own).
LoopRun through_rows(const io::Scenario& sc) {
  LoopRun r;
  simulation::TeeSink tee({&r.log});
  simulation::simulate_into(*plant_of(sc), *sc.controller, *sc.trajectory, sc.initial,
                            sc.simulation, sc.sensor, tee, &r.stats);
  return r;
}

bool same_bits(const Vec& a, const Vec& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

// Every value, the columns, how the run ended and what it cost, bit for bit.
void expect_same_run(const LoopRun& a, const LoopRun& b) {
  ASSERT_EQ(a.log.columns(), b.log.columns());
  ASSERT_EQ(a.log.rows(), b.log.rows());
  const std::size_t values = a.log.rows() * static_cast<std::size_t>(a.log.width());
  EXPECT_EQ(std::memcmp(a.log.row_data(0), b.log.row_data(0), values * sizeof(double)), 0);
  EXPECT_EQ(a.log.status, b.log.status);
  EXPECT_EQ(a.log.message, b.log.message);
  EXPECT_EQ(a.log.t_failure, b.log.t_failure);
  const auto &ta = a.log.loop_torque, &tb = b.log.loop_torque;
  EXPECT_TRUE(same_bits(ta.peak_tau, tb.peak_tau));
  EXPECT_TRUE(same_bits(ta.peak_tau_cmd, tb.peak_tau_cmd));
  EXPECT_TRUE(same_bits(ta.saturated_time, tb.saturated_time));
  EXPECT_EQ(ta.time, tb.time);
  EXPECT_EQ(a.stats.rhs_evals, b.stats.rhs_evals);
  EXPECT_EQ(a.stats.steps, b.stats.steps);
  EXPECT_EQ(a.stats.rows, b.stats.rows);
}

// The cases: nominal, every plant effect, the sensor's effects, a sparse log, substeps, and two
// runs that diverge (|q'| over max_qdot, the second pushed by a disturbance).
const std::vector<std::vector<std::string>>& cases() {
  static const std::vector<std::vector<std::string>> c{
      {},
      {"simulation.substeps=3", "simulation.log_dt=0.007"},
      {"plant.friction={viscous: [10.62, 2.12], coulomb: [12.26, 2.45], t_start: 0.5}"},
      {"plant.payload={mass: 2, com: [0.5, 0, 0], link: 1, t_attach: 0.7}",
       "plant.torque_rate_max=[3000, 800]"},
      {"plant.disturbance={type: noise, amplitude: [5, 2], hold: 0.01, seed: 3}"},
      {"sensor.counts_per_rev=4096", "sensor.noise_std=1e-4", "sensor.delay_samples=2"},
      {"simulation.max_qdot=1.5"},
      {"plant.disturbance={type: step, amplitude: [40, -10], t_start: 0.3}",
       "simulation.max_qdot=2"},
  };
  return c;
}

}  // namespace

// Bug caught: the 2-link form of the loop (its unrolled checks, row, torque figures) differing
// from the general form in any value, in when and why it stops, or in what it counts.
TEST(SampledLoop, TwoLinkFormIsTheGeneralFormBitForBit) {
  int diverged = 0;
  for (const auto& sets : cases()) {
    SCOPED_TRACE(::testing::PrintToString(sets));
    const auto sc = sampled(sets);
    const LoopRun fixed = fixed_form(sc), general = general_form(sc);
    expect_same_run(fixed, general);
    diverged += fixed.log.status == simulation::Status::diverged;
  }
  EXPECT_EQ(diverged, 2);  // the last two cases end early, as they are meant to
}

// Bug caught: the simulator's appends into the log's row store differing from the rows the log
// itself appends in row() (a row cut short, a block misplaced, a row lost at a divergence).
TEST(SampledLoop, RowStoreIsRowsHandedOverOneByOne) {
  for (const auto& sets : cases()) {
    SCOPED_TRACE(::testing::PrintToString(sets));
    const auto sc = sampled(sets);
    expect_same_run(fixed_form(sc), through_rows(sc));
  }
}

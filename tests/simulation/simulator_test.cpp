// The closed-loop simulator: the paper's zero-error case, sampled vs continuous, solvers,
// saturation over random scenarios, divergence detection and sensor effects.
#include "armctl/simulation/simulator.hpp"

#include <random>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "armctl/app/run.hpp"
#include "armctl/error.hpp"
#include "scenario_fixture.hpp"

using namespace armctl;

namespace {

double max_abs_q_difference(const simulation::Log& a, const simulation::Log& b) {
  // Compares at a's instants, which must be instants of b too (b logs every 1 ms).
  double worst = 0;
  for (std::size_t r = 0; r < a.rows(); ++r) {
    const auto rb = static_cast<std::size_t>(std::lround(a.t(r) / 1e-3));
    EXPECT_NEAR(b.t(rb), a.t(r), 1e-12);
    for (int i = 0; i < a.dof(); ++i)
      worst = std::max(worst, std::abs(a.at(r, a.col_q(i)) - b.at(rb, b.col_q(i))));
  }
  return worst;
}

// A well-damped, never-saturating variant of the paper's loop (checked: peak |tau_cmd| 107 / 22
// N m): solver and sampling comparisons on the printed gains measure chatter, not convergence.
std::vector<std::string> benign(double duration) {
  return {"controller.sigma=5",
          "controller.Kp=[100,30]",
          "controller.Kv=[60,20]",
          "controller.A=[50,50]",
          "controller.B=[50,50]",
          "controller.theta_hat0=[1.6666666666666667,2.5,5.833333333333333,10,2.5]",
          "initial.q_deg=[-89,-91]",
          fmt::format("simulation.duration={}", duration)};
}

}  // namespace

// The acceptance test: from q(0) = qd(0) the paper's controller tracks within 1e-3 rad
// after 6 s. A measurement, not a tuned figure: it fails if model, controller or solver is wrong.
TEST(Simulator, PaperZeroErrorTracksWithinTheBand) {
  const auto sc = io::load_scenario(fixture::scenario_path("paper-zero-error.yaml"));
  const auto run = app::run_scenario(sc);
  ASSERT_EQ(run.log.status, simulation::Status::ok) << run.log.message;
  EXPECT_EQ(run.log.rows(), 20001u);
  for (const auto& j : run.metrics.joints) EXPECT_LE(j.max_abs_e_after, 1e-3);
  EXPECT_TRUE(run.metrics.within_band_after);
}

// Zero-order hold at rate_hz converges to the continuous loop as the rate grows.
TEST(Simulator, SampledConvergesToContinuousAsRateGrows) {
  const auto doc = fixture::paper_doc("paper-zero-error.yaml");
  const std::vector<std::string> common = benign(4.0);
  auto cont_sets = common;
  const auto cont = app::run_scenario(fixture::build_with(doc, cont_sets));
  ASSERT_EQ(cont.log.status, simulation::Status::ok);
  std::vector<double> diffs;
  for (double rate : {250.0, 1000.0, 4000.0}) {
    auto sets = common;
    sets.push_back("simulation.mode=sampled");
    sets.push_back(fmt::format("simulation.rate_hz={}", rate));
    const auto run = app::run_scenario(fixture::build_with(doc, sets));
    ASSERT_EQ(run.log.status, simulation::Status::ok) << rate << ": " << run.log.message;
    diffs.push_back(max_abs_q_difference(run.log, cont.log));
  }
  // Forward-Euler controller state and ZOH: first order in 1/rate.
  EXPECT_LT(diffs[1], diffs[0]);
  EXPECT_LT(diffs[2], diffs[1]);
  EXPECT_LT(diffs[2], 0.3 * diffs[1]);
  EXPECT_LT(diffs[2], 1e-3);
}

// Samples sit at integer ticks: t_k = k / rate exactly, not an accumulated sum.
TEST(Simulator, SampledTimeIsCountedInTicks) {
  const auto sc =
      fixture::build_with(fixture::paper_doc("paper-zero-error.yaml"),
                          {"simulation.mode=sampled", "simulation.rate_hz=3000",
                           "simulation.duration=7", "simulation.log_dt=0.00033333333333333332"});
  const auto run = app::run_scenario(sc);
  ASSERT_EQ(run.log.rows(), 21001u);
  for (std::size_t r = 0; r < run.log.rows(); ++r)
    ASSERT_EQ(run.log.t(r), static_cast<double>(r) / 3000.0) << r;
}

// The stiff solver and the explicit one agree on a non-stiff variant of the paper's loop.
TEST(Simulator, Dopri5AndCvodeAgree) {
  const auto doc = fixture::paper_doc("paper-zero-error.yaml");
  const std::vector<std::string> sets = benign(5.0);
  auto a_sets = sets, b_sets = sets;
  b_sets.push_back("simulation.integrator=cvode_bdf");
  const auto a = app::run_scenario(fixture::build_with(doc, a_sets));
  const auto b = app::run_scenario(fixture::build_with(doc, b_sets));
  ASSERT_EQ(a.log.rows(), b.log.rows());
  // Both at rtol 1e-8 / atol 1e-10 over 5 s of a contracting loop.
  EXPECT_LT(max_abs_q_difference(b.log, a.log), 1e-5);
}

// The committed stiff scenario (Slotine-Li winding its estimate up, docs/simulation.md "A stiff
// loop") runs cvode_bdf with its own settings; over its first 2 s they must give dopri5's solution
// at rtol 1e-10. Measured: 4.0e-9 rad apart, each within 4e-9 of the reference; the bound 1e-7
// fails for settings loosened to rtol 1e-8 (CVODE 4.6e-7, dopri5 2.6e-7 rad off) and for a CVODE
// path that mis-integrates the saturated loop.
TEST(Simulator, StiffScenarioByItsCvodeIsDopri5sSolution) {
  const auto doc = fixture::paper_doc("compare-slotine-li.yaml");
  const auto own = app::run_scenario(fixture::build_with(doc, {"simulation.duration=2"}));
  const auto dopri5 = app::run_scenario(
      fixture::build_with(doc, {"simulation.duration=2", "simulation.integrator=dopri5",
                                "simulation.rtol=1e-10", "simulation.atol=1e-12"}));
  ASSERT_EQ(own.log.status, simulation::Status::ok) << own.log.message;
  ASSERT_EQ(dopri5.log.status, simulation::Status::ok) << dopri5.log.message;
  ASSERT_EQ(own.log.rows(), dopri5.log.rows());
  EXPECT_LT(max_abs_q_difference(own.log, dopri5.log), 1e-7);
}

// Over randomised gains and initial states, the applied torque never exceeds tau_max, and the
// logged applied torque is the clamp of the logged commanded torque.
TEST(Simulator, AppliedTorqueNeverAboveLimit) {
  std::mt19937_64 rng(2024);
  auto logu = [&](double lo, double hi) {
    return std::exp(std::uniform_real_distribution<double>(std::log(lo), std::log(hi))(rng));
  };
  std::uniform_real_distribution<double> angle(-180, 180);
  const auto doc = fixture::paper_doc();
  int saturating_runs = 0;
  for (int k = 0; k < 16; ++k) {
    const std::vector<std::string> sets = {
        fmt::format("controller.Kp=[{},{}]", logu(1, 500), logu(1, 500)),
        fmt::format("controller.Kv=[{},{}]", logu(1, 100), logu(1, 100)),
        fmt::format("controller.sigma={}", logu(1, 200)),
        fmt::format("initial.q_deg=[{},{}]", angle(rng), angle(rng)),
        "simulation.duration=1.5",
        k % 2 ? "simulation.mode=sampled" : "simulation.mode=continuous",
        "simulation.max_qdot=1000"};
    const auto sc = fixture::build_with(doc, sets);
    const auto run = app::run_scenario(sc);
    bool saturated = false;
    for (std::size_t r = 0; r < run.log.rows(); ++r)
      for (int i = 0; i < 2; ++i) {
        const double tau = run.log.at(r, run.log.col_tau(i));
        const double cmd = run.log.at(r, run.log.col_tau_cmd(i));
        ASSERT_LE(std::abs(tau), sc.tau_max(i)) << "run " << k;
        ASSERT_EQ(tau, std::clamp(cmd, -sc.tau_max(i), sc.tau_max(i))) << "run " << k;
        saturated |= std::abs(cmd) > sc.tau_max(i);
      }
    saturating_runs += saturated;
  }
  EXPECT_GT(saturating_runs, 4) << "the random set must exercise the saturation";
}

// Divergence stops the run, keeps the log up to then and says why, in both modes.
TEST(Simulator, DivergenceIsDetectedAndReported) {
  for (const char* mode : {"continuous", "sampled"}) {
    const auto sc = fixture::build_with(
        fixture::paper_doc(), {"simulation.max_qdot=0.5", std::string("simulation.mode=") + mode});
    const auto run = app::run_scenario(sc);
    EXPECT_EQ(run.log.status, simulation::Status::diverged) << mode;
    EXPECT_NE(run.log.message.find("max_qdot"), std::string::npos) << run.log.message;
    EXPECT_GT(run.log.rows(), 0u);
    EXPECT_LT(run.log.t(run.log.rows() - 1), 20.0);
    for (std::size_t r = 0; r < run.log.rows(); ++r)
      for (int c = 0; c < run.log.width(); ++c) ASSERT_TRUE(std::isfinite(run.log.at(r, c)));
  }
}

// A plant that really blows up (negative inertia is impossible, so use an absurd gain with a
// huge torque limit): NaN/Inf never reaches the log as data.
TEST(Simulator, BlowUpIsNotLoggedAsData) {
  const auto sc = fixture::build_with(
      fixture::paper_doc(),
      {"limits.tau_max=[1e12,1e12]", "controller.Kp=[1e11,1e11]", "controller.sigma=1e4",
       "simulation.mode=sampled", "simulation.rate_hz=100", "simulation.max_qdot=1e300"});
  const auto run = app::run_scenario(sc);
  EXPECT_EQ(run.log.status, simulation::Status::diverged);
  for (std::size_t r = 0; r < run.log.rows(); ++r)
    for (int c = 0; c < run.log.width(); ++c) ASSERT_TRUE(std::isfinite(run.log.at(r, c)));
}

// Sensor effects: seeded noise is reproducible, a different seed differs, quantisation and delay
// change what the controller sees, and all are off by default.
TEST(Simulator, SensorEffectsAreSeededAndEffective) {
  const auto doc = fixture::paper_doc("paper-zero-error.yaml");
  const std::vector<std::string> base = {"simulation.mode=sampled", "simulation.duration=1",
                                         "controller.sigma=50"};
  auto run_with = [&](std::vector<std::string> extra) {
    auto sets = base;
    sets.insert(sets.end(), extra.begin(), extra.end());
    return app::run_scenario(fixture::build_with(doc, sets));
  };
  auto last_q = [](const io::RunResult& r) { return r.log.at(r.log.rows() - 1, r.log.col_q(0)); };
  const auto clean = run_with({});
  const auto n1 = run_with({"sensor.noise_std=1e-4", "sensor.seed=5"});
  const auto n2 = run_with({"sensor.noise_std=1e-4", "sensor.seed=5"});
  const auto n3 = run_with({"sensor.noise_std=1e-4", "sensor.seed=6"});
  EXPECT_EQ(last_q(n1), last_q(n2));
  EXPECT_NE(last_q(n1), last_q(n3));
  EXPECT_NE(last_q(n1), last_q(clean));
  const auto quant = run_with({"sensor.counts_per_rev=1024"});
  EXPECT_NE(last_q(quant), last_q(clean));
  const auto delay = run_with({"sensor.delay_samples=3"});
  EXPECT_NE(last_q(delay), last_q(clean));
  // vartheta is computed from the measured position: quantised to 2 pi / 1024 multiples of B.
  const auto coarse = run_with({"sensor.counts_per_rev=64", "simulation.duration=0.01"});
  EXPECT_EQ(coarse.log.status, simulation::Status::ok);
}

TEST(Simulator, SensorEffectsNeedSampledMode) {
  EXPECT_THROW(fixture::build_with(fixture::paper_doc(), {"sensor.noise_std=1e-3"}), InputError);
}

// The ground-truth velocity columns hold the plant's q' and the desired qd': a central finite
// difference of the logged q (and qd) agrees with them. Catches logging the wrong state (a solver
// stage, the controller's surrogate), swapped blocks, or a shifted row. Tolerance: the central
// difference's error is dt^2/6 |q'''| (dt = 1 ms, |q'''| < 100 rad/s^3 here: < 2e-5 rad/s), far
// below 1e-3 rad/s; a wrong signal is off by O(1) rad/s.
TEST(Simulator, VelocityColumnsAgreeWithFiniteDifferenceOfPositions) {
  const auto doc = fixture::paper_doc("paper-zero-error.yaml");
  for (const std::string mode : {"continuous", "sampled"}) {
    auto sets = benign(3.0);
    sets.push_back("simulation.mode=" + mode);
    const auto run = app::run_scenario(fixture::build_with(doc, sets));
    const auto& log = run.log;
    ASSERT_EQ(log.status, simulation::Status::ok) << log.message;
    ASSERT_TRUE(log.has_velocity());
    EXPECT_EQ(log.columns()[log.col_qdot(0)], "qdot1");
    EXPECT_EQ(log.columns()[log.col_qd_dot(1)], "qd_dot2");
    double worst = 0, largest = 0;
    for (std::size_t r = 1; r + 1 < log.rows(); ++r) {
      const double dt2 = log.t(r + 1) - log.t(r - 1);
      for (int i = 0; i < log.dof(); ++i) {
        const double fd_q = (log.at(r + 1, log.col_q(i)) - log.at(r - 1, log.col_q(i))) / dt2;
        const double fd_qd = (log.at(r + 1, log.col_qd(i)) - log.at(r - 1, log.col_qd(i))) / dt2;
        worst = std::max({worst, std::abs(fd_q - log.at(r, log.col_qdot(i))),
                          std::abs(fd_qd - log.at(r, log.col_qd_dot(i)))});
        largest = std::max(largest, std::abs(log.at(r, log.col_qdot(i))));
      }
    }
    EXPECT_LT(worst, 1e-3) << mode;
    EXPECT_GT(largest, 0.1) << mode << ": the arm must move for the check to mean anything";
  }
}

// Peak torques and the saturated fraction are measured in the loop, so logging every 10 ms or
// every 1 ms gives the same figures. Catches computing them from logged rows: on the paper's gains
// from q(0) = qd(0) (3 s), the rows at 10 ms give a peak commanded torque of 118.3 / 42.7 N m against
// 121.3 / 45.5 N m at 1 ms (2.5 % / 6 %: the relay-like spikes last under 10 ms); in the loop both
// give 121.7 / 46.2 N m. 1 %: the agreement required of the in-loop figures (dopri5's steps do not
// depend on log_dt, the sampled loop runs the same samples, so they agree far closer).
TEST(Simulator, PeaksAndSaturationDoNotDependOnLogDt) {
  const auto doc = fixture::paper_doc("paper-zero-error.yaml");
  for (const std::string mode : {"continuous", "sampled"}) {
    auto run_at = [&](const std::string& log_dt) {
      return app::run_scenario(
          fixture::build_with(doc, {"simulation.duration=3", "simulation.mode=" + mode,
                                    "simulation.rate_hz=10000", "simulation.log_dt=" + log_dt}));
    };
    const auto ra = run_at("0.01"), rb = run_at("0.001");
    ASSERT_EQ(ra.log.status, simulation::Status::ok) << ra.log.message;
    ASSERT_EQ(rb.log.status, simulation::Status::ok) << rb.log.message;
    ASSERT_GT(rb.log.rows(), 5 * ra.log.rows()) << mode << ": the two runs must log differently";
    for (std::size_t i = 0; i < ra.metrics.joints.size(); ++i) {
      const auto &ja = ra.metrics.joints[i], &jb = rb.metrics.joints[i];
      EXPECT_NEAR(ja.peak_tau_cmd, jb.peak_tau_cmd, 0.01 * jb.peak_tau_cmd)
          << mode << " joint " << i + 1;
      EXPECT_NEAR(ja.peak_tau, jb.peak_tau, 0.01 * jb.peak_tau) << mode << " joint " << i + 1;
      EXPECT_NEAR(ja.saturated_fraction, jb.saturated_fraction, 0.01) << mode << " joint " << i + 1;
    }
  }
}

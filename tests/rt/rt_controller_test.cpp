// The real-time controller API: allocation-free step, bit-for-bit agreement with the sampled
// simulator, held torque on rejected samples, per-joint saturation, admissibility reporting.
#define EIGEN_RUNTIME_NO_MALLOC
#include "armctl/rt/controller.hpp"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>

#include <gtest/gtest.h>

#include "armctl/app/check.hpp"
#include "armctl/simulation/simulator.hpp"
#include "scenario_fixture.hpp"

// Every heap allocation of the process goes through malloc; count them while a flag is set.
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace
extern "C" void* __libc_malloc(size_t);
extern "C" void* malloc(size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  return __libc_malloc(size);
}

using namespace armctl;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

io::Scenario sampled_paper(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> sets = {"simulation.mode=sampled", "simulation.rate_hz=1000",
                                   "simulation.duration=3"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return fixture::build_with(fixture::paper_doc(), sets);
}

Vec row_q(const simulation::Log& log, std::size_t k) {
  Vec q(log.dof());
  for (int i = 0; i < log.dof(); ++i) q(i) = log.at(k, log.col_q(i));
  return q;
}

// Feeds the simulator's logged (t, q) to an rt controller and requires every torque, commanded
// torque and signal of the log bit for bit. `streamed` passes the scenario's trajectory as the
// caller's reference at every step.
void expect_reproduces_log(const io::Scenario& sc, bool streamed) {
  const simulation::Log log = simulation::simulate(*sc.robot, *sc.controller, *sc.trajectory,
                                                   sc.initial, sc.simulation, sc.sensor);
  ASSERT_EQ(log.status, simulation::Status::ok) << log.message;
  auto rt = rt::Controller::from_scenario(
      sc, {}, streamed ? rt::Reference::streamed : rt::Reference::scenario);
  const int n = log.dof();
  const int sig0 = log.col_tau_cmd(n - 1) + 1;
  const int w = sig0 + sc.controller->num_signals();  // the velocity ground truth follows
  Vec tau(n);
  for (std::size_t k = 0; k < log.rows(); ++k) {
    const double t = log.t(k);
    const Vec q = row_q(log, k);
    const trajectory::Desired d = sc.trajectory->at(t);
    if (k == 0) {
      ASSERT_TRUE((streamed ? rt.reset(t, q, d) : rt.reset(t, q)).ok());
    }
    const rt::Status s = streamed ? rt.step(t, q, d, tau) : rt.step(t, q, tau);
    ASSERT_FALSE(s.held()) << "row " << k;
    for (int i = 0; i < n; ++i) {
      ASSERT_EQ(tau(i), log.at(k, log.col_tau(i))) << "row " << k << " joint " << i;
      ASSERT_EQ(rt.tau_cmd()(i), log.at(k, log.col_tau_cmd(i))) << "row " << k;
      // Per-joint saturation flag against the log's own commanded torque.
      ASSERT_EQ(s.joint_saturated(i), std::abs(log.at(k, log.col_tau_cmd(i))) > sc.tau_max(i));
    }
    for (int c = sig0; c < w; ++c)
      ASSERT_EQ(rt.signals()(c - sig0), log.at(k, c)) << "row " << k << " " << log.columns()[c];
  }
}

// A law for the rollback test: s' = 1, tau = s + q; NaN torque when q_1 > 10.
class Poisoned final : public control::Controller {
 public:
  Poisoned() : control::Controller(Vec::Constant(1, 100.0)) {}
  std::string type() const override { return "poisoned"; }
  int dof() const override { return 1; }
  int state_size() const override { return 1; }
  std::vector<control::Channel> channels() const override { return {{"s", 1}}; }
  void initial_state(double, const Vec&, StateVec& s) const override { s = StateVec::Zero(1); }
  using control::Controller::law;
  using control::Controller::signals;
  void law(double, const Vec& q, const Vec&, const StateVec& s, model::ManipulatorData&, Vec& tau,
           StateVec& s_dot) const override {
    tau = Vec::Constant(1, q(0) > 10 ? kNaN : s(0) + q(0));
    s_dot = StateVec::Constant(1, 1.0);
  }
  void signals(double, const Vec&, const StateVec& s, model::ManipulatorData&,
               SignalVec& out) const override {
    out = s.head(1);
  }
};

}  // namespace

// Catches an rt wrapper that changes the numerics of the law it wraps: a nominal instead of the
// measured period, signals taken at the wrong state, a sample skipped or doubled.
TEST(RtController, ReproducesSampledSimulatorLogBitForBit) {
  expect_reproduces_log(sampled_paper(), false);
}

// Catches a streamed rebuild that loses a gain of the scenario's controller section, or a
// reference applied one sample late.
TEST(RtController, StreamedReferenceReproducesTheScenarioTrajectoryBitForBit) {
  expect_reproduces_log(sampled_paper({"controller.theta_hat0=[1,0.5,0.2,0.1,0.3]"}), true);
}

// Catches a heap allocation in step(), its diagnostics, or the plain-array form (a std::vector
// for the signals, a dynamic Eigen temporary).
TEST(RtController, StepAndDiagnosticsDoNotAllocate) {
  const auto sc = sampled_paper();
  auto rt = rt::Controller::from_scenario(sc);
  auto streamed = rt::Controller::from_scenario(sc, {}, rt::Reference::streamed);
  Vec q = sc.initial.q, tau(2);
  double q_raw[2], tau_raw[2];
  trajectory::Desired d = sc.trajectory->at(0.0);
  rt.reset(0.0, q);
  streamed.reset(0.0, q, d);
  rt.step(0.0, q, tau);  // warm-up outside the counted region
  double sink = 0;
  g_allocations = 0;
  g_counting = true;
  auto* probe = new int(3);  // sanity: the hook sees operator new
  asm volatile("" : : "g"(probe) : "memory");
  delete probe;
  ASSERT_GT(g_allocations.load(), 0);
  g_allocations = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  for (int k = 1; k <= 1000; ++k) {
    const double t = k * 1e-3;
    q(0) += 1e-4;
    rt.step(t, q, tau);
    sc.trajectory->evaluate(t, d);
    streamed.step(t, q, d, tau);
    q_raw[0] = q(0), q_raw[1] = q(1);
    if (k % 7 == 0) q_raw[1] = kNaN;  // the held path too
    rt.step(t + 5e-4, q_raw, tau_raw);
    sink += rt.theta_hat()[0] + rt.vartheta()[1] + rt.signals()(0) + rt.status().saturated_joints;
  }
  Eigen::internal::set_is_malloc_allowed(true);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

// Catches NaN leaking into the law's state or the state advancing on a rejected sample: after
// a NaN measurement the controller must continue exactly as one that never saw that sample.
TEST(RtController, NonFiniteMeasurementHoldsLastTorqueAndLeavesStateUntouched) {
  const auto sc = sampled_paper();
  auto a = rt::Controller::from_scenario(sc), b = rt::Controller::from_scenario(sc);
  Vec q = sc.initial.q, ta(2), tb(2);
  a.reset(0.0, q);
  b.reset(0.0, q);
  for (int k = 0; k < 10; ++k) {
    a.step(k * 1e-3, q, ta);
    b.step(k * 1e-3, q, tb);
  }
  const Vec before = ta;
  Vec bad = q;
  bad(1) = kNaN;
  const rt::Status s = a.step(0.010, bad, ta);
  EXPECT_TRUE(s.flags & rt::kHeldNonFiniteInput);
  EXPECT_TRUE(s.held());
  EXPECT_EQ(ta, before);
  EXPECT_EQ(a.held_steps(), 1);
  a.step(0.011, q, ta);
  b.step(0.011, q, tb);  // b skipped t = 0.010: a measured period of 2 ms
  EXPECT_EQ(ta, tb);
  EXPECT_DOUBLE_EQ(a.last_period(), 0.011 - 0.009);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(a.theta_hat()[k], b.theta_hat()[k]);
}

// Catches a non-finite output that is passed to the motors, or a state left advanced after it.
TEST(RtController, NonFiniteOutputIsRolledBack) {
  rt::Controller c(std::make_shared<Poisoned>());
  Vec q = Vec::Constant(1, 1.0), tau(1);
  ASSERT_TRUE(c.reset(0.0, q).ok());
  c.step(0.0, q, tau);
  c.step(1.0, q, tau);  // s = 1, tau = 2
  ASSERT_EQ(tau(0), 2.0);
  const rt::Status s = c.step(2.0, Vec::Constant(1, 11.0), tau);
  EXPECT_TRUE(s.flags & rt::kHeldNonFiniteOutput);
  EXPECT_EQ(tau(0), 2.0);
  EXPECT_EQ(c.signals()(0), 1.0);  // signals of the last accepted sample
  EXPECT_EQ(c.tau_cmd()(0), 2.0);  // and its command, not the rejected NaN
  c.step(3.0, q, tau);             // from s = 1 at t = 1 over the measured 2 s: s = 3
  EXPECT_EQ(tau(0), 4.0);
}

// Catches exceptions escaping step() and steps running before reset or backwards in time.
TEST(RtController, RejectsStepsItCannotTake) {
  const auto sc = sampled_paper();
  rt::Options o;
  o.nominal_period = 1e-3;
  auto c = rt::Controller::from_scenario(sc, o);
  Vec tau(2);
  rt::Status s = c.step(0.0, sc.initial.q, tau);
  EXPECT_TRUE(s.flags & rt::kHeldNotReset);
  EXPECT_EQ(tau, Vec::Zero(2));
  EXPECT_TRUE(c.reset(0.0, Vec::Constant(2, kNaN)).flags & rt::kHeldNonFiniteInput);
  EXPECT_TRUE(c.step(0.0, sc.initial.q, tau).flags & rt::kHeldNotReset);
  EXPECT_TRUE(c.reset(0.0, Vec::Zero(3)).flags & rt::kHeldBadArgument);
  ASSERT_TRUE(c.reset(0.0, sc.initial.q).ok());
  EXPECT_FALSE(c.step(0.0, sc.initial.q, tau).held());
  const Vec first = tau;
  EXPECT_TRUE(c.step(0.0, sc.initial.q, tau).flags & rt::kHeldTimeNotIncreasing);
  EXPECT_TRUE(c.step(-1.0, sc.initial.q, tau).flags & rt::kHeldTimeNotIncreasing);
  EXPECT_TRUE(c.step(kNaN, sc.initial.q, tau).flags & rt::kHeldNonFiniteInput);
  EXPECT_TRUE(c.step(1e-3, Vec::Zero(1), tau).flags & rt::kHeldBadArgument);
  EXPECT_TRUE(c.step(1e-3, sc.initial.q, sc.trajectory->at(1e-3), tau).flags &
              rt::kHeldBadArgument);  // a reference given to a controller that tracks its own
  EXPECT_EQ(tau, first);
  s = c.step(1e-3, sc.initial.q, tau);
  EXPECT_FALSE(s.held());
  EXPECT_FALSE(s.flags & rt::kLatePeriod);
  s = c.step(4e-3, sc.initial.q, tau);  // 3 ms after 1 ms: late
  EXPECT_TRUE(s.flags & rt::kLatePeriod);
  EXPECT_FALSE(s.held());
  EXPECT_STREQ(rt::flag_name(rt::kLatePeriod), "late_period");
}

// Catches an admissibility report that differs from armctl check's, or a missing one. The
// printed gains fail (18) (docs/reproduction.md), so all_pass() must be false.
TEST(RtController, ReportsTheAdmissibilityOfItsGains) {
  const auto sc = fixture::build_with(fixture::paper_doc(), {});
  const auto c = rt::Controller::from_scenario(sc);
  ASSERT_TRUE(c.admissibility().has_value());
  const auto expected = app::check_scenario(sc);
  EXPECT_EQ(analysis::to_json(*c.admissibility()), analysis::to_json(expected));
  EXPECT_FALSE(c.admissibility()->all_pass());

  const auto& ofb = dynamic_cast<const control::BoundedAdaptiveOFB&>(*sc.controller);
  auto direct =
      rt::Controller::bounded_adaptive_ofb(sc.robot, ofb.gains(), sc.tau_max, sc.trajectory);
  ASSERT_TRUE(direct.admissibility().has_value());
  EXPECT_FALSE(direct.admissibility()->all_pass());
  auto open = rt::Controller::bounded_adaptive_ofb(sc.robot, ofb.gains(), sc.tau_max);
  EXPECT_TRUE(open.streamed());
  EXPECT_FALSE(open.admissibility().has_value());
  EXPECT_THROW(rt::Controller::bounded_adaptive_ofb(sc.robot, ofb.gains(), Vec::Constant(3, 1.0)),
               std::invalid_argument);
}

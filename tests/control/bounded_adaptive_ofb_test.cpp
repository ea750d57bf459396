// The paper's controller: initial conditions, velocity-free form, allocation-free update,
// the integrated update law (13) against its derivative form, saturation.
#define EIGEN_RUNTIME_NO_MALLOC
#include "armctl/control/bounded_adaptive_ofb.hpp"

#include <dlfcn.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <boost/numeric/odeint.hpp>

#include "fused_signals.hpp"
#include "scenario_fixture.hpp"
#include "test_support.hpp"
#include "update_law_forms.hpp"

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

const control::BoundedAdaptiveOFB& ofb(const io::Scenario& sc) {
  return dynamic_cast<const control::BoundedAdaptiveOFB&>(*sc.controller);
}

}  // namespace

// x(0) = -B e(0) gives vartheta(0) = 0; z(0) gives theta_hat(0) = theta_hat0.
TEST(BoundedAdaptiveOFB, InitialStateStartsFilterAndEstimateWhereThePaperDoes) {
  const auto sc = fixture::build_with(fixture::paper_doc(), {"controller.theta_hat0=[1,2,3,4,5]"});
  const auto& c = ofb(sc);
  StateVec s;
  c.initial_state(0.0, sc.initial.q, s);
  SignalVec sig;
  c.signals(0.0, sc.initial.q, s, sig);
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(sig(k), k + 1.0, 1e-12);
  EXPECT_NEAR(sig(5), 0.0, 1e-15);
  EXPECT_NEAR(sig(6), 0.0, 1e-15);
}

// The law never reads velocity: NaN velocity gives the same, finite output.
TEST(BoundedAdaptiveOFB, NeverUsesVelocity) {
  const auto sc = fixture::build_with(fixture::paper_doc(), {});
  const auto& c = ofb(sc);
  EXPECT_FALSE(c.needs_velocity());
  StateVec s, sd1, sd2;
  c.initial_state(0.0, sc.initial.q, s);
  Vec tau1, tau2;
  const Vec nan = Vec::Constant(2, std::numeric_limits<double>::quiet_NaN());
  Vec v(2);
  v << 3.0, -7.0;
  c.law(0.5, sc.initial.q, nan, s, tau1, sd1);
  c.law(0.5, sc.initial.q, v, s, tau2, sd2);
  EXPECT_TRUE(tau1.allFinite());
  EXPECT_TRUE(sd1.allFinite());
  EXPECT_EQ(tau1, tau2);
  EXPECT_EQ(sd1, sd2);
}

// Requirement: no heap allocation in update() (checked via malloc and Eigen's own guard).
TEST(BoundedAdaptiveOFB, UpdateDoesNotAllocate) {
  const auto sc = fixture::build_with(fixture::paper_doc(), {});
  const auto& c = ofb(sc);
  control::ControllerData d = c.make_data();
  c.reset(0.0, sc.initial.q, d);
  Vec q = sc.initial.q;
  c.update(0.0, q, d);  // warm-up outside the counted region
  g_allocations = 0;
  g_counting = true;
  Eigen::internal::set_is_malloc_allowed(false);
  SignalVec sig;
  for (int k = 1; k <= 1000; ++k) {
    q(0) += 1e-4;
    if (k % 2)
      c.update(k * 1e-3, q, d);
    else
      c.update_and_signals(k * 1e-3, q, nullptr, d, sig);  // a logged sample
  }
  Eigen::internal::set_is_malloc_allowed(true);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
}

// The integrated, velocity-free update law equals the derivative form
//   theta_hat' = Gamma Yd^T ( e' + xi (tanh(sigma e) - [closed_loop] tanh(vartheta)) )
// integrated alongside with the true velocity. Catches a sign or term error in z'.
TEST(BoundedAdaptiveOFB, IntegratedUpdateLawMatchesDerivativeForm) {
  for (const char* law : {"closed_loop", "printed"}) {
    const auto sc =
        fixture::build_with(fixture::paper_doc(), {"controller.sigma=40", "controller.Kp=[60,20]",
                                                   std::string("controller.update_law=") + law,
                                                   "initial.q_deg=[-80,-95]"});
    const auto f = test::update_law_forms(sc, ofb(sc), 4.0);
    const double scale = f.derivative_form.cwiseAbs().maxCoeff();
    ASSERT_GT(scale, 0.1)
        << "adaptation must actually move theta_hat for this test to mean anything";
    for (int i = 0; i < f.integrated.size(); ++i)
      // Both are integrals of the same quantity at tolerance 1e-11 over 4 s.
      EXPECT_NEAR(f.integrated(i), f.derivative_form(i), 1e-6 * std::max(1.0, scale))
          << law << " theta_hat" << i + 1;
  }
}

// The two update laws differ exactly by -xi Gamma Yd^T tanh(vartheta) in theta_hat'.
TEST(BoundedAdaptiveOFB, PrintedAndClosedLoopLawsDifferByTheVarthetaTerm) {
  auto doc = fixture::paper_doc();
  const auto a = fixture::build_with(doc, {"controller.update_law=closed_loop"});
  const auto b = fixture::build_with(doc, {"controller.update_law=printed"});
  StateVec s;
  ofb(a).initial_state(0.0, a.initial.q, s);
  s(0) += 0.3;  // make vartheta non-zero
  s(1) -= 0.2;
  Vec tau_a, tau_b;
  StateVec sd_a, sd_b;
  const Vec v = Vec::Zero(2);
  const double t = 1.0;
  ofb(a).law(t, a.initial.q, v, s, tau_a, sd_a);
  ofb(b).law(t, b.initial.q, v, s, tau_b, sd_b);
  EXPECT_EQ(tau_a, tau_b);
  const auto d = a.trajectory->at(t);
  const Vec e = d.q - a.initial.q;
  const Vec vartheta = s.head(2) + ofb(a).gains().B.cwiseProduct(e);
  const ParamVec expected =
      -0.04 * (a.robot->Y(d.q, d.qdot, d.qddot).transpose() * vartheta.array().tanh().matrix());
  EXPECT_LT(((sd_a - sd_b).segment(2, 5) - expected).norm(), 1e-12);
}

// Saturation (16): the applied torque is the commanded one clamped per joint.
TEST(BoundedAdaptiveOFB, DigitalUpdateSaturatesPerJoint) {
  const auto sc = fixture::build_with(fixture::paper_doc(), {});
  const auto& c = ofb(sc);
  auto d = c.make_data();
  c.reset(0.0, sc.initial.q, d);
  const Vec& tau = c.update(0.0, sc.initial.q, d);
  // From q(0) = (-90, 30) deg the commanded torque on joint 2 is far beyond 35 N m.
  EXPECT_GT(std::abs(d.tau_cmd(1)), 35.0);
  EXPECT_NEAR(std::abs(tau(1)), 35.0, 0.0);
  for (int i = 0; i < 2; ++i) {
    EXPECT_LE(std::abs(tau(i)), sc.tau_max(i));
    if (std::abs(d.tau_cmd(i)) <= sc.tau_max(i)) {
      EXPECT_EQ(tau(i), d.tau_cmd(i));
    }
  }
}

namespace {
// The paper scenario under each update law and with a projection box, the variants the
// bit-for-bit tests below run; f(scenario, label).
template <class F>
void for_each_law_variant(F&& f) {
  const std::vector<std::vector<std::string>> variants = {
      {"controller.update_law=closed_loop"},
      {"controller.update_law=printed"},
      {"controller.projection.theta_min=[-0.5,-0.5,-0.5,-0.5,-0.5]",
       "controller.projection.theta_max=[0.5,0.5,0.5,0.5,0.5]"}};
  for (const auto& sets : variants)
    f(fixture::build_with(fixture::paper_doc(), sets), sets.front().c_str());
}
}  // namespace

// A logged sample's signals come from the update's own pass (law_and_signals: the 2-link arm's
// fixed-size path). They must be signals() at the same (t, q, s) bit for bit, and the torque and
// state derivative those of law(), for both update laws and with a projection box. Catches the
// fused pass drifting from signals() (the log would no longer show what signals() defines) or
// changing the law's arithmetic.
TEST(BoundedAdaptiveOFB, FusedSignalsAreSignalsBitForBit) {
  for_each_law_variant([](const auto& sc, const char* set) {
    test::expect_fused_signals_are_signals(ofb(sc), sc.initial.q, 7, 200, 0.05, set);
  });
}

namespace {
// The paper's trajectory behind another type without the fixed-array hook (cosine_form), so
// the controller takes the generic path (virtual evaluate and Y_and_Y_dot, dynamic-size regressors).
struct Opaque final : trajectory::Trajectory {
  std::shared_ptr<const trajectory::Trajectory> inner;
  explicit Opaque(std::shared_ptr<const trajectory::Trajectory> t) : inner(std::move(t)) {}
  std::string type() const override { return inner->type(); }
  int dof() const override { return inner->dof(); }
  void evaluate(double t, trajectory::Desired& out) const override { inner->evaluate(t, out); }
  int continuity() const override { return inner->continuity(); }
};

// Drives two controllers with the same 500 samples (a random walk of q from q0, update() and
// update_and_signals() alternately) and requires the same signals, torque and state derivative
// bit for bit at every sample.
void expect_same_samples(const control::Controller& x, const control::Controller& y, Vec q,
                         unsigned seed, const char* label) {
  control::ControllerData a = x.make_data(), b = y.make_data();
  x.reset(0.0, q, a);
  y.reset(0.0, q, b);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> dq(-0.05, 0.05);
  for (int k = 0; k < 500; ++k) {
    q(0) += dq(rng), q(1) += dq(rng);
    const double t = k * 1e-3;
    SignalVec sa, sb;
    const Vec tau_a = k % 2 ? x.update_and_signals(t, q, nullptr, a, sa) : x.update(t, q, a);
    const Vec tau_b = k % 2 ? y.update_and_signals(t, q, nullptr, b, sb) : y.update(t, q, b);
    ASSERT_EQ(test::first_bit_difference(sa, sb), -1) << label << " signals, sample " << k;
    ASSERT_EQ(test::first_bit_difference(a.tau_cmd, b.tau_cmd), -1) << label << " sample " << k;
    ASSERT_EQ(test::first_bit_difference(a.s_dot, b.s_dot), -1) << label << " sample " << k;
    ASSERT_EQ(test::first_bit_difference(tau_a, tau_b), -1) << label << " sample " << k;
  }
}
}  // namespace

// On the paper's arm and trajectory the law runs on fixed arrays (the two hooks); it must
// give the generic path's torque, state derivative and signals bit for bit (so logs do not change
// with the path), for both update laws and with a projection box. Catches an expression of the
// fixed path that differs from the generic one (another order of a sum, a missing term).
TEST(BoundedAdaptiveOFB, PaperPathIsTheGenericPathBitForBit) {
  for_each_law_variant([](const auto& sc, const char* set) {
    const auto& fast = ofb(sc);
    const control::BoundedAdaptiveOFB generic(sc.robot, std::make_shared<Opaque>(sc.trajectory),
                                              fast.gains(), fast.tau_max());
    expect_same_samples(fast, generic, sc.initial.q, 11, set);
  });
}

// Without a projection box the fixed-size path skips the box's clamp and rate (they are the
// identity then); it must give what the boxed path gives with a box that never binds (infinite
// faces), bit for bit, for both update laws. Catches the unboxed branch of the law drifting from
// the boxed one (a term dropped or reordered in z' or theta_hat).
TEST(BoundedAdaptiveOFB, NoBoxPathIsTheInfiniteBoxPathBitForBit) {
  for (const char* law : {"controller.update_law=closed_loop", "controller.update_law=printed"}) {
    const auto sc = fixture::build_with(fixture::paper_doc(), {law});
    const auto& unboxed = ofb(sc);
    ASSERT_FALSE(unboxed.gains().projection.active());
    auto gains = unboxed.gains();
    const double inf = std::numeric_limits<double>::infinity();
    gains.projection.theta_min = ParamVec::Constant(5, -inf);
    gains.projection.theta_max = ParamVec::Constant(5, inf);
    gains.projection.layer = ParamVec::Zero(5);
    const control::BoundedAdaptiveOFB boxed(sc.robot, sc.trajectory, gains, unboxed.tau_max());
    expect_same_samples(unboxed, boxed, sc.initial.q, 13, law);
  }
}

// An update on the fixed-size path leaves qd(t), qd'(t) in the data for the simulator's log row;
// they must be the trajectory's own values at t bit for bit (else the log would change), and the
// generic path must not claim any. Catches a wrong or stale entry (another derivative, the
// previous sample's time).
TEST(BoundedAdaptiveOFB, UpdateLeavesTheDesiredStateItUsed) {
  const auto sc = fixture::build_with(fixture::paper_doc(), {});
  const auto& fast = ofb(sc);
  ASSERT_EQ(fast.desired_trajectory(), sc.trajectory.get());
  const control::BoundedAdaptiveOFB generic(sc.robot, std::make_shared<Opaque>(sc.trajectory),
                                            fast.gains(), fast.tau_max());
  control::ControllerData a = fast.make_data(), b = generic.make_data();
  Vec q = sc.initial.q;
  fast.reset(0.0, q, a);
  generic.reset(0.0, q, b);
  EXPECT_FALSE(a.desired_valid);
  for (int k = 0; k < 50; ++k) {
    const double t = 0.37 + k * 1e-3;
    SignalVec sig;
    k % 2 ? fast.update_and_signals(t, q, nullptr, a, sig) : fast.update(t, q, a);
    k % 2 ? generic.update_and_signals(t, q, nullptr, b, sig) : generic.update(t, q, b);
    const auto d = sc.trajectory->at(t);
    ASSERT_TRUE(a.desired_valid);
    ASSERT_FALSE(b.desired_valid);
    ASSERT_EQ(a.qd.size(), 2);
    ASSERT_EQ(a.qd_dot.size(), 2);
    ASSERT_EQ(test::first_bit_difference(a.qd, d.q), -1) << k;
    ASSERT_EQ(test::first_bit_difference(a.qd_dot, d.qdot), -1) << k;
  }
}

// Cost of one law() evaluation of each controller on the paper's arm and trajectory
// (the simulator calls it once per right-hand side; a sampled loop once per tick).
#include <benchmark/benchmark.h>

#include "armctl/control/bounded_adaptive_ofb.hpp"
#include "armctl/control/dcal_ofb.hpp"
#include "armctl/control/pd_gravity.hpp"
#include "armctl/control/slotine_li.hpp"
#include "armctl/model/two_link_planar.hpp"
#include "armctl/trajectory/cosine.hpp"

using namespace armctl;

namespace {

struct Setup {
  std::shared_ptr<const model::TwoLinkPlanar> arm = std::make_shared<model::TwoLinkPlanar>();
  std::shared_ptr<const trajectory::Cosine> qd;
  Vec tau_max = Vec::Constant(2, 150);
  ParamVec gamma = ParamVec::Constant(5, 1.0), th0 = ParamVec::Zero(5);
  Setup() {
    Vec off = Vec::Constant(2, -M_PI / 2), amp = Vec::Constant(2, 52.5 * M_PI / 180),
        w = Vec::Constant(2, 1.26);
    qd = std::make_shared<trajectory::Cosine>(off, amp, w);
  }
};

void run(benchmark::State& state, const control::Controller& c) {
  const Vec q = Vec::Constant(2, -1.2), qdot = Vec::Constant(2, 0.3);
  StateVec s, s_dot;
  c.initial_state(0.0, q, s);
  const auto md = c.make_model_data();
  Vec tau = Vec::Zero(2);
  double t = 0;
  for (auto _ : state) {
    c.law(t, q, qdot, s, *md, tau, s_dot);
    benchmark::DoNotOptimize(tau.data());
    t += 1e-3;
  }
}

void BM_BoundedAdaptiveOFB(benchmark::State& st) {
  Setup S;
  control::BoundedAdaptiveOFBGains g;
  g.Kp = g.Kv = g.A = g.B = Vec::Constant(2, 10);
  g.Gamma = S.gamma;
  g.theta_hat0 = S.th0;
  run(st, control::BoundedAdaptiveOFB(S.arm, S.qd, g, S.tau_max));
}
void BM_DcalOFB(benchmark::State& st) {
  Setup S;
  run(st, control::DcalOFB(S.arm, S.qd, {Vec::Constant(2, 40), S.gamma, S.th0}, S.tau_max));
}
void BM_SlotineLi(benchmark::State& st) {
  Setup S;
  run(st, control::SlotineLi(
              S.arm, S.qd, {Vec::Constant(2, 5), Vec::Constant(2, 40), S.gamma, S.th0}, S.tau_max));
}
void BM_PdGravity(benchmark::State& st) {
  Setup S;
  run(st, control::PdGravity(S.arm, S.qd,
                             {Vec::Constant(2, 100), Vec::Constant(2, 20), Vec::Constant(2, 100)},
                             S.tau_max));
}
BENCHMARK(BM_BoundedAdaptiveOFB);
BENCHMARK(BM_DcalOFB);
BENCHMARK(BM_SlotineLi);
BENCHMARK(BM_PdGravity);

}  // namespace

// The serial-chain model through its workspace (no allocation): the 7-joint Panda's Y + Y_dot
// (target <= 3 us), M + G (<= 1.5 us) and forward dynamics (<= 3 us; also the 6-joint PUMA 560);
// the 2-link URDF arm beside the closed-form TwoLinkPlanar (target: within 3x). Results:
// docs/performance.md.
#include <benchmark/benchmark.h>

#include "armctl/model/serial_chain.hpp"
#include "armctl/model/two_link_planar.hpp"
#include "armctl/model/urdf_loader.hpp"

using namespace armctl;

namespace {

std::shared_ptr<const model::Manipulator> urdf_arm(const std::string& file) {
  return std::make_shared<model::SerialChain>(
      model::load_urdf(std::string(ARMCTL_SOURCE_DIR) + "/models/" + file));
}

std::shared_ptr<const model::Manipulator> arm_of(int which) {
  if (which == 0) return std::make_shared<model::TwoLinkPlanar>();
  return urdf_arm(which == 1 ? "two_link_planar.urdf" : which == 2 ? "panda.urdf" : "puma560.urdf");
}

const char* label(int which) {
  const char* const labels[] = {"two_link_closed_form", "two_link_urdf", "panda_urdf",
                                "puma560_urdf"};
  return labels[which];
}

void YAndYDot(benchmark::State& state) {
  const auto arm = arm_of(static_cast<int>(state.range(0)));
  const auto d = arm->make_data();
  const int n = arm->dof();
  Vec q = Vec::Constant(n, 0.3), qd = Vec::Constant(n, 0.2), qdd = Vec::Constant(n, -0.4),
      qddd = Vec::Constant(n, 1.1);
  Regressor Y, Yd;
  for (auto _ : state) {
    q(0) += 1e-9;
    arm->Y_and_Y_dot(q, qd, qdd, qddd, *d, Y, Yd);
    benchmark::DoNotOptimize(Y.data());
    benchmark::DoNotOptimize(Yd.data());
  }
  state.SetLabel(label(static_cast<int>(state.range(0))));
}

void Y(benchmark::State& state) {
  const auto arm = arm_of(static_cast<int>(state.range(0)));
  const auto d = arm->make_data();
  const int n = arm->dof();
  Vec q = Vec::Constant(n, 0.3), qd = Vec::Constant(n, 0.2), qdd = Vec::Constant(n, -0.4);
  Regressor Yo;
  for (auto _ : state) {
    q(0) += 1e-9;
    arm->Y(q, qd, qdd, *d, Yo);
    benchmark::DoNotOptimize(Yo.data());
  }
  state.SetLabel(label(static_cast<int>(state.range(0))));
}

void MAndG(benchmark::State& state) {
  const auto arm = arm_of(static_cast<int>(state.range(0)));
  const auto d = arm->make_data();
  const int n = arm->dof();
  Vec q = Vec::Constant(n, 0.3), g;
  Mat M;
  for (auto _ : state) {
    q(0) += 1e-9;
    arm->M(q, *d, M);
    arm->G(q, *d, g);
    benchmark::DoNotOptimize(M.data());
    benchmark::DoNotOptimize(g.data());
  }
  state.SetLabel(label(static_cast<int>(state.range(0))));
}

void ForwardDynamics(benchmark::State& state) {
  const auto arm = arm_of(static_cast<int>(state.range(0)));
  const auto d = arm->make_data();
  const int n = arm->dof();
  Vec q = Vec::Constant(n, 0.3), qd = Vec::Constant(n, 0.2), tau = Vec::Constant(n, 1.0), qdd;
  for (auto _ : state) {
    q(0) += 1e-9;
    arm->forward_dynamics(q, qd, tau, *d, qdd);
    benchmark::DoNotOptimize(qdd.data());
  }
  state.SetLabel(label(static_cast<int>(state.range(0))));
}

}  // namespace

BENCHMARK(YAndYDot)->Arg(0)->Arg(1)->Arg(2);
BENCHMARK(Y)->Arg(0)->Arg(1)->Arg(2);
BENCHMARK(MAndG)->Arg(0)->Arg(1)->Arg(2);
BENCHMARK(ForwardDynamics)->Arg(0)->Arg(1)->Arg(2)->Arg(3);

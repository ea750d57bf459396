// Whole 20 s runs of the paper's scenarios: sampled at 1 kHz (target <= 10 ms) and continuous at
// rtol = 1e-8 with each solver (report); the sampled run's plain-loop floor.
#include <algorithm>
#include <cmath>

#include <benchmark/benchmark.h>
#include <yaml-cpp/yaml.h>

#include "armctl/app/run.hpp"
#include "armctl/io/scenario.hpp"
#include "plain_loop.hpp"

using namespace armctl;

namespace {

void run(benchmark::State& state, const char* file, std::vector<std::string> sets) {
  const auto sc = io::load_scenario(std::string(ARMCTL_SOURCE_DIR) + "/scenarios/" + file, sets);
  long evals = 0;
  for (auto _ : state) {
    const auto r = app::run_scenario(sc);
    evals = r.stats.rhs_evals;
    benchmark::DoNotOptimize(r.metrics.joints.data());
  }
  state.counters["rhs_evals"] = static_cast<double>(evals);
}

// The closed-form arm's constants as the floor reads them.
bench::FloorArm floor_arm(const model::Manipulator& arm) {
  bench::FloorArm a{};
  for (int k = 0; k < 5; ++k) a.theta[k] = arm.theta()(k);
  for (const auto& p : arm.physical_parameters()) {
    if (p.name == "g") a.g = p.value;
    if (p.name == "fd1") a.fd[0] = p.value;
    if (p.name == "fd2") a.fd[1] = p.value;
  }
  return a;
}

// The scenario's gains, trajectory and torque limits as the floor's update reads them (a cosine
// with one omega for both joints; theta_hat0 and the rest as the scenario gives them).
bench::FloorLoop floor_loop(const YAML::Node& y) {
  const auto c = y["controller"], tr = y["trajectory"];
  const double deg = M_PI / 180;
  bench::FloorLoop f{};
  for (int i = 0; i < 2; ++i) {
    f.off[i] = tr["offset_deg"][i].as<double>() * deg;
    f.amp[i] = tr["amplitude_deg"][i].as<double>() * deg;
    f.Kp[i] = c["Kp"][i].as<double>(), f.Kv[i] = c["Kv"][i].as<double>();
    f.A[i] = c["A"][i].as<double>(), f.B[i] = c["B"][i].as<double>();
    f.tau_max[i] = y["limits"]["tau_max"][i].as<double>();
  }
  for (int k = 0; k < 5; ++k)
    f.Gamma[k] = c["Gamma"][k].as<double>(), f.th0[k] = c["theta_hat0"][k].as<double>();
  f.w = tr["omega"][0].as<double>();
  f.sigma = c["sigma"].as<double>(), f.xi = c["xi"].as<double>();
  f.g = y["robot"]["g"].as<double>();
  return f;
}

// The largest |q_i| difference between the floor's rows and the library's log.
double max_q_gap(const bench::FloorRun& f, const simulation::Log& log) {
  const std::size_t rows = f.rows.size() / bench::FloorRun::kWidth;
  if (rows != log.rows()) return INFINITY;
  double gap = 0;
  for (std::size_t r = 0; r < rows; ++r)
    for (int i = 1; i <= 2; ++i)
      gap = std::max(gap, std::abs(f.rows[r * bench::FloorRun::kWidth + i] - log.at(r, i)));
  return gap;
}

// The floor of the sampled run above (bench/plain_loop.hpp): paper-tuned-sampled.yaml as one
// plain loop. Its set-up takes the gains from the scenario file, the arm's theta, g and friction
// and the controller's initial state from the loaded scenario, runs the library once and stops
// with an error when the floor's joint angles leave the library's by more than 1e-9 rad at any
// row (the floor would then time other arithmetic). The two round differently in a few sums
// (odeint's RK4 tableau keeps its zero terms; the law groups some products otherwise); measured
// gap 1.4e-14 rad over the 20 s. The
// paper's printed gains cannot serve: at 1 kHz that loop wanders by radians (docs/reproduction.md),
// so round-off alone would take the two runs apart.
void plain_floor(benchmark::State& state) {
  const std::string file = std::string(ARMCTL_SOURCE_DIR) + "/scenarios/paper-tuned-sampled.yaml";
  const auto sc = io::load_scenario(file);
  bench::FloorRun f{floor_loop(YAML::LoadFile(file)), floor_arm(*sc.robot), {}, {}};
  StateVec s0;
  sc.controller->initial_state(0.0, sc.initial.q, s0);
  const long ticks = std::lround(sc.simulation.duration * sc.simulation.rate_hz);
  const double dt = 1.0 / sc.simulation.rate_hz, settle = sc.metrics.settle_after;
  auto start = [&] {
    for (int i = 0; i < 7; ++i) f.c.s[i] = s0(i), f.c.s_dot[i] = 0;
    f.c.t = 0;
    f.x[0] = sc.initial.q(0), f.x[1] = sc.initial.q(1);
    f.x[2] = sc.initial.qdot(0), f.x[3] = sc.initial.qdot(1);
  };
  start();
  const double max_e = f.run(ticks, dt, settle);
  const auto lib = app::run_scenario(sc);
  const double gap = max_q_gap(f, lib.log);
  state.counters["q_gap"] = gap;
  state.counters["max_e_after"] = max_e;
  if (!(gap <= 1e-9)) state.SkipWithError("the floor does not follow the library's run");
  for (auto _ : state) {
    start();
    benchmark::DoNotOptimize(f.run(ticks, dt, settle));
  }
}

}  // namespace

BENCHMARK_CAPTURE(run, paper_sampled_1kHz, "paper.yaml", {"simulation.mode=sampled"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run, zero_error_sampled_1kHz, "paper-zero-error.yaml",
                  {"simulation.mode=sampled"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run, paper_tuned_sampled_1kHz, "paper-tuned-sampled.yaml", {})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(plain_floor)->Name("floor/paper_tuned_sampled_1kHz")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run, paper_dopri5_rtol1e - 8, "paper.yaml", {})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run, zero_error_dopri5_rtol1e - 8, "paper-zero-error.yaml", {})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run, paper_cvode_rtol1e - 8, "paper.yaml", {"simulation.integrator=cvode_bdf"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run, zero_error_cvode_rtol1e - 8, "paper-zero-error.yaml",
                  {"simulation.integrator=cvode_bdf"})
    ->Unit(benchmark::kMillisecond);

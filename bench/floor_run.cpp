// The floor for `armctl run`: a minimal program of the same 2-link loop writing the same log.csv.
// It reads the scenario (as `run` does), then runs the loop with fixed-size state arrays, without
// the admissibility warning, summary.json or the generic Log, and formats every row with
// std::to_chars (shortest round-trip) into a 1 MB buffer written with fwrite. The arithmetic
// is the library's own (arm, trajectory, controller, Boost.Odeint steppers), so its log.csv is
// byte-identical to `armctl run`'s; scripts/time-cli.sh --floor times the two side by side.
// Usage: floor_run SCENARIO.yaml OUT.csv [sampled|continuous]   (2-joint arms only)
#include <array>
#include <charconv>
#include <cstdio>
#include <string>
#include <vector>

#include <boost/numeric/odeint.hpp>

#include "armctl/io/scenario.hpp"

namespace {

using namespace armctl;
namespace odeint = boost::numeric::odeint;
constexpr int n = 2;

struct Writer {  // rows into a 1 MB buffer, flushed to the file whenever it is nearly full
  std::vector<char> buf = std::vector<char>(1 << 20);
  char* p = buf.data();
  std::FILE* f;
  Writer(const io::Scenario& sc, const char* path) : f(std::fopen(path, "wb")) {
    std::string head = "t";
    const simulation::Log log(n, sc.controller->channels());
    for (int c = 1; c < log.width(); ++c) head += "," + log.columns()[c];
    head += '\n';
    std::fwrite(head.data(), 1, head.size(), f);
  }
  void put(double v, bool first) {
    if (!first) *p++ = ',';
    p = std::to_chars(p, buf.data() + buf.size(), v).ptr;
  }
  // t, q, qd, e = qd - q, tau, tau_cmd, the controller's signals, then the ground truth qdot
  // and qd_dot: the columns of Log. `x` is the plant state (q, qdot).
  void row(double t, const double* x, const trajectory::Desired& d, const Vec& tau,
           const Vec& tau_cmd, const SignalVec& sig) {
    put(t, true);
    for (int i = 0; i < n; ++i) put(x[i], false);
    for (int i = 0; i < n; ++i) put(d.q(i), false);
    for (int i = 0; i < n; ++i) put(d.q(i) - x[i], false);
    for (int i = 0; i < n; ++i) put(tau(i), false);
    for (int i = 0; i < n; ++i) put(tau_cmd(i), false);
    for (int i = 0; i < sig.size(); ++i) put(sig(i), false);
    for (int i = 0; i < n; ++i) put(x[n + i], false);
    for (int i = 0; i < n; ++i) put(d.qdot(i), false);
    *p++ = '\n';
    if (buf.data() + buf.size() - p < 4096) flush();
  }
  void flush() {
    std::fwrite(buf.data(), 1, p - buf.data(), f);
    p = buf.data();
  }
  void close() {
    flush();
    std::fclose(f);
  }
};

void sampled(const io::Scenario& sc, const char* path) {
  const auto& o = sc.simulation;
  const auto& arm = *sc.robot;
  const auto& c = *sc.controller;
  const long ticks = std::lround(o.duration * o.rate_hz);
  const double dt = 1.0 / o.rate_hz / o.substeps;
  using State = std::array<double, 2 * n>;
  State x{sc.initial.q(0), sc.initial.q(1), sc.initial.qdot(0), sc.initial.qdot(1)};
  Vec tau = Vec::Zero(n), q(n), qdot(n), qddot(n);
  const auto ws = arm.make_data();
  auto rhs = [&](const State& xs, State& dxdt, double) {
    q << xs[0], xs[1];
    qdot << xs[2], xs[3];
    arm.forward_dynamics(q, qdot, tau, *ws, qddot);
    dxdt = {xs[2], xs[3], qddot(0), qddot(1)};
  };
  odeint::runge_kutta4<State> rk4;
  control::ControllerData data = c.make_data();
  trajectory::Desired d;
  SignalVec sig;
  Writer w(sc, path);
  Vec qm(n);
  for (long k = 0; k <= ticks; ++k) {
    const double t = o.t0 + static_cast<double>(k) / o.rate_hz;
    qm << x[0], x[1];
    if (k == 0) c.reset(t, qm, data);
    // The signals and qd(t), qd'(t) from the update itself, as armctl's sampled loop takes them:
    // one trajectory and regressor evaluation a tick.
    tau = c.update_and_signals(t, qm, nullptr, data, sig);
    if (data.desired_valid) {
      d.q = data.qd;
      d.qdot = data.qd_dot;
    } else {
      sc.trajectory->evaluate(t, d);
    }
    w.row(t, x.data(), d, tau, data.tau_cmd, sig);
    if (k == ticks) break;
    for (int j = 0; j < o.substeps; ++j) rk4.do_step(rhs, x, t + j * dt, dt);
  }
  w.close();
}

template <int M>
void continuous(const io::Scenario& sc, const char* path) {
  const auto& o = sc.simulation;
  const auto& arm = *sc.robot;
  const auto& c = *sc.controller;
  using State = std::array<double, 2 * n + M>;
  const auto ws = arm.make_data();
  const auto cws = c.make_model_data();
  Vec q(n), qdot(n), qddot(n), tau_cmd(n), tau(n);
  StateVec s(M), s_dot(M);
  auto torque = [&](const State& xs, double t) {
    q << xs[0], xs[1];
    qdot << xs[2], xs[3];
    for (int i = 0; i < M; ++i) s(i) = xs[2 * n + i];
    c.law(t, q, qdot, s, *cws, tau_cmd, s_dot);
    c.saturate(tau_cmd, tau);
  };
  auto rhs = [&](const State& xs, State& dxdt, double t) {
    torque(xs, t);
    arm.forward_dynamics(q, qdot, tau, *ws, qddot);
    dxdt[0] = xs[2], dxdt[1] = xs[3], dxdt[2] = qddot(0), dxdt[3] = qddot(1);
    for (int i = 0; i < M; ++i) dxdt[2 * n + i] = s_dot(i);
  };
  const long rows = std::lround(o.duration / o.log_dt);
  Writer w(sc, path);
  trajectory::Desired d;
  SignalVec sig;
  auto observer = [&](const State& xs, double t) {
    torque(xs, t);
    sc.trajectory->evaluate(t, d);
    c.signals(t, q, s, *cws, sig);
    w.row(t, xs.data(), d, tau, tau_cmd, sig);
  };
  std::vector<double> times(rows + 1);
  for (long k = 0; k <= rows; ++k) times[k] = o.t0 + static_cast<double>(k) * o.log_dt;
  times.back() = o.t0 + o.duration;
  StateVec s0;
  c.initial_state(o.t0, sc.initial.q, s0);
  State x{sc.initial.q(0), sc.initial.q(1), sc.initial.qdot(0), sc.initial.qdot(1)};
  for (int i = 0; i < M; ++i) x[2 * n + i] = s0(i);
  auto stepper = odeint::make_dense_output(o.atol, o.rtol, odeint::runge_kutta_dopri5<State>());
  odeint::integrate_times(stepper, rhs, x, times.begin(), times.end(), 1e-4, observer);
  w.close();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: floor_run SCENARIO.yaml OUT.csv [sampled|continuous]\n");
    return 2;
  }
  const std::string mode = argc > 3 ? argv[3] : "sampled";
  const io::Scenario sc = io::load_scenario(argv[1], {"simulation.mode=" + mode});
  if (sc.robot->dof() != n || (mode != "sampled" && sc.controller->state_size() != 7)) {
    std::fprintf(stderr, "floor_run: 2-joint arm (and a 7-state controller for continuous) only\n");
    return 2;
  }
  if (mode == "sampled")
    sampled(sc, argv[2]);
  else
    continuous<7>(sc, argv[2]);
  return 0;
}

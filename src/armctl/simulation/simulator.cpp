#include "armctl/simulation/simulator.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <boost/numeric/odeint.hpp>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <fmt/format.h>

namespace armctl::simulation {
namespace {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;

// Thrown inside the solvers' callbacks; caught here and turned into a diverged log.
struct Diverged {
  double t;
  std::string why;
};

bool finite(const Vec& v) { return v.allFinite(); }

// The closed loop in continuous time: x = [q; q'; s].
class ClosedLoop {
 public:
  ClosedLoop(const model::Manipulator& plant, const control::Controller& c,
             const SimulationOptions& o)
      : plant_(plant),
        c_(c),
        o_(o),
        n_(plant.dof()),
        m_(c.state_size()),
        plant_data_(plant.make_data()),
        controller_data_(c.make_model_data()) {
    nan_ = Vec::Constant(n_, std::numeric_limits<double>::quiet_NaN());
  }
  int size() const { return 2 * n_ + m_; }

  void unpack(const double* x, Vec& q, Vec& qdot, StateVec& s) const {
    q = Eigen::Map<const Eigen::VectorXd>(x, n_);
    qdot = Eigen::Map<const Eigen::VectorXd>(x + n_, n_);
    s = Eigen::Map<const Eigen::VectorXd>(x + 2 * n_, m_);
  }
  // Commanded and applied torque at a state (used by the right-hand side and the logger).
  void torque(double t, const Vec& q, const Vec& qdot, const StateVec& s, Vec& tau_cmd, Vec& tau,
              StateVec& s_dot) {
    c_.law(t, q, c_.needs_velocity() ? qdot : nan_, s, *controller_data_, tau_cmd, s_dot);
    c_.saturate(tau_cmd, tau);
  }
  void signals(double t, const Vec& q, const StateVec& s, SignalVec& out) {
    c_.signals(t, q, s, *controller_data_, out);
  }
  void rhs(const double* x, double* dxdt, double t) {
    ++evals;
    Vec q, qdot, tau_cmd, tau;
    StateVec s, s_dot;
    unpack(x, q, qdot, s);
    torque(t, q, qdot, s, tau_cmd, tau, s_dot);
    plant_.forward_dynamics(q, qdot, tau, *plant_data_, qddot_);
    const Vec& qddot = qddot_;
    if (!finite(qddot) || !s_dot.allFinite())
      throw Diverged{t, "non-finite acceleration or controller state"};
    for (int i = 0; i < n_; ++i) {
      dxdt[i] = qdot(i);
      dxdt[n_ + i] = qddot(i);
    }
    for (int i = 0; i < m_; ++i) dxdt[2 * n_ + i] = s_dot(i);
  }
  long evals = 0;

 private:
  const model::Manipulator& plant_;
  const control::Controller& c_;
  const SimulationOptions& o_;
  int n_, m_;
  Vec nan_, qddot_;
  // Workspaces of the plant and of the controller's model, made once here.
  std::unique_ptr<model::ManipulatorData> plant_data_, controller_data_;
};

void check_state(double t, const Vec& q, const Vec& qdot, const StateVec& s, double max_qdot) {
  if (!finite(q) || !finite(qdot) || !s.allFinite()) throw Diverged{t, "state became NaN/Inf"};
  const double v = qdot.cwiseAbs().maxCoeff();
  if (v > max_qdot)
    throw Diverged{t, fmt::format("|q'| = {:.4g} rad/s exceeds simulation.max_qdot = {:.4g}", v,
                                  max_qdot)};
}

// Logs one row of the continuous loop at state x and time t.
void log_row(Log& log, ClosedLoop& loop, const trajectory::Trajectory& desired, const double* x,
             double t, double max_qdot) {
  Vec q, qdot, tau_cmd, tau;
  StateVec s, s_dot;
  loop.unpack(x, q, qdot, s);
  check_state(t, q, qdot, s, max_qdot);
  loop.torque(t, q, qdot, s, tau_cmd, tau, s_dot);
  trajectory::Desired d;
  desired.evaluate(t, d);
  SignalVec sig;
  loop.signals(t, q, s, sig);
  log.append(t, q, d.q, tau, tau_cmd, sig);
}

std::vector<double> output_times(const SimulationOptions& o) {
  const long n = std::lround(o.duration / o.log_dt);
  std::vector<double> times(n + 1);
  for (long k = 0; k <= n; ++k) times[k] = o.t0 + static_cast<double>(k) * o.log_dt;
  times.back() = o.t0 + o.duration;
  return times;
}

// odeint's max_step_checker restarts its count at every output instant; this one counts the
// solver's steps over the whole run, so max_steps bounds the run, not one log interval.
class RunStepBudget {
 public:
  RunStepBudget(long max_steps, long* steps) : max_(max_steps), steps_(steps) {}
  void operator()() {
    if (++*steps_ > max_)
      throw odeint::no_progress_error(fmt::format(
          "the run took more than simulation.max_steps = {} solver steps (raise it there)", max_));
  }
  void reset() {}  // called at each output instant: the budget is for the whole run

 private:
  long max_;
  long* steps_;  // RunStats::steps: the count so far when the budget ends the run
};

void run_dopri5(ClosedLoop& loop, Log& log, const trajectory::Trajectory& desired, State x,
                const SimulationOptions& o, RunStats& st) {
  auto system = [&](const State& xs, State& dxdt, double t) { loop.rhs(xs.data(), dxdt.data(), t); };
  auto observer = [&](const State& xs, double t) {
    log_row(log, loop, desired, xs.data(), t, o.max_qdot);
  };
  const auto times = output_times(o);
  auto stepper = odeint::make_dense_output(o.atol, o.rtol, odeint::runge_kutta_dopri5<State>());
  try {
    st.steps = static_cast<long>(odeint::integrate_times(
        stepper, system, x, times.begin(), times.end(), 1e-4, observer,
        RunStepBudget(o.max_steps, &st.steps)));
  } catch (const odeint::step_adjustment_error& e) {
    throw Diverged{log.rows() ? log.t(log.rows() - 1) : o.t0, std::string("dopri5: ") + e.what()};
  } catch (const odeint::no_progress_error& e) {
    throw Diverged{log.rows() ? log.t(log.rows() - 1) : o.t0, std::string("dopri5: ") + e.what()};
  }
}

struct CvodeUser {
  ClosedLoop* loop;
  bool failed = false;
  Diverged why{0.0, ""};
};

int cvode_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* u = static_cast<CvodeUser*>(user);
  try {
    u->loop->rhs(N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), t);
    return 0;
  } catch (const Diverged& d) {
    u->failed = true;
    u->why = d;
    return -1;
  }
}

void run_cvode(ClosedLoop& loop, Log& log, const trajectory::Trajectory& desired, const State& x0,
               const SimulationOptions& o, RunStats& st) {
  const int N = loop.size();
  SUNContext ctx = nullptr;
  if (SUNContext_Create(nullptr, &ctx) != 0) throw std::runtime_error("SUNContext_Create failed");
  N_Vector y = N_VNew_Serial(N, ctx);
  for (int i = 0; i < N; ++i) NV_Ith_S(y, i) = x0[i];
  void* mem = CVodeCreate(CV_BDF, ctx);
  SUNMatrix A = SUNDenseMatrix(N, N, ctx);
  SUNLinearSolver LS = SUNLinSol_Dense(y, A, ctx);
  CvodeUser user{&loop};
  auto cleanup = [&] {
    CVodeFree(&mem);
    SUNLinSolFree(LS);
    SUNMatDestroy(A);
    N_VDestroy(y);
    SUNContext_Free(&ctx);
  };
  CVodeInit(mem, cvode_rhs, o.t0, y);
  CVodeSStolerances(mem, o.rtol, o.atol);
  CVodeSetLinearSolver(mem, LS, A);
  CVodeSetUserData(mem, &user);

  CVodeSetMaxStep(mem, o.log_dt);  // never step over a logging instant's worth of relay switching
  const auto times = output_times(o);
  try {
    log_row(log, loop, desired, N_VGetArrayPointer(y), times[0], o.max_qdot);
    for (std::size_t k = 1; k < times.size(); ++k) {
      // CVODE's step limit is per call: what is left of the whole run's budget.
      long taken = 0;
      CVodeGetNumSteps(mem, &taken);
      if (taken >= o.max_steps)
        throw Diverged{times[k - 1], fmt::format("the run took more than simulation.max_steps = {} "
                                                 "solver steps (raise it there)", o.max_steps)};
      CVodeSetMaxNumSteps(mem, o.max_steps - taken);
      sunrealtype t = 0;
      const int flag = CVode(mem, times[k], y, &t, CV_NORMAL);
      if (user.failed) throw user.why;
      if (flag == CV_TOO_MUCH_WORK)
        throw Diverged{t, fmt::format("the run took more than simulation.max_steps = {} solver steps "
                                      "(raise it there)", o.max_steps)};
      if (flag < 0) {
        char* name = CVodeGetReturnFlagName(flag);  // malloc'ed by SUNDIALS
        const std::string text = name ? name : "?";
        std::free(name);
        throw Diverged{t, fmt::format("CVODE failed with flag {} ({})", flag, text)};
      }
      log_row(log, loop, desired, N_VGetArrayPointer(y), times[k], o.max_qdot);
    }
  } catch (...) {
    long steps = 0;
    CVodeGetNumSteps(mem, &steps);
    st.steps = steps;
    cleanup();
    throw;
  }
  long steps = 0;
  CVodeGetNumSteps(mem, &steps);
  st.steps = steps;
  cleanup();
}

void run_continuous(const model::Manipulator& plant, const control::Controller& c,
                    const trajectory::Trajectory& desired, const InitialState& x0,
                    const SimulationOptions& o, Log& log, RunStats& st) {
  ClosedLoop loop(plant, c, o);
  const int n = plant.dof();
  StateVec s;
  c.initial_state(o.t0, x0.q, s);
  State x(loop.size());
  for (int i = 0; i < n; ++i) {
    x[i] = x0.q(i);
    x[n + i] = x0.qdot(i);
  }
  for (int i = 0; i < s.size(); ++i) x[2 * n + i] = s(i);
  log.reserve(static_cast<std::size_t>(o.duration / o.log_dt) + 2);
  try {
    if (o.integrator == Integrator::dopri5)
      run_dopri5(loop, log, desired, x, o, st);
    else
      run_cvode(loop, log, desired, x, o, st);
  } catch (...) {
    st.rhs_evals = loop.evals;
    throw;
  }
  st.rhs_evals = loop.evals;
}

// Encoder, noise and delay between the true position and what the controller receives.
class Sensor {
 public:
  Sensor(const SensorOptions& o, int n) : o_(o), rng_(o.seed), noise_(0.0, 1.0), n_(n) {}
  Vec measure(const Vec& q_true) {
    Vec y = q_true;
    if (o_.counts_per_rev > 0) {
      const double step = 2.0 * M_PI / o_.counts_per_rev;
      for (int i = 0; i < n_; ++i) y(i) = step * std::floor(y(i) / step + 0.5);
    }
    if (o_.noise_std > 0)
      for (int i = 0; i < n_; ++i) y(i) += o_.noise_std * noise_(rng_);
    if (o_.delay_samples <= 0) return y;
    buffer_.push_back(y);
    if (static_cast<int>(buffer_.size()) <= o_.delay_samples) return buffer_.front();
    Vec out = buffer_.front();
    buffer_.pop_front();
    return out;
  }

 private:
  SensorOptions o_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_;
  int n_;
  std::deque<Vec> buffer_;
};

void run_sampled(const model::Manipulator& plant, const control::Controller& c,
                 const trajectory::Trajectory& desired, const InitialState& x0,
                 const SimulationOptions& o, const SensorOptions& so, Log& log, RunStats& st) {
  const int n = plant.dof();
  const long ticks = std::lround(o.duration * o.rate_hz);
  const double h = 1.0 / o.rate_hz;
  const double dt = h / o.substeps;
  auto tick_time = [&](long k) { return o.t0 + static_cast<double>(k) / o.rate_hz; };

  State x(2 * n);
  for (int i = 0; i < n; ++i) {
    x[i] = x0.q(i);
    x[n + i] = x0.qdot(i);
  }
  Vec tau = Vec::Zero(n), qddot;
  const auto plant_data = plant.make_data();
  auto plant_rhs = [&](const State& xs, State& dxdt, double) {
    ++st.rhs_evals;
    const Vec q = Eigen::Map<const Eigen::VectorXd>(xs.data(), n);
    const Vec qdot = Eigen::Map<const Eigen::VectorXd>(xs.data() + n, n);
    plant.forward_dynamics(q, qdot, tau, *plant_data, qddot);
    for (int i = 0; i < n; ++i) {
      dxdt[i] = qdot(i);
      dxdt[n + i] = qddot(i);
    }
  };
  odeint::runge_kutta4<State> rk4;
  Sensor sensor(so, n);
  control::ControllerData data = c.make_data();
  trajectory::Desired d;
  SignalVec sig;
  log.reserve(static_cast<std::size_t>(ticks / std::max(1, o.log_every)) + 2);

  for (long k = 0; k <= ticks; ++k) {
    const double t = tick_time(k);
    const Vec q = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
    const Vec qdot = Eigen::Map<const Eigen::VectorXd>(x.data() + n, n);
    check_state(t, q, qdot, data.s, o.max_qdot);
    const Vec q_meas = sensor.measure(q);
    if (k == 0) c.reset(t, q_meas, data);
    tau = c.needs_velocity() ? c.update(t, q_meas, qdot, data) : c.update(t, q_meas, data);
    if (!tau.allFinite() || !data.s.allFinite())
      throw Diverged{t, "controller produced a non-finite torque or state"};
    if (k % o.log_every == 0 || k == ticks) {
      desired.evaluate(t, d);
      c.signals(t, q_meas, data.s, *data.model_data, sig);
      log.append(t, q, d.q, tau, data.tau_cmd, sig);
    }
    if (k == ticks) break;
    for (int j = 0; j < o.substeps; ++j) rk4.do_step(plant_rhs, x, t + j * dt, dt);
    ++st.steps;
  }
}

}  // namespace

Log simulate(const model::Manipulator& plant, const control::Controller& controller,
             const trajectory::Trajectory& desired, const InitialState& x0,
             const SimulationOptions& options, const SensorOptions& sensor, RunStats* stats) {
  if (plant.dof() != controller.dof() || desired.dof() != plant.dof())
    throw std::invalid_argument("simulate: plant, controller and trajectory dof differ");
  RunStats local;
  RunStats& st = stats ? *stats : local;
  st = {};
  const auto start = std::chrono::steady_clock::now();
  Log log(plant.dof(), controller.channels());
  try {
    if (options.mode == Mode::continuous)
      run_continuous(plant, controller, desired, x0, options, log, st);
    else
      run_sampled(plant, controller, desired, x0, options, sensor, log, st);
  } catch (const Diverged& d) {
    log.status = Status::diverged;
    log.t_failure = d.t;
    log.message = fmt::format("diverged at t = {:.6g} s: {}", d.t, d.why);
  }
  st.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return log;
}

}  // namespace armctl::simulation

#include "armctl/simulation/simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <boost/iterator/counting_iterator.hpp>
#include <boost/iterator/transform_iterator.hpp>
#include <boost/numeric/odeint.hpp>

#include <fmt/format.h>

#include "armctl/error.hpp"
#include "armctl/simulation/plant.hpp"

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

// The stop request (simulator.hpp StopFlag), polled once per control sample or accepted step.
void poll_stop(const StopFlag* stop, double t) {
  if (stop && stop->load(std::memory_order_relaxed)) [[unlikely]]
    throw Interrupted(fmt::format("interrupted at t = {:.6g} s", t));
}

// The loop's side of a LogSink: lays out each row on the stack and hands it over (to the sink's
// row store when it has one, LogSink::row_store); counts the rows and keeps the last time (a
// divergence inside a solver is reported at it).
class RowLogger {
 public:
  RowLogger(LogSink& sink, LogLayout layout) : sink_(sink), layout_(std::move(layout)) {}
  void begin(std::size_t expected_rows) {
    sink_.begin(layout_, expected_rows);
    store_ = sink_.row_store();
  }
  // One row; N > 0: the joint count, known at compile time (the row's loops unroll).
  template <int N = 0>
  void append(double t, const Vec& q, const Vec& qd, const Vec& tau, const Vec& tau_cmd,
              const SignalVec& signals, const Vec& qdot, const Vec& qd_dot,
              const Vec& extra = Vec()) {
    double row[LogLayout::kMaxWidth];
    layout_.gather<N>(row, t, q, qd, tau, tau_cmd, signals, qdot, qd_dot, extra);
    if (store_)
      store_->insert(store_->end(), row, row + layout_.width());
    else
      sink_.row(row);
    ++rows_;
    t_last_ = t;
  }
  std::size_t rows() const { return rows_; }
  double t_last(double otherwise) const { return rows_ ? t_last_ : otherwise; }
  void end(const LogEnd& how) { sink_.end(how); }

 private:
  LogSink& sink_;
  LogLayout layout_;
  std::vector<double>* store_ = nullptr;
  std::size_t rows_ = 0;
  double t_last_ = 0.0;
};

// Fills the log's LoopTorque (log.hpp) from inside the loop.
class TorqueTracker {
 public:
  TorqueTracker(LoopTorque& out, const Vec& tau_max, int n)
      : out_(out), tau_max_(tau_max), n_(n), limits_(tau_max.size() == n), prev_sat_(n, false) {
    out_.measured = true;
    out_.peak_tau = out_.peak_tau_cmd = out_.saturated_time = Vec::Zero(n);
    out_.time = 0.0;
  }
  // A point of the trajectory: peaks only.
  void point(const Vec& tau, const Vec& tau_cmd) {
    for (int i = 0; i < n_; ++i) {
      out_.peak_tau(i) = std::max(out_.peak_tau(i), std::abs(tau(i)));
      out_.peak_tau_cmd(i) = std::max(out_.peak_tau_cmd(i), std::abs(tau_cmd(i)));
    }
  }
  // The end of an accepted step (or the initial state): peaks, and the saturated time of the step
  // by the trapezoidal rule on the indicator |tau_cmd_i| > tau_max_i.
  void step_end(double t, const Vec& tau, const Vec& tau_cmd) {
    point(tau, tau_cmd);
    const double h = started_ ? t - t_prev_ : 0.0;
    for (int i = 0; i < tau_cmd.size(); ++i) {
      const bool sat = saturated(tau_cmd, i);
      out_.saturated_time(i) +=
          0.5 * h * (static_cast<double>(sat) + static_cast<double>(prev_sat_[i]));
      prev_sat_[i] = sat;
    }
    out_.time += h;
    t_prev_ = t;
    started_ = true;
  }
  // Sampled mode: a torque held over the next h seconds (zero-order hold).
  void held(double h, const Vec& tau, const Vec& tau_cmd) {
    point(tau, tau_cmd);
    if (limits_)
      for (int i = 0; i < n_; ++i)
        if (saturated(tau_cmd, i)) out_.saturated_time(i) += h;
    out_.time += h;
  }

 private:
  bool saturated(const Vec& tau_cmd, int i) const {
    return limits_ && std::abs(tau_cmd(i)) > tau_max_(i);
  }
  LoopTorque& out_;
  Vec tau_max_;
  int n_;
  bool limits_;
  std::vector<bool> prev_sat_;
  double t_prev_ = 0.0;
  bool started_ = false;
};

// The closed loop in continuous time: x = [q; q'; s].
class ClosedLoop {
 public:
  ClosedLoop(const model::Manipulator& plant, const control::Controller& c,
             const SimulationOptions& o, const StopFlag* stop)
      : plant_(plant),
        c_(c),
        o_(o),
        stop_(stop),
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
  // The torques at an accepted step's end state x(t), into the tracker; then the stop request.
  void accepted_step(const double* x, double t, TorqueTracker& tracker) {
    poll_stop(stop_, t);
    unpack(x, q_, qdot_, s_);
    torque(t, q_, qdot_, s_, tau_cmd_, tau_, s_dot_);
    tracker.step_end(t, tau_, tau_cmd_);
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
  const StopFlag* stop_;
  int n_, m_;
  Vec nan_, qddot_;
  Vec q_, qdot_, tau_cmd_, tau_;  // accepted_step()'s scratch
  StateVec s_, s_dot_;
  // Workspaces of the plant and of the controller's model, made once here.
  std::unique_ptr<model::ManipulatorData> plant_data_, controller_data_;
};

void check_state(double t, const Vec& q, const Vec& qdot, const StateVec& s, double max_qdot) {
  if (!finite(q) || !finite(qdot) || !s.allFinite()) throw Diverged{t, "state became NaN/Inf"};
  const double v = qdot.cwiseAbs().maxCoeff();
  if (v > max_qdot)
    throw Diverged{
        t, fmt::format("|q'| = {:.4g} rad/s exceeds simulation.max_qdot = {:.4g}", v, max_qdot)};
}

// Logs one row of the continuous loop at state x and time t.
void log_row(RowLogger& log, ClosedLoop& loop, const trajectory::Trajectory& desired,
             const double* x, double t, double max_qdot, TorqueTracker& tracker) {
  Vec q, qdot, tau_cmd, tau;
  StateVec s, s_dot;
  loop.unpack(x, q, qdot, s);
  check_state(t, q, qdot, s, max_qdot);
  loop.torque(t, q, qdot, s, tau_cmd, tau, s_dot);
  trajectory::Desired d;
  desired.evaluate(t, d);
  SignalVec sig;
  loop.signals(t, q, s, sig);
  tracker.point(tau, tau_cmd);
  log.append(t, q, d.q, tau, tau_cmd, sig, qdot, d.qdot);
}

// The logged instants t0 + k log_dt, k = 0..n, the last exactly t0 + duration: computed when asked
// (a vector of them would grow with the run like the log itself).
struct OutputTimes {
  double t0 = 0.0, log_dt = 1.0, t_end = 0.0;
  long n = 0;
  double operator()(long k) const { return k == n ? t_end : t0 + static_cast<double>(k) * log_dt; }
};

OutputTimes output_times(const SimulationOptions& o) {
  return {o.t0, o.log_dt, o.t0 + o.duration, std::lround(o.duration / o.log_dt)};
}

// A dense-output stepper that reports each accepted step's end state to `on_step` and otherwise
// forwards to the wrapped one, so integrate_times() steps and interpolates exactly as without it.
template <class Dense, class OnStep>
class StepReporting {
 public:
  using stepper_category = odeint::dense_output_stepper_tag;
  using state_type = typename Dense::state_type;
  using value_type = typename Dense::value_type;
  using deriv_type = typename Dense::deriv_type;
  using time_type = typename Dense::time_type;
  StepReporting(Dense& st, OnStep& on_step) : st_(&st), on_(&on_step) {}
  template <class System>
  std::pair<time_type, time_type> do_step(System system) {
    const auto r = st_->do_step(system);
    (*on_)(st_->current_state(), st_->current_time());
    return r;
  }
  template <class S>
  void initialize(const S& x0, time_type t0, time_type dt0) {
    st_->initialize(x0, t0, dt0);
  }
  template <class S>
  void calc_state(time_type t, S& x) const {
    st_->calc_state(t, x);
  }
  template <class S>
  void calc_state(time_type t, const S& x) const {
    st_->calc_state(t, x);
  }
  const state_type& current_state() const { return st_->current_state(); }
  time_type current_time() const { return st_->current_time(); }
  const state_type& previous_state() const { return st_->previous_state(); }
  time_type previous_time() const { return st_->previous_time(); }
  time_type current_time_step() const { return st_->current_time_step(); }

 private:
  Dense* st_;
  OnStep* on_;
};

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

void run_dopri5(ClosedLoop& loop, RowLogger& log, const trajectory::Trajectory& desired, State x,
                const SimulationOptions& o, RunStats& st, TorqueTracker& tracker) {
  auto system = [&](const State& xs, State& dxdt, double t) {
    loop.rhs(xs.data(), dxdt.data(), t);
  };
  auto observer = [&](const State& xs, double t) {
    log_row(log, loop, desired, xs.data(), t, o.max_qdot, tracker);
  };
  auto on_step = [&](const State& xs, double t) { loop.accepted_step(xs.data(), t, tracker); };
  const OutputTimes times = output_times(o);
  using TimeIt = boost::transform_iterator<OutputTimes, boost::counting_iterator<long>, double>;
  const TimeIt first(boost::counting_iterator<long>(0), times);
  const TimeIt last(boost::counting_iterator<long>(times.n + 1), times);
  auto dense = odeint::make_dense_output(o.atol, o.rtol, odeint::runge_kutta_dopri5<State>());
  StepReporting<decltype(dense), decltype(on_step)> stepper(dense, on_step);
  loop.accepted_step(x.data(), o.t0, tracker);
  try {
    st.steps = static_cast<long>(odeint::integrate_times(
        stepper, system, x, first, last, 1e-4, observer, RunStepBudget(o.max_steps, &st.steps)));
  } catch (const odeint::step_adjustment_error& e) {
    throw Diverged{log.t_last(o.t0), std::string("dopri5: ") + e.what()};
  } catch (const odeint::no_progress_error& e) {
    throw Diverged{log.t_last(o.t0), std::string("dopri5: ") + e.what()};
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

// "CVODE failed with flag F (NAME)"; SUNDIALS mallocs the name, freed here.
std::string cvode_failure(const char* what, int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  const std::string text =
      fmt::format("{} failed with flag {} ({})", what, flag, name ? name : "?");
  std::free(name);
  return text;
}

// Advances CVODE to `tout` one step at a time (CV_ONE_STEP), reporting each accepted step to the
// tracker, then interpolates at tout into `out` - what CV_NORMAL does internally, so the logged
// values are the same. `t` is the solver's time, updated; `steps` counts the whole run's steps
// against max_steps (the budget is for the run, not for one log interval).
void cvode_advance(void* mem, CvodeUser& user, ClosedLoop& loop, sunrealtype tout, N_Vector y,
                   N_Vector out, sunrealtype& t, long max_steps, long& steps,
                   TorqueTracker& tracker) {
  while (t < tout) {
    if (++steps > max_steps)
      throw Diverged{t, fmt::format("the run took more than simulation.max_steps = {} solver "
                                    "steps (raise it there)",
                                    max_steps)};
    const int flag = CVode(mem, tout, y, &t, CV_ONE_STEP);
    if (user.failed) throw user.why;
    if (flag < 0) throw Diverged{t, cvode_failure("CVODE", flag)};
    loop.accepted_step(N_VGetArrayPointer(y), t, tracker);
  }
  const int flag = CVodeGetDky(mem, tout, 0, out);
  if (flag < 0) throw Diverged{t, cvode_failure("CVodeGetDky", flag)};
}

void run_cvode(ClosedLoop& loop, RowLogger& log, const trajectory::Trajectory& desired,
               const State& x0, const SimulationOptions& o, RunStats& st, TorqueTracker& tracker) {
  const int N = loop.size();
  SUNContext ctx = nullptr;
  if (SUNContext_Create(nullptr, &ctx) != 0) throw std::runtime_error("SUNContext_Create failed");
  N_Vector y = N_VNew_Serial(N, ctx);
  for (int i = 0; i < N; ++i) NV_Ith_S(y, i) = x0[i];
  N_Vector y_out = N_VClone(y);  // the state interpolated at a logged instant
  void* mem = CVodeCreate(CV_BDF, ctx);
  SUNMatrix A = SUNDenseMatrix(N, N, ctx);
  SUNLinearSolver LS = SUNLinSol_Dense(y, A, ctx);
  CvodeUser user{&loop};
  auto cleanup = [&] {
    CVodeFree(&mem);
    SUNLinSolFree(LS);
    SUNMatDestroy(A);
    N_VDestroy(y_out);
    N_VDestroy(y);
    SUNContext_Free(&ctx);
  };
  CVodeInit(mem, cvode_rhs, o.t0, y);
  CVodeSStolerances(mem, o.rtol, o.atol);
  CVodeSetLinearSolver(mem, LS, A);
  CVodeSetUserData(mem, &user);

  CVodeSetMaxStep(mem, o.log_dt);  // never step over a logging instant's worth of relay switching
  const OutputTimes times = output_times(o);
  try {
    log_row(log, loop, desired, N_VGetArrayPointer(y), times(0), o.max_qdot, tracker);
    loop.accepted_step(N_VGetArrayPointer(y), times(0), tracker);
    sunrealtype t = times(0);
    long run_steps = 0;
    for (long k = 1; k <= times.n; ++k) {
      cvode_advance(mem, user, loop, times(k), y, y_out, t, o.max_steps, run_steps, tracker);
      log_row(log, loop, desired, N_VGetArrayPointer(y_out), times(k), o.max_qdot, tracker);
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
                    const SimulationOptions& o, RowLogger& log, LoopTorque& torque, RunStats& st,
                    const StopFlag* stop) {
  ClosedLoop loop(plant, c, o, stop);
  const int n = plant.dof();
  TorqueTracker tracker(torque, c.tau_max(), n);
  StateVec s;
  c.initial_state(o.t0, x0.q, s);
  State x(loop.size());
  for (int i = 0; i < n; ++i) {
    x[i] = x0.q(i);
    x[n + i] = x0.qdot(i);
  }
  for (int i = 0; i < s.size(); ++i) x[2 * n + i] = s(i);
  try {
    if (o.integrator == Integrator::dopri5)
      run_dopri5(loop, log, desired, x, o, st, tracker);
    else
      run_cvode(loop, log, desired, x, o, st, tracker);
  } catch (...) {
    st.rhs_evals = loop.evals;
    throw;
  }
  st.rhs_evals = loop.evals;
}

// Encoder, noise and delay between the true position and what the controller receives.
class Sensor {
 public:
  Sensor(const SensorOptions& o, int n)
      : o_(o),
        ideal_(!(o.counts_per_rev > 0) && !(o.noise_std > 0) && o.delay_samples <= 0),
        rng_(o.seed),
        noise_(0.0, 1.0),
        n_(n) {}
  // The measurement of q_true, valid until the next call (an ideal sensor: q_true itself).
  const Vec& measure(const Vec& q_true) {
    if (ideal_) return q_true;
    y_ = q_true;
    if (o_.counts_per_rev > 0) {
      const double step = 2.0 * M_PI / o_.counts_per_rev;
      for (int i = 0; i < n_; ++i) y_(i) = step * std::floor(y_(i) / step + 0.5);
    }
    if (o_.noise_std > 0)
      for (int i = 0; i < n_; ++i) y_(i) += o_.noise_std * noise_(rng_);
    if (o_.delay_samples <= 0) return y_;
    buffer_.push_back(y_);
    out_ = buffer_.front();
    if (static_cast<int>(buffer_.size()) > o_.delay_samples) buffer_.pop_front();
    return out_;
  }

 private:
  SensorOptions o_;
  bool ideal_;  // no quantisation, noise or delay: the measurement is the true position
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_;
  int n_;
  Vec y_, out_;
  std::deque<Vec> buffer_;
};

// The applied torque of sample k: the controller's (already within tau_max) moved at most
// torque_rate_max * h from the previous sample's. The first sample is applied as commanded (the
// arm is held until t0 with that torque, so the rate limit starts from it).
void rate_limit(const Vec& rate, double h, long k, const Vec& tau, Vec& applied) {
  if (rate.size() == 0 || k == 0) {
    applied = tau;
    return;
  }
  for (int i = 0; i < tau.size(); ++i) {
    const double step = rate(i) * h;
    applied(i) = std::clamp(tau(i), applied(i) - step, applied(i) + step);
  }
}

// rate_limit() as the loop applies it: the controller's torque itself when there is no limit.
class AppliedTorque {
 public:
  AppliedTorque(const Vec& rate, double h) : rate_(rate), h_(h) {}
  const Vec& operator()(long k, const Vec& tau) {
    if (rate_.size() == 0) return tau;
    rate_limit(rate_, h_, k, tau, applied_);
    return applied_;
  }

 private:
  const Vec& rate_;
  double h_;
  Vec applied_;
};

// x * 0 is 0 for a finite x and NaN otherwise: added up over the first n values of v, a
// finiteness test of all of them that costs one compare at the end.
template <class V>
double zero_if_finite(const V& v, Eigen::Index n) {
  double zero = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) zero += v(i) * 0.0;
  return zero;
}

// The sampled loop (see simulator.hpp) with the joint count fixed at compile time when N > 0 (the
// 2-link arm: the per-sample loops unroll), else the plant's: the same operations in the same
// order either way. The checks pass on one compare; when it fails, the general check (check_state
// or the controller's) reports what is wrong.
template <int N>
class SampledLoop {
 public:
  SampledLoop(const Plant& plant, const control::Controller& c,
              const trajectory::Trajectory& desired, const SimulationOptions& o,
              const SensorOptions& so, RowLogger& log, LoopTorque& torque)
      : plant_(plant),
        c_(c),
        desired_(desired),
        o_(o),
        log_(log),
        n_(N > 0 ? N : plant.dof()),
        pd_(plant.make_data()),
        sensor_(so, plant.dof()),
        applied_(plant.effects().torque_rate_max, 1.0 / o.rate_hz),
        data_(c.make_data()),
        tracker_(torque, c.tau_max(), plant.dof()),
        extra_(!plant.nominal()),
        same_desired_(c.desired_trajectory() == &desired) {}

  void run(const InitialState& x0, RunStats& st, const StopFlag* stop) {
    const long ticks = std::lround(o_.duration * o_.rate_hz), every = std::max(1, o_.log_every);
    const double h = 1.0 / o_.rate_hz;
    plant_.reset(o_.t0, x0.q, x0.qdot, *pd_);
    for (long k = 0, next_logged = 0; k <= ticks; ++k) {
      const double t = o_.t0 + static_cast<double>(k) / o_.rate_hz;
      poll_stop(stop, t);
      st.rhs_evals = pd_->rhs_evals;
      check_state_at(t);
      const bool logged = k == next_logged || k == ticks;
      if (k == next_logged) next_logged += every;
      const Vec& applied = applied_(k, control(t, k, logged));
      if (logged) log_row(t, applied);
      if (k == ticks) {
        tracker_.point(applied, data_.tau_cmd);
        break;
      }
      tracker_.held(h, applied, data_.tau_cmd);
      const std::string failed = plant_.step(t, h, applied, *pd_);
      if (!failed.empty()) throw Diverged{t + h, failed};
      ++st.steps;
    }
    st.rhs_evals = pd_->rhs_evals;
  }

 private:
  // check_state() of the plant's state and the controller's. The controller's state needs no
  // second look here: it is checked after each update (control()) and holds make_data()'s zeros
  // before the first.
  void check_state_at(double t) const {
    const Vec &q = pd_->q, &qdot = pd_->qdot;
    const int n = N > 0 ? N : n_;
    double v = 0.0;
    for (int i = 0; i < n; ++i) v = std::max(v, std::abs(qdot(i)));
    const double zero = zero_if_finite(q, n) + zero_if_finite(qdot, n);
    if (!(zero == 0.0 && v <= o_.max_qdot)) check_state(t, q, qdot, data_.s, o_.max_qdot);
  }
  // The controller's torque at sample k; a logged sample takes its signals from the update (no
  // second trajectory and regressor pass).
  const Vec& control(double t, long k, bool logged) {
    const Vec& q_meas = sensor_.measure(pd_->q);
    if (k == 0) c_.reset(t, q_meas, data_);
    const Vec* qdot_meas = c_.needs_velocity() ? &pd_->qdot : nullptr;
    const Vec& tau = logged      ? c_.update_and_signals(t, q_meas, qdot_meas, data_, sig_)
                     : qdot_meas ? c_.update(t, q_meas, *qdot_meas, data_)
                                 : c_.update(t, q_meas, data_);
    const double zero =
        zero_if_finite(tau, N > 0 ? N : tau.size()) + zero_if_finite(data_.s, data_.s.size());
    if (!(zero == 0.0)) throw Diverged{t, "controller produced a non-finite torque or state"};
    return tau;
  }
  void log_row(double t, const Vec& applied) {
    // qd(t), qd'(t) as the update evaluated them (the same bits), else evaluated here.
    const bool shared = same_desired_ && data_.desired_valid;
    if (!shared) desired_.evaluate(t, d_);
    log_.append<N>(t, pd_->q, shared ? data_.qd : d_.q, applied, data_.tau_cmd, sig_, pd_->qdot,
                   shared ? data_.qd_dot : d_.qdot, extra_ ? pd_->tau_ext : Vec());
  }

  const Plant& plant_;
  const control::Controller& c_;
  const trajectory::Trajectory& desired_;
  const SimulationOptions& o_;
  RowLogger& log_;
  int n_;
  std::unique_ptr<PlantData> pd_;
  Sensor sensor_;
  AppliedTorque applied_;
  control::ControllerData data_;
  trajectory::Desired d_;
  SignalVec sig_;
  TorqueTracker tracker_;
  bool extra_, same_desired_;
};

void run_sampled(const Plant& plant, const control::Controller& c,
                 const trajectory::Trajectory& desired, const InitialState& x0,
                 const SimulationOptions& o, const SensorOptions& so, RowLogger& log,
                 LoopTorque& torque, RunStats& st, const StopFlag* stop, bool general) {
  if (plant.dof() == 2 && !general)
    SampledLoop<2>(plant, c, desired, o, so, log, torque).run(x0, st, stop);
  else
    SampledLoop<0>(plant, c, desired, o, so, log, torque).run(x0, st, stop);
}

// Runs `run` into the logger, timing it into st.wall_s, and tells the sink how it ended: a
// divergence ends the log with its status and message (the rows up to it are kept).
template <class Run>
void timed_run(RowLogger& log, std::size_t expected_rows, RunStats& st, Run run) {
  const auto start = std::chrono::steady_clock::now();
  LogEnd how;
  log.begin(expected_rows);
  try {
    run(how.loop_torque);
  } catch (const Diverged& d) {
    how.status = Status::diverged;
    how.t_failure = d.t;
    how.message = fmt::format("diverged at t = {:.6g} s: {}", d.t, d.why);
  } catch (...) {
    st.rows = log.rows();
    throw;
  }
  st.rows = log.rows();
  st.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  log.end(how);
}

// The log's channels: the controller's, then the plant's external torque when there is a plant.
std::vector<control::Channel> log_channels(const Plant& plant, const control::Controller& c) {
  auto channels = c.channels();
  if (!plant.nominal()) channels.push_back({"tau_ext", plant.dof()});
  return channels;
}

void run_logged(const Plant& plant, const control::Controller& c,
                const trajectory::Trajectory& desired, const InitialState& x0,
                const SimulationOptions& o, const SensorOptions& so, LogSink& sink, RunStats* stats,
                const StopFlag* stop, bool general = false) {
  RunStats local;
  RunStats& st = stats ? *stats : local;
  st = {};
  RowLogger log(sink, LogLayout(plant.dof(), log_channels(plant, c)));
  timed_run(log, expected_log_rows(o), st, [&](LoopTorque& torque) {
    run_sampled(plant, c, desired, x0, o, so, log, torque, st, stop, general);
  });
}

void check_dofs(int plant, const control::Controller& controller,
                const trajectory::Trajectory& desired) {
  if (plant != controller.dof() || desired.dof() != plant)
    throw std::invalid_argument("simulate: plant, controller and trajectory dof differ");
}

}  // namespace

std::size_t expected_log_rows(const SimulationOptions& o) {
  if (o.mode == Mode::continuous) return static_cast<std::size_t>(output_times(o).n) + 1;
  const long ticks = std::lround(o.duration * o.rate_hz);
  const long every = std::max(1, o.log_every);
  return static_cast<std::size_t>(ticks / every + 1 + (ticks % every != 0));
}

void simulate_into(const model::Manipulator& plant, const control::Controller& controller,
                   const trajectory::Trajectory& desired, const InitialState& x0,
                   const SimulationOptions& options, const SensorOptions& sensor, LogSink& sink,
                   RunStats* stats, const StopFlag* stop) {
  check_dofs(plant.dof(), controller, desired);
  if (options.mode == Mode::sampled) {  // the nominal arm as a plant with nothing added
    const ArmctlPlant nominal(
        std::shared_ptr<const model::Manipulator>(std::shared_ptr<void>(), &plant),
        options.substeps);
    run_logged(nominal, controller, desired, x0, options, sensor, sink, stats, stop);
    return;
  }
  RunStats local;
  RunStats& st = stats ? *stats : local;
  st = {};
  RowLogger log(sink, LogLayout(plant.dof(), controller.channels()));
  timed_run(log, expected_log_rows(options), st, [&](LoopTorque& torque) {
    run_continuous(plant, controller, desired, x0, options, log, torque, st, stop);
  });
}

void simulate_into(const Plant& plant, const control::Controller& controller,
                   const trajectory::Trajectory& desired, const InitialState& x0,
                   const SimulationOptions& options, const SensorOptions& sensor, LogSink& sink,
                   RunStats* stats, const StopFlag* stop) {
  check_dofs(plant.dof(), controller, desired);
  if (options.mode != Mode::sampled)
    throw std::invalid_argument("simulate: a plant runs in sampled mode only");
  run_logged(plant, controller, desired, x0, options, sensor, sink, stats, stop);
}

void detail::simulate_into_general(const Plant& plant, const control::Controller& controller,
                                   const trajectory::Trajectory& desired, const InitialState& x0,
                                   const SimulationOptions& options, const SensorOptions& sensor,
                                   LogSink& sink, RunStats* stats) {
  check_dofs(plant.dof(), controller, desired);
  if (options.mode != Mode::sampled)
    throw std::invalid_argument("simulate: a plant runs in sampled mode only");
  run_logged(plant, controller, desired, x0, options, sensor, sink, stats, nullptr, true);
}

Log simulate(const model::Manipulator& plant, const control::Controller& controller,
             const trajectory::Trajectory& desired, const InitialState& x0,
             const SimulationOptions& options, const SensorOptions& sensor, RunStats* stats,
             const StopFlag* stop) {
  Log log;
  simulate_into(plant, controller, desired, x0, options, sensor, log, stats, stop);
  return log;
}

Log simulate(const Plant& plant, const control::Controller& controller,
             const trajectory::Trajectory& desired, const InitialState& x0,
             const SimulationOptions& options, const SensorOptions& sensor, RunStats* stats,
             const StopFlag* stop) {
  Log log;
  simulate_into(plant, controller, desired, x0, options, sensor, log, stats, stop);
  return log;
}

}  // namespace armctl::simulation

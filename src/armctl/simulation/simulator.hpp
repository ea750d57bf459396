#pragma once
/// @file
/// The closed loop: a true arm (the plant), a controller that sees measured positions only, and
/// the desired trajectory, simulated in one of two modes:
///   continuous - plant and controller states integrated together by an error-controlled solver
///                (odeint dopri5, or SUNDIALS CVODE BDF for the stiff relay-like loop);
///   sampled    - the controller runs at rate_hz with zero-order hold, the plant is integrated
///                between samples; time is an integer tick count.
///
/// Thread safety: simulate() and simulate_into() keep all their state on the call's stack and
/// only read the plant, controller and trajectory (const objects), so any number of runs may
/// go on at once in different threads, sharing those objects; a sink belongs to one run.
#include <atomic>
#include <cstdint>
#include <string>

#include "armctl/control/controller.hpp"
#include "armctl/model/manipulator.hpp"
#include "armctl/simulation/log.hpp"
#include "armctl/trajectory/trajectory.hpp"

namespace armctl::simulation {

/// How the loop is simulated (see the file comment).
enum class Mode {
  continuous,  ///< plant and controller integrated together by an error-controlled solver
  sampled      ///< digital controller at SimulationOptions::rate_hz, zero-order hold
};
/// The solver of continuous mode.
enum class Integrator {
  dopri5,    ///< Boost.Odeint Dormand-Prince 5(4), dense output
  cvode_bdf  ///< SUNDIALS CVODE, BDF with a dense Newton solver (stiff loops)
};

/// The `simulation` section of a scenario (docs/scenario.md). Times in s.
struct SimulationOptions {
  Mode mode = Mode::continuous;                ///< continuous or sampled
  Integrator integrator = Integrator::dopri5;  ///< continuous mode: the solver
  double t0 = 0.0;                             ///< s, start time
  double duration = 20.0;                      ///< s, simulated span [t0, t0 + duration]
  double rtol = 1e-8;                          ///< continuous mode: relative tolerance
  double atol = 1e-10;                         ///< continuous mode: absolute tolerance
  double log_dt = 1e-3;                        ///< continuous mode: dense-output instants
  double rate_hz = 1000.0;                     ///< sampled mode: controller rate
  int substeps = 1;                            ///< sampled mode: RK4 steps of the plant per sample
  int log_every = 1;                           ///< sampled mode: log every k-th sample
  double max_qdot = 100.0;                     ///< rad/s; above it the run is declared diverged
  long max_steps = 5'000'000;                  ///< continuous mode: solver step budget
};

/// Sensor effects in sampled mode, each off by default and seeded.
struct SensorOptions {
  double counts_per_rev = 0.0;  ///< encoder quantisation; 0 = none
  double noise_std = 0.0;       ///< rad, Gaussian
  int delay_samples = 0;        ///< measurement delay in samples
  std::uint64_t seed = 1;       ///< seed of the noise generator
};

/// What a run cost, filled by simulate() when asked for (also when it stops early).
struct RunStats {
  long rhs_evals = 0;    ///< plant dynamics evaluations (right-hand sides)
  long steps = 0;        ///< accepted solver steps (continuous) or control samples (sampled)
  double wall_s = 0.0;   ///< s of wall-clock time of the loop
  std::size_t rows = 0;  ///< rows logged (handed to the sink)
};

/// The arm's state at t0.
struct InitialState {
  Vec q;     ///< rad, joint positions
  Vec qdot;  ///< rad/s, joint velocities
};

/// Rows a run logs when it does not stop early.
std::size_t expected_log_rows(const SimulationOptions& options);

/// A cooperative stop request: a flag another thread (or a signal handler) sets to end a run early.
/// The loop reads it (one relaxed atomic load) once per control sample in sampled mode and once
/// per accepted solver step in continuous mode, never inside the dynamics; a null pointer costs
/// one predictable branch. When set, the run throws armctl::Interrupted ("interrupted at t = ...")
/// and the sink gets no end().
using StopFlag = std::atomic<bool>;

/// Runs the loop, handing each logged row to `sink` as it is produced (simulation/log_sink.hpp);
/// a divergence is not an exception: the sink gets the rows so far and end() with
/// status == diverged and a message. Any other exception (one a sink throws, say) propagates
/// without end().
/// @param plant       the true arm; its dof must equal the controller's and the trajectory's
/// @param controller  the control law (seen: measured positions only, unless it needs velocity)
/// @param desired     the desired trajectory qd
/// @param x0          the state at options.t0
/// @param options     mode, span, tolerances or rate
/// @param sensor      sampled mode: quantisation, noise, delay
/// @param sink        receives begin(), the rows, end()
/// @param stats       filled with the run's cost when not null
/// @param stop        when not null and set during the run: armctl::Interrupted (see StopFlag)
/// @throws std::invalid_argument when the dofs differ
/// @throws armctl::Interrupted when `stop` is set
void simulate_into(const model::Manipulator& plant, const control::Controller& controller,
                   const trajectory::Trajectory& desired, const InitialState& x0,
                   const SimulationOptions& options, const SensorOptions& sensor, LogSink& sink,
                   RunStats* stats = nullptr, const StopFlag* stop = nullptr);
class Plant;
/// The same with a plant (see simulate below): sampled mode only.
/// @throws std::invalid_argument when the dofs differ or options.mode is continuous
/// @throws armctl::Interrupted when `stop` is set
void simulate_into(const Plant& plant, const control::Controller& controller,
                   const trajectory::Trajectory& desired, const InitialState& x0,
                   const SimulationOptions& options, const SensorOptions& sensor, LogSink& sink,
                   RunStats* stats = nullptr, const StopFlag* stop = nullptr);

namespace detail {
/// simulate_into() of a plant with the sampled loop's joint count left to run time also for a
/// 2-link plant, whose runs otherwise take the loop's compile-time 2-link form: the general form,
/// for tests that compare the two bit for bit.
/// @throws std::invalid_argument when the dofs differ or options.mode is continuous
void simulate_into_general(const Plant& plant, const control::Controller& controller,
                           const trajectory::Trajectory& desired, const InitialState& x0,
                           const SimulationOptions& options, const SensorOptions& sensor,
                           LogSink& sink, RunStats* stats = nullptr);
}  // namespace detail

/// The same into an in-memory Log, returned (its rows grow with the run: a long run at a fine
/// log_dt is better streamed with simulate_into).
/// @throws std::invalid_argument when the dofs differ
/// @throws armctl::Interrupted when `stop` is set
Log simulate(const model::Manipulator& plant, const control::Controller& controller,
             const trajectory::Trajectory& desired, const InitialState& x0,
             const SimulationOptions& options, const SensorOptions& sensor = {},
             RunStats* stats = nullptr, const StopFlag* stop = nullptr);

/// The same with a plant that may differ from the controller's model (simulation/plant.hpp):
/// sampled mode only (the controller is digital); the applied torque obeys the plant's
/// torque-rate limit, and the log gains the plant's external torque tau_ext1..n when the plant
/// is not nominal.
/// @throws std::invalid_argument when the dofs differ or options.mode is continuous
/// @throws armctl::Interrupted when `stop` is set
Log simulate(const Plant& plant, const control::Controller& controller,
             const trajectory::Trajectory& desired, const InitialState& x0,
             const SimulationOptions& options, const SensorOptions& sensor = {},
             RunStats* stats = nullptr, const StopFlag* stop = nullptr);

}  // namespace armctl::simulation

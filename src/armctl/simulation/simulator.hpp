#pragma once
// The closed loop: a true arm (the plant), a controller that sees measured positions only, and
// the desired trajectory, simulated in one of two modes:
//   continuous - plant and controller states integrated together by an error-controlled solver
//                (odeint dopri5, or SUNDIALS CVODE BDF for the stiff relay-like loop);
//   sampled    - the controller runs at rate_hz with zero-order hold, the plant is integrated
//                between samples; time is an integer tick count.
#include <cstdint>
#include <string>

#include "armctl/control/controller.hpp"
#include "armctl/model/manipulator.hpp"
#include "armctl/simulation/log.hpp"
#include "armctl/trajectory/trajectory.hpp"

namespace armctl::simulation {

enum class Mode { continuous, sampled };
enum class Integrator { dopri5, cvode_bdf };

struct SimulationOptions {
  Mode mode = Mode::continuous;
  Integrator integrator = Integrator::dopri5;
  double t0 = 0.0;
  double duration = 20.0;
  double rtol = 1e-8, atol = 1e-10;  // continuous mode
  double log_dt = 1e-3;              // continuous mode: dense-output instants
  double rate_hz = 1000.0;           // sampled mode: controller rate
  int substeps = 1;                  // sampled mode: RK4 steps of the plant per sample
  int log_every = 1;                 // sampled mode: log every k-th sample
  double max_qdot = 100.0;           // rad/s; above it the run is declared diverged
  long max_steps = 5'000'000;        // continuous mode: solver step budget
};

// Sensor effects in sampled mode, each off by default and seeded.
struct SensorOptions {
  double counts_per_rev = 0.0;  // encoder quantisation; 0 = none
  double noise_std = 0.0;       // rad, Gaussian
  int delay_samples = 0;        // measurement delay in samples
  std::uint64_t seed = 1;
};

struct RunStats {
  long rhs_evals = 0;
  long steps = 0;
  double wall_s = 0.0;
  std::size_t rows = 0;  // rows logged (handed to the sink)
};

struct InitialState {
  Vec q, qdot;
};

// Rows a run logs when it does not stop early.
std::size_t expected_log_rows(const SimulationOptions& options);

// Runs the loop, handing each logged row to `sink` as it is produced (simulation/log_sink.hpp);
// a divergence is not an exception: the sink gets the rows so far and end() with
// status == diverged and a message. Any other exception (one a sink throws, say) propagates
// without end().
void simulate_into(const model::Manipulator& plant, const control::Controller& controller,
                   const trajectory::Trajectory& desired, const InitialState& x0,
                   const SimulationOptions& options, const SensorOptions& sensor, LogSink& sink,
                   RunStats* stats = nullptr);
class Plant;
// The same with a plant (see simulate below).
void simulate_into(const Plant& plant, const control::Controller& controller,
                   const trajectory::Trajectory& desired, const InitialState& x0,
                   const SimulationOptions& options, const SensorOptions& sensor, LogSink& sink,
                   RunStats* stats = nullptr);

// The same into an in-memory Log, returned.
Log simulate(const model::Manipulator& plant, const control::Controller& controller,
             const trajectory::Trajectory& desired, const InitialState& x0,
             const SimulationOptions& options, const SensorOptions& sensor = {},
             RunStats* stats = nullptr);

// The same with a plant that may differ from the controller's model (simulation/plant.hpp):
// sampled mode only (the controller is digital); the applied torque obeys the plant's
// torque-rate limit, and the log gains the plant's external torque tau_ext1..n when the plant
// is not nominal.
Log simulate(const Plant& plant, const control::Controller& controller,
             const trajectory::Trajectory& desired, const InitialState& x0,
             const SimulationOptions& options, const SensorOptions& sensor = {},
             RunStats* stats = nullptr);

}  // namespace armctl::simulation

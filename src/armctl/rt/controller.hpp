#pragma once
/// @file
/// The real-time controller API: what a robot driver or a ros2_control plugin wraps.
///
/// Create (may allocate, validates, throws), reset at activation, then step once per sample:
/// @code
///   auto c = armctl::rt::Controller::from_scenario(armctl::io::load_scenario("paper.yaml"));
///   c.reset(t0, q0);                                      // on_activate
///   armctl::Vec tau(c.dof());
///   for (;;) { armctl::rt::Status s = c.step(t, q, tau); /* write tau */ }   // update()
/// @endcode
/// step() is noexcept, performs no heap allocation, runs in bounded time (fixed loops over the
/// joint and parameter counts, no iteration to convergence) and reports problems in its Status.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "armctl/analysis/admissibility.hpp"
#include "armctl/control/bounded_adaptive_ofb.hpp"
#include "armctl/control/controller.hpp"
#include "armctl/io/scenario.hpp"
#include "armctl/model/manipulator.hpp"
#include "armctl/trajectory/streamed.hpp"
#include "armctl/trajectory/trajectory.hpp"
#include "armctl/types.hpp"

namespace armctl::rt {

/// Bits of Status::flags. The `held_*` bits mean the torque of the previous accepted sample
/// (zero before the first one) was returned and the controller state was left unchanged.
enum Flag : std::uint32_t {
  kSaturated = 1u << 0,            ///< at least one joint's command exceeded its torque limit (16)
  kHeldNonFiniteInput = 1u << 1,   ///< t, q_measured or the reference held a NaN or an infinity
  kHeldNonFiniteOutput = 1u << 2,  ///< the law produced a non-finite torque or state (rolled back)
  kHeldTimeNotIncreasing = 1u << 3,  ///< t was not later than the last accepted sample
  kHeldNotReset = 1u << 4,           ///< step() before a successful reset()
  kHeldBadArgument =
      1u << 5,  ///< a vector of the wrong size, or a reference without a streamed one
  kHeldInternalError = 1u << 6,  ///< an exception inside the law (a bug): caught, never thrown
  kLatePeriod = 1u << 7,         ///< measured period above Options::late_factor x nominal_period
};
/// All `held_*` bits.
inline constexpr std::uint32_t kHeldMask = kHeldNonFiniteInput | kHeldNonFiniteOutput |
                                           kHeldTimeNotIncreasing | kHeldNotReset |
                                           kHeldBadArgument | kHeldInternalError;

/// The outcome of one reset() or step(); plain data, cheap to copy.
struct Status {
  std::uint32_t flags = 0;             ///< Flag bits
  std::uint32_t saturated_joints = 0;  ///< bit i set: joint i+1 was saturated this sample
  /// No flag raised.
  bool ok() const noexcept { return flags == 0; }
  /// The previous torque was held (the sample was rejected).
  bool held() const noexcept { return (flags & kHeldMask) != 0; }
  /// Joint `i` (0-based) was saturated this sample.
  bool joint_saturated(int i) const noexcept { return ((saturated_joints >> i) & 1u) != 0; }
};

/// A static, human-readable name of one flag ("saturated", "held_non_finite_input", ...).
const char* flag_name(Flag f) noexcept;

/// Settings of the real-time wrapper (not of the control law).
struct Options {
  /// Expected sample period in s; 0 disables the late-period check.
  double nominal_period = 0.0;
  /// A measured period above late_factor x nominal_period raises kLatePeriod (the step still runs,
  /// with the measured period).
  double late_factor = 1.5;
  /// Compute the logged signals (theta_hat, vartheta, ...) at every step; off saves one
  /// regressor evaluation per step.
  bool compute_signals = true;
  /// Horizon in s over which bounded_adaptive_ofb() evaluates the admissibility conditions on a
  /// given trajectory.
  double check_horizon = 20.0;
};

/// Which desired trajectory a controller built from a scenario tracks.
enum class Reference {
  scenario,  ///< the scenario's trajectory, a function of time
  streamed,  ///< the caller's, passed to every step()
};

/// A digital controller for a real sampled loop, built on control::Controller's
/// make_data / reset / update.
///
/// Thread safety: one instance per control loop; reset() and step() must not run concurrently on
/// the same instance. Distinct instances share only immutable objects. Move-only.
class Controller {
 public:
  /// Wraps any control law. @throws std::invalid_argument if `law` is null.
  explicit Controller(std::shared_ptr<const control::Controller> law, Options options = {});

  /// The scenario's controller, gains and torque limits. With Reference::streamed the law is
  /// rebuilt from the scenario's controller section around a streamed reference. The
  /// admissibility conditions (16)-(19) are evaluated as `armctl check` does.
  /// @throws InputError naming the scenario's file and key when the section is invalid.
  static Controller from_scenario(const io::Scenario& sc, Options options = {},
                                  Reference reference = Reference::scenario);

  /// The paper's controller on `model` with `gains` and limits `tau_max` (N m per joint).
  /// With a `desired` trajectory, admissibility is evaluated over [0, Options::check_horizon]
  /// from zero initial error; with none, the reference is streamed and admissibility is not
  /// evaluated (it needs bounds on the trajectory).
  /// @throws std::invalid_argument when sizes disagree with the model.
  static Controller bounded_adaptive_ofb(
      std::shared_ptr<const model::Manipulator> model, control::BoundedAdaptiveOFBGains gains,
      Vec tau_max, std::shared_ptr<const trajectory::Trajectory> desired = nullptr,
      Options options = {});

  /// Moves the controller (its law, state and diagnostics); the source must not be used after.
  Controller(Controller&&) noexcept = default;
  /// Move assignment, as the move constructor.
  Controller& operator=(Controller&&) noexcept = default;
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  /// Number of joints.
  int dof() const noexcept { return n_; }
  /// The wrapped law (gains, channels, type).
  const control::Controller& law() const noexcept { return *law_; }
  /// True when step() takes a reference (Reference::streamed or no trajectory given).
  bool streamed() const noexcept { return streamed_ != nullptr; }
  /// The admissibility report of the gains, when it could be evaluated.
  const std::optional<analysis::AdmissibilityReport>& admissibility() const noexcept {
    return admissibility_;
  }

  /// Starts (or restarts) at time `t0` (s) from the first measurement `q0` (rad): sets the
  /// filter and estimator state of the law, clears the held torque to zero. No allocation.
  /// A non-finite or wrongly sized `q0` leaves the controller unreset (kHeldNotReset on step).
  Status reset(double t0, const Vec& q0) noexcept;
  /// Streamed form: also sets the reference of the first sample.
  Status reset(double t0, const Vec& q0, const trajectory::Desired& desired) noexcept;

  /// One sample at time `t` (s, strictly increasing) with the measured positions `q` (rad):
  /// advances the law's state over the measured period t - t_previous, writes the applied
  /// (saturated) torque to `tau` (N m, resized to dof() without allocating). Never throws.
  Status step(double t, const Vec& q, Vec& tau) noexcept;
  /// Streamed form: `desired` (qd and three derivatives) is the reference at `t`.
  Status step(double t, const Vec& q, const trajectory::Desired& desired, Vec& tau) noexcept;
  /// Plain-array form for C and FFI callers: `q` and `tau` point to dof() doubles.
  Status step(double t, const double* q, double* tau) noexcept;

  /// Applied torque of the last step (N m).
  const Vec& tau() const noexcept { return tau_out_; }
  /// Commanded torque before saturation of the last accepted step (N m).
  const Vec& tau_cmd() const noexcept { return data_.tau_cmd; }
  /// Status of the last reset() or step().
  Status status() const noexcept { return status_; }
  /// Time of the last accepted sample (s).
  double t() const noexcept { return data_.t; }
  /// Measured period of the last accepted step (s); 0 at the first sample.
  double last_period() const noexcept { return last_period_; }
  /// Accepted steps since the last reset().
  long steps() const noexcept { return steps_; }
  /// Held (rejected) steps since the last reset().
  long held_steps() const noexcept { return held_steps_; }

  /// The law's logged signal blocks, in order (e.g. theta_hat r entries, vartheta n entries).
  const std::vector<control::Channel>& channels() const noexcept { return channels_; }
  /// All signals at the last accepted sample, laid out as channels() (empty if
  /// Options::compute_signals is off).
  const SignalVec& signals() const noexcept { return signals_; }
  /// theta_hat (13) at the last accepted sample; empty if the law has none.
  std::span<const double> theta_hat() const noexcept { return block(theta_hat_); }
  /// vartheta (12) at the last accepted sample; empty if the law has none.
  std::span<const double> vartheta() const noexcept { return block(vartheta_); }

 private:
  struct Block {
    int offset = -1, size = 0;
  };
  Controller(std::shared_ptr<const control::Controller> law,
             std::shared_ptr<trajectory::Streamed> streamed, Options options);
  std::span<const double> block(Block b) const noexcept;
  Status advance(double t, const Vec& q) noexcept;
  Status hold(std::uint32_t why) noexcept;

  std::shared_ptr<const control::Controller> law_;
  std::shared_ptr<trajectory::Streamed> streamed_;
  Options options_;
  int n_ = 0;
  std::vector<control::Channel> channels_;
  Block theta_hat_, vartheta_;
  std::optional<analysis::AdmissibilityReport> admissibility_;

  control::ControllerData data_;
  StateVec s_saved_, s_dot_saved_;  // rollback copy for a rejected output
  Vec tau_cmd_saved_, tau_out_, tau_safe_, q_work_;
  SignalVec signals_;
  Status status_;
  bool reset_done_ = false;
  double last_period_ = 0.0;
  long steps_ = 0, held_steps_ = 0;
};

}  // namespace armctl::rt

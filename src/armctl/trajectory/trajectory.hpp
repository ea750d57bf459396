#pragma once
/// @file
/// A desired joint trajectory qd(t), three times differentiable (Section 2): the update law (13)
/// needs Yd' and hence the third derivative of qd.
#include <string>

#include "armctl/trajectory/cosine_form.hpp"
#include "armctl/types.hpp"

namespace armctl::trajectory {

/// The desired trajectory at one instant (rad, rad/s, rad/s^2, rad/s^3).
struct Desired {
  Vec q;       ///< qd
  Vec qdot;    ///< first derivative qd'
  Vec qddot;   ///< second derivative qd''
  Vec qdddot;  ///< third derivative, needed by the update law (13) through Yd'
};

/// The interface of a desired trajectory. Implementations are immutable: evaluate() may be
/// called from any number of threads.
class Trajectory {
 public:
  virtual ~Trajectory() = default;
  /// The scenario's `type:` name, e.g. "cosine".
  virtual std::string type() const = 0;
  /// Number of joints.
  virtual int dof() const = 0;
  /// Fills all four derivatives at time t (s); no allocation (Desired holds fixed-capacity vectors).
  virtual void evaluate(double t, Desired& out) const = 0;
  /// How many derivatives are continuous everywhere (C^k); kSmooth for C-infinity.
  virtual int continuity() const = 0;
  /// continuity() of a C-infinity trajectory.
  static constexpr int kSmooth = 1000;
  /// Throws InputError (naming the trajectory's key) when qd leaves the arm's position limits
  /// [lower, upper] on a joint whose range is under a full turn (Manipulator::position_limits).
  /// The default checks nothing.
  virtual void check_position_limits(const Vec& /*lower*/, const Vec& /*upper*/) const {}
  /// Hook for a controller's fixed-size hot path, taken once at set-up: the trajectory's closed
  /// form (CosineForm: inline, on plain arrays, the bits of evaluate()) when it is a cosine one;
  /// null (the default) otherwise, and the caller uses evaluate().
  virtual const CosineForm* cosine_form() const { return nullptr; }

  /// evaluate() by value, for set-up and tests.
  Desired at(double t) const {
    Desired d;
    evaluate(t, d);
    return d;
  }
};

}  // namespace armctl::trajectory

#pragma once
/// @file
/// Bounds (3)-(4) on the desired trajectory over [t0, t1] and the regressor rows along it:
///   ||qd'||_M = sup_t ||qd'(t)||,  ||qd''||_M = sup_t ||qd''(t)||,  ||qd'''||_M = sup_t ||qd'''(t)||,
///   Yd_row_max_i = sup_t ||Y_i(qd(t), qd'(t), qd''(t))||   (the row norm in (18)).
/// Dense sampling, then NLopt refinement (1-D, LN_COBYLA) around the best samples of each quantity:
/// the values are lower estimates of the suprema over [t0, t1].
#include <atomic>
#include <string>

#include "armctl/model/manipulator.hpp"
#include "armctl/trajectory/trajectory.hpp"

namespace armctl::analysis {

/// The bounds (3)-(4) (lower estimates of the suprema over [t0, t1]).
struct TrajectoryBounds {
  double qd_dot_max = 0;    ///< rad/s, sup_t of the norm of the desired velocity
  double qd_ddot_max = 0;   ///< rad/s^2, sup_t of the norm of the desired acceleration
  double qd_dddot_max = 0;  ///< rad/s^3, sup_t of the norm of the desired jerk
  Vec Yd_row_max;           ///< per joint, sup_t ||Y_i|| along qd (the row norm in (18))
  int continuity = 0;       ///< Trajectory::continuity(): qd is C^k
  double t0 = 0;            ///< s, start of the span
  double t1 = 0;            ///< s, end of the span
  int samples = 0;          ///< samples taken before the refinement
  std::string method;       ///< how, one line
};

/// Sampling of the bounds, and a stop request.
struct TrajectoryBoundsOptions {
  double dt = 1e-3;          ///< s between samples
  int max_samples = 200001;  ///< at most this many samples (a long span gets a coarser dt)
  int refine_starts = 3;     ///< per quantity
  /// Set by another thread (Ctrl-C): the computation ends with armctl::Interrupted. Polled every
  /// 1024 samples and before each refinement; not part of the result.
  const std::atomic<bool>* stop = nullptr;
};

/// The bounds of `qd` (with the regressor of `arm`) over [t0, t1], t1 > t0.
/// Thread safety: reads the const objects only.
/// @throws armctl::Interrupted when options.stop is set
TrajectoryBounds trajectory_bounds(const trajectory::Trajectory& qd, const model::Manipulator& arm,
                                   double t0, double t1,
                                   const TrajectoryBoundsOptions& options = {});

}  // namespace armctl::analysis

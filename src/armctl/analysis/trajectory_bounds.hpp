#pragma once
// Bounds (3)-(4) on the desired trajectory over [t0, t1] and the regressor rows along it:
//   ||qd'||_M = sup_t ||qd'(t)||,  ||qd''||_M = sup_t ||qd''(t)||,  ||qd'''||_M = sup_t ||qd'''(t)||,
//   Yd_row_max_i = sup_t ||Y_i(qd(t), qd'(t), qd''(t))||   (the row norm in (18)).
// Dense sampling, then NLopt refinement (1-D, LN_COBYLA) around the best samples of each quantity:
// the values are lower estimates of the suprema over [t0, t1].
#include <string>

#include "armctl/model/manipulator.hpp"
#include "armctl/trajectory/trajectory.hpp"

namespace armctl::analysis {

struct TrajectoryBounds {
  double qd_dot_max = 0, qd_ddot_max = 0, qd_dddot_max = 0;
  Vec Yd_row_max;
  int continuity = 0;  // Trajectory::continuity(): qd is C^k
  double t0 = 0, t1 = 0;
  int samples = 0;
  std::string method;
};

struct TrajectoryBoundsOptions {
  double dt = 1e-3;  // s between samples
  int max_samples = 200001;
  int refine_starts = 3;  // per quantity
};

TrajectoryBounds trajectory_bounds(const trajectory::Trajectory& qd, const model::Manipulator& arm,
                                   double t0, double t1,
                                   const TrajectoryBoundsOptions& options = {});

}  // namespace armctl::analysis

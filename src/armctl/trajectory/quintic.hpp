#pragma once
// Point-to-point quintic segment: from q_start (at rest) at t_start to q_end (at rest) at
// t_start + duration, with zero velocity and acceleration at both ends, then held.
// It is C^2: its jerk qd''' jumps at both ends, which `armctl check` reports.
#include "armctl/trajectory/trajectory.hpp"

namespace armctl::trajectory {

class Quintic final : public Trajectory {
 public:
  Quintic(Vec q_start, Vec q_end, double t_start, double duration);
  std::string type() const override { return "quintic"; }
  int dof() const override { return static_cast<int>(q_start_.size()); }
  void evaluate(double t, Desired& out) const override;
  int continuity() const override { return 2; }

 private:
  Vec q_start_, q_end_;
  double t_start_, duration_;
};

}  // namespace armctl::trajectory

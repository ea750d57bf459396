#pragma once
// The paper's trajectory (Section 7):  qd_i(t) = offset_i + amplitude_i (1 - cos(omega_i t)).
#include "armctl/trajectory/trajectory.hpp"

namespace armctl::trajectory {

class Cosine final : public Trajectory {
 public:
  Cosine(Vec offset, Vec amplitude, Vec omega);
  std::string type() const override { return "cosine"; }
  int dof() const override { return static_cast<int>(offset_.size()); }
  void evaluate(double t, Desired& out) const override;
  int continuity() const override { return kSmooth; }

 private:
  Vec offset_, amplitude_, omega_;
};

}  // namespace armctl::trajectory

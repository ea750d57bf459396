#pragma once
/// @file
/// The paper's trajectory (Section 7):  qd_i(t) = offset_i + amplitude_i (1 - cos(omega_i t)).
#include "armctl/trajectory/cosine_form.hpp"
#include "armctl/trajectory/trajectory.hpp"

namespace armctl::trajectory {

/// qd_i(t) = offset_i + amplitude_i (1 - cos(omega_i t)), smooth (C^inf). Thread safety: const,
/// shared freely.
class Cosine final : public Trajectory {
 public:
  /// @param offset     rad, qd(0) per joint
  /// @param amplitude  rad, per joint (the swing is 2 amplitude)
  /// @param omega      rad/s, per joint
  /// Precondition: the three have the same size, the dof (not checked here; the scenario reader
  /// checks its keys' sizes).
  Cosine(Vec offset, Vec amplitude, Vec omega);
  std::string type() const override { return "cosine"; }
  int dof() const override { return form_.dof(); }
  void evaluate(double t, Desired& out) const override;
  /// Its closed form (the arithmetic of evaluate(), so the same bits).
  const CosineForm* cosine_form() const override { return &form_; }
  int continuity() const override { return kSmooth; }

 private:
  CosineForm form_;
};

}  // namespace armctl::trajectory

#pragma once
/// @file
/// The paper's trajectory (Section 7):  qd_i(t) = offset_i + amplitude_i (1 - cos(omega_i t)).
#include <cmath>

#include "armctl/trajectory/trajectory.hpp"

namespace armctl::trajectory {

/// The closed form of Cosine: its coefficients and the one source of its arithmetic, inline, for
/// Cosine::evaluate() and for a controller's fixed-size hot path (Trajectory::cosine_form(),
/// taken once at set-up). Plain data; const use is thread safe.
struct CosineForm {
  Vec offset;     ///< rad, qd(0) per joint
  Vec amplitude;  ///< rad, per joint
  Vec omega;      ///< rad/s, per joint

  /// Number of joints.
  int dof() const { return static_cast<int>(offset.size()); }
  /// qd, qd', qd'', qd''' at time t (s) into q, qdot, qddot, qdddot (a Vec or a double array,
  /// written as v[i]). N > 0: the joint count fixed at compile time (it must be dof()); 0: dof().
  /// Joints sharing omega with the joint before (the paper's) share its sincos.
  template <int N = 0, class V>
  void evaluate_into(double t, V& q, V& qdot, V& qddot, V& qdddot) const {
    const int n = N > 0 ? N : dof();
    double s = 0, c = 0;
    for (int i = 0; i < n; ++i) {
      const double w = omega[i], a = amplitude[i];
      if (i == 0 || w != omega[i - 1]) {
        s = std::sin(w * t);
        c = std::cos(w * t);
      }
      q[i] = offset[i] + a * (1.0 - c);
      qdot[i] = a * w * s;
      qddot[i] = a * w * w * c;
      qdddot[i] = -a * w * w * w * s;
    }
  }
};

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

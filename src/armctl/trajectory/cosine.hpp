#pragma once
/// @file
/// The paper's trajectory (Section 7):  qd_i(t) = offset_i + amplitude_i (1 - cos(omega_i t)).
#include <cmath>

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
  int dof() const override { return static_cast<int>(offset_.size()); }
  void evaluate(double t, Desired& out) const override;
  /// The closed form into plain arrays: the arithmetic of evaluate(), so the same bits.
  bool evaluate_arrays(double t, double* q, double* qdot, double* qddot,
                       double* qdddot) const override {
    evaluate_into(t, q, qdot, qddot, qdddot);
    return true;
  }
  int continuity() const override { return kSmooth; }

 private:
  // One source for evaluate() and evaluate_arrays(): V is a Vec or a double array.
  template <class V>
  void evaluate_into(double t, V& q, V& qdot, V& qddot, V& qdddot) const {
    const int n = dof();
    double s = 0, c = 0;
    for (int i = 0; i < n; ++i) {
      const double w = omega_(i), a = amplitude_(i);
      if (i == 0 || w != omega_(i - 1)) {  // joints sharing omega (the paper's) share one sincos
        s = std::sin(w * t);
        c = std::cos(w * t);
      }
      q[i] = offset_(i) + a * (1.0 - c);
      qdot[i] = a * w * s;
      qddot[i] = a * w * w * c;
      qdddot[i] = -a * w * w * w * s;
    }
  }

  Vec offset_, amplitude_, omega_;
};

}  // namespace armctl::trajectory

#pragma once
/// @file
/// The closed form of the paper's trajectory (Section 7), qd_i(t) = offset_i + amplitude_i
/// (1 - cos(omega_i t)), on plain arrays: what a controller's hot path needs of it, without the
/// trajectory (trajectory/cosine.hpp) itself.
#include <cmath>

#include "armctl/types.hpp"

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

}  // namespace armctl::trajectory

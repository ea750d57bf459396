#pragma once
/// @file
/// The fixed-array form of the paper's arm (26): Y and Y' in closed form on plain arrays, what a
/// controller's hot path needs of the arm, without the arm (model/two_link_planar.hpp) itself.
#include <cmath>

namespace armctl::model {

/// The regressor of the paper's arm (26) and its time derivative in closed form (5 parameters:
/// no friction in the regressor), with the arm's gravity constant: the one source of
/// TwoLinkPlanar's Y, Y' and Y_and_Y_dot, and the fixed-array evaluator a controller's hot path
/// takes once at set-up (Manipulator::two_link_regressor()), inline and on plain arrays.
/// Thread safety: const, shared freely.
struct TwoLinkRegressor {
  double g;  ///< m/s^2, the arm's gravity constant

  /// A plain array's values seen as v(i), for Trig and the fill_ forms.
  struct In {
    const double* v;                                 ///< the values
    double operator()(int i) const { return v[i]; }  ///< v[i]
  };

  /// sin/cos of q1, q2, q1 + q2 (the last two by angle addition).
  struct Trig {
    double s1;   ///< sin q1
    double c1;   ///< cos q1
    double s2;   ///< sin q2
    double c2;   ///< cos q2
    double s12;  ///< sin(q1 + q2)
    double c12;  ///< cos(q1 + q2)
    /// @param q  the two joint angles (rad), read as q(0), q(1)
    template <class V>
    explicit Trig(const V& q)
        : s1(std::sin(q(0))),
          c1(std::cos(q(0))),
          s2(std::sin(q(1))),
          c2(std::cos(q(1))),
          s12(s1 * c2 + c1 * s2),
          c12(c1 * c2 - s1 * s2) {}
  };

  /// The entries of Y(q, qdot, qddot) that are not zero into y(i, j) (the caller zeroes the
  /// others); `tr` at q. V reads v(i), Out writes y(i, j): a Vec and a Regressor, or array views.
  template <class V, class Out>
  void fill_Y(const Trig& tr, const V& qdot, const V& qddot, Out& y) const;
  /// The entries of Y'(q, qdot, qddot, qdddot) that are not zero into y(i, j), as fill_Y().
  template <class V, class Out>
  void fill_Y_dot(const Trig& tr, const V& qdot, const V& qddot, const V& qdddot, Out& y) const;

  /// Y and Y' at (q, qdot, qddot, qdddot), two values each, into 2 x 5 arrays, every entry
  /// written (the zeros too): the arithmetic of TwoLinkPlanar::Y_and_Y_dot, so the same bits.
  void Y_and_Y_dot_2x5(const double* q, const double* qdot, const double* qddot,
                       const double* qdddot, double (&Y_out)[2][5],
                       double (&Y_dot_out)[2][5]) const {
    struct Fixed {  // a 2 x 5 array seen as y(i, j)
      double (&a)[2][5];
      double& operator()(int i, int j) { return a[i][j]; }
    };
    Y_out[1][2] = Y_out[1][3] = Y_dot_out[1][2] = Y_dot_out[1][3] = 0.0;  // the structural zeros
    Fixed y{Y_out}, yd{Y_dot_out};
    const Trig tr(In{q});
    fill_Y(tr, In{qdot}, In{qddot}, y);
    fill_Y_dot(tr, In{qdot}, In{qddot}, In{qdddot}, yd);
  }
};

template <class V, class Out>
void TwoLinkRegressor::fill_Y(const Trig& tr, const V& qdot, const V& qddot, Out& y) const {
  const double s2 = tr.s2, c2 = tr.c2, c1 = tr.c1, c12 = tr.c12;
  y(0, 0) = qddot(0) + qddot(1);  // a11
  // a12
  y(0, 1) = (2.0 * qddot(0) + qddot(1)) * c2 - (2.0 * qdot(0) * qdot(1) + qdot(1) * qdot(1)) * s2;
  y(0, 2) = qddot(0);                                // a13
  y(0, 3) = g * c1;                                  // a14
  y(0, 4) = g * c12;                                 // a15
  y(1, 0) = qddot(0) + qddot(1);                     // a21
  y(1, 1) = qddot(0) * c2 + qdot(0) * qdot(0) * s2;  // a22
  y(1, 4) = g * c12;                                 // a25
}

template <class V, class Out>
void TwoLinkRegressor::fill_Y_dot(const Trig& tr, const V& qdot, const V& qddot, const V& qdddot,
                                  Out& y) const {
  const double s2 = tr.s2, c2 = tr.c2, s1 = tr.s1, s12 = tr.s12;
  const double w12 = qdot(0) + qdot(1);
  y(0, 0) = qdddot(0) + qdddot(1);
  y(0, 1) = (2.0 * qdddot(0) + qdddot(1)) * c2 - (2.0 * qddot(0) + qddot(1)) * s2 * qdot(1) -
            (2.0 * qddot(0) * qdot(1) + 2.0 * qdot(0) * qddot(1) + 2.0 * qdot(1) * qddot(1)) * s2 -
            (2.0 * qdot(0) * qdot(1) + qdot(1) * qdot(1)) * c2 * qdot(1);
  y(0, 2) = qdddot(0);
  y(0, 3) = -g * s1 * qdot(0);
  y(0, 4) = -g * s12 * w12;
  y(1, 0) = qdddot(0) + qdddot(1);
  y(1, 1) = qdddot(0) * c2 - qddot(0) * s2 * qdot(1) + 2.0 * qdot(0) * qddot(0) * s2 +
            qdot(0) * qdot(0) * c2 * qdot(1);
  y(1, 4) = -g * s12 * w12;
}

}  // namespace armctl::model

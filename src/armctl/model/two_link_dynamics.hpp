#pragma once
/// @file
/// The fixed-array form of the paper's arm (1): its closed-form forward dynamics on plain arrays,
/// what a plant's RK4 stages need of the arm, inline and without the arm
/// (model/two_link_planar.hpp) itself.
#include "armctl/model/two_link_regressor.hpp"

namespace armctl::model {

/// qddot = M^-1 (tau - Vm qdot - G - Fd qdot) of the paper's 2-link arm from theta1..5 (Table I),
/// g and the viscous friction: the one source of TwoLinkPlanar's forward dynamics, and the
/// evaluator a plant takes once at set-up (Manipulator::two_link_dynamics()).
/// Thread safety: const, shared freely.
struct TwoLinkDynamics {
  double theta[5];  ///< theta1..5 of (26)
  double g;         ///< m/s^2
  double Fd[2];     ///< N m s/rad, viscous friction per joint

  /// qddot (2 values) at q, qdot under tau (2 values each); qddot may not alias the inputs.
  void qddot(const double* q, const double* qdot, const double* tau, double* out) const {
    const TwoLinkRegressor::Trig tr(TwoLinkRegressor::In{q});
    const double c1 = tr.c1, s2 = tr.s2, c2 = tr.c2, c12 = tr.c12;
    const double m11 = theta[0] + theta[2] + 2.0 * theta[1] * c2;
    const double m12 = theta[0] + theta[1] * c2;
    const double m22 = theta[0];
    const double h = -theta[1] * s2;
    // tau - Vm qdot - G - Fd qdot
    const double r1 = tau[0] - h * (qdot[1] * qdot[0] + (qdot[0] + qdot[1]) * qdot[1]) -
                      g * (theta[3] * c1 + theta[4] * c12) - Fd[0] * qdot[0];
    const double r2 = tau[1] + h * qdot[0] * qdot[0] - g * theta[4] * c12 - Fd[1] * qdot[1];
    const double det = m11 * m22 - m12 * m12;
    out[0] = (m22 * r1 - m12 * r2) / det;
    out[1] = (m11 * r2 - m12 * r1) / det;
  }
};

}  // namespace armctl::model

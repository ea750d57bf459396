#pragma once
/// @file
/// Model constants of Section 5 (Kelly & Salgado 1994, Santibanez & Kelly 2001 notation), computed
/// numerically for any Manipulator over its joint-limit box B = Manipulator::position_limits() (a
/// full turn [-pi, pi] per unlimited revolute joint, so the torus for an arm without limits).
/// Definitions (norms: Euclidean vectors, induced 2-norm matrices; q, x, y in B):
///   lambda_min_M = inf_q lambda_min(M(q)),  lambda_max_M = sup_q lambda_max(M(q))        (5)
///   kM : ||M(x)z - M(y)z|| <= kM ||x-y|| ||z||        kM  = sup_{q,|z|=1} ||d/dq (M(q) z)||
///   kC1: ||Vm(q,x) y|| <= kC1 ||x|| ||y||              kC1 = sup_{q,|x|=1} ||Vm(q,x)||
///   kC2: ||Vm(x,z)w - Vm(y,z)w|| <= kC2 ||x-y|| ||z|| ||w||
///                                                      kC2 = sup_{q,|z|=|w|=1} ||d/dq (Vm(q,z) w)||
///   kG : ||G(x) - G(y)|| <= kG ||x-y||                 kG  = sup_q ||dG/dq||
///   k1 >= sup_q ||G(q)||,  k2 >= sup_q ||M(q)|| (= lambda_max_M, M symmetric positive definite)
/// A Lipschitz constant is the supremum of the induced norm of the Jacobian (mean-value inequality;
/// B is convex, and each axis of the torus is a circle). Jacobians in q are central differences.
/// Sampling: a regular grid for n <= 2, Sobol points (Boost.Random) otherwise, then NLopt bounded by
/// B. Seeded and reduced in a fixed order: the numbers do not depend on the thread count.
/// Derivation and method: docs/admissibility.md.
#include <atomic>
#include <string>

#include "armctl/model/manipulator.hpp"

namespace armctl::analysis {

/// One constant and how it was estimated.
struct Estimate {
  double value = 0.0;  ///< the estimate (units of the constant: kg m^2, kg m, N m, ...)
  /// "lower estimate of a supremum" or "upper estimate of an infimum": a sampled extremum can only
  /// miss the true one on that side. "exact" where a closed form was used.
  std::string kind;
  std::string method;      ///< how it was obtained, one line
  std::string sampling;    ///< "grid" or "sobol": how the q samples were placed in the box
  long samples = 0;        ///< q samples (grid points or Sobol points)
  int grid_per_axis = 0;   ///< q grid points per joint (0: Sobol points)
  int directions = 0;      ///< unit-vector samples per sphere factor (0: none)
  int refined_starts = 0;  ///< NLopt local refinements
};

/// The constants of Section 5 (definitions in the file comment), in SI units.
struct ModelConstants {
  Estimate lambda_min_M;  ///< inf_q lambda_min(M(q)), kg m^2
  Estimate lambda_max_M;  ///< sup_q lambda_max(M(q)), kg m^2
  Estimate kM;            ///< Lipschitz constant of M, kg m^2/rad
  Estimate kC1;           ///< bound of Vm, kg m^2
  Estimate kC2;           ///< Lipschitz constant of Vm, kg m^2/rad
  Estimate kG;            ///< Lipschitz constant of G, N m/rad
  Estimate k1;            ///< sup_q ||G(q)||, N m
  Estimate k2;            ///< sup_q ||M(q)||, kg m^2
};

/// Sampling budgets of the estimates (each bounds the cost), and a stop request.
struct ConstantsOptions {
  int q_budget =
      2500;  ///< q grid points at most (per axis: largest multiple of 4 fitting it, >= 4)
  int angle_points =
      6;  ///< per hyperspherical angle in [0, pi]; the last angle gets 2x on [0, 2pi)
  /// per sphere; above it (n >= 3) seeded random directions instead of the grid
  int max_directions = 24;
  /// q samples x direction tuples per constant; the q grid shrinks to fit,
  /// and below 4 per axis becomes Sobol points
  long eval_budget = 400000;
  /// n >= 3 (or a grid that does not fit): Sobol points in the box, the largest power of 2 within
  /// eval_budget / direction tuples, between 64 and sobol_max.
  long sobol_max = 8192;
  /// the fewest Sobol points (a power of 2); the warning of `armctl run` takes fewer than 64
  long sobol_min = 64;
  /// kC1 and kC2 from the Christoffel symbols of central differences of M (Vm(q, e_k)_ab =
  /// (dM_ab/dq_k + dM_ak/dq_b - dM_bk/dq_a) / 2; kC2 by central differences of those, step
  /// 10 fd_step) instead of Vm itself: 2n (kC1) or 4n^2 (kC2) evaluations of M per q sample in
  /// place of n or 2n^2 of Vm, the same constants up to rounding and truncation (~1e-7 relative).
  /// For the warning of `armctl run` only (`armctl check` keeps Vm: its digits).
  bool vm_from_inertia = false;
  /// best samples refined with NLopt LN_BOBYQA (bounded by the box); 0: none, the estimate is the
  /// best sample (never above a supremum's estimate with refinement from the same samples)
  int refine_starts = 4;
  int refine_evals = 400;  ///< NLopt evaluations per refinement at most
  double fd_step = 1e-5;   ///< rad, central differences (truncation ~h^2, round-off ~1e-16/h)
  /// A q sample whose per-q numbers (the difference quotients of M or Vm, or Vm's columns) equal
  /// the previous sample's bit for bit reuses that sample's values over the directions: the same
  /// result, fewer evaluations (on the 2-link arms M and Vm do not depend on q_1). false: every
  /// sample evaluated (the tests compare both). Not part of the result (nor a cache key).
  bool reuse_equal_samples = true;
  /// Set by another thread (Ctrl-C): the computation ends with armctl::Interrupted. Polled once per
  /// block of 32 q samples and before each refinement; not part of the result (nor a cache key).
  const std::atomic<bool>* stop = nullptr;
};

/// The constants of `arm` over its joint-limit box. Deterministic (seeded, fixed reduction order);
/// uses oneTBB worker threads. Thread safety: reads the const arm only.
/// @throws armctl::Interrupted when options.stop is set
ModelConstants model_constants(const model::Manipulator& arm, const ConstantsOptions& options = {});
/// sup_q |G_i(q)| per joint over the box (precondition of (16)): the larger of
/// Manipulator::gravity_bound() (the arm's kept value: ~20000
/// evaluations of G on a serial chain, done once per arm) and the sampling + NLopt estimate above.
/// @param arm      the arm
/// @param options  sampling budgets and the stop flag
/// @throws armctl::Interrupted when options.stop is set
Vec gravity_component_sup(const model::Manipulator& arm, const ConstantsOptions& options = {});

}  // namespace armctl::analysis

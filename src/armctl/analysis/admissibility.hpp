#pragma once
/// @file
/// The paper's admissibility conditions (Sections 4-5) for a scenario, before it runs:
///   (16)  tau_max_i > sup_q |G_i(q)|
///   (17)  ||theta_hat(t)|| <= ||theta_hat||_M from Gamma, theta_max, theta_hat(0), given e(0) = e'(0) = 0
///   (18)  sup_t ||Yd_i|| ||theta_hat||_M + kv_i + kp_i < tau_max_i            (no saturation)
///   (19)  lambda_min(Kp) > gamma1,  xi_min < xi < xi_max
/// with delta, alpha, c1, gamma1..6, xi1..6 of Sections 2 and 5. Readings of the garbled formulas and
/// every output field: docs/admissibility.md. (16) and the constants are the controller-independent
/// part; (17)-(19) are the conditions the controller states through Controller::admissibility
/// (bounded_adaptive_ofb's; the other controllers state none).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "armctl/analysis/model_constants.hpp"
#include "armctl/analysis/trajectory_bounds.hpp"
#include "armctl/control/controller.hpp"
#include "armctl/model/manipulator.hpp"
#include "armctl/trajectory/trajectory.hpp"

namespace armctl::analysis {

/// A controller states its own conditions (control::Controller::admissibility); the type is shared.
using Condition = control::Condition;

/// What the conditions are judged on: pointers to a scenario's objects (not owned; they must
/// outlive the call).
struct AdmissibilityInput {
  const model::Manipulator* arm = nullptr;          ///< the controller's model of the arm
  const trajectory::Trajectory* desired = nullptr;  ///< the desired trajectory qd
  const control::Controller* controller = nullptr;  ///< the controller whose gains are judged
  Vec tau_max;                                      ///< N m, torque limit per joint
  std::optional<ParamVec> theta_max;                ///< the user's bound on |theta_i|
  Vec q0;               ///< rad, initial positions, for the premise of (17)
  Vec qdot0;            ///< rad/s, initial velocities, for the premise of (17)
  double t0 = 0;        ///< s; the trajectory bounds are taken over [t0, t0 + duration]
  double duration = 0;  ///< s
};

/// How the suprema are estimated.
struct AdmissibilityOptions {
  double d = 1.0;  ///< bound on |vartheta_i| of the region considered (Section 5), enters sech^2(d)
  ConstantsOptions constants;          ///< sampling of the model constants (its `stop` too)
  TrajectoryBoundsOptions trajectory;  ///< sampling of the trajectory bounds (its `stop` too)
};

/// The smaller budget of `armctl check --quick`, which the warning of `armctl run` takes near a
/// verdict's edge (docs/admissibility.md, "The quick estimate"). For an arm of 3 or more joints: the first 512 of the Sobol points of `full` (kC2:
/// the first 64), the first 8 of its seeded random directions, no NLopt refinement; the trajectory
/// bounds unchanged. Every sample is then one of the samples of `full`, so each supremum comes out
/// at most, and each infimum at least, what `full` gives: a quicker, less conservative estimate.
/// For 1 or 2 joints (a grid, tens of milliseconds) `full` unchanged.
/// Preconditions: full's budgets at least these (the defaults are).
AdmissibilityOptions quick_options(int dof, const AdmissibilityOptions& full = {});

/// The cheaper budget of the warning of `armctl run` (docs/admissibility.md, "The warning's
/// estimate"), a few percent of a run's CPU. 1 or 2 joints: a 16-point grid per axis, 6 directions
/// per sphere, one NLopt refinement of 100 evaluations. 3 or more: 128 Sobol points (kM, kC1: the first
/// 64, kC2: the first 16), 8 seeded random directions, no refinement, kC1 and kC2 from the derivatives of M
/// (ConstantsOptions::vm_from_inertia). The trajectory bounds: 1001 samples at most (at least every
/// 0.02 s), one refinement per quantity. Each supremum a lower estimate, as `full`'s; it may be
/// further below the true one (the relative differences measured on the committed scenarios are in
/// the document). app::warning_report falls back to quick_options near a verdict's edge.
AdmissibilityOptions warning_options(int dof, const AdmissibilityOptions& full = {});

/// The whole report of `armctl check` (docs/admissibility.md).
struct AdmissibilityReport {
  std::string controller_type;         ///< e.g. bounded_adaptive_ofb
  bool controller_conditions = false;  ///< the controller stated conditions of its own ((17)-(19))
  ModelConstants constants;            ///< the model constants of Section 5
  Vec gravity_sup;                     ///< N m, sup_q |G_i(q)| per joint
  TrajectoryBounds trajectory;         ///< the bounds (3)-(4) along qd
  nlohmann::ordered_json derived;      ///< name -> number (null if undefined), plus "notes"
  std::vector<Condition> conditions;   ///< (16), then the controller's (17)-(19)
  std::vector<std::string> notes;      ///< report-wide remarks
  bool all_pass() const;               ///< Every condition holds.
  std::vector<const Condition*> failures() const;  ///< The conditions that do not hold.
};

/// The report of `in` (all of it; the model part is most of the cost: ~40 ms on the paper's arm,
/// seconds on a 7-joint one). Deterministic: the numbers do not depend on the thread count.
/// Thread safety: reads the const objects of `in` only; uses oneTBB worker threads inside.
/// Preconditions: in.arm, in.desired and in.controller are set, of the same dof.
/// @throws armctl::Interrupted when options.constants.stop or options.trajectory.stop is set
AdmissibilityReport check_admissibility(const AdmissibilityInput& in,
                                        const AdmissibilityOptions& options = {});

/// The controller-independent, expensive part of a report: it depends only on the arm, the
/// trajectory, [t0, t0 + duration] and the options, so it can be computed once and reused
/// (app::check_scenario_cached keeps it on disk for `armctl run`).
struct AdmissibilityModel {
  ModelConstants constants;     ///< the model constants of Section 5
  Vec gravity_sup;              ///< N m, sup_q |G_i(q)| per joint
  TrajectoryBounds trajectory;  ///< the bounds (3)-(4) along qd
};
/// The model part of check_admissibility(in, options).
/// @throws armctl::Interrupted when a stop flag of `options` is set
AdmissibilityModel admissibility_model(const AdmissibilityInput& in,
                                       const AdmissibilityOptions& options = {});
/// The same report as check_admissibility(in, options) from an already computed model part.
AdmissibilityReport check_admissibility(const AdmissibilityInput& in,
                                        const AdmissibilityOptions& options,
                                        const AdmissibilityModel& model);

/// The --json document: {"constants", "trajectory", "derived", "conditions"} (docs/admissibility.md).
nlohmann::ordered_json to_json(const AdmissibilityReport& r);
/// The terminal table, one row per condition.
std::string format_report(const AdmissibilityReport& r);
/// One line naming the failed conditions, e.g. "(18) torque_bound joint 1, ..."; empty if all pass.
std::string failure_summary(const AdmissibilityReport& r);

}  // namespace armctl::analysis

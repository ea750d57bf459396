#pragma once
/// @file
/// A scenario's admissibility report (armctl check, the warning of armctl run, and the tuning
/// constraints built on it): the scenario's objects handed to analysis::check_admissibility.
/// Thread safety: as analysis::check_admissibility (reads the const scenario only); two
/// processes may share a cache directory (entries are written whole, then renamed).
#include <string>
#include <vector>

#include "armctl/analysis/admissibility.hpp"
#include "armctl/io/scenario.hpp"

namespace armctl::app {

/// The conditions are the controller's, judged on its model (the `robot` section). When the
/// scenario's plant differs from that model, the report carries a note naming how (see
/// plant_differences); the verdicts are still the model's.
/// @param sc       a loaded scenario
/// @param options  sampling budgets; options.constants.stop and options.trajectory.stop end it
/// @throws armctl::Interrupted when a stop flag of `options` is set
analysis::AdmissibilityReport check_scenario(const io::Scenario& sc,
                                             const analysis::AdmissibilityOptions& options = {});

/// How the simulated plant differs from the controller's model, one item per part of the plant
/// section that changes it: the engine (mujoco and its model file), payload, friction,
/// disturbance, torque_rate_max. Empty without a plant section or when it only sets the step.
std::vector<std::string> plant_differences(const io::Scenario& sc);

/// The same report, with the controller-independent model part (model constants, sup|G_i|,
/// trajectory bounds: ~all of the cost) kept in a file of `cache_dir` keyed by everything it
/// depends on: the resolved robot and trajectory sections, [t0, t0 + duration], the options, the
/// armctl version, and the bits of M, Vm, G and qd at fixed sample points (so a changed model
/// or trajectory code gives a new key rather than a stale entry). Values are stored as their
/// exact bit patterns, so a hit gives the very report a miss computes. An unreadable, corrupt or
/// mismatching entry is recomputed; a failed write is ignored. Empty `cache_dir`: no cache.
analysis::AdmissibilityReport check_scenario_cached(
    const io::Scenario& sc, const std::string& cache_dir,
    const analysis::AdmissibilityOptions& options = {});
/// How far (relative) check's estimates may lie above the warning's cheap ones: its suprema
/// (constants, sup|G_i|, trajectory bounds) raised by 1 + slack, its infimum lambda_min_M divided
/// by it. A verdict that changes under that raise is near its edge. Set at about 2-3x the gaps
/// measured on the committed scenarios (docs/admissibility.md, "The warning's estimate").
struct WarningSlack {
  double constants = 0;   ///< the model constants of Section 5
  double gravity = 0;     ///< sup|G_i| of (16)
  double trajectory = 0;  ///< the bounds (3)-(4) and the rows of Yd
};
/// 1 or 2 joints: 0.01 each (measured gaps < 1e-6); 3 or more: constants 1.0 (kC2 up to 36 %
/// below check's on the Panda), sup|G_i| 0.5 (up to 18 %), trajectory 0.05 (< 1e-4).
WarningSlack warning_slack(int dof);

/// The report the warning of `armctl run` is judged on.
struct WarningReport {
  analysis::AdmissibilityReport report;  ///< the conditions the warning names
  bool near_edge = false;  ///< a verdict of the cheap estimate changes under warning_slack
  bool fallback = false;   ///< so `report` is quick_options' (the full one for 1 or 2 joints)
  std::string estimate;    ///< "an estimate from N q samples (kC2: M) and T trajectory samples"
};

/// The warning's report: analysis::warning_options (cheap, a few percent of a run), and when a
/// verdict is near its edge (warning_slack) and `fall_back` is set, analysis::quick_options
/// instead (for 1 or 2 joints `armctl check`'s own budget). Both through check_scenario_cached.
/// @param sc         a loaded scenario
/// @param cache_dir  as check_scenario_cached ("": no cache)
/// @param base       d and the stop flags; its budgets are replaced
/// @param fall_back  false: the cheap report whatever its edges (near_edge still says)
/// @throws armctl::Interrupted when a stop flag of `base` is set
WarningReport warning_report(const io::Scenario& sc, const std::string& cache_dir,
                             const analysis::AdmissibilityOptions& base = {},
                             bool fall_back = true);

/// $ARMCTL_CACHE_DIR, else $XDG_CACHE_HOME/armctl, else $HOME/.cache/armctl; "" if none is set
/// or ARMCTL_CACHE_DIR is "off".
std::string default_cache_dir();

}  // namespace armctl::app

#pragma once
/// @file
/// What a change of the plant does to a run (the mismatch scenarios of `armctl reproduce`): the
/// tracking error before the change, its peak after, when it is back in the band, and the
/// parameter estimates at the end. Measured from the log; the change time is the plant section's
/// (payload.t_attach, friction.t_start, disturbance.t_start, the earliest present).
#include <optional>
#include <string>
#include <vector>

#include "armctl/io/scenario.hpp"
#include "armctl/simulation/log.hpp"

namespace armctl::app {

/// How one joint's tracking reacts to the plant's change.
struct MismatchJoint {
  double error_before = 0.0;          ///< max |e_i| over [t_change - window, t_change), rad
  double peak_after = 0.0;            ///< max |e_i| over [t_change, T], rad
  std::optional<double> reconverged;  ///< s after t_change from which |e_i| <= band to the end
  /// s after t_change from which |e_i| <= 2 error_before to the end (back to the accuracy it had)
  std::optional<double> recovered;
  double error_end = 0.0;  ///< max |e_i| over the last `window` s of the run, rad
  /// Fraction of the logged samples with |tau_cmd_i| > tau_max_i (the saturation clips the
  /// command) over the `window` s before the change and over [t_change, T]: a change that drives
  /// the loop into saturation shows as after >> before.
  double saturated_before = 0.0;
  double saturated_after = 0.0;  ///< see saturated_before
};

/// The reaction of a run to its plant's change (`armctl run` of a time-switched plant section).
struct MismatchResult {
  double t_change = 0.0;                 ///< s
  double window = 2.0;                   ///< s before the change that "before" covers
  double band = 0.0;                     ///< rad, the scenario's settle_band
  std::vector<MismatchJoint> joints;     ///< one per joint
  std::vector<double> theta_hat_before;  ///< at t_change; empty when the controller logs none
  std::vector<double> theta_hat_end;     ///< at the end; empty when the controller logs none
  std::vector<double> theta_plant;       ///< the plant's theta after the change, if known
};

/// When the plant section changes the plant (nullopt: no plant section or nothing time-switched).
std::optional<double> change_time(const io::Scenario& sc);
/// Measures a run of `sc`; nullopt when it has no change time or its log ends before it.
std::optional<MismatchResult> measure_mismatch(const io::Scenario& sc, const simulation::Log& log);

}  // namespace armctl::app

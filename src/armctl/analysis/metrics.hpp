#pragma once
// Tracking and torque figures of one run, computed from its log alone.
#include <optional>
#include <vector>

#include "armctl/simulation/log.hpp"
#include "armctl/types.hpp"

namespace armctl::analysis {

struct MetricsOptions {
  double settle_after = 6.0;   // s: the paper's claim window starts here
  double settle_band = 1e-3;   // rad: the paper's claimed tracking accuracy
  Vec tau_max;                 // for the saturation fraction
  ParamVec theta;              // true parameters, for ||theta - theta_hat|| (may be empty)
};

struct JointMetrics {
  double max_abs_e_after = 0;         // max |e_i(t)| for t >= settle_after
  std::optional<double> settling_time;  // first t after which |e_i| stays inside the band; none if it never does
  double rms_e_after = 0;             // RMS of e_i over t >= settle_after
  double peak_tau = 0;                // max |tau_i| applied
  double peak_tau_cmd = 0;            // max |tau_cmd_i| commanded
  double saturated_fraction = 0;      // fraction of logged instants with |tau_cmd_i| > tau_max_i
};

struct Metrics {
  std::vector<JointMetrics> joints;
  std::optional<ParamVec> theta_hat_final;  // when the controller logs theta_hat
  std::optional<double> param_error;        // ||theta - theta_hat(T)||
  double t_end = 0;
  bool within_band_after = false;  // every joint's max |e| after settle_after <= band
  bool settled_before = false;     // every joint settles no later than settle_after
};

Metrics compute_metrics(const simulation::Log& log, const MetricsOptions& options);

}  // namespace armctl::analysis

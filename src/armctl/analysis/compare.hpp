#pragma once
/// @file
/// `armctl compare`: are several scenarios comparable (same arm, trajectory, limits, initial state,
/// duration and settling window), and the side-by-side table of their runs.
/// Works on the resolved scenario trees (JSON, angles in rad) and on Metrics, not on files.
/// Thread safety: pure functions of their arguments.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "armctl/analysis/metrics.hpp"

namespace armctl::analysis {

using Json = nlohmann::ordered_json;  ///< JSON with the keys in insertion order.

/// The first reason two scenarios are not comparable.
struct Mismatch {
  std::string section;  ///< "robot", "trajectory", "limits", "initial" or "simulation"
  std::string detail;   ///< first differing key with both values, e.g. "initial.q: [..] vs [..]"
};

/// The parts of a resolved scenario that must agree for a fair comparison. From `simulation`
/// only duration, settle_after and settle_band count (mode, integrator, tolerances may differ).
Json comparable_part(const Json& resolved);
/// The first difference of comparable_part() between two resolved scenarios; nullopt if none.
std::optional<Mismatch> find_mismatch(const Json& resolved_a, const Json& resolved_b);

/// One run of a comparison.
struct CompareEntry {
  std::string name;        ///< run directory name under DIR
  std::string file;        ///< scenario file
  std::string controller;  ///< controller.type
  Json gains;              ///< the resolved controller section (every gain, defaults filled in)
  std::string status;      ///< "ok" or "diverged"
  std::string message;     ///< why it diverged
  std::optional<Metrics> metrics;  ///< none if the run logged nothing
  double wall_s = 0;               ///< simulation wall time
};

/// The shared settling window of the compared runs.
struct CompareSettings {
  double settle_after = 0;       ///< s, the errors are measured from then on
  double settle_band = 0;        ///< rad, the settling band
  bool allow_different = false;  ///< the scenarios were compared despite a Mismatch
};

/// compare.json: the settings and one object per entry (docs/compare.md).
Json compare_json(const std::vector<CompareEntry>& entries, const CompareSettings& s);
/// compare.md: the side-by-side table of the entries.
std::string compare_markdown(const std::vector<CompareEntry>& entries, const CompareSettings& s);
/// One-line compact form of a gains section, e.g. "k=[40, 40] Gamma=[1, 1, 1, 1, 1]".
std::string gains_inline(const Json& controller_section);

}  // namespace armctl::analysis

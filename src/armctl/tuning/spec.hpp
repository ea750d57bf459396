#pragma once
// The `tuning` section of a scenario (docs/tuning.md): which controller parameters are free and
// over which ranges, the error envelope, the objective, constraints, robustness and optimiser
// settings. Read with YamlReader, so every error names the file and key (exit code 2).
#include <cstdint>
#include <limits>
#include <string>

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "armctl/io/scenario.hpp"
#include "armctl/names.hpp"
#include "armctl/tuning/optimizer.hpp"

namespace armctl::tuning {

// One free controller key, e.g. Kp. It owns coords() consecutive unit-box coordinates.
struct FreeParam {
  enum class Mode { per_entry, shared, scale };
  static constexpr EnumTable<Mode, 3> kModeNames{
      {{Mode::per_entry, "per_entry"}, {Mode::shared, "shared"}, {Mode::scale, "scale"}}};
  std::string name;
  bool is_list = false;  // the scenario gives it as a list (else a single number)
  int size = 1;          // entries
  Mode mode = Mode::per_entry;
  std::vector<double> base;    // the scenario's value (scale multiplies it; also the baseline)
  std::vector<double> lo, hi;  // per coordinate (a multiplier in scale mode)
  std::vector<bool> log;       // per coordinate
  int offset = 0;              // first coordinate
  int coords() const { return static_cast<int>(lo.size()); }
};

// Piecewise-linear bound on |e_i(t)|: no bound before the first point, linear between points,
// the last bound held to the end.
struct Envelope {
  std::vector<std::pair<double, double>> points;  // (t, bound), t increasing, bound > 0
  std::vector<int> joints;                        // 0-based joints it applies to
  double bound(double t) const;                   // +inf before the first point
  double final_bound() const { return points.back().second; }
  double start() const { return points.front().first; }
};

// The objective after the violation: minimised among designs inside the envelope.
enum class Secondary { settling_time, max_error, rms_error, peak_torque };
inline constexpr EnumTable<Secondary, 4> kSecondaryNames{
    {{Secondary::settling_time, "settling_time"},
     {Secondary::max_error, "max_error"},
     {Secondary::rms_error, "rms_error"},
     {Secondary::peak_torque, "peak_torque"}}};
inline const char* to_string(Secondary s) { return enum_name(kSecondaryNames, s); }

struct RobustSpec {
  int variations = 0;     // 0: off; --robust N sets it
  double percent = 10.0;  // each parameter scaled by 1 + U(-p, p)/100
  std::vector<std::string>
      params;                   // physical parameters of the arm; default: its robust_default ones
  std::uint64_t seed = 1;       // default: the optimiser's seed
  bool include_nominal = true;  // the scenario's own arm is one of the plants scored
  double payload_mass = 0.0;  // kg; > 0: each variation also carries U(0, payload_mass) on its tip
  Eigen::Vector3d payload_com = Eigen::Vector3d::Zero();  // m, in the tip link's frame
};

struct TuningSpec {
  std::vector<FreeParam> free;
  int dim = 0;
  Envelope envelope;
  // false: |tau_cmd_i| <= tau_max_i at every instant, (16) never acts
  bool allow_saturation = true;
  Secondary secondary = Secondary::settling_time;
  std::vector<std::string> constraints;  // names in constraints()
  RobustSpec robust;
  OptimizerOptions optimizer;
  io::Json resolved;  // the section with defaults filled in
};

// Reads sc.source["tuning"]; checks each free range by building the scenario at its corners.
TuningSpec read_tuning_spec(const io::Scenario& sc);

// Where a tuning section is read from when it is not the scenario's own: the settings (every key
// but `free`) and the free ranges may sit in another file, at other key paths (compare
// --tune-each: shared settings once, free ranges per controller). Errors name that file and path.
struct TuningSource {
  YAML::Node settings;  // a mapping: envelope, objective, optimizer, ... (no free)
  std::string file, path;
  YAML::Node free;  // a mapping: controller key -> range
  std::string free_file, free_path;
};
TuningSpec read_tuning_spec(const io::Scenario& sc, const TuningSource& source);
// The physical parameters robust tuning perturbs when none are named: those the arm marks
// robust_default (for the 2-link arm: masses, centres of mass and inertias).
std::vector<std::string> default_robust_params(const model::Manipulator& arm);

// The keys of the scenario's controller section that can be tuned (numbers and lists of numbers).
std::vector<std::string> tunable_keys(const io::Scenario& sc);

}  // namespace armctl::tuning

namespace armctl::tuning {

// Controller values at a point of the unit box, each rounded to 6 significant digits (what
// tuned.yaml will say, so a rerun from the file reproduces the trial exactly).
struct Design {
  std::vector<std::pair<std::string, std::vector<double>>> values;  // key -> entries
};
Design design_at(const TuningSpec& spec, const std::vector<double>& u);
// The scenario's own controller values as a unit-box point (clamped into the ranges).
std::vector<double> baseline_point(const TuningSpec& spec);
// A copy of `source` with the design written into its controller section; without the tuning
// section unless keep_tuning.
YAML::Node apply_design(const YAML::Node& source, const TuningSpec& spec, const Design& d,
                        bool keep_tuning = false);
std::string format_value(double v);  // 6 significant digits, as written to YAML

// The scenario with its controller rebuilt at the design, in memory: the base controller's
// parameters with the design's values, through registry::build_controller (no YAML). The design's
// values are already rounded as tuned.yaml writes them, so the trial and a rerun of tuned.yaml
// build the same controller. InputError if the values are not valid for the controller.
io::Scenario with_design(const io::Scenario& base, const TuningSpec& spec, const Design& d);

}  // namespace armctl::tuning

#pragma once
/// @file
/// A scenario file fully describes a run: robot, trajectory, controller, limits, initial state,
/// simulation and sensor settings. Every key is documented in docs/scenario.md.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "armctl/analysis/metrics.hpp"
#include "armctl/control/controller.hpp"
#include "armctl/model/manipulator.hpp"
#include "armctl/registry/parameters.hpp"
#include "armctl/simulation/plant.hpp"
#include "armctl/simulation/simulator.hpp"
#include "armctl/trajectory/trajectory.hpp"

namespace armctl::io {

/// JSON documents (resolved scenarios, summaries, reports), with keys in insertion order.
using Json = nlohmann::ordered_json;

/// Which files `armctl run` writes the log to (`output.log_format`): log.csv (decimal, the
/// default), log.npy with log.columns.json (NumPy binary, io/log_npy.hpp), or both.
enum class LogFormat { csv, npy, both };

/// A validated scenario: the objects it describes, built and ready to simulate.
///
/// Plain data; the objects are immutable and shared, so a Scenario may be copied and used from
/// several threads at once.
struct Scenario {
  std::string name;  ///< `name:` or the file's base name
  std::string file;  ///< where it was read from, for messages
  std::shared_ptr<const model::Manipulator>
      robot;  ///< the true arm, also the controller's model structure
  std::shared_ptr<const trajectory::Trajectory> trajectory;  ///< the desired trajectory qd(t)
  std::shared_ptr<const control::Controller> controller;     ///< the control law with its gains
  /// The controller's registered type; with controller_parameters, what it was built from (the
  /// tuner rebuilds it with other values through registry::build_controller, no YAML).
  std::string controller_type;
  registry::ParameterSet controller_parameters;  ///< the controller section's values, by key
  Vec tau_max;  ///< torque limits per joint (N m), `limits.tau_max`
  std::optional<ParamVec>
      theta_max;  ///< `limits.theta_max`: the user's bound on |theta_i| (for check)
  simulation::InitialState initial;          ///< q(0), q'(0) (rad, rad/s)
  simulation::SimulationOptions simulation;  ///< mode, duration, solver settings
  simulation::SensorOptions sensor;          ///< quantisation, noise, delay (sampled mode)
  /// `plant:` the simulated robot when it differs from `robot` (simulation/plant.hpp); null when
  /// the section is absent (the plant is then the nominal robot).
  std::shared_ptr<const simulation::Plant> plant;
  analysis::MetricsOptions metrics;       ///< claim window and band
  LogFormat log_format = LogFormat::csv;  ///< `output.log_format`: the run directory's log files
  Json resolved;      ///< every key with the value used, defaults filled in (angles in rad)
  YAML::Node source;  ///< the document after --set overrides (tune edits and rebuilds it)
};

/// Reads a scenario file, applies "key.path=value" overrides (as `armctl run --set`), validates
/// and builds it.
/// @param path the scenario file (YAML)
/// @param overrides e.g. {"controller.Kp=[50,20]", "simulation.mode=sampled"}
/// @throws InputError naming the file and the key path on any problem (exit code 2 in the CLI)
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});
/// Builds from an already-parsed document.
/// @param doc the scenario document
/// @param label names the document in error messages (a file name)
/// @throws InputError as load_scenario()
Scenario build_scenario(const YAML::Node& doc, const std::string& label);

/// A copy of a scenario document whose file references (`robot.file`, `plant.model`), relative to
/// the directory of `scenario_file`, are rewritten relative to `new_dir`, so that the copy written
/// into `new_dir` (e.g. `armctl tune`'s tuned.yaml) names the same files. Absolute paths are kept.
YAML::Node rebase_file_references(const YAML::Node& doc, const std::string& scenario_file,
                                  const std::string& new_dir);

}  // namespace armctl::io

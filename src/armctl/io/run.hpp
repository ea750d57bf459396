#pragma once
// One scenario, run: simulate it, measure it, and write its run directory
// (log.csv, summary.json) atomically.
#include <string>

#include "armctl/analysis/metrics.hpp"
#include "armctl/io/scenario.hpp"
#include "armctl/simulation/log.hpp"
#include "armctl/simulation/simulator.hpp"

namespace armctl::io {

struct RunResult {
  simulation::Log log;
  analysis::Metrics metrics;
  simulation::RunStats stats;
};

RunResult run_scenario(const Scenario& sc);
// Same, but the plant may differ from the scenario's robot (robust tuning, model mismatch).
RunResult run_scenario(const Scenario& sc, const model::Manipulator& plant);

Json metrics_json(const analysis::Metrics& m, const std::vector<std::string>& param_names = {});
Json summary_json(const Scenario& sc, const RunResult& run);
// Writes DIR/log.csv and DIR/summary.json; creates DIR.
void write_run_dir(const std::string& dir, const Scenario& sc, const RunResult& run);
// A few lines for the terminal.
std::string human_summary(const Scenario& sc, const RunResult& run);

}  // namespace armctl::io

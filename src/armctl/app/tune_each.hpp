#pragma once
/// @file
/// `armctl compare --tune-each SPEC`: the comparison at equal tuning effort. Every controller listed
/// in the spec is tuned by the same tuner with the same settings (envelope, objective, torque
/// limits, constraints, robustness, optimiser, evaluation budget, seed: given once), each from its
/// own scenario's gains over its own free ranges; then the tuned designs are compared as
/// `armctl compare` compares scenarios. Writes `OUT/tune/<name>/` per controller (what `armctl tune`
/// writes), `OUT/<name>/`, OUT/compare.md and OUT/compare.json (what `armctl compare` writes), and
/// OUT/tune-each.md / OUT/tune-each.json (the shared settings and each search's budget and time).
#include <atomic>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "armctl/app/compare.hpp"
#include "armctl/app/tune.hpp"

namespace armctl::app {

/// What `armctl compare --tune-each` is asked.
struct TuneEachRequest {
  std::string spec;                    ///< the spec file (docs/compare.md)
  std::vector<std::string> overrides;  ///< --set, applied to every scenario after the spec's `set`
  std::string out_dir;                 ///< OUT: `tune/<name>/` per controller, the comparison
  long evals = -1;               ///< > 0: override tuning.optimizer.evals for every controller
  long seed = -1;                ///< >= 0: override tuning.optimizer.seed for every controller
  int threads = 0;               ///< tuner worker threads (0: all cores)
  int jobs = 1;                  ///< comparison runs at once
  bool allow_different = false;  ///< compare even if the scenarios' comparable parts differ
  bool resume = false;  ///< continue each search journaled in `OUT/tune/<name>/trials.jsonl`
  std::ostream* progress = nullptr;              ///< progress lines; null: silent
  bool tty = false;                              ///< redraw one progress line
  const std::atomic<bool>* interrupt = nullptr;  ///< set: the current search ends, no more start
};

/// What `armctl compare --tune-each` did.
struct TuneEachOutcome {
  std::vector<std::string> names;            ///< one per controller, as in the comparison
  std::vector<TuneFileOutcome> tunes;        ///< the searches that ran (fewer when interrupted)
  std::optional<CompareOutcome> comparison;  ///< absent when interrupted
  bool interrupted = false;                  ///< the interrupt flag ended it (no comparison)
  std::string summary;                       ///< what tune-each.md holds (empty when interrupted)
};

/// The controllers' tune directory inside out_dir.
std::string tune_each_dir(const std::string& out_dir, const std::string& name);

/// InputError (exit 2, naming the file and key) before anything is written if the spec, a
/// scenario, a free range or the comparability of the scenarios is wrong.
TuneEachOutcome tune_each(const TuneEachRequest& request, std::ostream* warnings = nullptr);

}  // namespace armctl::app

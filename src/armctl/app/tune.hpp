#pragma once
/// @file
/// `armctl tune`: read a scenario with a tuning section, apply the command line's budget, seed,
/// threads and robustness to the spec, and tune (tuning/tuner.hpp): OUT/tuned.yaml, OUT/tune.json,
/// OUT/verify/ (the rerun of tuned.yaml), OUT/baseline/ (the scenario's own design), and the
/// journal OUT/trials.jsonl as trials finish (--resume continues from it).
/// Thread safety: one search per output directory at a time (a lock refuses a second); the
/// search runs its trials on its own worker threads.
#include <atomic>
#include <ostream>
#include <string>
#include <vector>

#include "armctl/tuning/tuner.hpp"

namespace armctl::app {

/// What `armctl tune` is asked.
struct TuneRequest {
  std::string scenario;                ///< file with a tuning section
  std::vector<std::string> overrides;  ///< --set key.path=value
  std::string out_dir;                 ///< default: `runs/<scenario name>-tune`
  double budget_s = -1;                ///< > 0: wall-clock budget (alone: evaluations unlimited)
  long evals = -1;                     ///< > 0: override tuning.optimizer.evals
  long seed = -1;                      ///< >= 0: override tuning.optimizer.seed
  int threads = 0;                     ///< 0: all cores
  int robust = -1;                     ///< >= 0: tuning.robust.variations
  std::ostream* progress = nullptr;    ///< progress lines; null: silent
  bool tty = false;                    ///< redraw one progress line
  const std::atomic<bool>* interrupt = nullptr;  ///< set: finish running trials, write the best
  bool resume = false;  ///< continue the search journaled in out_dir/trials.jsonl
  std::string command =
      {};  ///< recorded in tune.json; empty: this request as an `armctl tune` line
};

/// What a search gave and where it wrote it.
struct TuneFileOutcome {
  tuning::TuneOutcome outcome;  ///< verdict, summary, tune.json (evaluations 0: interrupted early)
  std::string out_dir;          ///< the output directory used
};

/// Reads the scenario, applies the request and tunes (apply_tune_request, tune_scenario).
/// Interrupted (request.interrupt set) is not an exception: the running trials finish and the
/// best so far is written, outcome.stop says so.
/// @throws InputError on bad input (no tuning section, a value over its limit, a journal of
///         another search with resume)
TuneFileOutcome tune_file(const TuneRequest& request);

/// The two halves of tune_file, for a scenario already read (compare --tune-each reads its
/// scenarios and specs itself): the spec with the request's budget, seed, threads and robustness
/// applied (InputError on a value over its limit), then the search into request.out_dir (or the
/// default `runs/<name>-tune`).
tuning::TuningSpec apply_tune_request(const TuneRequest& request, const io::Scenario& sc,
                                      tuning::TuningSpec spec);
/// The search of tune_file for a scenario and spec already read.
TuneFileOutcome tune_scenario(const TuneRequest& request, const io::Scenario& sc,
                              const tuning::TuningSpec& spec);

}  // namespace armctl::app

#pragma once
// `armctl tune`: read a scenario with a tuning section, apply the command line's budget, seed,
// threads and robustness to the spec, and tune (tuning/tuner.hpp): OUT/tuned.yaml, OUT/tune.json,
// OUT/verify/ (the rerun of tuned.yaml), OUT/baseline/ (the scenario's own design), and the
// journal OUT/trials.jsonl as trials finish (--resume continues from it).
#include <atomic>
#include <ostream>
#include <string>
#include <vector>

#include "armctl/tuning/tuner.hpp"

namespace armctl::app {

struct TuneRequest {
  std::string scenario;                // file with a tuning section
  std::vector<std::string> overrides;  // --set key.path=value
  std::string out_dir;                 // default: runs/<scenario name>-tune
  double budget_s = -1;                // > 0: wall-clock budget (alone: evaluations unlimited)
  long evals = -1, seed = -1;          // >= 0 / > 0: override tuning.optimizer
  int threads = 0;                     // 0: all cores
  int robust = -1;                     // >= 0: tuning.robust.variations
  std::ostream* progress = nullptr;    // progress lines; null: silent
  bool tty = false;                    // redraw one progress line
  const std::atomic<bool>* interrupt = nullptr;  // set: finish running trials, write the best
  bool resume = false;       // continue the search journaled in out_dir/trials.jsonl
  std::string command = {};  // recorded in tune.json; empty: this request as an `armctl tune` line
};

struct TuneFileOutcome {
  tuning::TuneOutcome outcome;
  std::string out_dir;
};

TuneFileOutcome tune_file(const TuneRequest& request);

// The two halves of tune_file, for a scenario already read (compare --tune-each reads its
// scenarios and specs itself): the spec with the request's budget, seed, threads and robustness
// applied (InputError on a value over its limit), then the search into request.out_dir (or the
// default runs/<name>-tune).
tuning::TuningSpec apply_tune_request(const TuneRequest& request, const io::Scenario& sc,
                                      tuning::TuningSpec spec);
TuneFileOutcome tune_scenario(const TuneRequest& request, const io::Scenario& sc,
                              const tuning::TuningSpec& spec);

}  // namespace armctl::app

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
  bool resume = false;  // continue the search journaled in out_dir/trials.jsonl
};

struct TuneFileOutcome {
  tuning::TuneOutcome outcome;
  std::string out_dir;
};

TuneFileOutcome tune_file(const TuneRequest& request);

}  // namespace armctl::app

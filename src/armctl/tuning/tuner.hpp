#pragma once
// `armctl tune`: search the free controller parameters for a design inside the envelope, write
// DIR/tuned.yaml and DIR/tune.json, and verify the result by reloading tuned.yaml and rerunning
// it from scratch (DIR/verify/); DIR/baseline/ holds the run of the scenario's own design.
// Never reports "feasible" unless that rerun is inside the envelope. Every finished trial is
// appended to DIR/trials.jsonl as it finishes (tuning/journal.hpp).
#include <atomic>
#include <ostream>
#include <string>

#include "armctl/io/scenario.hpp"
#include "armctl/tuning/evaluate.hpp"
#include "armctl/tuning/spec.hpp"

namespace armctl::tuning {

struct TuneOptions {
  std::string out_dir;
  std::string command;               // recorded in tune.json
  std::ostream* progress = nullptr;  // progress and verdict lines (stderr); null: silent
  bool tty = false;                  // redraw one progress line; else sparse lines
  const std::atomic<bool>* interrupt = nullptr;
  // Continue the search recorded in out_dir/trials.jsonl (tuning/journal.hpp): its trials are
  // replayed, not simulated; a journal of another tuning problem is an InputError naming what differs.
  bool resume = false;
};

struct TuneOutcome {
  bool feasible = false;  // from the rerun of tuned.yaml
  std::string verdict;    // one line
  std::string summary;    // a few lines for the terminal
  long evaluations = 0;   // 0: interrupted before the first trial finished (nothing written)
  long replayed = 0;      // trials answered from the journal (--resume)
  double wall_s = 0;
  StopReason stop = StopReason::evals;
  io::Json json;  // what tune.json holds
};

TuneOutcome tune(const io::Scenario& sc, const TuningSpec& spec, const TuneOptions& options);

}  // namespace armctl::tuning

#pragma once
/// @file
/// Every size limit armctl enforces on its inputs, in one place (docs/security.md). Inputs are
/// untrusted: a limit is checked before the memory or time it bounds is spent. Each can be raised
/// with the environment variable ARMCTL_LIMIT_\<NAME\> (e.g.
/// ARMCTL_LIMIT_MAX_INPUT_BYTES=67108864); an error names the limit, its value and that variable.
#include <string>

namespace armctl::io {

/// One limit: its name, default and what it counts. Constants; thread safe.
struct Limit {
  const char* name;      ///< lower-case; the variable is ARMCTL_LIMIT_ + the name upper-cased
  double default_value;  ///< when the variable is not set
  const char* what;      ///< what it counts, for the message
};

/// Input files (scenario, tuning, sweep YAML; summary.json; tune.json).
inline constexpr Limit kMaxInputBytes{"max_input_bytes", 16.0 * 1024 * 1024,
                                      "bytes in one input file"};
/// One log.csv or log.npy, written (`armctl run` streams it to disk: refused before the run when
/// even the shortest rows could not fit, stopped when the file reaches it) or read back by
/// plot/compare.
inline constexpr Limit kMaxLogBytes{"max_log_bytes", 4.0 * 1024 * 1024 * 1024,
                                    "bytes in one log file (log.csv, log.npy)"};
/// YAML nodes of one input document.
inline constexpr Limit kMaxYamlNodes{"max_yaml_nodes", 100'000,
                                     "YAML nodes (keys, values, list entries, aliases expanded)"};
/// Nesting depth of one YAML document.
inline constexpr Limit kMaxYamlDepth{"max_yaml_depth", 32, "levels of YAML nesting"};
/// Entries of one YAML list.
inline constexpr Limit kMaxListLength{"max_list_length", 10'000, "entries in one YAML list"};
/// Columns of a log.csv read back.
inline constexpr Limit kMaxLogColumns{"max_log_columns", 10'000, "columns in log.csv"};
/// Rows of a log kept in memory: a run that keeps its log (compare, sweep, tune, reproduce, Python;
/// duration / log_dt, or samples / log_every) or a log.csv read back. ~200 bytes each on the 2-link
/// arm, so the default bounds such a log near 1 GB. `armctl run` streams its log to disk instead
/// and is bounded by max_log_bytes alone.
inline constexpr Limit kMaxLogRows{"max_log_rows", 5'000'000,
                                   "log rows kept in memory (duration / log_dt)"};
/// Controller samples of one sampled-mode run (duration x rate_hz).
inline constexpr Limit kMaxSamples{"max_samples", 100'000'000,
                                   "controller samples of one run (duration x rate_hz)"};
/// Perturbed arms of robust tuning (--robust N, tuning.robust.variations).
inline constexpr Limit kMaxRobustVariations{"max_robust_variations", 10'000,
                                            "robust variations of a tuning run"};
/// tuning.optimizer samples, starts, local_evals and evals.
inline constexpr Limit kMaxTuneSamples{"max_tune_samples", 1'000'000,
                                       "tuning samples, starts or evaluations"};
/// Characters of a scenario or run name (a path component).
inline constexpr Limit kMaxNameLength{"max_name_length", 100,
                                      "characters in a scenario or run name"};

/// The limit's value: ARMCTL_LIMIT_<NAME> when set to a positive number, else the default.
/// A malformed variable is an InputError naming it.
double limit_value(const Limit& l);
/// "WHAT = GOT exceeds the limit NAME = VALUE (raise it with ARMCTL_LIMIT_NAME=...)"
std::string limit_message(const Limit& l, double got);
/// InputError(where, limit_message(...)) when got > limit_value(l).
void enforce_limit(const Limit& l, double got, const std::string& where);

}  // namespace armctl::io

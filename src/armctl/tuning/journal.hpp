#pragma once
/// @file
/// The trials journal of `armctl tune`, DIR/trials.jsonl (docs/tuning.md): one JSON object a line,
/// a header first, then one line per finished trial, each written with a single write() as the
/// trial finishes. A search that is killed (even SIGKILL) keeps every trial it finished, and
/// `tune --resume` replays them (their recorded results are the objective's answers) instead of
/// simulating them again. Lines are in order of completion, which depends on thread timing; each
/// carries its trial id, and nothing read back depends on the order.
#include <cstdint>
#include <string>
#include <vector>

#include "armctl/io/files.hpp"
#include "armctl/io/scenario.hpp"
#include "armctl/tuning/evaluate.hpp"
#include "armctl/tuning/optimizer.hpp"
#include "armctl/tuning/spec.hpp"

namespace armctl::tuning {

/// The journal's file name in the tune directory.
inline constexpr const char* kJournalFile = "trials.jsonl";
/// The header's `format`; a journal of another format is refused on --resume.
inline constexpr int kJournalFormat = 1;

/// What a trial's result and the search's plan depend on: the resolved scenario (after --set), the
/// resolved tuning section without the two budgets (optimizer.evals and optimizer.budget_s, which
/// a resume may raise), and the nominal arm's physical parameters (which the scenario may take
/// from a URDF file). In the form it reads back from JSON.
io::Json journal_key(const io::Scenario& sc, const TuningSpec& spec);
/// The XXH64 (seed 0) hash of the key's JSON text as written in the header, as 16 hex digits.
std::string journal_hash(const io::Json& key);
/// The first line of a new journal.
io::Json journal_header(const io::Scenario& sc, const TuningSpec& spec, const io::Json& key);
/// "" when `recorded` equals `now`; else the first difference, e.g.
/// "tuning.envelope.points[0][1] is 0.002 in the journal, 0.003 now".
std::string key_difference(const io::Json& recorded, const io::Json& now);

/// One trial as its line records it.
struct JournalTrial {
  Trial trial;         ///< id, u, f, stage, round, start as the search that ran it numbered them
  TrialResult result;  ///< worst plant's score, f per plant, wall time
  double t_s = 0;      ///< seconds from the start of its search (segment) to its end
};
/// The line of a finished trial.
/// @param t       the trial (id, u, f, stage, round, start)
/// @param params  the design's controller values, as tune.json lists them
/// @param r       its result on every plant
/// @param t_s     s, from the start of this search segment to the trial's end
io::Json journal_line(const Trial& t, const io::Json& params, const TrialResult& r, double t_s);

/// A journal as read back.
struct JournalContents {
  io::Json header;                   ///< the first line
  std::vector<JournalTrial> trials;  ///< every complete trial line, in file order
  int segments = 1;                  ///< searches that wrote it: the first and one per resume
  double spent_s = 0;  ///< their wall time: the sum over segments of the last trial's t_s
  std::uint64_t valid_bytes = 0;  ///< the length up to the end of the last complete line
  std::string dropped;            ///< set when an incomplete last line was ignored: why
};

/// Reads a journal (its trials' points have the header's `dim` coordinates). A last line without
/// its line break (the writer was killed while writing it) is ignored and described in `dropped`;
/// any other malformed line is an InputError naming the file and line.
JournalContents read_journal(const std::string& path);

/// Appends lines to a journal. A write error is kept, not thrown (appends happen inside the
/// optimiser's callbacks, where NLopt would swallow an exception); the search goes on.
class JournalWriter {
 public:
  /// A new journal holding `header` (replacing one there, atomically), opened for appending.
  /// @throws InputError when the file cannot be written
  JournalWriter(const std::string& path, const io::Json& header);
  /// The existing journal cut to `valid_bytes`, with a line starting a resumed segment.
  /// @throws InputError when the file cannot be opened (or is not a regular file)
  JournalWriter(const std::string& path, std::uint64_t valid_bytes, const io::Json& resume_line);
  /// Writes `line` and a line break in one write(). Not thread safe: the optimiser serialises
  /// its callbacks. After a failure, error() says why and later appends are still tried.
  void append(const io::Json& line) noexcept;
  /// "" while every append succeeded; else the first failure.
  const std::string& error() const { return error_; }
  /// The journal's path.
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  io::AppendFile file_;
  std::string error_;
};

}  // namespace armctl::tuning

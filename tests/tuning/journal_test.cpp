// The trials journal of `armctl tune` (tuning/journal.hpp) and --resume, in process: a search cut
// short and resumed ends where the uninterrupted search ends, replayed trials are not simulated
// again, and a journal of another problem, a cut last line and a corrupt line are handled as
// documented (docs/tuning.md, "The journal").
#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "armctl/error.hpp"
#include "armctl/io/scenario.hpp"
#include "armctl/io/xxh64.hpp"
#include "armctl/tuning/journal.hpp"
#include "armctl/tuning/spec.hpp"
#include "armctl/tuning/tuner.hpp"
#include "test_support.hpp"

using namespace armctl;
namespace fs = std::filesystem;

namespace {

const std::string kSmall = std::string(ARMCTL_SOURCE_DIR) + "/tests/tuning/small-tune.yaml";

// small-tune (one free gain, 3 s runs) with rounds of 8 global + 2 local runs of 8 trials.
struct Problem {
  io::Scenario sc;
  tuning::TuningSpec spec;
  Problem(long evals, std::vector<std::string> set = {}) : sc(io::load_scenario(kSmall, set)) {
    spec = tuning::read_tuning_spec(sc);
    spec.optimizer.max_evals = evals;
    spec.optimizer.threads = 2;
  }
};

tuning::TuneOutcome tune(const Problem& p, const fs::path& dir, bool resume) {
  tuning::TuneOptions opt;
  opt.out_dir = dir.string();
  opt.resume = resume;
  return tuning::tune(p.sc, p.spec, opt);
}

std::vector<std::string> lines_of(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

void write_lines(const fs::path& file, const std::vector<std::string>& lines,
                 bool last_newline = true) {
  std::ofstream out(file, std::ios::trunc);
  for (std::size_t i = 0; i < lines.size(); ++i)
    out << lines[i] << (i + 1 < lines.size() || last_newline ? "\n" : "");
}

// The trials as (id, u, f): what must not change when a search is cut and resumed.
std::vector<std::tuple<long, std::vector<double>, double>> trial_points(const Json& tune_json) {
  std::vector<std::tuple<long, std::vector<double>, double>> v;
  for (const auto& t : tune_json["trials"])
    v.emplace_back(t["id"].get<long>(), t["u"].get<std::vector<double>>(), t["f"].get<double>());
  return v;
}

// Trials of a search whose point is one the journal recorded: those a resume answers from it (a
// point met again later in the search, e.g. by a local run, is answered from it too).
long on_journaled_points(const std::vector<std::string>& journal, const Json& tune_json) {
  std::set<std::vector<double>> points;
  for (const auto& l : journal)
    if (const Json j = Json::parse(l); j.contains("u"))
      points.insert(j["u"].get<std::vector<double>>());
  long n = 0;
  for (const auto& t : tune_json["trials"])
    n += points.count(t["u"].get<std::vector<double>>()) ? 1 : 0;
  return n;
}

long trial_lines(const fs::path& journal) {
  long n = 0;
  for (const auto& l : lines_of(journal)) n += Json::parse(l).contains("id") ? 1 : 0;
  return n;
}

}  // namespace

// --evals N against --evals N/2 then --resume to N, exactly: the best trial (id, parameters, f),
// tuned.yaml and every trial's point and score. N/2 = 24 is one whole round, so every journaled
// trial is asked again and all 24 are replayed; N/2 = 20 cuts the first local stage short (two
// runs of 6 instead of 8), so only the points both plans share are replayed. Catches a resume
// that restarts the seed stream, renumbers trials, or answers a point with another point's result.
TEST(TuneJournal, ResumedSearchEqualsTheUninterruptedOne) {
  for (long n : {48L, 40L}) {
    const fs::path full = test::scratch_dir("journal-full"), cut = test::scratch_dir("journal-cut");
    const auto whole = tune(Problem(n), full, false);
    const auto first = tune(Problem(n / 2), cut, false);
    ASSERT_EQ(first.evaluations, n / 2);
    const long journaled = trial_lines(cut / tuning::kJournalFile);
    EXPECT_EQ(journaled, n / 2);  // every finished trial has its line
    const auto journal = lines_of(cut / tuning::kJournalFile);
    const auto resumed = tune(Problem(n), cut, true);
    EXPECT_EQ(resumed.json["best"], whole.json["best"]) << n;
    EXPECT_EQ(trial_points(resumed.json), trial_points(whole.json)) << n;
    EXPECT_EQ(test::slurp(cut / "tuned.yaml"), test::slurp(full / "tuned.yaml")) << n;
    // Every trial on a journaled point is replayed (at least the first global batch, 8), and
    // only those; the replayed ones are not journaled again.
    EXPECT_EQ(resumed.replayed, on_journaled_points(journal, resumed.json)) << n;
    if (n == 48) {
      EXPECT_GE(resumed.replayed, n / 2);
    }
    EXPECT_GE(resumed.replayed, 8) << n;
    EXPECT_EQ(trial_lines(cut / tuning::kJournalFile),
              journaled + resumed.evaluations - resumed.replayed);
    EXPECT_EQ(resumed.json["journal"]["replayed"], resumed.replayed);
  }
}

// A replayed trial's result is the journal's, not a new simulation: a journaled score changed by
// hand comes back in tune.json. Catches a resume that quietly simulates everything again (which
// the equality test above cannot tell from a replay).
TEST(TuneJournal, ReplayedTrialsAreAnsweredFromTheJournal) {
  const fs::path dir = test::scratch_dir("journal-replay");
  tune(Problem(24), dir, false);
  auto lines = lines_of(dir / tuning::kJournalFile);
  bool edited = false;
  for (auto& l : lines) {
    Json j = Json::parse(l);
    if (j.value("id", -1L) != 3) continue;
    const double f = j["f"].get<double>() + 0.5;  // still a valid objective value
    j["f"] = f;
    j["metrics"]["f"] = f;
    l = j.dump();
    edited = true;
  }
  ASSERT_TRUE(edited);
  write_lines(dir / tuning::kJournalFile, lines);
  const Json before = Json::parse(lines[0]);
  const auto r = tune(Problem(24), dir, true);
  EXPECT_EQ(r.replayed, 24);
  for (const auto& t : r.json["trials"])
    if (t["id"] == 3)
      for (const auto& l : lines)
        if (Json::parse(l).value("id", -1L) == 3) {
          EXPECT_EQ(t["f"], Json::parse(l)["f"]);
        }
  EXPECT_EQ(Json::parse(lines_of(dir / tuning::kJournalFile)[0]), before);  // the header is kept
}

// The key names what differs. Catches a journal replayed into another problem (its results would
// be wrong there) and a refusal that does not say why.
TEST(TuneJournal, AJournalOfAnotherProblemIsRefusedNamingTheDifference) {
  const fs::path dir = test::scratch_dir("journal-other");
  tune(Problem(8), dir, false);
  struct Case {
    std::vector<std::string> set;
    std::string expect;
  };
  for (const Case& c : std::vector<Case>{
           {{"tuning.envelope.points=[[1, 0.002]]"}, "tuning.envelope.points"},
           {{"controller.Kv=[12, 10]"}, "controller.Kv[0] is 10.0 in the journal, 12.0 now"},
           {{"tuning.optimizer.seed=2"}, "tuning.optimizer.seed"},
           {{"robot.m=[10, 6]"}, "robot.m[1]"}}) {
    try {
      tune(Problem(16, c.set), dir, true);
      ADD_FAILURE() << "accepted " << c.set[0];
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(tuning::kJournalFile), std::string::npos) << msg;
      EXPECT_NE(msg.find("another tuning problem"), std::string::npos) << msg;
      EXPECT_NE(msg.find(c.expect), std::string::npos) << msg;
    }
  }
  // A larger budget is the same problem.
  EXPECT_NO_THROW(tune(Problem(16), dir, true));
}

// A last line cut short (the writer killed mid-write) is ignored and that trial runs again; the
// journal is cut back to its last whole line before new lines follow. Catches a resume that
// refuses the journal a SIGKILL leaves, or glues the next line onto the fragment.
TEST(TuneJournal, ACutLastLineIsIgnoredAndTheSearchResumes) {
  const fs::path full = test::scratch_dir("journal-whole"), dir = test::scratch_dir("journal-torn");
  const auto whole = tune(Problem(24), full, false);
  tune(Problem(24), dir, false);
  // The line cut is a trial whose point is journaled once (lines may come in any order).
  auto lines = lines_of(dir / tuning::kJournalFile);
  std::multiset<std::vector<double>> points;
  for (std::size_t i = 1; i < lines.size(); ++i)
    points.insert(Json::parse(lines[i])["u"].get<std::vector<double>>());
  std::size_t k = 1;
  while (k < lines.size() &&
         points.count(Json::parse(lines[k])["u"].get<std::vector<double>>()) > 1)
    ++k;
  ASSERT_LT(k, lines.size());
  const long cut_id = Json::parse(lines[k])["id"].get<long>();
  std::rotate(lines.begin() + static_cast<long>(k), lines.begin() + static_cast<long>(k) + 1,
              lines.end());
  lines.back() = lines.back().substr(0, lines.back().size() / 2);
  write_lines(dir / tuning::kJournalFile, lines, false);
  lines.pop_back();  // what is left to replay: the whole lines
  const auto r = tune(Problem(24), dir, true);
  const long replayed = on_journaled_points(lines, r.json);
  EXPECT_EQ(r.replayed, replayed);
  EXPECT_LT(r.replayed, 24);  // the cut trial ran again
  EXPECT_NE(r.summary.find("cut short"), std::string::npos) << r.summary;
  EXPECT_EQ(r.json["best"], whole.json["best"]);
  EXPECT_EQ(trial_points(r.json), trial_points(whole.json));
  const auto after = lines_of(dir / tuning::kJournalFile);
  for (const auto& l : after) EXPECT_NO_THROW(Json::parse(l)) << l;
  EXPECT_EQ(trial_lines(dir / tuning::kJournalFile), 23 + 24 - replayed);
  EXPECT_EQ(Json::parse(after.back())["id"], cut_id);  // journaled again, after the resume line
}

// Anything else malformed is an error naming the file and line (exit 2 from the command line).
TEST(TuneJournal, ACorruptLineIsAnErrorNamingFileAndLine) {
  const fs::path dir = test::scratch_dir("journal-corrupt");
  tune(Problem(8), dir, false);
  const auto good = lines_of(dir / tuning::kJournalFile);
  struct Case {
    int line;  // 0-based
    std::string text, expect;
  };
  Json bad_u = Json::parse(good[3]);
  bad_u["u"] = {1.5};
  Json no_metrics = Json::parse(good[2]);
  no_metrics.erase("metrics");
  for (const Case& c : std::vector<Case>{{4, "{\"id\": 3, \"stage\"", "line 5: not valid JSON"},
                                         {3, bad_u.dump(), "line 4: key 'u'"},
                                         {2, no_metrics.dump(), "line 3: key 'metrics'"},
                                         {0, "{\"x\": 1}", "line 1: not the header"}}) {
    auto lines = good;
    lines[c.line] = c.text;
    write_lines(dir / tuning::kJournalFile, lines);
    try {
      tune(Problem(8), dir, true);
      ADD_FAILURE() << "accepted " << c.text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(tuning::kJournalFile + std::string(": ") + c.expect),
                std::string::npos)
          << e.what();
    }
  }
}

// A time budget cannot be resumed exactly: the journal's searches' time comes off it, and a
// budget already used up is refused rather than ending with no new trial.
TEST(TuneJournal, TheTimeAlreadySpentComesOffATimeBudget) {
  const fs::path dir = test::scratch_dir("journal-time");
  tune(Problem(8), dir, false);
  const auto c = tuning::read_journal((dir / tuning::kJournalFile).string());
  ASSERT_EQ(c.trials.size(), 8u);
  double last = 0;
  for (const auto& t : c.trials) last = std::max(last, t.t_s);
  EXPECT_EQ(c.spent_s, last);  // one segment: the time to its last trial
  Problem p(0);
  p.spec.optimizer.budget_s = c.spent_s / 2;
  EXPECT_THROW(tune(p, dir, true), InputError);
  p.spec.optimizer.budget_s = c.spent_s + 0.5;
  const auto r = tune(p, dir, true);
  EXPECT_GE(r.replayed, 8);
  const auto again = tuning::read_journal((dir / tuning::kJournalFile).string());
  EXPECT_EQ(again.segments, 2);
  EXPECT_GT(again.spent_s, c.spent_s);
}

// A stop flag already set when the search starts (a signal during the scenario's loading): no
// trial, nothing written but the journal's header, and no exception. Catches the optimiser's
// "stopped before the first trial" error, which reached the command line as exit 4 (a bug).
TEST(TuneJournal, AnInterruptBeforeTheFirstTrialLeavesOnlyTheJournal) {
  const fs::path dir = test::scratch_dir("journal-early");
  const Problem p(8);
  std::atomic<bool> stop{true};
  tuning::TuneOptions opt;
  opt.out_dir = dir.string();
  opt.interrupt = &stop;
  const auto r = tuning::tune(p.sc, p.spec, opt);
  EXPECT_EQ(r.evaluations, 0);
  EXPECT_EQ(r.stop, tuning::StopReason::interrupted);
  EXPECT_FALSE(fs::exists(dir / "tune.json"));
  EXPECT_FALSE(fs::exists(dir / "tuned.yaml"));
  const auto c = tuning::read_journal((dir / tuning::kJournalFile).string());
  EXPECT_TRUE(c.trials.empty());
  EXPECT_EQ(c.header["dim"], 1);
  stop = false;
  EXPECT_EQ(tune(Problem(8), dir, true).evaluations, 8);  // and it resumes from there
}

// The header's hash is XXH64 of the key's JSON text (docs/tuning.md), so two problems that differ
// only in one number get different hashes. Catches a hash of something other than the key (e.g.
// of the scenario file name) and a hash left at a constant.
TEST(TuneJournal, TheHeaderHashIsXxh64OfTheKeyText) {
  const Problem a(8), b(8, {"controller.Kp=[240,240.5]"});
  const io::Json ka = tuning::journal_key(a.sc, a.spec), kb = tuning::journal_key(b.sc, b.spec);
  const io::Json ha = tuning::journal_header(a.sc, a.spec, ka);
  const std::string text = ka.dump(-1, ' ', false, io::Json::error_handler_t::replace);
  EXPECT_EQ(ha["hash"], fmt::format("{:016x}", io::xxh64(text.data(), text.size())));
  EXPECT_EQ(ha["key"], ka);
  EXPECT_NE(ha["hash"], tuning::journal_header(b.sc, b.spec, kb)["hash"]);
}

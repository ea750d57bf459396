// `armctl tune` killed and resumed, end to end: SIGTERM while trials run (handled like Ctrl-C),
// SIGKILL (nothing handled: only the journal is left) followed by --resume, and the journal
// refusals as exit code 2 (docs/tuning.md, "The journal"; docs/security.md, signals).
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace fs = std::filesystem;
using armctl::test::run_armctl;
using nlohmann::json;

extern char** environ;

namespace {

const std::string kSmall = std::string(ARMCTL_SOURCE_DIR) + "/tests/tuning/small-tune.yaml";

std::vector<std::string> lines_of(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

long trial_lines(const fs::path& journal) {
  long n = 0;
  for (const auto& l : lines_of(journal)) n += json::parse(l).contains("id") ? 1 : 0;
  return n;
}

// Starts `armctl tune small-tune.yaml --out DIR ARGS...` (output to DIR.log), waits until the
// journal holds `trials` complete trial lines (at most 60 s), sends `sig`, and returns the wait
// status (-1 if the journal never got there).
int tune_and_signal(const fs::path& dir, std::vector<std::string> args, long trials, int sig) {
  std::vector<std::string> argv = {ARMCTL_BINARY, "tune", kSmall, "--out", dir.string(), "--quiet"};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargv;
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  const std::string log = dir.string() + ".log";
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = 0;
  if (posix_spawn(&pid, cargv[0], &fa, nullptr, cargv.data(), environ) != 0) return -1;
  posix_spawn_file_actions_destroy(&fa);
  const auto t0 = std::chrono::steady_clock::now();
  bool reached = false;
  while (!reached && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
    long whole = 0;  // complete lines only: the last one may be half written
    std::ifstream in(dir / "trials.jsonl");
    std::string text((std::istreambuf_iterator<char>(in)), {});
    for (char c : text) whole += c == '\n';
    reached = whole >= trials + 1;
    if (!reached) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(pid, reached ? sig : SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return reached ? status : -1;
}

}  // namespace

// SIGTERM: the running trials finish, the best so far is verified and written with the usual exit
// code (0: the small problem is feasible from its first trial), and every trial tune.json lists
// has its journal line. Catches SIGTERM killing the process (no tuned.yaml) and a journal that
// lags behind the trials.
TEST(TuneSignals, SigtermWritesTheBestSoFarAndAWholeJournal) {
  const fs::path dir = armctl::test::scratch_dir("tune-sigterm");
  const int status = tune_and_signal(dir, {"--evals", "400", "--threads", "2"}, 3, SIGTERM);
  ASSERT_TRUE(WIFEXITED(status)) << status << "\n" << armctl::test::slurp(dir.string() + ".log");
  EXPECT_EQ(WEXITSTATUS(status), 0) << armctl::test::slurp(dir.string() + ".log");
  const json t = json::parse(armctl::test::slurp(dir / "tune.json"));
  EXPECT_EQ(t["stop_reason"], "interrupted");
  EXPECT_LT(t["evaluations"].get<long>(), 400);
  EXPECT_EQ(trial_lines(dir / "trials.jsonl"), t["evaluations"].get<long>());
  double best_f = INFINITY;
  for (const auto& l : lines_of(dir / "trials.jsonl")) {
    const json j = json::parse(l);
    if (j.contains("f")) best_f = std::min(best_f, j["f"].get<double>());
  }
  EXPECT_EQ(t["best"]["f"].get<double>(), best_f);  // the best of the journal is the one written
  EXPECT_FALSE(armctl::test::slurp(dir / "tuned.yaml").empty());
  const json m = json::parse(armctl::test::slurp(dir / "manifest.json"));
  EXPECT_TRUE(m["complete"].get<bool>());
  EXPECT_TRUE(m["files"].contains("trials.jsonl"));
}

// SIGKILL: nothing but the journal survives (the directory is marked incomplete); --resume with
// the same budget replays its trials and ends exactly where an uninterrupted run ends. Catches a
// journal that is buffered (lost on SIGKILL) and a resume that does not continue the same search.
TEST(TuneSignals, SigkillLeavesAJournalThatResumesToTheUninterruptedResult) {
  const fs::path full = armctl::test::scratch_dir("tune-full"),
                 cut = armctl::test::scratch_dir("tune-killed");
  const std::string args = " --evals 48 --threads 2 --quiet";
  const auto whole = run_armctl("tune " + kSmall + " --out " + full.string() + args);
  ASSERT_TRUE(whole.code == 0 || whole.code == 1) << whole.output;
  const int status = tune_and_signal(cut, {"--evals", "48", "--threads", "2"}, 6, SIGKILL);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the search ended before the kill: " << status;
  EXPECT_FALSE(fs::exists(cut / "tuned.yaml"));
  EXPECT_FALSE(json::parse(armctl::test::slurp(cut / "manifest.json"))["complete"].get<bool>());
  const long journaled = trial_lines(cut / "trials.jsonl");  // a cut last line is not counted
  ASSERT_GE(journaled, 6);

  const auto resumed = run_armctl("tune " + kSmall + " --out " + cut.string() + args + " --resume");
  EXPECT_EQ(resumed.code, whole.code) << resumed.output;
  const json a = json::parse(armctl::test::slurp(full / "tune.json"));
  const json b = json::parse(armctl::test::slurp(cut / "tune.json"));
  EXPECT_EQ(b["best"], a["best"]);
  ASSERT_EQ(b["trials"].size(), a["trials"].size());
  for (std::size_t i = 0; i < a["trials"].size(); ++i) {
    EXPECT_EQ(b["trials"][i]["u"], a["trials"][i]["u"]) << i;
    EXPECT_EQ(b["trials"][i]["f"], a["trials"][i]["f"]) << i;
  }
  EXPECT_GE(b["journal"]["replayed"].get<long>(), journaled);
  EXPECT_EQ(armctl::test::slurp(cut / "tuned.yaml"), armctl::test::slurp(full / "tuned.yaml"));
}

// From the command line a journal that cannot be resumed is bad input, exit 2, naming the file
// (and line, or what differs).
TEST(TuneSignals, UnusableJournalsExitWithCode2) {
  const fs::path dir = armctl::test::scratch_dir("tune-refuse");
  const std::string base =
      "tune " + kSmall + " --out " + dir.string() + " --quiet --evals 4 --threads 2";
  const auto none = run_armctl(base + " --resume");
  EXPECT_EQ(none.code, 2) << none.output;
  EXPECT_NE(none.output.find("trials.jsonl: missing: nothing to resume"), std::string::npos)
      << none.output;
  ASSERT_EQ(run_armctl(base).code, 0);
  const auto other = run_armctl(base + " --resume --set 'tuning.envelope.points=[[1, 0.002]]'");
  EXPECT_EQ(other.code, 2) << other.output;
  EXPECT_NE(
      other.output.find("trials.jsonl: written for another tuning problem: tuning.envelope.points"),
      std::string::npos)
      << other.output;
  auto lines = lines_of(dir / "trials.jsonl");
  lines[2] = "garbage";
  std::ofstream(dir / "trials.jsonl") << lines[0] << "\n"
                                      << lines[1] << "\n"
                                      << lines[2] << "\n"
                                      << lines[3] << "\n";
  const auto corrupt = run_armctl(base + " --resume");
  EXPECT_EQ(corrupt.code, 2) << corrupt.output;
  EXPECT_NE(corrupt.output.find("trials.jsonl: line 3: not valid JSON"), std::string::npos)
      << corrupt.output;
  // A link planted under the journal's name is not followed (docs/security.md): its target would
  // be read and cut, outside the output directory.
  const fs::path elsewhere = armctl::test::scratch_dir("tune-refuse-target");
  fs::rename(dir / "trials.jsonl", elsewhere);
  fs::create_symlink(elsewhere, dir / "trials.jsonl");
  const std::string before = armctl::test::slurp(elsewhere);
  const auto link = run_armctl(base + " --resume");
  EXPECT_EQ(link.code, 2) << link.output;
  EXPECT_NE(link.output.find("trials.jsonl: a symbolic link (not followed)"), std::string::npos)
      << link.output;
  EXPECT_EQ(armctl::test::slurp(elsewhere), before);
}

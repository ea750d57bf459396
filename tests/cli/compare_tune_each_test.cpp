// armctl compare --tune-each, run as a user would: every controller of a spec tuned alike, then
// the tuned designs compared. A tiny budget (3 trials per controller, 2 s runs) keeps it quick.
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../support/test_support.hpp"

namespace fs = std::filesystem;
using armctl::test::run_armctl;
using armctl::test::scratch_dir;
using armctl::test::slurp;
using nlohmann::json;

namespace {

std::string scen(const std::string& f) {
  return std::string(ARMCTL_SOURCE_DIR) + "/scenarios/" + f;
}

// The four controllers of the paper's case study. Every range excludes the scenario's own gains,
// so the start (the baseline trial, clamped into the ranges) and every other trial differ from
// the scenario: a comparison run on the untuned scenarios shows up as gains that differ from
// tune.json's best design.
std::string controllers_yaml() {
  return "controllers:\n"
         "  - scenario: " +
         scen("paper.yaml") +
         "\n"
         "    free: {sigma: {min: 20, max: 200}, Kp: {shared: true, min: 300, max: 600}}\n"
         "  - scenario: " +
         scen("compare-dcal.yaml") +
         "\n"
         "    free: {k: {min: [100, 40], max: [300, 120]}}\n"
         "  - scenario: " +
         scen("compare-slotine-li.yaml") +
         "\n"
         "    free: {Lambda: {min: 2, max: 20}, Gamma: {scale: true, min: 2, max: 10}}\n"
         "  - scenario: " +
         scen("compare-pd-gravity.yaml") +
         "\n"
         "    free: {Kp: {scale: true, min: 1.5, max: 3}, filter: {min: 400, max: 800, shared: "
         "true}}\n";
}

// Shared part: short runs, a loose envelope, 3 trials per controller with the plan given in full.
std::string spec_yaml() {
  return "name: tiny-tune-each\n"
         "set: [simulation.duration=2, simulation.settle_after=1, simulation.log_dt=0.01,\n"
         "      simulation.max_steps=300000]\n"
         "tuning:\n"
         "  envelope: {points: [[1, 0.5], [2, 0.5]]}\n"
         "  objective: settling_time\n"
         "  optimizer: {evals: 3, seed: 7, samples: 2, starts: 1, local_evals: 1}\n" +
         controllers_yaml();
}

const char* kNames[] = {"paper", "compare-dcal", "compare-slotine-li", "compare-pd-gravity"};

class TuneEach : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(scratch_dir("tune-each"));
    fs::create_directories(*dir_);
    std::ofstream(*dir_ / "spec.yaml") << spec_yaml();
    result_ = new armctl::test::CliResult(
        run_armctl("compare --tune-each " + (*dir_ / "spec.yaml").string() + " --out " +
                   (*dir_ / "out").string() + " --threads 2 --quiet"));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete dir_;
  }
  static json read_json(const fs::path& p) { return json::parse(slurp(p)); }
  static fs::path out() { return *dir_ / "out"; }
  static fs::path* dir_;
  static armctl::test::CliResult* result_;
};
fs::path* TuneEach::dir_ = nullptr;
armctl::test::CliResult* TuneEach::result_ = nullptr;

// Catches: a missing tune directory or journal, a comparison of fewer runs than controllers.
TEST_F(TuneEach, WritesATuneDirectoryPerControllerAndTheComparison) {
  ASSERT_EQ(result_->code, 0) << result_->output;
  for (const char* name : kNames) {
    const fs::path t = out() / "tune" / name;
    for (const char* f : {"tuned.yaml", "tune.json", "trials.jsonl", "verify/summary.json"})
      EXPECT_TRUE(fs::exists(t / f)) << t / f;
    EXPECT_EQ(read_json(t / "tune.json")["evaluations"], 3) << name;
    EXPECT_TRUE(fs::exists(out() / name / "summary.json")) << name;
  }
  const json c = read_json(out() / "compare.json");
  ASSERT_EQ(c["runs"].size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(c["runs"][i]["name"], kNames[i]);
  EXPECT_TRUE(fs::exists(out() / "compare.md"));
  const json s = read_json(out() / "tune-each.json");
  ASSERT_EQ(s["controllers"].size(), 4u);
  EXPECT_EQ(s["controllers"][2]["tune_dir"], "tune/compare-slotine-li");
}

// Catches: the comparison run on the scenarios' own (untuned) gains, or on another trial than
// the best: every free gain in compare.json must be tune.json's best design, and the ranges
// exclude the scenarios' own values.
TEST_F(TuneEach, ComparesTheTunedDesigns) {
  ASSERT_EQ(result_->code, 0) << result_->output;
  const json c = read_json(out() / "compare.json");
  for (std::size_t i = 0; i < 4; ++i) {
    const json best = read_json(out() / "tune" / kNames[i] / "tune.json")["best"]["params"];
    ASSERT_FALSE(best.empty());
    for (const auto& [key, v] : best.items())
      EXPECT_EQ(c["runs"][i]["gains"][key], v) << kNames[i] << " " << key;
  }
}

// Catches: a comparison whose metrics are not those of the tuned design as `armctl run` gives
// them (another scenario, other overrides, a run before the design was written). The same
// scenario through the same code is deterministic, so the numbers must agree exactly.
TEST_F(TuneEach, ATunedDesignsMetricsAreThoseOfRerunningItsTunedYaml) {
  ASSERT_EQ(result_->code, 0) << result_->output;
  const json c = read_json(out() / "compare.json");
  for (std::size_t i : {1u, 3u}) {  // DCAL and PD: quick runs
    const fs::path rerun = *dir_ / ("rerun-" + std::to_string(i));
    const auto r = run_armctl("run " + (out() / "tune" / kNames[i] / "tuned.yaml").string() +
                              " --out " + rerun.string() + " --quiet");
    ASSERT_EQ(r.code, 0) << r.output;
    const json joints = read_json(rerun / "summary.json")["metrics"]["joints"];
    ASSERT_EQ(joints.size(), 2u);
    for (std::size_t j = 0; j < 2; ++j)
      for (const char* key : {"max_abs_e_after", "rms_e_after", "settling_time", "peak_tau"})
        EXPECT_EQ(c["runs"][i]["joints"][j][key], joints[j][key]) << kNames[i] << " " << key;
  }
}

// Catches per-controller drift of the settings that must be shared: every tune.json has the same
// seed, budget, envelope, objective, optimiser and robustness (all of `tuning` but `free`).
TEST_F(TuneEach, TheSharedSettingsAreTheSameInEveryTuneJson) {
  ASSERT_EQ(result_->code, 0) << result_->output;
  json first;
  for (const char* name : kNames) {
    json t = read_json(out() / "tune" / name / "tune.json");
    json shared = t["tuning"];
    ASSERT_TRUE(shared.contains("free")) << name;
    shared.erase("free");
    EXPECT_EQ(t["seed"], 7) << name;
    EXPECT_EQ(shared["optimizer"]["evals"], 3) << name;
    EXPECT_EQ(shared["envelope"]["points"], json::parse("[[1, 0.5], [2, 0.5]]")) << name;
    if (first.is_null())
      first = shared;
    else
      EXPECT_EQ(shared, first) << name;
  }
}

struct BadSpec {
  const char* what;
  std::string text;
  std::string key;  // the key path the message must name
};

// Catches: a bad spec that is not refused (exit 2) before anything is written, or a message that
// does not name the spec file and the key.
TEST(TuneEachBadSpec, ExitsTwoNamingFileAndKeyAndWritesNothing) {
  const std::string ok_head = "tuning: {optimizer: {evals: 2}}\n";
  const std::string dcal = "  - scenario: " + scen("compare-dcal.yaml") +
                           "\n    free: {k: {min: [1, 1], max: [10, 10]}}\n";
  const std::vector<BadSpec> cases = {
      {"free in the shared part",
       "tuning: {free: {k: {min: 1, max: 2}}}\ncontrollers:\n" + dcal + dcal, "tuning.free"},
      {"one controller", ok_head + "controllers:\n" + dcal, "controllers"},
      {"no free", ok_head + "controllers:\n" + dcal + "  - scenario: " + scen("paper.yaml") + "\n",
       "controllers[1].free"},
      {"unknown free key",
       ok_head + "controllers:\n" + dcal + "  - scenario: " + scen("paper.yaml") +
           "\n    free: {Kq: {min: 1, max: 2}}\n",
       "controllers[1].free.Kq"},
      {"empty range",
       ok_head + "controllers:\n" + dcal + "  - scenario: " + scen("paper.yaml") +
           "\n    free: {sigma: {min: 5, max: 5}}\n",
       "controllers[1].free.sigma.max"},
      {"time budget", "tuning: {optimizer: {budget_s: 60}}\ncontrollers:\n" + dcal + dcal,
       "tuning.optimizer.budget_s"},
      {"unknown shared key", "tuning: {objectiv: max_error}\ncontrollers:\n" + dcal + dcal,
       "tuning.objectiv"},
      {"unknown entry key", ok_head + "controllers:\n" + dcal + dcal + "    gains: {}\n",
       "controllers[1].gains"},
  };
  const fs::path dir = scratch_dir("tune-each-bad");
  fs::create_directories(dir);
  int k = 0;
  for (const auto& c : cases) {
    const fs::path spec = dir / ("spec" + std::to_string(k++) + ".yaml");
    std::ofstream(spec) << c.text;
    const fs::path out = dir / "out";
    const auto r = run_armctl("compare --tune-each " + spec.string() + " --out " + out.string());
    EXPECT_EQ(r.code, 2) << c.what << ": " << r.output;
    EXPECT_NE(r.output.find(spec.string() + ": " + c.key), std::string::npos)
        << c.what << ": " << r.output;
    EXPECT_FALSE(fs::exists(out)) << c.what;
  }
}

// Catches: tuning for minutes and only then refusing scenarios that cannot be compared.
TEST(TuneEachBadSpec, RefusesDifferentProblemsBeforeTuning) {
  const fs::path dir = scratch_dir("tune-each-mismatch");
  fs::create_directories(dir);
  std::ofstream(dir / "spec.yaml")
      << "tuning: {optimizer: {evals: 2}}\ncontrollers:\n  - scenario: " << scen("paper.yaml")
      << "\n    free: {sigma: {min: 10, max: 100}}\n  - scenario: " << scen("paper-zero-error.yaml")
      << "\n    free: {sigma: {min: 10, max: 100}}\n";
  const auto r = run_armctl("compare --tune-each " + (dir / "spec.yaml").string() + " --out " +
                            (dir / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("section 'initial' differs"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace

namespace {

// Catches: an interrupted run that still writes a comparison (the interrupted controller had
// fewer trials: not equal effort), a lost journal, and a --resume that does not continue it.
TEST(TuneEachSignals, CtrlCWritesNoComparisonAndResumeFinishesIt) {
  const fs::path dir = scratch_dir("tune-each-int");
  fs::create_directories(dir);
  std::ofstream(dir / "spec.yaml")
      << "set: [simulation.log_dt=0.01]\ntuning: {optimizer: {evals: 80, seed: 3}}\n"
         "controllers:\n  - scenario: "
      << scen("compare-dcal.yaml") << "\n    free: {k: {min: [10, 4], max: [1000, 400]}}\n"
      << "  - scenario: " << scen("compare-pd-gravity.yaml")
      << "\n    free: {Kp: {scale: true, min: 0.1, max: 10}}\n";
  const std::string out = (dir / "out").string();
  const std::string journal = out + "/tune/compare-dcal/trials.jsonl";
  const std::string base = std::string(ARMCTL_BINARY) + " compare --tune-each " +
                           (dir / "spec.yaml").string() + " --out " + out + " --threads 2 --quiet";
  // SIGINT once the first journal holds two finished trials (at most 60 s of waiting).
  const std::string cmd = "sh -c '" + base + " & pid=$!; i=0; while [ $i -lt 1200 ] && [ $(cat " +
                          journal + " 2>/dev/null | wc -l) -lt 3 ]; do sleep 0.05; i=$((i+1)); " +
                          "done; kill -INT $pid; wait $pid; echo rc=$?' 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string text;
  char buf[4096];
  while (p && std::fgets(buf, sizeof buf, p)) text += buf;
  if (p) pclose(p);
  ASSERT_NE(text.find("rc=1"), std::string::npos) << text;
  EXPECT_NE(text.find("--resume"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(out + "/compare.md"));
  EXPECT_FALSE(fs::exists(out + "/tune/compare-pd-gravity"));  // never started
  const json t = json::parse(slurp(out + "/tune/compare-dcal/tune.json"));
  EXPECT_EQ(t["stop_reason"], "interrupted");
  const long done = t["evaluations"].get<long>();
  EXPECT_LT(done, 80);

  const auto r = run_armctl(base.substr(std::string(ARMCTL_BINARY).size() + 1) + " --resume");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out + "/compare.md"));
  const json resumed = json::parse(slurp(out + "/tune/compare-dcal/tune.json"));
  EXPECT_EQ(resumed["evaluations"], 80);
  EXPECT_TRUE(resumed["journal"]["resumed"].get<bool>());
  EXPECT_GE(resumed["journal"]["replayed"].get<long>(), 2);
  EXPECT_EQ(json::parse(slurp(out + "/tune/compare-pd-gravity/tune.json"))["evaluations"], 80);
}

}  // namespace

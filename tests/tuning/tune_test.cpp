// armctl tune: the tuning section, envelope scoring, the search on a small problem, and the CLI
// (determinism across thread counts, verdicts, exit codes).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "armctl/app/run.hpp"
#include "armctl/error.hpp"
#include "armctl/io/scenario.hpp"
#include "armctl/io/yaml_reader.hpp"
#include "armctl/tuning/constraints.hpp"
#include "armctl/tuning/evaluate.hpp"
#include "armctl/tuning/spec.hpp"
#include "armctl/tuning/tuner.hpp"
#include "test_support.hpp"

using namespace armctl;

namespace {

const std::string kSmall = std::string(ARMCTL_SOURCE_DIR) + "/tests/tuning/small-tune.yaml";
const std::string kPaper = std::string(ARMCTL_SOURCE_DIR) + "/scenarios/paper-tune.yaml";

using Cli = test::CliResult;
Cli run_cli(const std::string& args) { return test::run_armctl(args); }

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string tmp_dir(const std::string& name) {
  const std::string d = testing::TempDir() + "armctl_tune_" + name;
  std::system(("rm -rf '" + d + "'").c_str());
  return d;
}

}  // namespace

TEST(TuningSpec, ReadsRangesModesAndDefaults) {
  const auto sc = io::load_scenario(kPaper);
  const auto spec = tuning::read_tuning_spec(sc);
  // Kp, Kv, A, B per joint (2 each), Gamma one scale, sigma, xi.
  EXPECT_EQ(spec.dim, 2 + 2 + 2 + 2 + 1 + 1 + 1);
  EXPECT_EQ(spec.free[4].name, "Gamma");
  EXPECT_EQ(spec.free[4].mode, tuning::FreeParam::Mode::scale);
  EXPECT_TRUE(spec.free[0].log[0]);  // [10, 2000] spans decades: log by default
  EXPECT_DOUBLE_EQ(spec.envelope.bound(5.9), INFINITY);
  EXPECT_DOUBLE_EQ(spec.envelope.bound(10), 0.001);
  EXPECT_TRUE(spec.allow_saturation);
}

TEST(TuningSpec, DesignRoundTripsThroughTheScenario) {
  const auto sc = io::load_scenario(kPaper);
  const auto spec = tuning::read_tuning_spec(sc);
  // The baseline point reproduces the printed gains (rounded to 6 digits).
  const auto d = tuning::design_at(spec, tuning::baseline_point(spec));
  EXPECT_EQ(d.values[0].second, (std::vector<double>{240, 240}));
  EXPECT_EQ(d.values[4].second, (std::vector<double>{1.2, 3.36, 7.44, 19.33, 2.42}));
  EXPECT_DOUBLE_EQ(d.values[5].second[0], 6620);
  const auto built = io::build_scenario(tuning::apply_design(sc.source, spec, d), "x");
  EXPECT_FALSE(built.source["tuning"]);
  EXPECT_EQ(built.resolved["controller"]["Kp"], sc.resolved["controller"]["Kp"]);
}

TEST(TuningSpec, PiecewiseLinearEnvelope) {
  auto sc =
      io::load_scenario(kSmall, {"tuning.envelope.points=[[1, 0.1], [2, 0.01], [2.5, 0.02]]"});
  const auto spec = tuning::read_tuning_spec(sc);
  EXPECT_DOUBLE_EQ(spec.envelope.bound(0.5), INFINITY);
  EXPECT_DOUBLE_EQ(spec.envelope.bound(1.5), 0.055);
  EXPECT_DOUBLE_EQ(spec.envelope.bound(2.25), 0.015);
  EXPECT_DOUBLE_EQ(spec.envelope.bound(2.9), 0.02);
}

TEST(Scoring, DivergedRunGetsAFinitePenalty) {
  // max_qdot so low that the first motion counts as divergence.
  const auto sc = io::load_scenario(kSmall, {"simulation.max_qdot=1e-3"});
  const auto spec = tuning::read_tuning_spec(sc);
  const tuning::Evaluator ev(sc, spec);
  const auto r = ev.evaluate_scenario(sc);
  EXPECT_EQ(r.worst.status, "diverged");
  EXPECT_TRUE(std::isfinite(r.worst.f));
  EXPECT_GE(r.worst.f, tuning::kDivergedPenalty);
  EXPECT_FALSE(r.worst.feasible);
}

TEST(Scoring, ViolationIsZeroExactlyWhenTheRunMeetsTheBand) {
  // The envelope default is the scenario's band after settle_after, so it must agree with metrics.
  for (const char* kp : {"[30, 30]", "[300, 300]"}) {
    const auto sc = io::load_scenario(kSmall, {std::string("controller.Kp=") + kp});
    const auto spec = tuning::read_tuning_spec(sc);
    const auto run = app::run_scenario(sc);
    const auto s = tuning::score_run(sc, run, spec, 0.0);
    EXPECT_EQ(s.feasible, run.metrics.within_band_after) << kp;
    EXPECT_EQ(s.violation > 0, !run.metrics.within_band_after) << kp;
    EXPECT_EQ(s.f < 1, s.feasible) << kp;
    for (int i = 0; i < 2; ++i) {
      EXPECT_DOUBLE_EQ(s.joints[i].metrics.max_abs_e_after, run.metrics.joints[i].max_abs_e_after);
      // One settling definition: the tuner's (into the envelope's final bound, here the band)
      // is the run's; they were computed separately once, with different edge cases.
      EXPECT_EQ(s.joints[i].metrics.settling_time, run.metrics.joints[i].settling_time) << kp;
    }
  }
}

TEST(Robust, VariationsArePerturbedSeededAndScoredOnTheWorst) {
  auto sc = io::load_scenario(kSmall, {"tuning.robust.variations=3", "tuning.robust.percent=20"});
  const auto spec = tuning::read_tuning_spec(sc);
  const tuning::Evaluator ev(sc, spec), ev2(sc, spec);
  ASSERT_EQ(ev.plants().size(), 4u);  // nominal + 3
  for (std::size_t k = 1; k < 4; ++k) {
    EXPECT_EQ(ev.plants()[k].params, ev2.plants()[k].params);  // same seed, same arms
    for (const auto& [name, v] : ev.plants()[k].params) {
      const double nominal = name == "m1"     ? 10
                             : name == "m2"   ? 5
                             : name[0] == 'l' ? 0.5
                             : name == "I1"   ? 10.0 / 12
                                              : 5.0 / 12;
      EXPECT_LE(std::abs(v / nominal - 1), 0.2 + 1e-12) << name;
      EXPECT_NE(v, nominal) << name;
    }
  }
  const auto r = ev.evaluate_scenario(sc);
  for (double f : r.f_per_plant) EXPECT_LE(f, r.worst.f);
  EXPECT_EQ(r.worst.f, r.f_per_plant[r.worst_plant]);
}

// An arm read from a URDF perturbs its own physical parameters (masses and centres of mass by
// default) and carries a payload of U(0, payload_mass) on its tip link. The plant of each variation
// is rebuilt independently here from the recorded values; catches perturbed values that never reach
// the simulated arm, a payload on the wrong link, or draws that are not reproducible.
TEST(Robust, UrdfArmVariationsPerturbMassesAndCarryATipPayload) {
  const std::string file = std::string(ARMCTL_SOURCE_DIR) + "/tests/tuning/small-tune-urdf.yaml";
  auto sc = io::load_scenario(file, {"tuning.robust.variations=3"});
  const auto spec = tuning::read_tuning_spec(sc);
  const tuning::Evaluator ev(sc, spec), ev2(sc, spec);
  ASSERT_EQ(ev.plants().size(), 4u);
  const auto nominal = sc.robot->physical_parameters();
  for (std::size_t k = 1; k < 4; ++k) {
    const auto& p = ev.plants()[k];
    EXPECT_EQ(p.params, ev2.plants()[k].params);
    ASSERT_EQ(p.params.back().first, "payload_mass");
    const double load = p.params.back().second;
    EXPECT_GT(load, 0.0);
    EXPECT_LE(load, 2.0);
    std::vector<double> values;
    for (const auto& x : nominal) values.push_back(x.value);
    int perturbed = 0;
    for (std::size_t j = 0; j + 1 < p.params.size(); ++j)
      for (std::size_t i = 0; i < nominal.size(); ++i)
        if (nominal[i].name == p.params[j].first) {
          values[i] = p.params[j].second;
          if (nominal[i].value != 0) {
            EXPECT_LE(std::abs(values[i] / nominal[i].value - 1), 0.2 + 1e-12) << nominal[i].name;
            ++perturbed;
          }
        }
    EXPECT_EQ(perturbed, 4);  // m1, m2, cx1, cx2 (the other centre-of-mass coordinates are 0)
    model::Payload payload;
    payload.mass = load;
    payload.com = Eigen::Vector3d(0.8, 0, 0);
    const auto expected = sc.robot->with_physical_parameters(values)->with_payload(payload);
    Vec q(2);
    q << 0.3, -0.7;
    // Same arithmetic on both sides, up to the order of two sums: 1e-12 relative.
    EXPECT_LE((p.arm->G(q) - expected->G(q)).norm(), 1e-12 * expected->G(q).norm());
    EXPECT_GT((p.arm->G(q) - sc.robot->G(q)).norm(), 1e-3);
  }
}

TEST(Tune, FindsTheBestOfADenseScanOfOneGain) {
  // One free gain: the shared Kp on [1, 1000] (log). Objective max_error: among designs inside
  // the envelope, the smallest max |e|/bound. The brute-force optimum: a 25-point log scan.
  auto sc = io::load_scenario(kSmall, {"tuning.objective=max_error"});
  const auto spec = tuning::read_tuning_spec(sc);
  const tuning::Evaluator ev(sc, spec);
  double grid_best = INFINITY;
  for (int k = 0; k < 25; ++k)
    grid_best = std::min(grid_best, ev.evaluate(tuning::design_at(spec, {k / 24.0})).worst.f);
  ASSERT_LT(grid_best, 1.0);  // the scan finds a feasible design: the problem is feasible
  tuning::TuneOptions opt;
  opt.out_dir = tmp_dir("scan");
  const auto out = tuning::tune(sc, spec, opt);
  EXPECT_TRUE(out.feasible);
  EXPECT_LE(out.json["best"]["f"].get<double>(), grid_best * (1 + 1e-9));
  EXPECT_LE(out.evaluations, 24);
}

TEST(Tune, InfeasibleBoxIsReportedInfeasible) {
  // Kp <= 20 cannot hold the arm inside 1 mrad (measured: max|e1| after 1 s is 0.12 at Kp = 10).
  const std::string dir = tmp_dir("infeasible");
  const auto r = run_cli("tune " + kSmall + " --out " + dir + " --quiet --threads 2" +
                         " --set 'tuning.free.Kp={shared: true, min: 1, max: 20}'");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("verdict: best infeasible"), std::string::npos) << r.output;
  const auto j = nlohmann::json::parse(slurp(dir + "/tune.json"));
  EXPECT_FALSE(j["feasible"].get<bool>());
  EXPECT_GT(j["verification"]["score"]["violation"].get<double>(), 0);
}

TEST(Tune, UnreachableEnvelopeIsReportedInfeasible) {
  const std::string dir = tmp_dir("tight");
  const auto r = run_cli("tune " + kSmall + " --out " + dir + " --quiet --evals 10" +
                         " --set 'tuning.envelope.points=[[0.5, 1.0e-9]]'");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("best infeasible"), std::string::npos) << r.output;
}

TEST(Tune, FeasibleVerdictHoldsWhenTheTunedScenarioIsRunAgain) {
  const std::string dir = tmp_dir("feasible");
  const auto r = run_cli("tune " + kSmall + " --out " + dir + " --quiet");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("verdict: feasible"), std::string::npos);
  // An independent `armctl run` of tuned.yaml meets the band (= the default envelope).
  const auto run = run_cli("run " + dir + "/tuned.yaml --out " + dir + "/rerun --quiet");
  ASSERT_EQ(run.code, 0) << run.output;
  const auto s = nlohmann::json::parse(slurp(dir + "/rerun/summary.json"));
  for (const auto& j : s["metrics"]["joints"]) EXPECT_LE(j["max_abs_e_after"].get<double>(), 1e-3);
  // tune.json lists every trial with parameters, violation, metrics and seed.
  const auto t = nlohmann::json::parse(slurp(dir + "/tune.json"));
  ASSERT_EQ(t["trials"].size(), t["evaluations"].get<std::size_t>());
  for (const char* key : {"params", "violation", "metrics", "seed", "f"})
    EXPECT_TRUE(t["trials"][0].contains(key));
  EXPECT_TRUE(t["verification"]["reproduced_trial"].get<bool>());
}

// tuned.yaml is written into --out but read the robot's URDF relative to the scenario's directory:
// the reference must be rewritten relative to --out. Catches the verification rerun (and any later
// `armctl run` of tuned.yaml) failing with "cannot open the URDF file" for a scenario naming its URDF
// relatively (every committed urdf scenario: `file: ../models/...`).
TEST(Tune, TunedYamlOfAUrdfScenarioFindsItsModelFromTheOutputDirectory) {
  const std::string dir = tmp_dir("urdf_relative") + "/nested";
  const auto r = run_cli("tune " + std::string(ARMCTL_SOURCE_DIR) +
                         "/scenarios/urdf-two-link-pd-gravity.yaml --out " + dir +
                         " --quiet --evals 2 --threads 1 --set simulation.duration=1" +
                         " --set 'tuning.free={Kp: {scale: true, min: 0.5, max: 2}}'" +
                         " --set 'tuning.envelope.points=[[0.5, 1.0]]'" +
                         " --set 'tuning.optimizer={samples: 2, starts: 1, local_evals: 1}'");
  ASSERT_TRUE(r.code == 0 || r.code == 1) << r.output;
  const std::string tuned = slurp(dir + "/tuned.yaml");
  EXPECT_EQ(tuned.find("file: ../models/"), std::string::npos) << tuned;
  const auto run = run_cli("run " + dir + "/tuned.yaml --out " + dir + "/rerun --quiet");
  EXPECT_EQ(run.code, 0) << run.output;
}

TEST(Tune, SameSeedSameTunedScenarioWithOneAndTwoThreads) {
  std::string yaml[2];
  for (int threads : {1, 2}) {
    const std::string dir = tmp_dir("threads" + std::to_string(threads));
    // Four free coordinates and a short paper run, so local runs really interleave on 2 threads.
    const auto r = run_cli("tune " + kPaper + " --out " + dir +
                           " --quiet --evals 40 --seed 5 --threads " + std::to_string(threads) +
                           " --set simulation.duration=4 --set simulation.rtol=1e-6 --set "
                           "'tuning.envelope.points=[[3, 0.001]]'"
                           " --set 'tuning.free={Kp: {min: [10, 2], max: [2000, 400]}, Kv: {min: "
                           "[1, 0.5], max: [500, 100]}}'"
                           " --set 'tuning.optimizer={samples: 12, starts: 2, local_evals: 10}'");
    ASSERT_TRUE(r.code == 0 || r.code == 1) << r.output;
    yaml[threads - 1] = slurp(dir + "/tuned.yaml");
  }
  EXPECT_FALSE(yaml[0].empty());
  EXPECT_EQ(yaml[0], yaml[1]);
}

TEST(TuneInput, BadTuningSectionsExitWithCode2) {
  struct Case {
    std::string set, expect;
  };
  const std::vector<Case> cases = {
      {"tuning.free.Kp={shared: true, min: 5, max: 5}", "tuning.free.Kp.max: empty range"},
      {"tuning.free.Kp={shared: true, min: 50, max: 5}",
       "tuning.free.Kp.min: lower end 50 is above"},
      {"tuning.free.Kq={min: 1, max: 2}", "tuning.free.Kq: not a tunable parameter"},
      {"tuning.free.sigma={min: 0, max: 10, log: true}",
       "tuning.free.sigma.log: a log-scale range needs min > 0"},
      {"tuning.free.Kp={min: [1, 2, 3], max: 10}", "tuning.free.Kp.min: expected 2 entries"},
      {"tuning.free.Kp={shared: true, min: -5, max: 10}", "tuning.free: at the lower ends"},
      {"tuning.free={}", "tuning.free: no free parameters"},
      {"tuning.envelope.points=[[2, 0.001], [1, 0.001]]",
       "tuning.envelope.points[1]: times must increase"},
      {"tuning.envelope.points=[[1, -1]]", "the bound must be positive"},
      {"tuning.objective=fastest", "tuning.objective: unknown value 'fastest'"},
      {"tuning.constraints=[gains_below_tau]", "did you mean 'gains_below_tau_max'"},
      {"tuning.optimzer={}", "tuning.optimzer: unknown key (did you mean 'optimizer'?)"},
      {"tuning.robust.params=[m3]", "tuning.robust.params[0]: unknown arm parameter 'm3'"},
  };
  for (const auto& c : cases) {
    const auto r =
        run_cli("tune " + kSmall + " --out " + tmp_dir("bad") + " --quiet --set '" + c.set + "'");
    EXPECT_EQ(r.code, 2) << c.set << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.set << "\n" << r.output;
    EXPECT_NE(r.output.find("small-tune.yaml"), std::string::npos) << r.output;  // names the file
  }
  const auto none = run_cli("tune " + std::string(ARMCTL_SOURCE_DIR) +
                            "/scenarios/paper.yaml --out " + tmp_dir("none") + " --quiet");
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.output.find("paper.yaml: tuning: missing section"), std::string::npos)
      << none.output;
}

TEST(Tune, CtrlCStopsCleanlyAndWritesTheBestSoFar) {
  const std::string dir = tmp_dir("sigint");
  // A budget it cannot finish (the 60 s cap turns a missing handler into a failure, not a hang);
  // SIGINT once the journal holds a finished trial (header + one line; a fixed sleep raced a slow
  // first trial in the sanitizer build) must end it with the usual outputs.
  const std::string wait_for_trial =
      "i=0; while [ $i -lt 1200 ] && [ $(cat " + dir +
      "/trials.jsonl 2>/dev/null | wc -l) -lt 2 ]; do sleep 0.05; i=$((i+1)); done; ";
  const std::string cmd = "sh -c '" + std::string(ARMCTL_BINARY) + " tune " + kSmall + " --out " +
                          dir + " --evals 1000000 --budget-s 60 --threads 2 & pid=$!; " +
                          wait_for_trial + "kill -INT $pid; wait $pid; echo rc=$?'";
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  pclose(p);
  EXPECT_NE(out.find("(interrupted)"), std::string::npos) << out;
  EXPECT_NE(out.find("rc=0"), std::string::npos) << out;  // the small problem is feasible at once
  const auto j = nlohmann::json::parse(slurp(dir + "/tune.json"));
  EXPECT_EQ(j["stop_reason"], "interrupted");
  EXPECT_LT(j["evaluations"].get<long>(), 1000000);
  EXPECT_FALSE(slurp(dir + "/tuned.yaml").empty());
}

TEST(Constraints, GainConditionMakesAnOtherwiseFeasibleDesignInfeasible) {
  // Kp = 300 tracks (see ViolationIsZero...), but kp_2 + kv_2 = 310 > tau_max_2 = 35.
  for (bool with : {false, true}) {
    std::vector<std::string> set = {"controller.Kp=[300, 300]"};
    if (with) set.push_back("tuning.constraints=[gains_below_tau_max]");
    const auto sc = io::load_scenario(kSmall, set);
    const auto spec = tuning::read_tuning_spec(sc);
    const auto r = tuning::Evaluator(sc, spec).evaluate_scenario(sc);
    EXPECT_EQ(r.worst.feasible, !with);
    // (310 - 35) / 35: the worst relative excess, joint 2.
    EXPECT_NEAR(r.worst.violation_constraints, with ? 275.0 / 35.0 : 0.0, 1e-12);
  }
}

TEST(Constraints, AdmissibilityHookFollowsArmctlCheck) {
  const auto& reg = tuning::constraints();
  // scenarios/admissible-example.yaml passes every row of `armctl check`; the paper's design fails
  // (17) (nonzero initial error), (18) and (19).
  const auto good =
      io::load_scenario(std::string(ARMCTL_SOURCE_DIR) + "/scenarios/admissible-example.yaml");
  const auto paper = io::load_scenario(kPaper);
  for (const char* name : {"admissible", "condition_18", "condition_19"}) {
    EXPECT_EQ(reg.get(name)->build(good), 0.0) << name;
    EXPECT_GT(reg.get(name)->build(paper), 0.0) << name;
  }
  EXPECT_GT(reg.get("admissible")->build(paper), reg.get("condition_18")->build(paper));
}

// ---- the scenario's plant section (a payload and friction the controller's model does not have)

namespace {

const std::string kPayload =
    std::string(ARMCTL_SOURCE_DIR) + "/tests/tuning/small-tune-payload.yaml";

double f_of_run(const io::Scenario& sc, const tuning::TuningSpec& spec, const io::RunResult& run) {
  return tuning::score_run(sc, run, spec, 0.0).f;
}

// The scenario file with `sets` applied and its plant section removed: the nominal arm as plant.
io::Scenario without_plant(const std::string& path, const std::vector<std::string>& sets = {}) {
  YAML::Node doc = YAML::LoadFile(path);
  for (const auto& s : sets) io::apply_override(doc, s);
  doc.remove("plant");
  return io::build_scenario(doc, path);
}

}  // namespace

// A trial runs on the plant the scenario simulates. Catches the evaluator running the robot
// section (the controller's nominal model) in place of the plant section: the payload (20 % of m2)
// and the friction move every trial's score.
TEST(PlantSection, TrialsRunOnTheScenariosPlant) {
  const auto sc = io::load_scenario(kPayload);
  ASSERT_TRUE(sc.plant && !sc.plant->nominal());
  const auto spec = tuning::read_tuning_spec(sc);
  const tuning::Evaluator ev(sc, spec);
  const auto without = without_plant(kPayload);
  ASSERT_FALSE(without.plant);
  const auto spec0 = tuning::read_tuning_spec(without);
  const tuning::Evaluator ev0(without, spec0);
  for (double u : {0.3, 0.6, 0.9}) {
    const auto d = tuning::design_at(spec, {u});
    const double f = ev.evaluate(d).worst.f, f0 = ev0.evaluate(d).worst.f;
    // The trial's score is that of `armctl run` on the same design: same plant, same arithmetic.
    const auto sc_d = tuning::with_design(sc, spec, d);
    EXPECT_EQ(f, f_of_run(sc_d, spec, app::run_scenario(sc_d))) << u;
    EXPECT_NE(f, f0) << u;
  }
}

// Each robust variation is the scenario's plant (payload from t_attach, friction) on the perturbed
// arm, while the controller keeps its nominal model. The plant of each variation is rebuilt here
// from the recorded values and the plant section's parts. Catches variations that drop the plant
// section (the perturbed bare arm), that drop the perturbation (the nominal plant), or a payload
// attached at t = 0 instead of t_attach.
TEST(PlantSection, RobustVariationsPerturbThePlantSectionsArm) {
  const auto sc = io::load_scenario(kPayload, {"tuning.robust.variations=3"});
  const auto spec = tuning::read_tuning_spec(sc);
  const tuning::Evaluator ev(sc, spec);
  ASSERT_EQ(ev.plants().size(), 4u);
  const auto without = without_plant(kPayload, {"tuning.robust.variations=3"});
  const auto spec0 = tuning::read_tuning_spec(without);
  const tuning::Evaluator ev0(without, spec0);
  const auto d = tuning::design_at(spec, {0.8});
  const io::Scenario sc_d = tuning::with_design(sc, spec, d);
  const auto r = ev.evaluate(d), r0 = ev0.evaluate(d);
  ASSERT_EQ(r.f_per_plant.size(), 4u);
  EXPECT_EQ(r.f_per_plant[0], f_of_run(sc_d, spec, app::run_scenario(sc_d)));
  model::Payload payload;
  payload.mass = 1;
  payload.com = Eigen::Vector3d(1, 0, 0);
  payload.link = 1;
  const auto nominal = sc.robot->physical_parameters();
  for (std::size_t k = 1; k < 4; ++k) {
    const auto& p = ev.plants()[k];
    EXPECT_EQ(p.params, ev0.plants()[k].params);  // the same draws with and without the plant
    std::vector<double> values;
    for (const auto& x : nominal) values.push_back(x.value);
    for (const auto& [name, v] : p.params)
      for (std::size_t i = 0; i < nominal.size(); ++i)
        if (nominal[i].name == name) values[i] = v;
    const auto arm = sc.robot->with_physical_parameters(values);
    simulation::PlantEffects fx;
    fx.friction.viscous = Vec(2);
    fx.friction.viscous << 2, 0.5;
    const simulation::ArmctlPlant expected(arm, 1, fx, arm->with_payload(payload), 1.0);
    EXPECT_EQ(r.f_per_plant[k], f_of_run(sc_d, spec, app::run_scenario(sc_d, expected))) << k;
    EXPECT_NE(r.f_per_plant[k], r0.f_per_plant[k]) << k;  // the plant section is there
    EXPECT_NE(r.f_per_plant[k], r.f_per_plant[0]) << k;   // and so is the perturbation
  }
}

// `armctl tune --robust` on a scenario with a plant section: tuned.yaml keeps the plant, and the
// best trial's score on the nominal plant is that of tuned.yaml run again from the file. Catches
// the plant section lost on the way to tuned.yaml (the rerun would simulate the nominal arm).
TEST(PlantSection, BestTrialRerunsFromTunedYamlToTheSameScore) {
  const std::string dir = tmp_dir("plant_robust");
  const auto r = run_cli("tune " + kPayload + " --out " + dir + " --quiet --robust 2 --threads 2");
  ASSERT_TRUE(r.code == 0 || r.code == 1) << r.output;
  const auto t = nlohmann::json::parse(slurp(dir + "/tune.json"));
  ASSERT_EQ(t["plants"].size(), 3u);
  const long best = t["best"]["id"].get<long>();
  nlohmann::json best_trial;
  for (const auto& tr : t["trials"])
    if (tr["id"].get<long>() == best) best_trial = tr;
  ASSERT_FALSE(best_trial.is_null());
  EXPECT_TRUE(t["verification"]["reproduced_trial"].get<bool>());
  const auto again = io::load_scenario(dir + "/tuned.yaml");
  ASSERT_TRUE(again.plant && !again.plant->nominal());
  const auto spec = tuning::read_tuning_spec(io::load_scenario(kPayload));
  EXPECT_EQ(f_of_run(again, spec, app::run_scenario(again)),
            best_trial["f_per_plant"][0].get<double>());
  const auto bare = without_plant(dir + "/tuned.yaml");
  EXPECT_NE(f_of_run(bare, spec, app::run_scenario(bare)),
            best_trial["f_per_plant"][0].get<double>());
}

// MuJoCo simulates its model file, which the arm's named parameters do not reach: --robust is
// refused before anything is written, naming the file and plant.engine. Catches a robust search
// that silently scores MuJoCo's nominal arm (or our arm) in place of perturbed plants.
TEST(PlantSection, RobustWithAMujocoPlantIsRefused) {
  const std::string dir = tmp_dir("plant_mujoco_robust");
  const std::string mujoco =
      " --set plant.engine=mujoco --set plant.model=../../models/two_link_planar.xml";
  const auto r = run_cli("tune " + kPayload + " --out " + dir + " --quiet --robust 2" + mujoco);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("small-tune-payload.yaml: plant.engine"), std::string::npos) << r.output;
  EXPECT_FALSE(std::ifstream(dir + "/tune.json").good());
  EXPECT_FALSE(std::ifstream(dir + "/trials.jsonl").good());
  // Without --robust the MuJoCo plant is tuned on as it is.
  const auto ok = run_cli("tune " + kPayload + " --out " + dir + " --quiet --evals 2" + mujoco);
  EXPECT_TRUE(ok.code == 0 || ok.code == 1) << ok.output;
}

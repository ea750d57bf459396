// `armctl init`, `armctl list`, `armctl describe`, and the help and flag hints of every subcommand.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "armctl/io/scenario.hpp"
#include "armctl/model/urdf_loader.hpp"
#include "armctl/registry/registry.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using armctl::test::run_armctl;

namespace {

// `init`'s stdout (stderr merged: must be empty on success) into DIR/<robot>-<controller>.yaml.
fs::path init_file(const fs::path& dir, const std::string& robot, const std::string& controller) {
  fs::create_directories(dir);
  const fs::path f = dir / (fs::path(robot).stem().string() + "-" + controller + ".yaml");
  const auto r = run_armctl("init --robot " + robot + " --controller " + controller);
  EXPECT_EQ(r.code, 0) << r.output;
  std::ofstream(f) << r.output;
  return f;
}

}  // namespace

// Every robot/controller pair init knows gives a scenario that runs (exit 0). Catches a
// registered type whose required keys init has no value for, a key init writes under a wrong
// name or size, and a non-runnable section (limits, initial, simulation).
TEST(CliInit, EveryRobotControllerPairRuns) {
  const fs::path dir = armctl::test::scratch_dir("init");
  // The urdf type is initialised from a file (the 3-joint arm of models/).
  const std::string urdf = std::string(ARMCTL_SOURCE_DIR) + "/models/three_link_planar.urdf";
  for (const auto& type : armctl::registry::robots().names())
    for (const auto& controller : armctl::registry::controllers().names()) {
      const std::string robot = type == "urdf" ? urdf : type;
      const fs::path f = init_file(dir, robot, controller);
      const auto r = run_armctl("run " + f.string() + " --set simulation.duration=0.5 --out " +
                                (dir / (type + "-" + controller)).string());
      EXPECT_EQ(r.code, 0) << robot << " + " << controller << ":\n" << r.output;
    }
}

// init's scenario starts on its trajectory, as its comments say (q(0) = qd(0): zero initial error),
// and on a URDF arm the trajectory stays inside every joint's limits. Catches q(0) written as
// offset + amplitude although the cosine is offset + amplitude (1 - cos) (qd(0) = offset: a 20 deg
// initial error on every joint), and a swing about the middle that overruns the upper limit.
TEST(CliInit, StartsOnTheTrajectoryInsideTheJointLimits) {
  const fs::path dir = armctl::test::scratch_dir("init_start");
  const std::string panda = std::string(ARMCTL_SOURCE_DIR) + "/models/panda.urdf";
  for (const std::string& robot : {std::string("two_link_planar"), panda}) {
    const auto sc = armctl::io::load_scenario(init_file(dir, robot, "pd_gravity").string());
    const auto d0 = sc.trajectory->at(0.0);
    for (int i = 0; i < sc.robot->dof(); ++i)
      EXPECT_NEAR(sc.initial.q(i), d0.q(i), 1e-9) << robot << " joint " << i + 1;
    if (robot != panda) continue;
    const auto chain = armctl::model::load_urdf(panda);
    for (double t = 0; t < 7.0; t += 0.01) {  // omega = 1 rad/s: one period
      const auto d = sc.trajectory->at(t);
      for (int i = 0; i < sc.robot->dof(); ++i) {
        EXPECT_GE(d.q(i), chain.joints[i].lower) << "joint " << i + 1 << " t " << t;
        EXPECT_LE(d.q(i), chain.joints[i].upper) << "joint " << i + 1 << " t " << t;
      }
    }
  }
}

// `describe TYPE` lists every key the scenario reader accepted for that type: the resolved
// scenario (every key read, defaults included) is compared with describe's key lines. Catches a
// key read by a factory or builder but missing from the registry's KeySpecs (so docs and CLI
// would not show it).
TEST(CliDescribe, ListsEveryKeyTheReaderAccepts) {
  const fs::path dir = armctl::test::scratch_dir("describe");
  for (const auto& controller : armctl::registry::controllers().names()) {
    const fs::path f = init_file(dir, "two_link_planar", controller);
    const auto sc = armctl::io::load_scenario(f.string());
    for (const char* section : {"robot", "trajectory", "controller"}) {
      const auto& part = sc.resolved[section];
      const std::string type = part["type"].get<std::string>();
      const auto d = run_armctl("describe " + type);
      ASSERT_EQ(d.code, 0) << d.output;
      for (const auto& [key, value] : part.items()) {
        if (key == "type") continue;
        std::string base = key;
        if (base.size() > 4 && base.substr(base.size() - 4) == "_deg") base.resize(base.size() - 4);
        EXPECT_NE(d.output.find("\n    " + base + " "), std::string::npos)
            << "armctl describe " << type << " does not list '" << key << "':\n"
            << d.output;
      }
    }
  }
}

TEST(CliDescribe, UnknownTypeIsBadInputWithSuggestion) {
  const auto r = run_armctl("describe dcal_obf");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("did you mean 'dcal_ofb'"), std::string::npos) << r.output;
}

// `list` shows every registered name of each kind (catches a kind left out).
TEST(CliList, ShowsEveryRegisteredType) {
  const auto r = run_armctl("list");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const auto* reg : {&armctl::registry::controllers()})
    for (const auto& n : reg->names()) EXPECT_NE(r.output.find(n), std::string::npos) << n;
  for (const auto& n : armctl::registry::robots().names())
    EXPECT_NE(r.output.find(n), std::string::npos);
  for (const auto& n : armctl::registry::trajectories().names())
    EXPECT_NE(r.output.find(n), std::string::npos);
  EXPECT_NE(r.output.find("gains_below_tau_max"), std::string::npos) << r.output;
}

// Each subcommand's --help shows examples and the exit codes (sweep's own subcommands too); a
// mistyped flag or command is bad input (2) with the nearest one suggested; compare's usage names
// its files, not CLI11's `(2x)`. Bugs caught: a command whose help has no example (model and
// sweep had none), `armctl plto` answered only with "A subcommand is required".
TEST(CliHelp, ExamplesExitCodesAndFlagHints) {
  for (const char* sub : {"run", "check", "compare", "tune", "plot", "reproduce", "init", "list",
                          "describe", "model", "sweep", "sweep plan", "sweep run", "sweep merge"}) {
    const auto r = run_armctl(std::string(sub) + " --help");
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.output.find("Examples:"), std::string::npos) << sub << ":\n" << r.output;
    EXPECT_NE(r.output.find("Exit codes: 0 ok, 1 a check failed, 2 bad input"), std::string::npos)
        << sub;
  }
  EXPECT_EQ(run_armctl("compare --help").output.find("(2x)"), std::string::npos);
  const auto typo = run_armctl("plot some-dir --fromat svg");
  EXPECT_EQ(typo.code, 2) << typo.output;
  EXPECT_NE(typo.output.find("did you mean '--format'"), std::string::npos) << typo.output;
  const auto command = run_armctl("plto runs/paper");
  EXPECT_EQ(command.code, 2) << command.output;
  EXPECT_NE(command.output.find("'plto' is not a command; did you mean 'plot'?"), std::string::npos)
      << command.output;
}

// Bad waypoint data in a scenario: exit 2, one message naming the file and the key, nothing
// written; and `armctl describe`/`list` show the type. Each case is a defect the reader must
// refuse before a run starts (a zero-length segment divides by zero, a NaN poisons the log, a
// waypoint beyond a joint limit drives the arm into its stop, a huge list exhausts memory).
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace fs = std::filesystem;
using armctl::test::run_armctl;

namespace {

const std::string kScenario = std::string(ARMCTL_SOURCE_DIR) + "/scenarios/panda-waypoints.yaml";

// `run` with the overrides; expects exit 2, `key` and `what` in the message, and no run directory.
void expect_refused(const std::string& overrides, const std::string& key, const std::string& what) {
  const fs::path out = armctl::test::scratch_dir("waypoints-bad");
  const auto r = run_armctl("run " + kScenario + " " + overrides + " --out " + out.string());
  EXPECT_EQ(r.code, 2) << overrides << "\n" << r.output;
  EXPECT_NE(r.output.find("panda-waypoints.yaml: trajectory." + key), std::string::npos)
      << overrides << "\n"
      << r.output;
  EXPECT_NE(r.output.find(what), std::string::npos) << overrides << "\n" << r.output;
  EXPECT_FALSE(fs::exists(out / "log.csv")) << overrides;
}

std::string rows(int count, const std::string& row) {
  std::string s = "[";
  for (int k = 0; k < count; ++k) s += (k ? "," : "") + row;
  return s + "]";
}

const std::string kRow = "[0,-0.8,0,-2.4,0,1.6,0.8]";  // inside the Panda's limits

}  // namespace

TEST(WaypointsCli, NonIncreasingTimes) {
  expect_refused("--set 'trajectory.times=[0,3,3,7,11,13]'", "times[2]", "strictly increasing");
}

TEST(WaypointsCli, TimesOfTheWrongLength) {
  expect_refused("--set 'trajectory.times=[0,2,4]'", "times", "one per waypoint");
}

TEST(WaypointsCli, AWaypointOfTheWrongLength) {
  expect_refused("--set 'trajectory.waypoints=[" + kRow + ",[0,1]]' --set 'trajectory.times=[0,2]'",
                 "waypoints[1]", "expected 7 entries, got 2 (one per joint)");
}

TEST(WaypointsCli,
     AWaypointOutsideTheJointLimits) {  // Panda joint 4 is limited to [-3.07, -0.07] rad
  expect_refused("--set 'trajectory.waypoints=[" + kRow +
                     ",[0,-0.8,0,0.5,0,1.6,0.8]]' --set 'trajectory.times=[0,2]'",
                 "waypoints[1]", "joint 4: 0.5 rad");
}

TEST(WaypointsCli, ANonFiniteNumber) {
  expect_refused("--set 'trajectory.waypoints=[" + kRow +
                     ",[0,-0.8,.nan,-2.4,0,1.6,0.8]]' --set 'trajectory.times=[0,2]'",
                 "waypoints[1][2]", "finite");
}

TEST(WaypointsCli, TooManyWaypoints) {
  expect_refused("--set 'trajectory.waypoints=" + rows(1001, kRow) + "'", "waypoints",
                 "expected at most 1000 lists, got 1001");
}

TEST(WaypointsCli, ANegativeStartAndASingleWaypoint) {
  expect_refused("--set 'trajectory.times=[-1,3,5,7,11,13]'", "times[0]", "non-negative");
  expect_refused("--set 'trajectory.waypoints=[" + kRow + "]' --set 'trajectory.times=[0]'",
                 "waypoints", "at least 2");
}

// describe and list read the registry: the type, its two keys and the waypoint limit are shown.
// Catches a type registered without its key specs or a rows key described as a flat list.
TEST(WaypointsCli, DescribeAndListShowTheType) {
  const auto d = run_armctl("describe waypoints");
  EXPECT_EQ(d.code, 0) << d.output;
  EXPECT_NE(
      d.output.find("waypoints (or waypoints_deg) [up to 1000 lists, one entry per joint each]"),
      std::string::npos)
      << d.output;
  EXPECT_NE(d.output.find("times [list] s"), std::string::npos) << d.output;
  const auto l = run_armctl("list");
  EXPECT_NE(l.output.find("waypoints"), std::string::npos) << l.output;
}

#include "armctl/analysis/compare.hpp"

#include <gtest/gtest.h>

#include "armctl/io/scenario.hpp"

using namespace armctl;

namespace {
const std::string dir = std::string(ARMCTL_SOURCE_DIR) + "/scenarios/";
analysis::Json resolved(const std::string& file, const std::vector<std::string>& set = {}) {
  return io::load_scenario(dir + file, set).resolved;
}
}  // namespace

TEST(CompareMismatch, ShippedComparisonScenariosMatchPaper) {
  const auto paper = resolved("paper.yaml");
  for (const char* f : {"compare-dcal.yaml", "compare-slotine-li.yaml", "compare-pd-gravity.yaml"})
    EXPECT_FALSE(analysis::find_mismatch(paper, resolved(f))) << f;
}

TEST(CompareMismatch, NamesTheSection) {
  const auto paper = resolved("paper.yaml");
  struct Case {
    std::string set, section;
  };
  for (const auto& c :
       {Case{"initial.q_deg=[-90,-90]", "initial"}, Case{"robot.m=[10,6]", "robot"},
        Case{"trajectory.omega=[1,1]", "trajectory"}, Case{"limits.tau_max=[160,35]", "limits"},
        Case{"simulation.settle_band=0.01", "simulation"},
        Case{"simulation.duration=10", "simulation"}}) {
    const auto m = analysis::find_mismatch(paper, resolved("compare-dcal.yaml", {c.set}));
    ASSERT_TRUE(m) << c.set;
    EXPECT_EQ(m->section, c.section) << c.set;
  }
  // Settings that may differ: solver, mode, tolerances, the controller itself.
  for (const char* s :
       {"simulation.integrator=cvode_bdf", "simulation.rtol=1e-6", "simulation.mode=sampled"})
    EXPECT_FALSE(analysis::find_mismatch(paper, resolved("compare-dcal.yaml", {s}))) << s;
  // Degrees and radians resolve to the same value.
  EXPECT_FALSE(analysis::find_mismatch(
      paper, resolved("paper.yaml", {"initial.q=[-1.5707963267948966,0.5235987755982988]"})));
}

TEST(CompareTable, ListsGainsAndNever) {
  analysis::CompareEntry e;
  e.name = "a";
  e.controller = "dcal_ofb";
  e.status = "ok";
  e.gains = {{"type", "dcal_ofb"}, {"k", {40, 40}}};
  analysis::Metrics m;
  m.joints.resize(2);
  m.joints[0].settling_time = 3.5;
  e.metrics = m;
  const std::string md = analysis::compare_markdown({e}, {6, 1e-3, false});
  EXPECT_NE(md.find("k=[40, 40]"), std::string::npos) << md;
  EXPECT_NE(md.find("3.500"), std::string::npos) << md;
  EXPECT_NE(md.find("never"), std::string::npos) << md;
  const auto js = analysis::compare_json({e}, {6, 1e-3, false});
  EXPECT_TRUE(js["runs"][0]["settling_time"].is_null());  // joint 2 never settles
}

// compare.json and summary.json describe a joint with the same record: a serialiser of its own
// once dropped peak_tau_cmd from compare.json. Values are distinct so a swapped key shows.
TEST(CompareTable, JointRecordIsTheOneOfSummaryJson) {
  analysis::JointMetrics j;
  j.max_abs_e_after = 1e-3;
  j.settling_time = 2.5;
  j.rms_e_after = 2e-4;
  j.peak_tau = 150;
  j.peak_tau_cmd = 201;
  j.saturated_fraction = 0.25;
  analysis::CompareEntry e;
  e.name = "a";
  analysis::Metrics m;
  m.joints = {j};
  e.metrics = m;
  const auto row = analysis::compare_json({e}, {6, 1e-3, false})["runs"][0]["joints"][0];
  const auto summary = analysis::to_json(m)["joints"][0];
  EXPECT_EQ(row, summary);
  EXPECT_EQ(row["peak_tau_cmd"].get<double>(), 201.0);
  EXPECT_EQ(row["settling_time"].get<double>(), 2.5);
}

// The admissibility cache of `armctl run` (app::check_scenario_cached).
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <gtest/gtest.h>

#include "armctl/app/check.hpp"
#include "scenario_fixture.hpp"

namespace armctl {
namespace {

namespace fs = std::filesystem;

struct CacheDir {
  std::string path =
      (fs::temp_directory_path() / ("armctl-cache-test-" + std::to_string(::getpid()))).string();
  CacheDir() { fs::remove_all(path); }
  ~CacheDir() { fs::remove_all(path); }
  std::vector<fs::path> entries() const {
    std::vector<fs::path> e;
    if (fs::exists(path))
      for (const auto& f : fs::directory_iterator(path)) e.push_back(f.path());
    return e;
  }
};

std::string report_text(const analysis::AdmissibilityReport& r) {
  return analysis::to_json(r).dump();
}

// Catches a lossy round trip through the entry (e.g. decimal text with too few digits, a field
// not stored): a hit must give byte for byte the report a fresh computation gives.
TEST(CheckCache, MissAndHitGiveTheFreshReport) {
  CacheDir dir;
  const io::Scenario sc = io::load_scenario(fixture::scenario_path("paper-zero-error.yaml"));
  const std::string fresh = report_text(app::check_scenario(sc));
  // miss: computes, stores
  EXPECT_EQ(report_text(app::check_scenario_cached(sc, dir.path)), fresh);
  ASSERT_EQ(dir.entries().size(), 1u);
  EXPECT_EQ(report_text(app::check_scenario_cached(sc, dir.path)), fresh);  // hit
}

// Catches a key that misses what the model part depends on: another arm must not reuse the entry.
TEST(CheckCache, ChangedArmGetsItsOwnEntry) {
  CacheDir dir;
  const auto doc = fixture::paper_doc();
  const io::Scenario a = fixture::build_with(doc, {});
  const io::Scenario b = fixture::build_with(doc, {"robot.m=[12, 5]"});
  app::check_scenario_cached(a, dir.path);
  EXPECT_EQ(report_text(app::check_scenario_cached(b, dir.path)),
            report_text(app::check_scenario(b)));
  EXPECT_EQ(dir.entries().size(), 2u);
}

// Catches a key that leaves out the sampling budget: an entry of a smaller budget (as the quick
// estimate of `armctl run`: no refinement, fewer directions) must never be read for the full one.
TEST(CheckCache, SmallerBudgetIsNeverTakenForTheFullOne) {
  CacheDir dir;
  const io::Scenario sc = io::load_scenario(fixture::scenario_path("paper-zero-error.yaml"));
  analysis::AdmissibilityOptions small;
  small.constants.refine_starts = 0;
  small.constants.max_directions = 8;
  const std::string quick = report_text(app::check_scenario_cached(sc, dir.path, small));
  const std::string full = report_text(app::check_scenario(sc));
  ASSERT_NE(quick, full);  // else the test shows nothing
  EXPECT_EQ(report_text(app::check_scenario_cached(sc, dir.path)), full);
  EXPECT_EQ(dir.entries().size(), 2u);
}

// Catches trusting a damaged entry: it is recomputed, not parsed into wrong constants.
TEST(CheckCache, CorruptEntryIsRecomputed) {
  CacheDir dir;
  const io::Scenario sc = fixture::build_with(fixture::paper_doc(), {});
  const std::string fresh = report_text(app::check_scenario_cached(sc, dir.path));
  ASSERT_EQ(dir.entries().size(), 1u);
  std::ofstream(dir.entries()[0]) << "{\"key\": 1}";
  EXPECT_EQ(report_text(app::check_scenario_cached(sc, dir.path)), fresh);
}

}  // namespace
}  // namespace armctl

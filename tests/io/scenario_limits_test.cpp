// Scenario sizes and names checked before a run spends memory or time, and run names that cannot
// become paths outside the output directory. Each test names the defect it catches.
#include <string>

#include <gtest/gtest.h>

#include "armctl/error.hpp"
#include "armctl/io/files.hpp"
#include "scenario_fixture.hpp"

using armctl::InputError;
using armctl::fixture::build_with;
using armctl::fixture::paper_doc;

namespace {
std::string error_of(const std::vector<std::string>& sets) {
  try {
    (void)build_with(paper_doc(), sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(ScenarioLimits, TraversalNamesRefused) {  // bug: name ../../x wrote runs/../../x
  for (const std::string n : {"../../x", "a/b", ".hidden", "x\ny", "-rf", ""}) {
    const auto e = error_of({"name='" + n + "'"});
    EXPECT_NE(e.find("test: name"), std::string::npos) << n << " -> " << e;
  }
  EXPECT_EQ(error_of({"name=paper-2.v1_x"}), "");
}

TEST(ScenarioLimits, SafeNameRule) {
  EXPECT_FALSE(armctl::io::unsafe_name_reason("paper-tuned"));
  EXPECT_TRUE(armctl::io::unsafe_name_reason(".."));
  EXPECT_TRUE(armctl::io::unsafe_name_reason("a\\b"));
  EXPECT_TRUE(armctl::io::unsafe_name_reason(std::string(101, 'a')));  // kMaxNameLength
}

TEST(ScenarioLimits,
     TinyLogStepRefused) {  // bug: duration 1e-300 with log_dt 1e-300 ended in SIGSEGV
  const auto e = error_of({"simulation.duration=1e-300", "simulation.log_dt=1e-300"});
  EXPECT_NE(e.find("simulation.log_dt"), std::string::npos) << e;
}

TEST(ScenarioLimits,
     LogSizeLimited) {  // bug: duration 1e9 / log_dt 1e-12 ended in bad_alloc (exit 4); the log
                        // streams to disk now, so the bound is the file's size (max_log_bytes)
  for (const auto& sets : std::vector<std::vector<std::string>>{{"simulation.duration=1e9"},
                                                                {"simulation.log_dt=1e-9"}}) {
    const auto e = error_of(sets);
    EXPECT_NE(e.find("simulation.log_dt"), std::string::npos) << e;
    EXPECT_NE(e.find("max_log_bytes"), std::string::npos) << e;
  }
  // 2000 s at 1 ms (2e6 rows) is a long run, not a refused one.
  EXPECT_EQ(error_of({"simulation.duration=2000"}), "");
}

TEST(ScenarioLimits,
     SampledRateLimited) {  // bug: rate_hz 1e9 ran with no budget; 1e300 logged nothing, "ok"
  auto e = error_of({"simulation.mode=sampled", "simulation.rate_hz=1e300"});
  EXPECT_NE(e.find("simulation.rate_hz"), std::string::npos) << e;
  EXPECT_NE(e.find("max_samples"), std::string::npos) << e;
  e = error_of({"simulation.mode=sampled", "simulation.rate_hz=1e7"});  // 2e8 samples > 1e8
  EXPECT_NE(e.find("max_samples"), std::string::npos) << e;
  e = error_of({"simulation.mode=sampled", "simulation.rate_hz=1e6"});  // 2e7 steps > 5e6 budget
  EXPECT_NE(e.find("simulation.max_steps"), std::string::npos) << e;
  e = error_of({"simulation.mode=sampled", "simulation.rate_hz=0.01"});  // no sample in 20 s
  EXPECT_NE(e.find("simulation.rate_hz"), std::string::npos) << e;
  EXPECT_EQ(error_of({"simulation.mode=sampled"}), "");
}

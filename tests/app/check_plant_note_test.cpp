// `armctl check` judges the controller's model (the robot section). When the scenario's plant
// differs from it, the report must say so and how, instead of judging the model silently.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "armctl/app/check.hpp"
#include "scenario_fixture.hpp"
#include "test_support.hpp"

namespace {

using namespace armctl;

// The plant note of a report, or "" when it has none.
std::string plant_note(const analysis::AdmissibilityReport& r) {
  for (const auto& n : r.notes)
    if (n.find("simulated plant differs") != std::string::npos) return n;
  return "";
}

std::string note_of(const std::string& file, const std::vector<std::string>& sets = {}) {
  return plant_note(app::check_scenario(io::load_scenario(fixture::scenario_path(file), sets)));
}

// Catches: a payload, friction, disturbance or MuJoCo plant not mentioned (the check silently
// judging the model), or the wrong part named.
TEST(CheckPlantNote, NamesEachPartOfThePlantThatDiffers) {
  const std::string payload = note_of("mismatch-payload.yaml");
  EXPECT_NE(payload.find("payload 1 kg on link 1"), std::string::npos) << payload;
  EXPECT_NE(payload.find("from t = 8"), std::string::npos) << payload;
  EXPECT_EQ(payload.find("friction"), std::string::npos) << payload;
  const std::string friction = note_of("mismatch-friction.yaml");
  EXPECT_NE(friction.find("unmodelled friction"), std::string::npos) << friction;
  EXPECT_NE(friction.find("12.26"), std::string::npos) << friction;
  EXPECT_EQ(friction.find("payload"), std::string::npos) << friction;
  const std::string dist = note_of("mismatch-disturbance.yaml");
  EXPECT_NE(dist.find("disturbance torque (step"), std::string::npos) << dist;
  const std::string mj = note_of("paper-tuned-mujoco.yaml");
  EXPECT_NE(mj.find("engine mujoco"), std::string::npos) << mj;
  EXPECT_NE(mj.find("two_link_planar.xml"), std::string::npos) << mj;
  const std::string rate =
      note_of("paper-tuned-sampled.yaml", {"plant={torque_rate_max: [1000, 500]}"});
  EXPECT_NE(rate.find("torque rate limit [1000, 500]"), std::string::npos) << rate;
}

// Catches a note where the plant is the model: no plant section, or one that only sets the
// integration step of our own engine.
TEST(CheckPlantNote, NoNoteWhenThePlantIsTheModel) {
  EXPECT_EQ(note_of("paper-tuned-sampled.yaml"), "");
  EXPECT_EQ(note_of("paper-tuned-sampled.yaml", {"plant={engine: armctl, timestep: 0.0005}"}), "");
}

// Catches the note missing from what the user sees: the terminal text of `armctl check`.
TEST(CheckPlantNote, CommandPrintsIt) {
  const auto dir = test::scratch_dir("check-plant-note");
  std::filesystem::create_directories(dir);
  const std::string out = (dir / "out.txt").string();
  const int rc = std::system((std::string(ARMCTL_BINARY) + " check " +
                              fixture::scenario_path("mismatch-disturbance.yaml") + " > " + out)
                                 .c_str());
  EXPECT_NE(rc, -1);
  const std::string text = test::slurp(out);
  EXPECT_NE(text.find("note: the simulated plant differs"), std::string::npos) << text;
}

}  // namespace

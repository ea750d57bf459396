// Strict YAML reading (io::load_yaml_file via io::load_scenario): what yaml-cpp accepts silently
// (duplicate keys, a second document, list-valued keys, integers that do not fit) is an InputError
// (exit 2) naming the file and the key. Each test names the misreading it catches.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "armctl/error.hpp"
#include "armctl/io/scenario.hpp"
#include "armctl/io/yaml_reader.hpp"
#include "armctl/tuning/spec.hpp"
#include "scenario_fixture.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using armctl::InputError;

namespace {

std::string paper_text() {
  return armctl::test::slurp(armctl::fixture::scenario_path("paper.yaml"));
}

// Writes `text` to a scratch file and returns its path.
std::string write_yaml(const std::string& name, const std::string& text) {
  static const fs::path dir = armctl::test::scratch_dir("yaml-strict");
  fs::create_directories(dir);
  const fs::path p = dir / (name + ".yaml");
  std::ofstream(p) << text;
  return p.string();
}

// The InputError message of loading `path`, or "" if it loaded.
std::string load_error(const std::string& path, const std::vector<std::string>& sets = {}) {
  try {
    (void)armctl::io::load_scenario(path, sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

}  // namespace

TEST(YamlStrict, PaperScenarioStillLoads) {  // the strict reader must not refuse a good file
  EXPECT_EQ(load_error(armctl::fixture::scenario_path("paper.yaml")), "");
}

TEST(YamlStrict, DuplicateKeyRefused) {  // bug: `sigma` given twice, the first silently won
  const auto p = write_yaml(
      "dup-key", replace(paper_text(), "  sigma: 6620\n", "  sigma: 6620\n  sigma: 1\n"));
  const auto e = load_error(p);
  EXPECT_NE(e.find(p + ": controller.sigma"), std::string::npos) << e;
  EXPECT_NE(e.find("duplicate key"), std::string::npos) << e;
}

TEST(YamlStrict, DuplicateSectionRefused) {  // bug: a second `controller:` section was ignored
  const auto p = write_yaml("dup-section", paper_text() + "controller:\n  type: pd_gravity\n");
  const auto e = load_error(p);
  EXPECT_NE(e.find(p + ": controller"), std::string::npos) << e;
  EXPECT_NE(e.find("duplicate key"), std::string::npos) << e;
}

TEST(YamlStrict, SecondDocumentRefused) {  // bug: everything after `---` was ignored
  const auto p = write_yaml("two-docs", paper_text() + "---\nname: other\n");
  const auto e = load_error(p);
  EXPECT_NE(e.find(p), std::string::npos) << e;
  EXPECT_NE(e.find("2 YAML documents"), std::string::npos) << e;
}

TEST(YamlStrict, NonScalarKeyRefused) {  // bug: a list as a key ended in "bad conversion" (exit 4)
  const auto p = write_yaml("list-key", paper_text() + "? [a, b]\n: 1\n");
  const auto e = load_error(p);
  EXPECT_NE(e.find(p), std::string::npos) << e;
  EXPECT_NE(e.find("plain name"), std::string::npos) << e;
}

TEST(YamlStrict, NonScalarNameRefused) {  // bug: `name: [1, 2]` ended in "bad conversion" (exit 4)
  for (const std::string v : {"[1, 2]", "{a: 1}"}) {
    const auto p = write_yaml("name-list", replace(paper_text(), "name: paper", "name: " + v));
    const auto e = load_error(p);
    EXPECT_NE(e.find(p + ": name"), std::string::npos) << e;
  }
}

TEST(YamlStrict, IntegersRangeCheckedBeforeNarrowing) {
  const auto p = armctl::fixture::scenario_path("paper.yaml");
  // bug: 4294967295 narrowed to int -1 and silently turned the delay off
  auto e = load_error(p, {"simulation.mode=sampled", "sensor.delay_samples=4294967295"});
  EXPECT_NE(e.find("sensor.delay_samples"), std::string::npos) << e;
  EXPECT_NE(e.find("4294967295"), std::string::npos) << e;
  // bug: 2^32 narrowed to 0 substeps: the arm never moved and the run said "ok"
  e = load_error(p, {"simulation.mode=sampled", "simulation.substeps=4294967296"});
  EXPECT_NE(e.find("simulation.substeps"), std::string::npos) << e;
  // an integer beyond long is refused too, not wrapped
  e = load_error(p, {"simulation.max_steps=99999999999999999999999"});
  EXPECT_NE(e.find("simulation.max_steps"), std::string::npos) << e;
}

TEST(YamlStrict, TuningSamplesRangeChecked) {  // bug: samples 2^32 narrowed to 0 -> the default
  const auto p = std::string(ARMCTL_SOURCE_DIR) + "/tests/tuning/small-tune.yaml";
  const auto sc = armctl::io::load_scenario(p, {"tuning.optimizer.samples=4294967296"});
  try {
    (void)armctl::tuning::read_tuning_spec(sc);
    FAIL() << "accepted samples = 2^32";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tuning.optimizer.samples"), std::string::npos)
        << e.what();
  }
}

TEST(YamlStrict,
     DirectoryAsScenarioRefused) {  // bug: a directory path ended in exit 4 (and leaked)
  const auto dir = armctl::test::scratch_dir("yaml-dir");
  fs::create_directories(dir);
  const auto e = load_error(dir.string());
  EXPECT_NE(e.find(dir.string()), std::string::npos) << e;
  EXPECT_NE(e.find("directory"), std::string::npos) << e;
}

TEST(YamlStrict,
     AliasBombRefusedByNodeLimit) {  // a "billion laughs" tree must not be walked in full
  // a0 has 10 entries, each a_i 10 aliases of a_(i-1): a11 stands for 10^12 nodes.
  std::string t = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 12; ++i) {
    const std::string prev = "*a" + std::to_string(i - 1);
    std::string items;
    for (int k = 0; k < 10; ++k) items += (k ? ", " : "") + prev;
    t += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [" + items + "]\n";
  }
  const auto p = write_yaml("bomb", t);
  const auto e = load_error(p);
  EXPECT_NE(e.find("max_yaml_nodes"), std::string::npos) << e;
  EXPECT_NE(e.find("ARMCTL_LIMIT_MAX_YAML_NODES"), std::string::npos) << e;
}

TEST(YamlStrict,
     LongListRefusedByLengthLimit) {  // bug: a huge list was read in full before the size check
  std::string t = replace(paper_text(), "  Kp: [240, 240]\n", "  Kp: [");
  std::string list;
  for (int i = 0; i < 20000; ++i) list += "1, ";
  t = replace(t, "  Kp: [", "  Kp: [" + list + "1]\n");
  const auto p = write_yaml("long-list", t);
  const auto e = load_error(p);
  EXPECT_NE(e.find(p + ": controller.Kp"), std::string::npos) << e;
  EXPECT_NE(e.find("max_list_length"), std::string::npos) << e;
}

TEST(YamlStrict, FileSizeLimitNamesItsVariable) {  // a 50 MB file must be refused before parsing
  ::setenv("ARMCTL_LIMIT_MAX_INPUT_BYTES", "1000", 1);
  const auto e = load_error(armctl::fixture::scenario_path("paper.yaml"));
  ::unsetenv("ARMCTL_LIMIT_MAX_INPUT_BYTES");
  EXPECT_NE(e.find("max_input_bytes = 1000"), std::string::npos) << e;
  EXPECT_NE(e.find("ARMCTL_LIMIT_MAX_INPUT_BYTES"), std::string::npos) << e;
}

// bug: yaml-cpp 0.7 loops forever, allocating, on a document whose first token is ','; the
// libFuzzer run found ", 2]'..." (a 46-byte input that hung `armctl run` and `check`). Each
// text here hung before the guard; now each is refused at once, naming the file.
TEST(YamlStrict, LeadingCommaDocumentRefusedNotHung) {
  for (const std::string text : {", 2]\n", "--- ,\n", "# comment\n  ,\n", "&a !t ,\n",
                                 "a: 1\n...\n,\n", "%YAML 1.2\n---\n,\n", "!a,\n", "&a, b\n"}) {
    try {
      armctl::io::parse_yaml_text(text, "hostile.yaml");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("hostile.yaml"), std::string::npos) << e.what();
    }
  }
  // The same through --set, whose value is parsed as YAML too.
  YAML::Node doc = YAML::Load("controller: {sigma: 1}");
  EXPECT_THROW(armctl::io::apply_override(doc, "controller.sigma=, 2"), InputError);
  // Not over-eager: commas inside a document are fine.
  EXPECT_NO_THROW(armctl::io::parse_yaml_text("a: x, y\nb: [1, 2]\n", "ok.yaml"));
}

// bug: another input the fuzzer found on which yaml-cpp 0.7 loops (no leading comma: the guard
// above does not see it). The parse runs first in a child process with a CPU limit; this input
// must come back as InputError naming the file, within seconds, instead of hanging.
TEST(YamlStrict, ParserLoopInChildRefusedNotHung) {
  const std::string path =
      std::string(ARMCTL_SOURCE_DIR) + "/tests/hostile/scenarios/yaml-parser-loop.yaml";
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(text.empty());
  try {
    armctl::io::parse_yaml_text(text, "loop.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("loop.yaml"), std::string::npos) << e.what();
  }
}

// Bug caught: the fast path that skips the parser's child check accepting text with a construct
// yaml-cpp loops on (a leading comma, an empty or nested entry, quotes, anchors, tags, keys), so
// such text would be parsed in the process itself; or refusing the plain values sweeps make.
TEST(YamlStrict, OnlyPlainFlowTextSkipsTheChildCheck) {
  using armctl::io::plain_flow_text;
  for (const char* ok : {"100", "-1.5e-3", "true", " [1.5e-3, -2, true] ", "[a_b]", "x+y.z"})
    EXPECT_TRUE(plain_flow_text(ok)) << ok;
  for (const char* hard : {", 2]",   "[1, , 2]", "[]",   "[1, [2]]", "[1, 2", "1, 2]", "a: b",
                           "&a 1",   "!t 1",     "*a",   "\"x\"",    "'x'",   "1\n2",  "? a",
                           "{a: 1}", "",         "[1,]", "1 # c",    "\t1",   "[1] x"})
    EXPECT_FALSE(plain_flow_text(hard)) << hard;
  EXPECT_FALSE(plain_flow_text(std::string(5000, '1')));
}

// libFuzzer target: the scenario reader's YAML layer (io::parse_yaml_text, then YamlReader reads
// of every kind) on arbitrary bytes. Only armctl::InputError may come out; anything else (another
// exception, a crash, a sanitizer report, a hang) is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "armctl/error.hpp"
#include "armctl/io/yaml_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    YAML::Node doc = armctl::io::parse_yaml_text(text, "fuzz.yaml");
    if (!doc.IsMap()) return 0;
    nlohmann::ordered_json resolved;
    armctl::io::YamlReader r(doc, "fuzz.yaml", "", resolved);
    // The reads the scenario builders make, each on a key the fuzzer may have written.
    (void)r.number("duration", 1.0, armctl::io::Sign::positive);
    (void)r.integer("substeps", 1, 1);
    (void)r.integer("seed", 1, 0, 9'000'000'000'000'000'000L);
    (void)r.boolean("flag", false);
    (void)r.choice("mode", {"continuous", "sampled"}, std::string("continuous"));
    (void)r.list("Kp", 2, Eigen::VectorXd::Zero(2), armctl::io::Sign::any, true);
    if (auto c = r.optional_child("controller")) {
      (void)c->number("sigma", 1.0);
      c->finish({"type"});
    }
    std::string override_text = "controller.sigma=" + text.substr(0, 64);
    armctl::io::apply_override(doc, override_text);
    armctl::io::check_yaml_tree(doc, "fuzz.yaml");
    r.finish({"controller", "name"});
  } catch (const armctl::InputError&) {}
  return 0;
}

#pragma once
// Test helpers: the shipped paper scenario as a YAML document to edit, and built scenarios.
#include <string>

#include <yaml-cpp/yaml.h>

#include "armctl/io/scenario.hpp"
#include "armctl/io/yaml_reader.hpp"

namespace armctl::fixture {

inline std::string scenario_path(const std::string& name) {
  return std::string(ARMCTL_SOURCE_DIR) + "/scenarios/" + name;
}

inline YAML::Node paper_doc(const std::string& name = "paper.yaml") {
  return YAML::LoadFile(scenario_path(name));
}

// Applies "key=value" overrides to a copy of a document and builds it.
inline io::Scenario build_with(YAML::Node doc, const std::vector<std::string>& sets) {
  YAML::Node d = YAML::Clone(doc);
  for (const auto& s : sets) io::apply_override(d, s);
  return io::build_scenario(d, "test");
}

}  // namespace armctl::fixture

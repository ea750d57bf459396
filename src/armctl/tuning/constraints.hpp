#pragma once
// Design constraints checked before a trial is simulated (`tuning.constraints`). Each returns a
// violation >= 0 (0: satisfied) for a built scenario. This is the hook for the admissibility
// conditions of Sections 4-5: constraints.cpp registers `admissible`, `condition_18` and
// `condition_19` from `armctl check` (io::check_scenario); more can be added with a static
// ConstraintRegistration in constraints.cpp (a registration in another object file of the static
// library is linked only if something else in that file is referenced).
#include <functional>
#include <map>
#include <string>

#include "armctl/io/scenario.hpp"

namespace armctl::tuning {

struct ConstraintDef {
  std::string description;
  // Violation >= 0; throws InputError when it does not apply to the scenario (e.g. another
  // controller type), which read_tuning_spec reports against tuning.constraints.
  std::function<double(const io::Scenario&)> violation;
};

std::map<std::string, ConstraintDef>& constraint_registry();

struct ConstraintRegistration {
  ConstraintRegistration(const std::string& name, ConstraintDef def) {
    constraint_registry()[name] = std::move(def);
  }
};

}  // namespace armctl::tuning

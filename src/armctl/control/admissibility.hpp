#pragma once
// A controller's own admissibility conditions: the hook through which analysis::check_admissibility
// evaluates the conditions of any controller without knowing its type. Analysis computes what is
// known before a run (model constants, trajectory bounds, the residual-dynamics constants of (9))
// and hands it over as numbers; the controller states its conditions on its gains.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "armctl/model/manipulator.hpp"
#include "armctl/trajectory/trajectory.hpp"
#include "armctl/types.hpp"

namespace armctl::control {

struct Condition {
  std::string name, equation;
  std::optional<int> joint;  // 1-based; none for whole-arm conditions
  double value = 0, required = 0;
  double margin = 0;     // > 0 exactly when the condition holds; NaN when it cannot be evaluated
  std::string relation;  // how value must compare with required: ">", "<", ">=", "<=", "="
  bool pass = false;
  std::string meaning;  // one line, for the table
  std::string note;     // a reading of a garbled formula, a default used, why undefined
};

// A condition "value REL required"; margin > 0 iff it holds (NaN: cannot be evaluated, fails).
Condition make_condition(std::string name, std::string equation, std::optional<int> joint,
                         double value, std::string relation, double required, std::string meaning,
                         std::string note = {});

// What is known before a run, for the conditions of Sections 4-5.
struct AdmissibilityContext {
  const model::Manipulator* arm = nullptr;
  const trajectory::Trajectory* desired = nullptr;
  Vec tau_max;
  std::optional<ParamVec> theta_max;  // the user's bound on |theta_i|
  Vec q0, qdot0;                      // initial state
  double t0 = 0;
  double d = 1.0;  // bound on |vartheta_i| of the region considered (Section 5)
  // Model constants (Section 2, (5)) and trajectory bounds ((3)-(4)) over the run.
  double lambda_min_M = 0, lambda_max_M = 0, kC1 = 0;
  double qd_dot_max = 0, qd_ddot_max = 0;
  Vec Yd_row_max;
  int continuity = 0;  // Trajectory::continuity() of the desired trajectory
  // Residual-dynamics constants of (9).
  double delta = 0, alpha = 0, delta_alpha = 0, c1 = 0;
};

// What a controller adds to the report: its conditions (in table order), named derived numbers
// (null when undefined), notes on them, and report-wide remarks.
struct AdmissibilityResult {
  std::vector<Condition> conditions;
  nlohmann::ordered_json derived = nlohmann::ordered_json::object();
  nlohmann::ordered_json derived_notes = nlohmann::ordered_json::object();
  std::vector<std::string> notes;
};

}  // namespace armctl::control

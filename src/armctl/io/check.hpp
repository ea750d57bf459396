#pragma once
// A scenario's admissibility report (armctl check, and the warning of armctl run).
#include "armctl/analysis/admissibility.hpp"
#include "armctl/io/scenario.hpp"

namespace armctl::io {

analysis::AdmissibilityReport check_scenario(const Scenario& sc,
                                             const analysis::AdmissibilityOptions& options = {});

}  // namespace armctl::io

#pragma once
// log.csv: a header row of column names, then one row per logged instant, full precision.
#include <string>

#include "armctl/simulation/log.hpp"

namespace armctl::io {

void write_log_csv(const simulation::Log& log, const std::string& path);
// Reads a log written by write_log_csv; InputError (naming the file, line and column) on a
// missing column, a ragged row or a non-number.
simulation::Log read_log_csv(const std::string& path);

}  // namespace armctl::io

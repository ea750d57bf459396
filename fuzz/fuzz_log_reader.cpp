// libFuzzer target: the log.csv reader (io::read_log_csv on a stream) on arbitrary bytes. Only
// armctl::InputError may come out; anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "armctl/error.hpp"
#include "armctl/io/log_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const armctl::simulation::Log log = armctl::io::read_log_csv(in, "fuzz/log.csv");
    // What plot does next with it: every row's time and every column's name.
    double sum = 0;
    for (std::size_t r = 0; r < log.rows(); ++r) sum += log.t(r);
    for (const auto& c : log.columns()) sum += static_cast<double>(c.size());
    (void)sum;
  } catch (const armctl::InputError&) {}
  return 0;
}

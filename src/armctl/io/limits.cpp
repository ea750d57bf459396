#include "armctl/io/limits.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

#include "armctl/error.hpp"

namespace armctl::io {

namespace {
std::string variable(const Limit& l) {
  std::string v = "ARMCTL_LIMIT_";
  for (const char* p = l.name; *p; ++p)
    v += static_cast<char>(std::toupper(static_cast<unsigned char>(*p)));
  return v;
}
}  // namespace

double limit_value(const Limit& l) {
  const std::string var = variable(l);
  const char* env = std::getenv(var.c_str());
  if (!env || !*env) return l.default_value;
  char* end = nullptr;
  const double v = std::strtod(env, &end);
  if (end == env || *end != '\0' || !std::isfinite(v) || !(v > 0))
    throw InputError(var, fmt::format("expected a positive number, got '{}'", env));
  return v;
}

std::string limit_message(const Limit& l, double got) {
  return fmt::format("{} = {:.6g} exceeds the limit {} = {:.6g} (raise it with {}=...)", l.what,
                     got, l.name, limit_value(l), variable(l));
}

void enforce_limit(const Limit& l, double got, const std::string& where) {
  if (!(got <= limit_value(l))) throw InputError(where, limit_message(l, got));
}

}  // namespace armctl::io

#pragma once
// Subcommands register themselves: each cmd_<name>.cpp defines one static Registration that adds
// its CLI11 subcommand and returns the function to run when it is chosen.
#include <cmath>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace armctl::cli {

using Action = std::function<int()>;  // returns the exit code
using Setup = std::function<Action(CLI::App& sub)>;

struct Command {
  std::string name, description;
  Setup setup;
};

std::vector<Command>& registry();

// The `--set key.path=value` option every scenario-reading command takes (repeatable).
inline void add_set_option(CLI::App& sub, std::vector<std::string>& set,
                           const std::string& example = "controller.sigma=100") {
  sub.add_option("--set", set, "override a scenario key, e.g. --set " + example)
      ->allow_extra_args(false);
}

// Examples for a subcommand's --help (main.cpp appends the exit codes to every footer).
inline void set_examples(CLI::App& sub, const std::vector<std::string>& lines) {
  std::string s = "Examples:\n";
  for (const auto& l : lines) s += "  " + l + "\n";
  sub.footer(s + (sub.get_footer().empty() ? "" : "\n" + sub.get_footer()));
}

inline constexpr const char* kExitCodesHelp =
    "Exit codes: 0 ok, 1 a check failed, 2 bad input (the message names the file and key), "
    "3 a run diverged, 4 internal error.";

// A number option's check: finite and in [lo, hi] (CLI11's PositiveNumber and Range let NaN pass).
inline CLI::Validator finite_in(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !std::isfinite(v) || v < lo || v > hi)
          return "expected a number in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                 "], got '" + text + "'";
        return {};
      },
      "NUMBER in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

struct Registration {
  Registration(std::string name, std::string description, Setup setup) {
    registry().push_back({std::move(name), std::move(description), std::move(setup)});
  }
};

}  // namespace armctl::cli

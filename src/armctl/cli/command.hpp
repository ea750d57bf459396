#pragma once
// Subcommands register themselves: each cmd_<name>.cpp defines one static Registration that adds
// its CLI11 subcommand and returns the function to run when it is chosen.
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

struct Registration {
  Registration(std::string name, std::string description, Setup setup) {
    registry().push_back({std::move(name), std::move(description), std::move(setup)});
  }
};

}  // namespace armctl::cli

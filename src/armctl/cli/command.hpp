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

struct Registration {
  Registration(std::string name, std::string description, Setup setup) {
    registry().push_back({std::move(name), std::move(description), std::move(setup)});
  }
};

}  // namespace armctl::cli

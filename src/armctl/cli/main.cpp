// armctl: simulate, check, tune and compare bounded-torque adaptive output-feedback controllers.
#include <iostream>
#include <map>

#include "armctl/cli/command.hpp"
#include "armctl/error.hpp"
#include "armctl/names.hpp"
#include "armctl/registry/registry.hpp"
#include "armctl/version.hpp"

namespace armctl::cli {
std::vector<Command>& registry() {
  static std::vector<Command> commands;
  return commands;
}

// For an unexpected argument that looks like a flag: the nearest flag of the subcommand given.
std::string flag_hint(CLI::App& app, const CLI::ParseError& e, int argc, char** argv) {
  if (e.get_exit_code() != static_cast<int>(CLI::ExitCodes::ExtrasError)) return {};
  CLI::App* scope = &app;
  for (const auto& c : registry())
    if (argc > 1 && c.name == argv[1]) scope = app.get_subcommand(c.name);
  std::vector<std::string> flags;
  for (const CLI::Option* o : scope->get_options())
    for (const auto& l : o->get_lnames()) flags.push_back("--" + l);
  const std::string what = e.what();
  std::string out;
  std::size_t pos = what.find(": ");
  for (std::size_t p = pos == std::string::npos ? what.size() : pos + 2; p < what.size();) {
    const std::size_t q = std::min(what.find(' ', p), what.size());
    const std::string word = what.substr(p, q - p);
    const std::string flag = word.substr(0, word.find('='));
    if (flag.rfind("--", 0) == 0)
      if (const auto near = nearest(flag, flags))
        out += "armctl: " + flag + ": did you mean '" + *near + "'?\n";
    p = q + 1;
  }
  return out;
}

// For a first argument that is not a command (`armctl plto`): the nearest command, or the list.
std::string command_hint(int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return {};
  std::vector<std::string> names;
  for (const auto& c : registry()) {
    if (c.name == argv[1]) return {};
    names.push_back(c.name);
  }
  const auto near = nearest(argv[1], names);
  return std::string("armctl: '") + argv[1] + "' is not a command" +
         (near ? "; did you mean '" + *near + "'?" : " (armctl --help lists them)") + "\n";
}
}  // namespace armctl::cli

namespace {
// Output that could not be written (a full disk, /dev/full, a closed pipe) is an error, not exit 0.
int finish_output(int code) {
  std::cout.flush();
  if (!std::cout) {
    std::cerr << "armctl: error: cannot write standard output\n";
    return code == armctl::kExitOk ? armctl::kExitBadInput : code;
  }
  return code;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace armctl;
  CLI::App app{
      "armctl: adaptive output-feedback control of robot manipulators with bounded torque"};
  app.set_version_flag("--version", std::string(kVersion) + " (" + kGitRevision + ")");
  app.require_subcommand(1);
  app.footer("Types a scenario can name: robot " + join(registry::robots().names(), ", ") +
             "; trajectory " + join(registry::trajectories().names(), ", ") + "; controller " +
             join(registry::controllers().names(), ", ") +
             ". The keys of one: armctl describe TYPE (of all: armctl run --help).");
  std::map<CLI::App*, cli::Action> actions;
  for (auto& c : cli::registry()) {
    CLI::App* sub = app.add_subcommand(c.name, c.description);
    actions[sub] = c.setup(*sub);
    sub->footer(sub->get_footer() + (sub->get_footer().empty() ? "" : "\n") + cli::kExitCodesHelp);
  }
  app.footer(app.get_footer() + "\n" + cli::kExitCodesHelp);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    if (code != 0) std::cerr << cli::command_hint(argc, argv) << cli::flag_hint(app, e, argc, argv);
    return code == 0 ? 0 : kExitBadInput;
  }
  try {
    for (auto& [sub, action] : actions)
      if (sub->parsed()) return finish_output(action());
  } catch (const InputError& e) {
    std::cerr << "armctl: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const NumericalFailure& e) {
    std::cerr << "armctl: numerical failure: " << e.what() << "\n";
    return kExitDiverged;
  } catch (const Interrupted& e) {
    std::cerr << "armctl: " << e.what() << "\n";
    return kExitCheckFailed;
  } catch (const std::bad_alloc&) {
    // Input limits (io/limits.hpp) keep every run inside them; reaching this is still the
    // machine's limit, not a bug.
    std::cerr << "armctl: error: out of memory; the input asks for more than this machine has\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "armctl: internal error (a bug; please report it): " << e.what() << "\n";
    return kExitInternal;
  }
  return kExitBadInput;
}

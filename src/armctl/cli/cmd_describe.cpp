// armctl describe TYPE: a type's scenario keys with units, defaults and meaning (from the registry).
#include <iostream>

#include "armctl/app/init.hpp"
#include "armctl/cli/command.hpp"
#include "armctl/error.hpp"

namespace armctl::cli {
namespace {

Registration reg{
    "describe", "Print the scenario keys of a type (units, defaults, meaning)", [](CLI::App& sub) {
      auto name = std::make_shared<std::string>();
      sub.add_option("type", *name,
                     "a robot, trajectory, controller or constraint type (armctl list)")
          ->required();
      set_examples(sub, {"armctl describe bounded_adaptive_ofb", "armctl describe cosine"});
      return Action([name] {
        std::cout << app::describe_type(*name);
        return kExitOk;
      });
    }};

}  // namespace
}  // namespace armctl::cli

// armctl list: every robot, trajectory, controller and tuning-constraint type.
#include <iostream>

#include "armctl/app/init.hpp"
#include "armctl/cli/command.hpp"
#include "armctl/error.hpp"

namespace armctl::cli {
namespace {

Registration reg{
    "list",
    "List the robot, trajectory, controller and tuning-constraint types a scenario can name",
    [](CLI::App& sub) {
      set_examples(sub, {"armctl list", "armctl describe dcal_ofb    # the keys of one"});
      return Action([] {
        std::cout << app::list_types();
        return kExitOk;
      });
    }};

}  // namespace
}  // namespace armctl::cli

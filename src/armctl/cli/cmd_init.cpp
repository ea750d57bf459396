// armctl init [--robot TYPE] [--controller TYPE] > my.yaml
#include <iostream>

#include "armctl/app/init.hpp"
#include "armctl/cli/command.hpp"
#include "armctl/error.hpp"

namespace armctl::cli {
namespace {

Registration reg{
    "init", "Print a commented, runnable scenario for a robot and a controller (YAML on stdout)",
    [](CLI::App& sub) {
      auto a = std::make_shared<app::InitRequest>();
      sub.add_option("--robot", a->robot, "robot type (default two_link_planar; armctl list)");
      sub.add_option("--controller", a->controller,
                     "controller type (default bounded_adaptive_ofb; armctl list)");
      set_examples(sub, {"armctl init > my.yaml && armctl run my.yaml --out runs/my",
                         "armctl init --controller dcal_ofb > dcal.yaml"});
      return Action([a] {
        std::cout << app::init_scenario(*a);
        return kExitOk;
      });
    }};

}  // namespace
}  // namespace armctl::cli

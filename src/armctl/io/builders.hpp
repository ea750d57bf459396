#pragma once
// Builders from scenario sections to objects, one per `type:`. Adding a robot, trajectory or
// controller means adding a builder here and in its .cpp.
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "armctl/control/controller.hpp"
#include "armctl/io/yaml_reader.hpp"
#include "armctl/model/manipulator.hpp"
#include "armctl/trajectory/trajectory.hpp"

namespace armctl::io {

std::shared_ptr<const model::Manipulator> build_robot(YamlReader& section);
std::shared_ptr<const trajectory::Trajectory> build_trajectory(YamlReader& section, int dof);

struct ControllerContext {
  std::shared_ptr<const model::Manipulator> model;
  std::shared_ptr<const trajectory::Trajectory> desired;
  Vec tau_max;
};
using ControllerBuilder =
    std::function<std::shared_ptr<const control::Controller>(YamlReader&, const ControllerContext&)>;
// type name -> builder; the section's `type` key is read before the builder runs.
const std::map<std::string, ControllerBuilder>& controller_builders();
std::shared_ptr<const control::Controller> build_controller(YamlReader& section,
                                                            const ControllerContext& ctx);

}  // namespace armctl::io

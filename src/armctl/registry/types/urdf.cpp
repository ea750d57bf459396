// robot: {type: urdf, file, base, tip, gravity, parameters, coulomb_eps, armature} (docs/model.md, docs/scenario.md)
#include "armctl/model/serial_chain.hpp"
#include "armctl/model/urdf_loader.hpp"
#include "armctl/registry/builtin.hpp"

namespace armctl::registry::types {

RobotType urdf() {
  return {
      "urdf",
      "any serial arm of revolute/prismatic joints from a URDF file (Newton-Euler regressor)",
      {file_name("file", "the URDF file, relative to the scenario file"),
       text("base", false, "", "the fixed link the chain starts from (default: the root link)"),
       text("tip", false, "", "the last link of the chain (default: the single leaf)"),
       with_default(fixed_size(list("gravity", Size::fixed, Sign::any, "m/s^2",
                                    "gravity in the base link's frame"),
                               3),
                    {0.0, 0.0, -9.81}),
       with_default_choice(
           choice("parameters", {"base", "full"},
                  "what the controllers adapt: the base parameters or all 10 per link"),
           "base"),
       with_default(number("coulomb_eps", Sign::positive, "rad/s",
                           "width of the smooth Coulomb sign tanh(qdot/eps)"),
                    {0.01}),
       with_default(list("armature", Size::any, Sign::non_negative, "kg m^2",
                         "reflected rotor inertia per joint, link side (G^2 Jm), added to M's "
                         "diagonal and adapted as parameters Ia1..n (URDF has no element for it)"),
                    {})},
      [](const ParameterSet& p) {
        model::UrdfOptions o;
        o.base = p.text("base");
        o.tip = p.text("tip");
        const auto& g = p.list("gravity");
        o.gravity = Eigen::Vector3d(g(0), g(1), g(2));
        o.coulomb_eps = p.number("coulomb_eps");
        const auto kind = p.text("parameters") == "full" ? model::ParameterSetKind::full
                                                         : model::ParameterSetKind::base;
        o.armature = p.list("armature");
        return std::make_shared<model::SerialChain>(model::load_urdf(p.text("file"), o), kind);
      }};
}

}  // namespace armctl::registry::types

#include "armctl/io/plant_section.hpp"

#include <cmath>
#include <filesystem>
#include <optional>

#include <fmt/format.h>

#include "armctl/error.hpp"
#include "armctl/simulation/plant_mujoco.hpp"

namespace armctl::io {
namespace {

namespace fs = std::filesystem;
using simulation::Disturbance;

const std::vector<std::string> kEngines{"armctl", "mujoco"};
const std::vector<std::string> kDisturbances{"step", "sine", "noise"};

// payload: {mass, com, inertia (diagonal), link, t_attach}
model::Payload read_payload(YamlReader& r, int dof, double& t_attach) {
  model::Payload p;
  p.mass = r.number("mass", Sign::non_negative);
  p.com = r.list("com", 3, Eigen::VectorXd::Zero(3)).head<3>();
  p.inertia = r.list("inertia", 3, Eigen::VectorXd::Zero(3), Sign::non_negative).asDiagonal();
  p.link = static_cast<int>(r.integer("link", -1, -1));
  if (p.link >= dof)
    r.fail("link", fmt::format("link {} does not exist: 0..{} or -1 (the last)", p.link, dof - 1));
  t_attach = r.number("t_attach", 0.0, Sign::non_negative);
  r.finish();
  return p;
}

simulation::Friction read_friction(YamlReader& r, int dof) {
  simulation::Friction f;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(dof);
  f.viscous = r.list("viscous", dof, zero, Sign::non_negative);
  f.coulomb = r.list("coulomb", dof, zero, Sign::non_negative);
  f.coulomb_velocity = r.number("coulomb_velocity", 0.01, Sign::positive);
  f.t_start = r.number("t_start", 0.0, Sign::non_negative);
  r.finish();
  return f;
}

Disturbance read_disturbance(YamlReader& r, int dof) {
  Disturbance d;
  const std::string type = r.choice("type", kDisturbances);
  d.type = type == "step"   ? Disturbance::Type::step
           : type == "sine" ? Disturbance::Type::sine
                            : Disturbance::Type::noise;
  d.amplitude = r.list("amplitude", dof);
  d.t_start = r.number("t_start", 0.0, Sign::non_negative);
  if (d.type == Disturbance::Type::sine) d.frequency = r.number("frequency", Sign::positive);
  if (d.type == Disturbance::Type::noise) {
    d.hold = r.number("hold", 1e-3, Sign::positive);
    d.seed = static_cast<std::uint64_t>(r.integer("seed", 1, 0));
  }
  r.finish();
  return d;
}

// `model:` resolved against the scenario's directory; default: the robot's own `file`.
std::string read_model_path(YamlReader& r, const Scenario& sc) {
  r.skip("model");
  const YAML::Node& src = sc.source;  // const: a lookup must not add keys
  const YAML::Node robot_file = src["robot"]["file"];
  const YAML::Node model = src["plant"]["model"];
  const YAML::Node chosen = model ? model : robot_file;
  if (!chosen || !chosen.IsScalar())
    r.fail("model", fmt::format("engine mujoco needs the plant's model file (MJCF or URDF); robot "
                                "type {} names none",
                                sc.robot->type()));
  const fs::path p(chosen.Scalar());
  const fs::path dir = fs::path(sc.file).parent_path();
  return (p.is_absolute() || dir.empty() ? p : dir / p).string();
}

// Integration steps per control period for `timestep`, which must divide the period.
int read_substeps(YamlReader& r, const Scenario& sc, int fallback) {
  const double h = 1.0 / sc.simulation.rate_hz;
  const double dt = r.number("timestep", h / fallback, Sign::positive);
  const long k = std::lround(h / dt);
  if (k < 1 || std::abs(k * dt - h) > 1e-9 * h)
    r.fail("timestep",
           fmt::format("{:g} s does not divide the control period 1/rate_hz = {:g} s", dt, h));
  return static_cast<int>(k);
}

}  // namespace

std::shared_ptr<const simulation::Plant> read_plant(YamlReader& r, Scenario& sc) {
  const int n = sc.robot->dof();
  if (sc.simulation.mode != simulation::Mode::sampled)
    throw InputError(
        sc.file + ": simulation.mode",
        "a plant section needs simulation.mode: sampled (the controller is digital: it "
        "samples the plant's positions at rate_hz and holds its torque)");
  const std::string engine = r.choice("engine", kEngines, "armctl");
  simulation::PlantEffects fx;
  if (r.has("torque_rate_max"))
    fx.torque_rate_max = r.list("torque_rate_max", n, Sign::positive);
  else
    r.skip("torque_rate_max");
  if (auto f = r.optional_child("friction")) fx.friction = read_friction(*f, n);
  if (auto d = r.optional_child("disturbance")) fx.disturbance = read_disturbance(*d, n);
  std::shared_ptr<const model::Manipulator> loaded;  // also checks the payload against the robot
  std::optional<model::Payload> payload;
  double t_attach = 0.0;
  if (auto p = r.optional_child("payload")) {
    payload = read_payload(*p, n, t_attach);
    try {
      loaded = sc.robot->with_payload(*payload);
    } catch (const InputError& e) {
      p->fail("", e.what());
    }
  }
  if (engine == "armctl") {
    r.skip("model");
    if (r.has("model"))
      r.fail("model",
             "engine armctl simulates the robot section's arm; a model file needs engine mujoco");
    const int substeps = read_substeps(r, sc, sc.simulation.substeps);
    r.finish();
    return std::make_shared<simulation::ArmctlPlant>(sc.robot, substeps, fx, loaded, t_attach,
                                                     payload);
  }
  const std::string file = read_model_path(r, sc);
  sc.resolved["plant"]["model"] = file;
  const int substeps = read_substeps(r, sc, 10);
  r.finish();
  return std::make_shared<simulation::MujocoPlant>(
      file, sc.robot->joint_names(), 1.0 / sc.simulation.rate_hz / substeps, substeps, fx,
      r.where("model"), payload, t_attach, sc.robot.get());
}

}  // namespace armctl::io

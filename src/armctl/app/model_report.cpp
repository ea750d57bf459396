#include "armctl/app/model_report.hpp"

#include <cmath>
#include <random>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>
#include <nlopt.hpp>

#include "armctl/error.hpp"
#include "armctl/io/builders.hpp"
#include "armctl/io/yaml_reader.hpp"
#include "armctl/registry/builtin.hpp"

namespace armctl::app {
namespace {

using Json = nlohmann::ordered_json;

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The URDF options of a scenario's robot section (type urdf), read with the type's own keys (the
// reader takes `file` relative to the scenario's directory).
model::UrdfOptions options_from_scenario(const std::string& path, std::string& urdf_file) {
  const YAML::Node doc = io::load_yaml_file(path);  // strict, size-limited, hang-guarded
  Json resolved;
  io::YamlReader root(doc, path, "", resolved);
  io::YamlReader robot = root.child("robot");
  if (robot.choice("type", registry::robots().names()) != "urdf")
    throw InputError(path + ": robot.type", "armctl model reads robots of type urdf");
  const auto p = io::read_parameters(robot, registry::types::urdf().keys, 0, 0);
  model::UrdfOptions o;
  urdf_file = p.text("file");
  o.base = p.text("base");
  o.tip = p.text("tip");
  const auto& g = p.list("gravity");
  o.gravity = Eigen::Vector3d(g(0), g(1), g(2));
  o.coulomb_eps = p.number("coulomb_eps");
  o.armature = p.list("armature");
  return o;
}

// The chain, with an armature error named in the scenario it came from.
model::ChainDescription load_chain(const std::string& urdf, const model::UrdfOptions& o,
                                   const std::string& scenario) {
  try {
    return model::load_urdf(urdf, o);
  } catch (const InputError& e) {
    if (e.where().rfind("armature", 0) != 0) throw;
    const std::string what = e.what();
    throw InputError(scenario + ": robot." + e.where(), what.substr(e.where().size() + 2));
  }
}

// sup |G_i| over the joint limits: the best of random samples, refined locally (NLopt BOBYQA).
// A lower estimate of the supremum.
double gravity_sup(const model::SerialChain& arm, int joint) {
  const auto& c = arm.description();
  const int n = arm.dof();
  std::vector<double> lo(n), hi(n);
  for (int i = 0; i < n; ++i) {
    lo[i] = c.joints[i].limited() ? c.joints[i].lower : -M_PI;
    hi[i] = c.joints[i].limited() ? c.joints[i].upper : M_PI;
  }
  const auto d = arm.make_data();
  struct Ctx {
    const model::SerialChain* arm;
    model::ManipulatorData* d;
    int joint, n;
  } ctx{&arm, d.get(), joint, n};
  auto f = [](unsigned, const double* x, double*, void* data) -> double {
    const auto& k = *static_cast<Ctx*>(data);
    Vec q = Eigen::Map<const Eigen::VectorXd>(x, k.n), g;
    k.arm->G(q, *k.d, g);
    return std::abs(g(k.joint));
  };
  std::mt19937_64 rng(17 + joint);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> best(n), x(n);
  double best_v = -1.0;
  for (int s = 0; s < 4000; ++s) {
    for (int i = 0; i < n; ++i) x[i] = lo[i] + (hi[i] - lo[i]) * u(rng);
    const double v = f(0, x.data(), nullptr, &ctx);
    if (v > best_v) best_v = v, best = x;
  }
  nlopt::opt opt(n >= 2 ? nlopt::LN_BOBYQA : nlopt::LN_COBYLA, n);
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  opt.set_max_objective(f, &ctx);
  opt.set_xtol_abs(1e-10);
  opt.set_maxeval(2000);
  double v = best_v;
  try {
    opt.optimize(best, v);
  } catch (const std::exception&) {
    // round-off limited: v holds the best value reached
  }
  return std::max(v, best_v);
}

Json vec_json(const Vec& v) {
  Json a = Json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

Json joints_json(const model::SerialChain& arm, const Json& gsup) {
  Json joints = Json::array();
  const auto& c = arm.description();
  for (int i = 0; i < arm.dof(); ++i) {
    const auto& j = c.joints[i];
    Json o;
    o["name"] = j.name;
    o["type"] = j.kind == model::JointKind::revolute ? (j.limited() ? "revolute" : "continuous")
                                                     : "prismatic";
    o["axis"] = {j.axis.x(), j.axis.y(), j.axis.z()};
    o["lower"] = j.limited() ? Json(j.lower) : Json(nullptr);
    o["upper"] = j.limited() ? Json(j.upper) : Json(nullptr);
    o["effort"] = j.effort > 0 ? Json(j.effort) : Json(nullptr);
    o["velocity"] = j.velocity > 0 ? Json(j.velocity) : Json(nullptr);
    o["damping"] = j.damping;
    o["friction"] = j.friction;
    o["link"] = j.link;
    o["link_mass"] = c.pi[i](0);
    o["gravity_bound"] = gsup[i];
    joints.push_back(o);
  }
  return joints;
}

Vec state_of(const std::optional<Eigen::VectorXd>& v, int n, const char* key) {
  if (!v) return Vec::Zero(n);
  if (v->size() != n)
    throw InputError(key, fmt::format("expected {} entries (one per joint), got {}", n, v->size()));
  if (!v->allFinite()) throw InputError(key, "expected finite numbers");
  return *v;
}

}  // namespace

Json model_report(const ModelRequest& r) {
  model::UrdfOptions o;
  std::string urdf = r.file;
  if (ends_with(r.file, ".yaml") || ends_with(r.file, ".yml")) {
    o = options_from_scenario(r.file, urdf);  // the file relative to the scenario's directory
  }
  if (!r.base.empty()) o.base = r.base;
  if (!r.tip.empty()) o.tip = r.tip;
  if (r.gravity) o.gravity = *r.gravity;
  const auto desc = load_chain(urdf, o, r.file);
  const model::SerialChain full(desc, model::ParameterSetKind::full);
  const model::SerialChain base(desc, model::ParameterSetKind::base);
  const int n = full.dof();
  Json gsup = Json::array();
  for (int i = 0; i < n; ++i) gsup.push_back(gravity_sup(full, i));
  Json j;
  j["file"] = urdf;
  j["base_link"] = desc.base_link;
  j["tip_link"] = desc.tip_link;
  j["gravity"] = {desc.gravity.x(), desc.gravity.y(), desc.gravity.z()};
  j["dof"] = n;
  j["joints"] = joints_json(full, gsup);
  j["gravity_bound_note"] =
      "sup |G_i(q)| over the joint limits (a full turn for continuous joints): "
      "best of 4000 random samples refined locally with NLopt BOBYQA, a lower "
      "estimate; (16) needs each joint's torque limit above it";
  j["parameters"] = {{"full", full.num_params()},
                     {"base_inertial", base.base().rank_inertial},
                     {"base", base.num_params()}};
  j["full_names"] = full.param_names();
  j["base_combinations"] = base.param_names();
  j["base_values"] = Json::array();
  for (int k = 0; k < base.num_params(); ++k) j["base_values"].push_back(base.theta()(k));
  j["physically_valid"] = true;  // the loader refuses a link that is not a rigid body
  if (r.q || r.qdot || r.qddot) {
    const Vec q = state_of(r.q, n, "--q"), qdot = state_of(r.qdot, n, "--qdot"),
              qddot = state_of(r.qddot, n, "--qddot");
    const Mat M = full.M(q);
    Json rows = Json::array();
    for (int i = 0; i < n; ++i) rows.push_back(vec_json(Vec(M.row(i).transpose())));
    j["q"] = vec_json(q);
    j["qdot"] = vec_json(qdot);
    j["qddot"] = vec_json(qddot);
    j["M"] = rows;
    j["G"] = vec_json(full.G(q));
    j["tau"] = vec_json(Vec(full.Y(q, qdot, qddot) * full.theta()));
  }
  return j;
}

std::string format_model_report(const Json& j) {
  std::string s = fmt::format(
      "{}: {} joints from '{}' to '{}', gravity [{}, {}, {}] m/s^2\n", j["file"].get<std::string>(),
      j["dof"].get<int>(), j["base_link"].get<std::string>(), j["tip_link"].get<std::string>(),
      j["gravity"][0].get<double>(), j["gravity"][1].get<double>(), j["gravity"][2].get<double>());
  s += fmt::format("  {:<14} {:<10} {:>22} {:>20} {:>9} {:>11} {:>9}\n", "joint", "type", "axis",
                   "limits (rad|m)", "effort", "sup|G_i|", "mass kg");
  for (const auto& jt : j["joints"]) {
    const auto num = [](const Json& v) {
      return v.is_null() ? std::string("-") : fmt::format("{:.4g}", v.get<double>());
    };
    s += fmt::format("  {:<14} {:<10} {:>22} {:>20} {:>9} {:>11.4g} {:>9.4g}\n",
                     jt["name"].get<std::string>(), jt["type"].get<std::string>(),
                     fmt::format("[{:.3g}, {:.3g}, {:.3g}]", jt["axis"][0].get<double>(),
                                 jt["axis"][1].get<double>(), jt["axis"][2].get<double>()),
                     fmt::format("[{}, {}]", num(jt["lower"]), num(jt["upper"])), num(jt["effort"]),
                     jt["gravity_bound"].get<double>(), jt["link_mass"].get<double>());
  }
  s += "  sup|G_i| is a lower estimate (sampled, refined locally); (16) needs effort > sup|G_i|\n";
  s += fmt::format("parameters: full {}, base (rigid bodies) {}, base with joint columns {}\n",
                   j["parameters"]["full"].get<int>(), j["parameters"]["base_inertial"].get<int>(),
                   j["parameters"]["base"].get<int>());
  for (std::size_t k = 0; k < j["base_combinations"].size(); ++k)
    s += fmt::format("  theta{:<3} = {:<12.6g} {}\n", k + 1, j["base_values"][k].get<double>(),
                     j["base_combinations"][k].get<std::string>());
  s += "physical validity: every moving link is a rigid body (mass > 0, inertia positive definite, "
       "triangle inequality)\n";
  if (j.contains("M")) {
    s += "at q = " + j["q"].dump() + ", qdot = " + j["qdot"].dump() +
         ", qddot = " + j["qddot"].dump() + ":\n";
    s += "  M = " + j["M"].dump() + "\n  G = " + j["G"].dump() + "\n  tau = " + j["tau"].dump() +
         "\n";
  }
  return s;
}

}  // namespace armctl::app

#include "armctl/io/builders.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "armctl/error.hpp"

namespace armctl::io {
namespace {

Sign sign_of(registry::Sign s) {
  switch (s) {
    case registry::Sign::any: return Sign::any;
    case registry::Sign::positive: return Sign::positive;
    case registry::Sign::non_negative: return Sign::non_negative;
  }
  return Sign::any;
}

registry::ParameterSet::Value read_list(YamlReader& r, const registry::KeySpec& k, int size) {
  const Sign sign = sign_of(k.sign);
  const std::string per = registry::size_meaning(k.size);
  if (k.required) return r.list(k.name, size, sign, k.degrees, per);
  const Eigen::VectorXd fallback = k.default_value.empty()
                                       ? Eigen::VectorXd(Eigen::VectorXd::Zero(std::max(size, 0)))
                                       : Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(
                                             k.default_value.data(), k.default_value.size()));
  return r.list(k.name, size, fallback, sign, k.degrees, per);
}

// `none` or {theta_min, theta_max, layer} (registry::parameter_box).
registry::ParameterSet::Value read_box(YamlReader& r, const registry::KeySpec& k, int size) {
  if (!r.has_map(k.name)) {
    r.choice(k.name, {"none"}, std::optional<std::string>("none"));
    return registry::Box{};
  }
  YamlReader p = r.child(k.name);
  registry::Box b;
  b.lo = p.list("theta_min", size);
  b.hi = p.list("theta_max", size);
  b.layer = p.number("layer", 0.01, Sign::non_negative);
  p.finish();
  for (int j = 0; j < size; ++j)
    if (!(b.lo(j) < b.hi(j)))
      p.fail("theta_max",
             fmt::format("entry {}: {} is not above theta_min = {}", j + 1, b.hi(j), b.lo(j)));
  return b;
}

// A word; a file name is taken relative to the scenario file's directory (recorded as written).
registry::ParameterSet::Value read_text(YamlReader& r, const registry::KeySpec& k) {
  std::string v =
      r.text(k.name, k.required ? std::nullopt : std::optional<std::string>(k.default_choice));
  if (!k.file || v.empty() || v.front() == '/') return v;
  const auto slash = r.file().find_last_of('/');
  return slash == std::string::npos ? v : r.file().substr(0, slash + 1) + v;
}

registry::ParameterSet::Value read_key(YamlReader& r, const registry::KeySpec& k, int dof,
                                       int params) {
  using registry::Kind;
  switch (k.kind) {
    case Kind::number:
      return k.required ? r.number(k.name, sign_of(k.sign))
                        : r.number(k.name, k.default_value.at(0), sign_of(k.sign));
    case Kind::flag: return r.boolean(k.name, k.default_flag);
    case Kind::choice:
      return r.choice(k.name, k.choices,
                      k.required ? std::nullopt : std::optional<std::string>(k.default_choice));
    case Kind::box: return read_box(r, k, k.entries(dof, params));
    case Kind::text: return read_text(r, k);
    case Kind::rows:
      return r.rows(k.name, k.entries(dof, params), k.max_rows, sign_of(k.sign), k.degrees,
                    registry::size_meaning(k.size));
    case Kind::list: break;
  }
  return read_list(r, k, k.entries(dof, params));
}

template <typename E>
const E& read_type(YamlReader& r, const registry::Registry<E>& reg) {
  return *reg.get(r.choice("type", reg.names()));
}

}  // namespace

registry::ParameterSet read_parameters(YamlReader& r, const std::vector<registry::KeySpec>& keys,
                                       int dof, int params) {
  registry::ParameterSet p;
  for (const auto& k : keys) p.set(k.name, read_key(r, k, dof, params));
  return p;
}

namespace {

// Whether an error's `where` is one of the section's keys ("armature", "armature[2]"), as a
// factory's cross-key check names it (other errors, e.g. a URDF file's, name their own file).
bool names_a_key(const std::string& where, const std::vector<registry::KeySpec>& keys) {
  for (const auto& k : keys)
    if (where.rfind(k.name, 0) == 0 &&
        (where.size() == k.name.size() || where[k.name.size()] == '['))
      return true;
  return false;
}

}  // namespace

std::shared_ptr<const model::Manipulator> build_robot(YamlReader& r) {
  const auto& type = read_type(r, registry::robots());
  const auto p = read_parameters(r, type.keys, 0, 0);
  r.finish();
  try {
    return type.build(p);
  } catch (const InputError& e) {
    if (!names_a_key(e.where(), type.keys)) throw;
    const std::string what = e.what();
    r.fail(e.where(), what.substr(std::min(what.size(), e.where().size() + 2)));
  }
}

std::shared_ptr<const trajectory::Trajectory> build_trajectory(
    YamlReader& r, int n, const model::Manipulator::PositionLimits* limits) {
  const auto& type = read_type(r, registry::trajectories());
  const auto p = read_parameters(r, type.keys, n, 0);
  r.finish();
  try {
    auto trajectory = type.build(p, n);
    if (limits) trajectory->check_position_limits(limits->lower, limits->upper);
    return trajectory;
  } catch (const InputError& e) {  // a factory's cross-key check or a limit: name the file too
    if (!names_a_key(e.where(), type.keys)) throw;
    const std::string what = e.what();
    r.fail(e.where(), what.substr(std::min(what.size(), e.where().size() + 2)));
  }
}

std::shared_ptr<const control::Controller> build_controller(YamlReader& c,
                                                            const ControllerContext& ctx,
                                                            std::string* type_out,
                                                            registry::ParameterSet* parameters) {
  const auto& type = read_type(c, registry::controllers());
  const auto p = read_parameters(c, type.keys, ctx.model->dof(), ctx.model->num_params());
  std::shared_ptr<const control::Controller> controller;
  try {
    controller = type.build(p, ctx);
  } catch (const InputError& e) {  // a factory's cross-key check: name the file too
    const std::string what = e.what();
    c.fail(e.where(), what.substr(std::min(what.size(), e.where().size() + 2)));
  }
  c.finish();
  if (type_out) *type_out = type.name;
  if (parameters) *parameters = p;
  return controller;
}

}  // namespace armctl::io

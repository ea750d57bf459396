#include "armctl/tuning/spec.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "armctl/error.hpp"
#include "armctl/io/limits.hpp"
#include "armctl/io/yaml_reader.hpp"
#include "armctl/registry/registry.hpp"
#include "armctl/tuning/constraints.hpp"

namespace armctl::tuning {

double Envelope::bound(double t) const {
  if (t < points.front().first) return std::numeric_limits<double>::infinity();
  for (std::size_t k = 1; k < points.size(); ++k) {
    const auto& [t0, b0] = points[k - 1];
    const auto& [t1, b1] = points[k];
    if (t <= t1) return b0 + (b1 - b0) * (t - t0) / (t1 - t0);
  }
  return points.back().second;
}

std::vector<std::string> tunable_keys(const io::Scenario& sc) {
  std::vector<std::string> keys;
  const auto& c = sc.resolved["controller"];
  for (auto it = c.begin(); it != c.end(); ++it) {
    const auto& v = it.value();
    bool numeric = v.is_number();
    if (v.is_array() && !v.empty()) {
      numeric = true;
      for (const auto& x : v) numeric = numeric && x.is_number();
    }
    if (numeric) keys.push_back(it.key());
  }
  return keys;
}

std::string format_value(double v) { return fmt::format("{:.6g}", v); }

namespace {

// min/max: one number for every entry, or a list with one number per entry.
std::vector<double> read_bound(io::YamlReader& r, const YAML::Node& node, const std::string& key,
                               int entries, bool single_only) {
  if (!r.has(key)) r.fail(key, "missing; give the range as min: and max:");
  if (node[key].IsSequence()) {
    if (single_only) r.fail(key, "expected one number (this parameter has one free coordinate)");
    const Eigen::VectorXd v = r.list(key, entries);
    return {v.data(), v.data() + v.size()};
  }
  return std::vector<double>(single_only ? 1 : entries, r.number(key));
}

FreeParam read_free(io::YamlReader& e, const YAML::Node& node, const std::string& name,
                    const io::Json& value) {
  FreeParam p;
  p.name = name;
  p.is_list = value.is_array();
  if (p.is_list)
    for (const auto& x : value) p.base.push_back(x.get<double>());
  else
    p.base.push_back(value.get<double>());
  p.size = static_cast<int>(p.base.size());
  const bool shared = e.boolean("shared", false);
  const bool scale = e.boolean("scale", false);
  if (shared && scale) e.fail("scale", "give either shared: true or scale: true, not both");
  if (!p.is_list && (shared || scale))
    e.fail(shared ? "shared" : "scale",
           "'" + name + "' is a single number; shared/scale apply to lists");
  p.mode = shared  ? FreeParam::Mode::shared
           : scale ? FreeParam::Mode::scale
                   : FreeParam::Mode::per_entry;
  const bool single = p.mode != FreeParam::Mode::per_entry;
  p.lo = read_bound(e, node, "min", p.size, single);
  p.hi = read_bound(e, node, "max", p.size, single);
  for (int c = 0; c < p.coords(); ++c) {
    const std::string at = p.coords() > 1 ? fmt::format(" (entry {})", c + 1) : "";
    if (p.lo[c] > p.hi[c])
      e.fail("min", fmt::format("lower end {} is above the upper end {}{}", format_value(p.lo[c]),
                                format_value(p.hi[c]), at));
    if (!(p.lo[c] < p.hi[c]))
      e.fail("max",
             fmt::format("empty range: min = max = {}{}; to fix a value, leave the parameter "
                         "out of tuning.free",
                         format_value(p.lo[c]), at));
  }
  // log: default on where the range spans a decade or more and is positive.
  if (e.has("log")) {
    const bool log = e.boolean("log", false);
    p.log.assign(p.coords(), log);
    for (int c = 0; c < p.coords(); ++c)
      if (log && !(p.lo[c] > 0)) e.fail("log", "a log-scale range needs min > 0");
  } else {
    e.skip("log");
    for (int c = 0; c < p.coords(); ++c) p.log.push_back(p.lo[c] > 0 && p.hi[c] >= 10 * p.lo[c]);
  }
  e.finish();
  return p;
}

}  // namespace

Design design_at(const TuningSpec& spec, const std::vector<double>& u) {
  Design d;
  for (const auto& p : spec.free) {
    std::vector<double> coord(p.coords());
    for (int c = 0; c < p.coords(); ++c) {
      const double x = std::clamp(u.at(p.offset + c), 0.0, 1.0);
      const double lo = p.lo[c], hi = p.hi[c];
      const double v = p.log[c] ? std::exp(std::log(lo) + x * (std::log(hi) - std::log(lo)))
                                : lo + x * (hi - lo);
      coord[c] = std::clamp(v, lo, hi);
    }
    std::vector<double> vals(p.size);
    for (int k = 0; k < p.size; ++k) {
      double v = p.mode == FreeParam::Mode::per_entry ? coord[k]
                 : p.mode == FreeParam::Mode::shared  ? coord[0]
                                                      : p.base[k] * coord[0];
      vals[k] = std::stod(format_value(v));  // exactly what the YAML file will hold
    }
    d.values.emplace_back(p.name, std::move(vals));
  }
  return d;
}

std::vector<double> baseline_point(const TuningSpec& spec) {
  std::vector<double> u(spec.dim);
  const auto to_unit = [](double v, double lo, double hi, bool log) {
    if (log) return v > 0 ? (std::log(v) - std::log(lo)) / (std::log(hi) - std::log(lo)) : 0.0;
    return (v - lo) / (hi - lo);
  };
  for (const auto& p : spec.free) {
    for (int c = 0; c < p.coords(); ++c) {
      double v = 1.0;  // scale mode: the scenario's own vector
      if (p.mode == FreeParam::Mode::per_entry) {
        v = p.base[c];
      } else if (p.mode == FreeParam::Mode::shared) {
        double s = 0;  // geometric mean on a log range, else arithmetic
        for (double b : p.base) s += p.log[0] ? std::log(std::max(b, 1e-300)) : b;
        s /= p.size;
        v = p.log[0] ? std::exp(s) : s;
      }
      u[p.offset + c] = std::clamp(to_unit(v, p.lo[c], p.hi[c], p.log[c]), 0.0, 1.0);
    }
  }
  return u;
}

YAML::Node apply_design(const YAML::Node& source, const TuningSpec& spec, const Design& d,
                        bool keep_tuning) {
  YAML::Node doc = YAML::Clone(source);
  if (!keep_tuning) doc.remove("tuning");
  YAML::Node ctrl = doc["controller"];
  for (std::size_t i = 0; i < d.values.size(); ++i) {
    const auto& [name, vals] = d.values[i];
    if (spec.free[i].is_list) {
      YAML::Node seq(YAML::NodeType::Sequence);
      for (double v : vals) seq.push_back(format_value(v));
      seq.SetStyle(YAML::EmitterStyle::Flow);
      ctrl[name] = seq;
    } else {
      ctrl[name] = format_value(vals[0]);
    }
  }
  return doc;
}

io::Scenario with_design(const io::Scenario& base, const TuningSpec& spec, const Design& d) {
  io::Scenario sc = base;  // shares the arm and trajectory
  for (std::size_t i = 0; i < d.values.size(); ++i) {
    const auto& [name, vals] = d.values[i];
    if (spec.free[i].is_list)
      sc.controller_parameters.set(name, Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(
                                             vals.data(), static_cast<Eigen::Index>(vals.size()))));
    else
      sc.controller_parameters.set(name, vals[0]);
  }
  sc.controller = registry::build_controller(sc.controller_type, sc.controller_parameters,
                                             {sc.robot, sc.trajectory, sc.tau_max});
  return sc;
}

namespace {

// tuning.free: which controller parameters are searched, with their ranges.
void read_free_section(io::YamlReader& free, const YAML::Node& fnode, const io::Scenario& sc,
                       TuningSpec& spec) {
  const auto keys = tunable_keys(sc);
  std::vector<std::string> names;
  if (fnode.IsMap())
    for (const auto& kv : fnode) names.push_back(kv.first.as<std::string>());
  if (names.empty())
    free.fail("", "no free parameters; name at least one, e.g. Kp: {min: 10, max: 1000}");
  for (const auto& name : names) {
    if (std::find(keys.begin(), keys.end(), name) == keys.end()) {
      free.fail(name, "not a tunable parameter of the '" +
                          sc.resolved["controller"]["type"].get<std::string>() + "' controller" +
                          did_you_mean(name, keys) + "; tunable: " + join(keys));
    }
    auto e = free.child(name);
    FreeParam p = read_free(e, fnode[name], name, sc.resolved["controller"][name]);
    spec.resolved["free"][name]["log"] = std::vector<bool>(p.log.begin(), p.log.end());
    p.offset = spec.dim;
    spec.dim += p.coords();
    spec.free.push_back(std::move(p));
  }
  free.finish();
}

// tuning.envelope.points: [[time, bound], ...], strictly increasing times.
void read_envelope_points(io::YamlReader& env, const YAML::Node& enode, double t0, Envelope& out) {
  const YAML::Node pts = enode["points"];
  const std::string where = env.where("points");
  if (!pts.IsSequence() || pts.size() == 0)
    throw InputError(where,
                     "expected a list of [time, bound] pairs, e.g. [[6, 0.001], [20, 0.001]]");
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const std::string at = fmt::format("{}[{}]", where, k);
    if (!pts[k].IsSequence() || pts[k].size() != 2)
      throw InputError(at, "expected a [time, bound] pair");
    double tk = 0, bk = 0;
    try {
      tk = pts[k][0].as<double>();
      bk = pts[k][1].as<double>();
    } catch (const YAML::Exception&) {
      throw InputError(at, "expected two numbers [time in s, bound in rad]");
    }
    if (!std::isfinite(tk) || !std::isfinite(bk)) throw InputError(at, "expected finite numbers");
    if (!(bk > 0)) throw InputError(at, "the bound must be positive (rad)");
    if (tk < t0) throw InputError(at, "the time must not be before the start of the run");
    if (k > 0 && !(tk > out.points.back().first))
      throw InputError(at, "times must increase strictly");
    out.points.emplace_back(tk, bk);
  }
}

// tuning.envelope.joints: 1-based joint numbers; default: every joint.
void read_envelope_joints(io::YamlReader& env, const YAML::Node& enode, int n, Envelope& out) {
  Eigen::VectorXd all(n);
  for (int i = 0; i < n; ++i) all(i) = i + 1;
  const Eigen::VectorXd joints = env.has("joints")
      ? [&] {
          const YAML::Node j = enode["joints"];
          if (!j.IsSequence() || j.size() == 0 || static_cast<int>(j.size()) > n)
            env.fail("joints", fmt::format("expected a list of joint numbers 1..{}", n));
          return env.list("joints", static_cast<int>(j.size()), io::Sign::positive);
        }()
      : env.list("joints", n, all);
  for (int k = 0; k < joints.size(); ++k) {
    const double j = joints(k);
    if (j != std::floor(j) || j < 1 || j > n)
      env.fail("joints", fmt::format("expected joint numbers 1..{}, got {:g}", n, j));
    out.joints.push_back(static_cast<int>(j) - 1);
  }
}

// tuning.envelope: the error bound the design must stay inside; default: the settling band from
// metrics.settle_after to the end.
void read_envelope(io::YamlReader& t, const YAML::Node& tnode, const io::Scenario& sc,
                   TuningSpec& spec) {
  const double duration = sc.simulation.duration, t0 = sc.simulation.t0;
  io::YamlReader env = t.section("envelope");
  env.skip("points");
  if (env.has("points"))
    read_envelope_points(env, tnode["envelope"], t0, spec.envelope);
  else
    spec.envelope.points = {{sc.metrics.settle_after, sc.metrics.settle_band},
                            {t0 + duration, sc.metrics.settle_band}};
  if (spec.envelope.start() >= t0 + duration)
    env.fail("points",
             fmt::format("the envelope starts at t = {:g} s, not before the end of the run "
                         "({:g} s)",
                         spec.envelope.start(), t0 + duration));
  io::Json pts = io::Json::array();
  for (const auto& [tk, bk] : spec.envelope.points) pts.push_back({tk, bk});
  spec.resolved["envelope"]["points"] = pts;
  read_envelope_joints(env, tnode["envelope"], sc.robot->dof(), spec.envelope);
  env.finish();
}

// tuning.constraints: names of registered constraints, each checked to apply to this scenario.
void read_constraints(io::YamlReader& t, const YAML::Node& tnode, const io::Scenario& sc,
                      TuningSpec& spec) {
  t.skip("constraints");
  spec.resolved["constraints"] = io::Json::array();
  if (!t.has("constraints")) return;
  const YAML::Node c = tnode["constraints"];
  const std::vector<std::string> known = constraints().names();
  if (!c.IsSequence()) t.fail("constraints", "expected a list of names; known: " + join(known));
  for (std::size_t k = 0; k < c.size(); ++k) {
    const std::string where = fmt::format("{}[{}]", t.where("constraints"), k);
    const std::string name = c[k].IsScalar() ? c[k].Scalar() : "";
    if (!constraints().get(name)) {
      throw InputError(where, "unknown constraint '" + name + "'" + did_you_mean(name, known) +
                                  "; known: " + join(known));
    }
    constraints().get(name)->build(sc);  // throws InputError if it does not apply
    spec.constraints.push_back(name);
    spec.resolved["constraints"].push_back(name);
  }
}

// tuning.optimizer: budget, seed and the two stages' settings (optimizer.hpp).
void read_optimizer(io::YamlReader& t, TuningSpec& spec) {
  io::YamlReader opt = t.section("optimizer");
  OptimizerOptions& o = spec.optimizer;
  const long max_n = static_cast<long>(io::limit_value(io::kMaxTuneSamples));  // io/limits.hpp
  o.max_evals = opt.integer("evals", 200, 1, max_n);
  o.budget_s = opt.number("budget_s", 0.0, io::Sign::non_negative);
  o.seed = static_cast<std::uint64_t>(opt.integer("seed", 1, 0, std::numeric_limits<long>::max()));
  o.local = opt.choice("local", kLocalAlgorithmNames, LocalAlgorithm::sbplx);
  o.samples = static_cast<int>(opt.integer("samples", std::max(16, 8 * spec.dim), 1, max_n));
  o.starts = static_cast<int>(opt.integer("starts", 4, 1, max_n));
  o.local_evals =
      static_cast<int>(opt.integer("local_evals", std::max(30, 25 * spec.dim), 1, max_n));
  o.initial_step = opt.number("initial_step", 0.1, io::Sign::positive);
  if (o.initial_step > 1)
    opt.fail("initial_step", "expected a step in unit-box coordinates, at most 1");
  o.xtol = opt.number("xtol", 1e-4, io::Sign::positive);
  opt.finish();
}

// tuning.robust.params: names among the arm's physical parameters (its perturbation hook).
std::vector<std::string> read_robust_params(io::YamlReader& rob, const YAML::Node& pn,
                                            const model::Manipulator& arm) {
  std::vector<std::string> known;
  for (const auto& p : arm.physical_parameters()) known.push_back(p.name);
  if (known.empty())
    rob.fail("params", "robot type " + arm.type() + " has no physical parameters to perturb");
  if (!pn.IsSequence() || pn.size() == 0)
    rob.fail("params", "expected a list of arm parameters, e.g. [" + known.front() +
                           "]; known: " + join(known));
  std::vector<std::string> names;
  for (std::size_t k = 0; k < pn.size(); ++k) {
    const std::string name = pn[k].IsScalar() ? pn[k].Scalar() : "";
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      throw InputError(fmt::format("{}[{}]", rob.where("params"), k),
                       "unknown arm parameter '" + name + "'" + did_you_mean(name, known) +
                           "; known: " + join(known));
    }
    names.push_back(name);
  }
  return names;
}

// tuning.robust: variations of the arm's physical parameters scored with the nominal arm.
void read_robust(io::YamlReader& t, const YAML::Node& tnode, const io::Scenario& sc,
                 TuningSpec& spec) {
  io::YamlReader rob = t.section("robust");
  RobustSpec& rs = spec.robust;
  rs.variations = static_cast<int>(rob.integer(
      "variations", 0, 0, static_cast<long>(io::limit_value(io::kMaxRobustVariations))));
  rs.percent = rob.number("percent", 10.0, io::Sign::positive);
  if (rs.percent >= 100) rob.fail("percent", "expected a percentage below 100");
  rs.seed = static_cast<std::uint64_t>(rob.integer("seed", static_cast<long>(spec.optimizer.seed),
                                                   0, std::numeric_limits<long>::max()));
  rs.include_nominal = rob.boolean("include_nominal", true);
  rs.payload_mass = rob.number("payload_mass", 0.0, io::Sign::non_negative);
  rs.payload_com = rob.list("payload_com", 3, Eigen::VectorXd::Zero(3));
  rob.skip("params");
  rs.params = rob.has("params") ? read_robust_params(rob, tnode["robust"]["params"], *sc.robot)
                                : default_robust_params(*sc.robot);
  spec.resolved["robust"]["params"] = rs.params;
  rob.finish();
}

// The ranges must give valid controllers: build the controller at both corners of the box.
void check_corners(const io::Scenario& sc, const TuningSpec& spec, const std::string& where) {
  for (double corner : {0.0, 1.0}) {
    const std::vector<double> u(spec.dim, corner);
    try {
      with_design(sc, spec, design_at(spec, u));
    } catch (const InputError& e) {
      throw InputError(where,
                       fmt::format("at the {} ends of the ranges the controller is invalid: {}",
                                   corner == 0 ? "lower" : "upper", e.what()));
    }
  }
}

}  // namespace

std::vector<std::string> default_robust_params(const model::Manipulator& arm) {
  std::vector<std::string> names;
  for (const auto& p : arm.physical_parameters())
    if (p.robust_default) names.push_back(p.name);
  return names;
}

TuningSpec read_tuning_spec(const io::Scenario& sc) {
  io::Json scratch = io::Json::object();
  io::YamlReader root(sc.source, sc.file, "", scratch);
  if (!root.has("tuning"))
    root.fail("tuning",
              "missing section; armctl tune needs tuning.free (which controller "
              "parameters to tune, with ranges): see docs/tuning.md");
  const YAML::Node tnode = sc.source["tuning"];
  if (!tnode.IsMap()) root.fail("tuning", "expected a mapping (free:, envelope:, ...)");
  io::YamlReader t(tnode, sc.file, "tuning", scratch);
  if (!t.has("free")) t.fail("free", "missing required section");
  if (!tnode["free"].IsMap()) t.fail("free", "expected a mapping (a section of key: value lines)");
  return read_tuning_spec(sc, {tnode, sc.file, "tuning", tnode["free"], sc.file, "tuning.free"});
}

TuningSpec read_tuning_spec(const io::Scenario& sc, const TuningSource& src) {
  TuningSpec spec;
  spec.resolved = io::Json::object();
  spec.resolved["free"] = io::Json::object();
  {
    io::YamlReader free(src.free, src.free_file, src.free_path, spec.resolved["free"]);
    read_free_section(free, src.free, sc, spec);
  }
  const YAML::Node& tnode = src.settings;
  io::YamlReader t(tnode, src.file, src.path, spec.resolved);
  if (src.free_file == src.file && src.free_path == src.path + ".free") t.skip("free");
  read_envelope(t, tnode, sc, spec);
  spec.allow_saturation = t.boolean("allow_saturation", true);
  spec.secondary = t.choice("objective", kSecondaryNames, Secondary::settling_time);
  read_constraints(t, tnode, sc, spec);
  read_optimizer(t, spec);
  read_robust(t, tnode, sc, spec);
  t.finish();
  check_corners(sc, spec, src.free_file + ": " + src.free_path);
  return spec;
}

}  // namespace armctl::tuning

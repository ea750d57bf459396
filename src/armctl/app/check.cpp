#include "armctl/app/check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "armctl/io/files.hpp"
#include "armctl/io/xxh64.hpp"
#include "armctl/version.hpp"

namespace armctl::app {
namespace {

analysis::AdmissibilityInput input_of(const io::Scenario& sc) {
  analysis::AdmissibilityInput in;
  in.arm = sc.robot.get();
  in.desired = sc.trajectory.get();
  in.controller = sc.controller.get();
  in.tau_max = sc.tau_max;
  in.theta_max = sc.theta_max;
  in.q0 = sc.initial.q;
  in.qdot0 = sc.initial.qdot;
  in.t0 = sc.simulation.t0;
  in.duration = sc.simulation.duration;
  return in;
}

// Exact text form of a double (its bit pattern) and back.
std::string bits(double v) {
  std::uint64_t u;
  std::memcpy(&u, &v, sizeof u);
  return fmt::format("{:016x}", u);
}
double from_bits(const Json& j) {
  const std::uint64_t u = std::stoull(j.get<std::string>(), nullptr, 16);
  double v;
  std::memcpy(&v, &u, sizeof v);
  return v;
}
Json vec_bits(const Eigen::Ref<const Eigen::VectorXd>& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(bits(v(i)));
  return a;
}
Vec vec_from(const Json& a) {
  Vec v(static_cast<Eigen::Index>(a.size()));
  for (std::size_t i = 0; i < a.size(); ++i) v(static_cast<Eigen::Index>(i)) = from_bits(a[i]);
  return v;
}

// Everything the model part depends on, as one string (stored in the entry and compared whole).
std::string key_material(const io::Scenario& sc, const analysis::AdmissibilityOptions& o) {
  const auto& arm = *sc.robot;
  const auto& c = o.constants;
  const auto& t = o.trajectory;
  // the box of the suprema
  const model::Manipulator::PositionLimits arm_limits = arm.position_limits();
  Json k = {{"version", kVersion},
            {"robot", sc.resolved.value("robot", Json())},
            {"trajectory", sc.resolved.value("trajectory", Json())},
            {"t0", bits(sc.simulation.t0)},
            {"duration", bits(sc.simulation.duration)},
            {"constants",
             {c.q_budget, c.angle_points, c.max_directions, c.eval_budget, c.refine_starts,
              bits(c.fd_step), c.sobol_max, c.refine_evals, c.sobol_min, c.vm_from_inertia}},
            {"position_limits", {vec_bits(arm_limits.lower), vec_bits(arm_limits.upper)}},
            {"trajectory_options", {bits(t.dt), t.max_samples, t.refine_starts}}};
  Json probe = Json::array();  // the model and trajectory code at fixed points
  const int n = arm.dof();
  for (int p = 0; p < 3; ++p) {
    Vec q(n), x(n);
    for (int i = 0; i < n; ++i) {
      q(i) = 0.7 * (p + 1) - 0.3 * i;
      x(i) = 0.5 + 0.2 * i - 0.4 * p;
    }
    const Mat M = arm.M(q), V = arm.Vm(q, x);
    probe.push_back({vec_bits(Eigen::Map<const Eigen::VectorXd>(M.data(), M.size())),
                     vec_bits(Eigen::Map<const Eigen::VectorXd>(V.data(), V.size())),
                     vec_bits(arm.G(q))});
    trajectory::Desired d;
    sc.trajectory->evaluate(sc.simulation.t0 + sc.simulation.duration * p / 2.0, d);
    probe.push_back({vec_bits(d.q), vec_bits(d.qdot), vec_bits(d.qddot), vec_bits(d.qdddot)});
  }
  k["probe"] = probe;
  return k.dump();
}

Json estimate_bits(const analysis::Estimate& e) {
  return {bits(e.value), e.kind,           e.method,   e.grid_per_axis,
          e.directions,  e.refined_starts, e.sampling, e.samples};
}
analysis::Estimate estimate_from(const Json& j) {
  analysis::Estimate e;
  e.value = from_bits(j.at(0));
  e.kind = j.at(1).get<std::string>();
  e.method = j.at(2).get<std::string>();
  e.grid_per_axis = j.at(3).get<int>();
  e.directions = j.at(4).get<int>();
  e.refined_starts = j.at(5).get<int>();
  e.sampling = j.at(6).get<std::string>();
  e.samples = j.at(7).get<long>();
  return e;
}

Json model_json(const analysis::AdmissibilityModel& m) {
  const auto& k = m.constants;
  const auto& t = m.trajectory;
  Json c = Json::array();
  for (const auto* e :
       {&k.lambda_min_M, &k.lambda_max_M, &k.kM, &k.kC1, &k.kC2, &k.kG, &k.k1, &k.k2})
    c.push_back(estimate_bits(*e));
  return {{"constants", c},
          {"gravity_sup", vec_bits(m.gravity_sup)},
          {"trajectory",
           {bits(t.qd_dot_max), bits(t.qd_ddot_max), bits(t.qd_dddot_max), vec_bits(t.Yd_row_max),
            t.continuity, bits(t.t0), bits(t.t1), t.samples, t.method}}};
}

analysis::AdmissibilityModel model_from(const Json& j) {
  analysis::AdmissibilityModel m;
  auto& k = m.constants;
  const Json& c = j.at("constants");
  int i = 0;
  for (auto* e : {&k.lambda_min_M, &k.lambda_max_M, &k.kM, &k.kC1, &k.kC2, &k.kG, &k.k1, &k.k2})
    *e = estimate_from(c.at(i++));
  m.gravity_sup = vec_from(j.at("gravity_sup"));
  const Json& t = j.at("trajectory");
  auto& tb = m.trajectory;
  tb.qd_dot_max = from_bits(t.at(0));
  tb.qd_ddot_max = from_bits(t.at(1));
  tb.qd_dddot_max = from_bits(t.at(2));
  tb.Yd_row_max = vec_from(t.at(3));
  tb.continuity = t.at(4).get<int>();
  tb.t0 = from_bits(t.at(5));
  tb.t1 = from_bits(t.at(6));
  tb.samples = t.at(7).get<int>();
  tb.method = t.at(8).get<std::string>();
  return m;
}

std::optional<analysis::AdmissibilityModel> read_entry(const std::string& path,
                                                       const std::string& key) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  try {
    const Json j = Json::parse(in);
    if (j.at("key").get<std::string>() != key) return std::nullopt;
    return model_from(j.at("model"));
  } catch (const std::exception&) {
    return std::nullopt;  // corrupt or from another layout: recompute
  }
}

}  // namespace

namespace {

std::string number(const Json& v) {
  return v.is_number() ? fmt::format("{:g}", v.get<double>()) : v.dump();
}

std::string numbers(const Json& v) {  // a number or a list of numbers, as the scenario gives it
  if (!v.is_array()) return number(v);
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + number(x);
  return "[" + s + "]";
}

std::string from_time(const Json& section, const char* key) {
  return section.contains(key) ? " from t = " + number(section[key]) + " s" : "";
}

// The note of check_scenario: the verdicts are the model's, not the plant's.
analysis::AdmissibilityReport with_plant_note(const io::Scenario& sc,
                                              analysis::AdmissibilityReport r) {
  const auto diffs = plant_differences(sc);
  if (diffs.empty()) return r;
  std::string list;
  for (const auto& d : diffs) list += (list.empty() ? "" : "; ") + d;
  r.notes.push_back(
      "the simulated plant differs from the controller's model (the robot section) "
      "that these conditions are judged on: " +
      list);
  return r;
}

}  // namespace

std::vector<std::string> plant_differences(const io::Scenario& sc) {
  std::vector<std::string> out;
  if (!sc.plant || sc.plant->nominal() || !sc.resolved.contains("plant")) return out;
  const Json& p = sc.resolved["plant"];
  if (sc.plant->engine() != "armctl")
    out.push_back(fmt::format(
        "engine {} (its own dynamics of {})", sc.plant->engine(),
        p.contains("model")
            ? std::filesystem::path(p["model"].get<std::string>()).lexically_normal().string()
            : "its model"));
  if (p.contains("payload")) {
    const Json& l = p["payload"];
    out.push_back(fmt::format("payload {} kg on link {}, com {} m{}",
                              number(l.value("mass", Json(0))), number(l.value("link", Json(-1))),
                              numbers(l.value("com", Json(0))), from_time(l, "t_attach")));
  }
  if (p.contains("friction")) {
    const Json& f = p["friction"];
    out.push_back(fmt::format("unmodelled friction (viscous {} N m s/rad, coulomb {} N m){}",
                              numbers(f.value("viscous", Json(0))),
                              numbers(f.value("coulomb", Json(0))), from_time(f, "t_start")));
  }
  if (p.contains("disturbance")) {
    const Json& d = p["disturbance"];
    out.push_back(fmt::format("disturbance torque ({}, amplitude {} N m){}",
                              d.value("type", std::string("?")),
                              numbers(d.value("amplitude", Json(0))), from_time(d, "t_start")));
  }
  if (p.contains("torque_rate_max"))
    out.push_back("torque rate limit " + numbers(p["torque_rate_max"]) + " N m/s");
  return out;
}

analysis::AdmissibilityReport check_scenario(const io::Scenario& sc,
                                             const analysis::AdmissibilityOptions& options) {
  return with_plant_note(sc, analysis::check_admissibility(input_of(sc), options));
}

analysis::AdmissibilityReport check_scenario_cached(const io::Scenario& sc,
                                                    const std::string& cache_dir,
                                                    const analysis::AdmissibilityOptions& options) {
  const analysis::AdmissibilityInput in = input_of(sc);
  if (cache_dir.empty()) return with_plant_note(sc, analysis::check_admissibility(in, options));
  const std::string key = key_material(sc, options);
  const std::string path =
      fmt::format("{}/admissibility-{:016x}.json", cache_dir, io::xxh64(key.data(), key.size()));
  if (auto m = read_entry(path, key))
    return with_plant_note(sc, analysis::check_admissibility(in, options, *m));
  const analysis::AdmissibilityModel m = analysis::admissibility_model(in, options);
  try {
    io::ensure_directory(cache_dir);
    const Json entry = {{"key", key}, {"model", model_json(m)}};
    io::write_file_atomically(path, [&](std::ostream& out) { out << entry.dump() << '\n'; });
  } catch (const std::exception&) {
    // a read-only or missing home: the cache is an optimisation only
  }
  return with_plant_note(sc, analysis::check_admissibility(in, options, m));
}

namespace {

// The cheap model part of `r` with its suprema raised and its infimum lowered by the slack.
analysis::AdmissibilityModel raised(const analysis::AdmissibilityReport& r, const WarningSlack& s) {
  analysis::AdmissibilityModel m{r.constants, r.gravity_sup, r.trajectory};
  analysis::ModelConstants& k = m.constants;
  for (analysis::Estimate* e : {&k.lambda_max_M, &k.kM, &k.kC1, &k.kC2, &k.kG, &k.k1, &k.k2})
    e->value *= 1 + s.constants;
  k.lambda_min_M.value /= 1 + s.constants;
  m.gravity_sup *= 1 + s.gravity;
  analysis::TrajectoryBounds& t = m.trajectory;
  for (double* v : {&t.qd_dot_max, &t.qd_ddot_max, &t.qd_dddot_max}) *v *= 1 + s.trajectory;
  t.Yd_row_max *= 1 + s.trajectory;
  return m;
}

// Some verdict of `r` changes when its model part is raised by the slack.
bool near_edge(const io::Scenario& sc, const analysis::AdmissibilityOptions& o,
               const analysis::AdmissibilityReport& r) {
  const analysis::AdmissibilityReport up =
      analysis::check_admissibility(input_of(sc), o, raised(r, warning_slack(sc.robot->dof())));
  if (up.conditions.size() != r.conditions.size()) return true;
  for (std::size_t i = 0; i < r.conditions.size(); ++i)
    if (up.conditions[i].pass != r.conditions[i].pass) return true;
  return false;
}

std::string estimate_text(const analysis::AdmissibilityReport& r) {
  const analysis::ModelConstants& k = r.constants;
  return fmt::format("an estimate from {} q samples (kC2: {}) and {} trajectory samples",
                     k.lambda_min_M.samples, k.kC2.samples, r.trajectory.samples);
}

}  // namespace

WarningSlack warning_slack(int dof) {
  if (dof <= 2) return {0.01, 0.01, 0.01};
  return {1.0, 0.5, 0.05};
}

WarningReport warning_report(const io::Scenario& sc, const std::string& cache_dir,
                             const analysis::AdmissibilityOptions& base, bool fall_back) {
  const int n = sc.robot->dof();
  const analysis::AdmissibilityOptions cheap = analysis::warning_options(n, base);
  WarningReport w;
  w.report = check_scenario_cached(sc, cache_dir, cheap);
  w.near_edge = near_edge(sc, cheap, w.report);
  if (w.near_edge && fall_back) {
    w.report = check_scenario_cached(sc, cache_dir, analysis::quick_options(n, base));
    w.fallback = true;
  }
  w.estimate = estimate_text(w.report);
  return w;
}

std::string default_cache_dir() {
  auto env = [](const char* name) {
    const char* v = std::getenv(name);
    return v && *v ? std::string(v) : std::string();
  };
  if (const std::string d = env("ARMCTL_CACHE_DIR"); !d.empty()) return d == "off" ? "" : d;
  if (const std::string d = env("XDG_CACHE_HOME"); !d.empty()) return d + "/armctl";
  if (const std::string d = env("HOME"); !d.empty()) return d + "/.cache/armctl";
  return "";
}

}  // namespace armctl::app

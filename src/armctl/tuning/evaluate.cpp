#include "armctl/tuning/evaluate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include "armctl/error.hpp"
#include "armctl/tuning/constraints.hpp"

namespace armctl::tuning {

namespace {

// Per-joint metrics over the envelope's window, and the largest excess over the bound there.
void score_joints(const io::Scenario& sc, const simulation::Log& log, const Envelope& env,
                  Score& s) {
  const int n = sc.robot->dof();
  s.joints.assign(n, JointScore{});
  if (log.rows() == 0) return;
  analysis::MetricsOptions mo;
  mo.settle_after = env.start();
  mo.settle_band = env.final_bound();
  mo.tau_max = sc.tau_max;
  const analysis::Metrics m = analysis::compute_metrics(log, mo);
  for (int i = 0; i < n; ++i) {
    JointScore& j = s.joints[i];
    j.metrics = m.joints[i];
    j.max_excess = -std::numeric_limits<double>::infinity();
    for (std::size_t r = 0; r < log.rows(); ++r)
      if (log.t(r) >= env.start())
        j.max_excess =
            std::max(j.max_excess, std::abs(log.at(r, log.col_e(i))) - env.bound(log.t(r)));
    if (!std::isfinite(j.max_excess)) j.max_excess = 0;  // no logged instant in the window
  }
}

struct Excursions {
  bool outside = false;     // a constrained joint left the envelope in the window
  bool over_limit = false;  // a command exceeded its limit while saturation is not allowed
  std::size_t count = 0;    // constrained samples in the window
};

// The integrals of the envelope and saturation violations and the error ratios, accumulated
// row by row, joint by joint (this order fixes the rounding of the sums).
Excursions integrate_violations(const io::Scenario& sc, const simulation::Log& log,
                                const TuningSpec& spec, Score& s) {
  const Envelope& env = spec.envelope;
  const int n = sc.robot->dof();
  const std::size_t rows = log.rows();
  std::vector<bool> constrained(n, false);
  for (int j : env.joints) constrained[j] = true;
  Excursions x;
  double sum_sq = 0;
  for (std::size_t r = 0; r < rows; ++r) {
    const double t = log.t(r);
    const double dt = rows < 2 ? 0.0 : r + 1 < rows ? log.t(r + 1) - t : t - log.t(r - 1);
    const double b = env.bound(t);
    for (int i = 0; i < n; ++i) {
      const double e = std::abs(log.at(r, log.col_e(i)));
      const double tau_cmd = std::abs(log.at(r, log.col_tau_cmd(i)));
      const double tmax = sc.tau_max(i);
      if (tau_cmd > tmax && !spec.allow_saturation) {
        x.over_limit = true;
        s.violation_saturation += (tau_cmd / tmax - 1.0) * dt;
      }
      if (t < env.start() || !constrained[i]) continue;
      if (e > b) {
        x.outside = true;
        s.violation_envelope += (e - b) * dt;
      }
      s.max_error_ratio = std::max(s.max_error_ratio, e / b);
      sum_sq += (e / b) * (e / b);
      ++x.count;
    }
  }
  s.rms_error_ratio = x.count ? std::sqrt(sum_sq / x.count) : 0.0;
  return x;
}

// The arm's settling time into the envelope's final bound (constrained joints) and peak ratio.
void score_settling(const io::Scenario& sc, const simulation::Log& log, const Envelope& env,
                    Score& s) {
  s.settling_time = log.rows() ? log.t(0) : sc.simulation.t0;
  for (int i : env.joints) {
    const auto& ts = s.joints[i].metrics.settling_time;
    s.settling_time = std::max(s.settling_time, ts ? *ts : std::numeric_limits<double>::infinity());
  }
  for (int i = 0; i < sc.robot->dof(); ++i)
    s.peak_torque_ratio =
        std::max(s.peak_torque_ratio, s.joints[i].metrics.peak_tau_cmd / sc.tau_max(i));
}

// f inside the envelope: s / (1 + s) with s the secondary objective.
double secondary_f(const Score& s, const TuningSpec& spec, double t_begin, double T) {
  double v = 0;
  switch (spec.secondary) {
    case Secondary::settling_time: v = (s.settling_time - t_begin) / T; break;
    case Secondary::max_error: v = s.max_error_ratio; break;
    case Secondary::rms_error: v = s.rms_error_ratio; break;
    case Secondary::peak_torque: v = s.peak_torque_ratio; break;
  }
  if (!std::isfinite(v)) v = 1e6;
  v = std::max(v, 0.0);
  return v / (1.0 + v);
}

}  // namespace

Score score_run(const io::Scenario& sc, const io::RunResult& run, const TuningSpec& spec,
                double constraint_violation) {
  Score s;
  const auto& log = run.log;
  const double t_begin = sc.simulation.t0, T = sc.simulation.duration, t_end = t_begin + T;
  s.violation_constraints = constraint_violation;
  score_joints(sc, log, spec.envelope, s);
  const Excursions x = integrate_violations(sc, log, spec, s);
  score_settling(sc, log, spec.envelope, s);
  s.violation = s.violation_envelope + s.violation_saturation + s.violation_constraints;
  if (log.status != simulation::Status::ok || log.rows() == 0) {
    s.status = "diverged";
    s.message = log.message;
    const double tf = std::clamp(log.rows() ? log.t_failure : t_begin, t_begin, t_end);
    s.f = kDivergedPenalty * (2.0 - (tf - t_begin) / T);
    s.feasible = false;
    return s;
  }
  // A log that stops short of the envelope's window cannot show it is met.
  s.feasible = !x.outside && x.count > 0 && !x.over_limit && s.violation_constraints <= 0;
  s.f = s.feasible ? secondary_f(s, spec, t_begin, T)
                   : 1.0 + std::min(std::max(s.violation, 1e-12), kMaxViolationScore);
  return s;
}

io::Json score_json(const Score& s) {
  io::Json j = io::Json::object();
  j["status"] = s.status;
  if (!s.message.empty()) j["message"] = s.message;
  j["feasible"] = s.feasible;
  j["violation"] = s.violation;
  j["violation_envelope"] = s.violation_envelope;
  j["violation_saturation"] = s.violation_saturation;
  j["violation_constraints"] = s.violation_constraints;
  j["settling_time"] = finite_or_null(s.settling_time);
  j["max_error_ratio"] = s.max_error_ratio;
  j["rms_error_ratio"] = s.rms_error_ratio;
  j["peak_torque_ratio"] = s.peak_torque_ratio;
  io::Json joints = io::Json::array();
  for (const auto& js : s.joints) {
    io::Json jj = analysis::to_json(js.metrics);
    jj["max_excess"] = js.max_excess;
    joints.push_back(jj);
  }
  j["joints"] = joints;
  j["f"] = s.f;
  return j;
}

Score score_from_json(const io::Json& j) {
  if (!j.is_object() || !j.contains("status") || !j["status"].is_string() ||
      !j.contains("feasible") || !j["feasible"].is_boolean() || !j.contains("joints") ||
      !j["joints"].is_array())
    throw std::invalid_argument("expected an object with status, feasible and joints");
  Score s;
  s.status = j["status"].get<std::string>();
  if (j.contains("message")) {
    if (!j["message"].is_string()) throw std::invalid_argument("key 'message': expected a string");
    s.message = j["message"].get<std::string>();
  }
  s.feasible = j["feasible"].get<bool>();
  s.violation = json_number(j, "violation");
  s.violation_envelope = json_number(j, "violation_envelope");
  s.violation_saturation = json_number(j, "violation_saturation");
  s.violation_constraints = json_number(j, "violation_constraints");
  s.settling_time = json_number(j, "settling_time", INFINITY);
  s.max_error_ratio = json_number(j, "max_error_ratio");
  s.rms_error_ratio = json_number(j, "rms_error_ratio");
  s.peak_torque_ratio = json_number(j, "peak_torque_ratio");
  for (const auto& jj : j["joints"]) {
    JointScore js;
    js.metrics = analysis::joint_metrics_from_json(jj);
    js.max_excess = json_number(jj, "max_excess");
    s.joints.push_back(js);
  }
  s.f = json_number(j, "f");
  return s;
}

namespace {

// Index of the named physical parameter of the arm; InputError if the arm has none of that name.
std::size_t parameter_index(const std::vector<model::Manipulator::PhysicalParameter>& pp,
                            const std::string& name, const io::Scenario& base) {
  for (std::size_t i = 0; i < pp.size(); ++i)
    if (pp[i].name == name) return i;
  throw InputError(
      base.file + ": tuning.robust.params",
      fmt::format("robot type {} has no physical parameter '{}'", base.robot->type(), name));
}

double constraint_violation(const io::Scenario& sc, const TuningSpec& spec) {
  double v = 0;
  for (const auto& name : spec.constraints) v += std::max(0.0, constraints().get(name)->build(sc));
  return v;
}

}  // namespace

namespace {

constexpr int kMaxRedraws = 100;  // draws of one variation before giving up on a rigid body

double unit_draw(std::uint64_t& s) { return (splitmix64(s) >> 11) * 0x1.0p-53; }

// One perturbed arm: the listed parameters scaled by 1 + U(-p, p)/100, plus a payload on the tip
// when asked. A draw that is not a rigid body (a perturbed inertia tensor breaking the triangle
// inequality) is drawn again from the next seed, up to kMaxRedraws times.
Plant draw_variation(const io::Scenario& base, const RobustSpec& rs,
                     const std::vector<std::string>& names, const std::vector<std::size_t>& index,
                     std::uint64_t& state, int v) {
  const auto nominal = base.robot->physical_parameters();
  for (int attempt = 0;; ++attempt) {
    Plant p;
    p.label = fmt::format("variation {}", v + 1);
    p.seed = splitmix64(state);
    std::uint64_t s = p.seed;
    std::vector<double> values;
    for (const auto& x : nominal) values.push_back(x.value);
    for (std::size_t j = 0; j < names.size(); ++j) {
      double& x = values[index[j]];
      x *= 1.0 + rs.percent / 100.0 * (2.0 * unit_draw(s) - 1.0);
      p.params.emplace_back(names[j], x);
    }
    try {
      p.arm = base.robot->with_physical_parameters(values);
      if (rs.payload_mass > 0) {
        model::Payload load;
        load.mass = rs.payload_mass * unit_draw(s);
        load.com = rs.payload_com;
        p.params.emplace_back("payload_mass", load.mass);
        if (load.mass > 0) p.arm = p.arm->with_payload(load);
      }
      return p;
    } catch (const InputError& e) {
      if (attempt + 1 >= kMaxRedraws)
        throw InputError(base.file + ": tuning.robust",
                         fmt::format("no physical arm in {} draws of variation {} (percent {} too "
                                     "large for these parameters?): {}",
                                     kMaxRedraws, v + 1, rs.percent, e.what()));
    }
  }
}

}  // namespace

namespace {

// The scenario's plant section as robust variations rebuild it (Plant::with_arm): a plant that
// cannot be rebuilt on another arm (MuJoCo's, which simulates its model file) is refused.
const simulation::Plant* perturbable_plant(const io::Scenario& base) {
  if (!base.plant) return nullptr;
  if (!base.plant->with_arm(base.robot))
    throw InputError(base.file + ": plant.engine",
                     fmt::format("robust tuning (--robust, tuning.robust.variations) perturbs the "
                                 "robot's arm, which engine {} does not simulate (it loads its "
                                 "model file); use engine: armctl, or tune without --robust",
                                 base.plant->engine()));
  return base.plant.get();
}

}  // namespace

Evaluator::Evaluator(const io::Scenario& base, const TuningSpec& spec) : base_(base), spec_(spec) {
  const RobustSpec& rs = spec.robust;
  if (rs.variations == 0 || rs.include_nominal)
    plants_.push_back({"nominal", 0, {}, base.robot, base.plant, true});
  if (rs.variations > 0) {
    const simulation::Plant* plant = perturbable_plant(base);
    const auto nominal = base.robot->physical_parameters();
    if (nominal.empty())
      throw InputError(base.file + ": tuning.robust",
                       fmt::format("robust variations need an arm with named physical parameters; "
                                   "robot type {} has none",
                                   base.robot->type()));
    const std::vector<std::string> names =
        rs.params.empty() ? default_robust_params(*base.robot) : rs.params;
    std::vector<std::size_t> index;
    for (const auto& name : names) index.push_back(parameter_index(nominal, name, base));
    std::uint64_t state = rs.seed;
    for (int v = 0; v < rs.variations; ++v) {
      plants_.push_back(draw_variation(base, rs, names, index, state, v));
      if (plant) plants_.back().plant = plant->with_arm(plants_.back().arm);
    }
  }
}

TrialResult Evaluator::evaluate_scenario(const io::Scenario& sc, io::RunResult* first_run) const {
  const auto t0 = std::chrono::steady_clock::now();
  TrialResult res;
  const int np = static_cast<int>(plants_.size());
  std::vector<Score> scores(np);
  const double cv = constraint_violation(sc, spec_);
  tbb::parallel_for(0, np, [&](int k) {
    try {
      const Plant& p = plants_[k];
      io::RunResult run = p.nominal ? app::run_scenario(sc)
                          : p.plant ? app::run_scenario(sc, *p.plant)
                                    : app::run_scenario(sc, *p.arm);
      scores[k] = score_run(sc, run, spec_, cv);
      if (k == 0 && first_run) *first_run = std::move(run);
    } catch (const std::exception& e) {  // a solver error: scored, never NaN
      scores[k].status = "diverged";
      scores[k].message = e.what();
      scores[k].f = 2.0 * kDivergedPenalty;
    }
  });
  for (int k = 0; k < np; ++k) {
    res.f_per_plant.push_back(scores[k].f);
    if (scores[k].f > scores[res.worst_plant].f) res.worst_plant = k;
  }
  res.worst = scores[res.worst_plant];
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

TrialResult Evaluator::evaluate(const Design& d) const {
  const auto t0 = std::chrono::steady_clock::now();
  try {
    return evaluate_scenario(with_design(base_, spec_, d));
  } catch (const std::exception& e) {
    TrialResult res;
    res.worst.status = "invalid";
    res.worst.message = e.what();
    res.worst.f = kInvalidPenalty;
    res.f_per_plant.assign(plants_.size(), kInvalidPenalty);
    res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return res;
  }
}

}  // namespace armctl::tuning

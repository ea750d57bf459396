#include "armctl/tuning/tuner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>

#include <fmt/format.h>
#include <tbb/task_arena.h>

#include "armctl/error.hpp"
#include "armctl/io/files.hpp"
#include "armctl/io/scenario.hpp"
#include "armctl/app/run.hpp"
#include "armctl/version.hpp"

namespace armctl::tuning {
namespace {

struct Record {
  Design design;
  TrialResult result;
};

std::string clock_text(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--";
  const long t = std::lround(s);
  return t >= 3600 ? fmt::format("{}:{:02}:{:02}", t / 3600, t / 60 % 60, t % 60)
                   : fmt::format("{:02}:{:02}", t / 60, t % 60);
}

std::string settle_text(double t) { return std::isfinite(t) ? fmt::format("{:.3f} s", t) : "never"; }

io::Json design_json(const Design& d) {
  io::Json j = io::Json::object();
  for (const auto& [name, vals] : d.values) j[name] = vals.size() == 1 ? io::Json(vals[0]) : io::Json(vals);
  return j;
}

std::string design_text(const Design& d) {
  std::string s;
  for (const auto& [name, vals] : d.values) {
    std::string v;
    for (double x : vals) v += (v.empty() ? "" : ", ") + format_value(x);
    s += fmt::format("{}{} = {}", s.empty() ? "" : ", ", name, vals.size() == 1 ? v : "[" + v + "]");
  }
  return s;
}

// The progress line and the best-so-far figures it shows (the optimiser serialises the callback).
class Progress {
 public:
  Progress(const OptimizerOptions& oo, const TuneOptions& opt) : oo_(oo), opt_(opt) {}

  void trial(const Score& s, double f, long done) {
    if (f < best_f_) {
      best_f_ = f;
      best_violation_ = s.status == "ok" ? s.violation : std::numeric_limits<double>::infinity();
      best_settle_ = s.feasible ? s.settling_time : std::numeric_limits<double>::infinity();
    }
    if (!opt_.progress) return;
    const double now = elapsed();
    if (opt_.tty) {
      if (now - last_print_ >= 0.2) {
        *opt_.progress << "\r\033[K" << line(done) << std::flush;
        last_print_ = now;
      }
    } else if (now - last_print_ >= 30.0) {
      *opt_.progress << line(done) << "\n" << std::flush;
      last_print_ = now;
    }
  }

  void finish(const OptimizerResult& res) {
    if (!opt_.progress) return;
    if (opt_.tty) *opt_.progress << "\r\033[K";
    *opt_.progress << line(static_cast<long>(res.trials.size())) << " (" << to_string(res.stop) << ")\n";
  }

 private:
  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start_).count();
  }
  std::string line(long done) const {
    const std::string evals = oo_.max_evals > 0 ? fmt::format("{}/{}", done, oo_.max_evals) : fmt::format("{}", done);
    const std::string viol = std::isfinite(best_violation_) ? fmt::format("{:.3e}", best_violation_) : "-";
    const double left = oo_.budget_s > 0 ? oo_.budget_s - elapsed() : std::nan("");
    return fmt::format("tune: {} evals | best violation {} | best settling {} | {} elapsed{}", evals,
                       viol, settle_text(best_settle_), clock_text(elapsed()),
                       oo_.budget_s > 0 ? ", " + clock_text(std::max(0.0, left)) + " left" : "");
  }

  const OptimizerOptions& oo_;
  const TuneOptions& opt_;
  double best_f_ = std::numeric_limits<double>::infinity(), best_violation_ = best_f_, best_settle_ = best_f_;
  const std::chrono::steady_clock::time_point t_start_ = std::chrono::steady_clock::now();
  double last_print_ = -1e9;
};

// Every trial's design and result, by id (filled from the optimiser's parallel evaluations).
struct Records {
  std::mutex mu;
  std::map<long, Record> by_id;
};

// The search itself: every trial evaluated on every plant, progress shown as it goes.
OptimizerResult search(const TuningSpec& spec, const Evaluator& ev, const OptimizerOptions& oo,
                       const TuneOptions& opt, Records& records) {
  Progress progress(oo, opt);
  const Objective objective = [&](const std::vector<double>& u, long id) {
    Record r{design_at(spec, u), {}};
    r.result = ev.evaluate(r.design);
    const double f = r.result.worst.f;
    std::lock_guard<std::mutex> lock(records.mu);
    records.by_id.emplace(id, std::move(r));
    return f;
  };
  const TrialCallback on_trial = [&](const Trial& t, long done) {
    const Score* s = nullptr;
    {
      std::lock_guard<std::mutex> lock(records.mu);
      s = &records.by_id.at(t.id).result.worst;
    }
    progress.trial(*s, t.f, done);
  };
  const OptimizerResult res = minimise(spec.dim, baseline_point(spec), objective, oo, on_trial);
  progress.finish(res);
  return res;
}

// tuned.yaml: the scenario with the best design written in, headed by where it came from.
void write_tuned_yaml(const std::string& path, const io::Scenario& sc, const TuningSpec& spec,
                      const OptimizerOptions& oo, const OptimizerResult& res, const Record& best_rec) {
  YAML::Emitter em;
  // Written next to the run's outputs: file references follow (a URDF named relative to the scenario).
  const std::string dir = std::filesystem::path(path).parent_path().string();
  em << io::rebase_file_references(apply_design(sc.source, spec, best_rec.design), sc.file, dir);
  const Score& bs = best_rec.result.worst;
  const std::string head = fmt::format(
      "# Tuned by armctl tune from {} (seed {}, {} trials, best trial {}).\n"
      "# Tuning verdict for this design: {}; violation {:.6g}.\n",
      sc.file, oo.seed, res.trials.size(), res.trials[res.best].id,
      bs.feasible ? "inside the envelope" : "outside the envelope", bs.violation);
  io::write_file_atomically(path, [&](std::ostream& out) { out << head << em.c_str() << "\n"; });
}

// One line: did the rerun of tuned.yaml stay inside the envelope, and if not, why.
std::string verdict_text(const Evaluator& ev, const TrialResult& check, const std::string& tuned_path) {
  const Score& w = check.worst;
  const std::string plant_note =
      ev.plants().size() > 1 ? fmt::format(" (worst of {} plants: {})", ev.plants().size(),
                                           ev.plants()[check.worst_plant].label)
                             : "";
  if (w.feasible)
    return fmt::format("feasible: rerun of {} stays inside the envelope{}; settling {}, max |e|/bound {:.3g}",
                       tuned_path, plant_note, settle_text(w.settling_time), w.max_error_ratio);
  if (w.status != "ok")
    return fmt::format("best infeasible: rerun of {} {}{}: {}", tuned_path, w.status, plant_note, w.message);
  return fmt::format(
      "best infeasible: rerun of {} leaves the envelope{}; remaining violation {:.4g} "
      "(envelope {:.4g} rad s, saturation {:.4g} s, constraints {:.4g})",
      tuned_path, plant_note, w.violation, w.violation_envelope, w.violation_saturation,
      w.violation_constraints);
}

// The human summary: the best trial, the rerun's summary and the per-joint envelope figures.
std::string summary_text(const OptimizerResult& res, const Record& best_rec, const io::Scenario& again,
                         const io::RunResult& run, const Score& w, bool reproduced) {
  const Trial& best = res.trials[res.best];
  std::string s = fmt::format("best trial {} of {} ({}, {:.1f} s wall): {}\n", best.id, res.trials.size(),
                              to_string(res.stop), res.wall_s, design_text(best_rec.design));
  s += app::human_summary(again, run);
  for (std::size_t i = 0; i < w.joints.size(); ++i)
    s += fmt::format("  joint {}: max |e| in envelope window {:.4e} rad, settling {}, peak |tau| {:.2f} / {:g} N m\n",
                     i + 1, w.joints[i].metrics.max_abs_e_after,
                     settle_text(w.joints[i].metrics.settling_time.value_or(
                         std::numeric_limits<double>::infinity())),
                     w.joints[i].metrics.peak_tau, again.tau_max(i));
  if (!reproduced)
    s += fmt::format("  note: the rerun scored f = {:.6g}, the trial f = {:.6g}\n", w.f,
                     best_rec.result.worst.f);
  return s;
}

io::Json free_json(const TuningSpec& spec) {
  io::Json freej = io::Json::array();
  for (const auto& p : spec.free)
    freej.push_back({{"name", p.name},
                     {"mode", enum_name(FreeParam::kModeNames, p.mode)},
                     {"min", p.lo},
                     {"max", p.hi},
                     {"log", std::vector<bool>(p.log.begin(), p.log.end())},
                     {"offset", p.offset}});
  return freej;
}

io::Json plants_json(const Evaluator& ev) {
  io::Json plants = io::Json::array();
  for (const auto& p : ev.plants()) {
    io::Json pj = {{"label", p.label}};
    if (!p.params.empty()) {
      pj["seed"] = p.seed;
      for (const auto& [name, v] : p.params) pj["params"][name] = v;
    }
    plants.push_back(pj);
  }
  return plants;
}

io::Json trials_json(const OptimizerResult& res, const Records& records, std::uint64_t seed) {
  io::Json trials = io::Json::array();
  for (const auto& t : res.trials) {
    const Record& r = records.by_id.at(t.id);
    io::Json tj = {{"id", t.id}, {"stage", t.stage}, {"round", t.round}};
    if (t.start >= 0) tj["start"] = t.start;
    tj["seed"] = seed;
    tj["u"] = t.u;
    tj["params"] = design_json(r.design);
    tj["f"] = t.f;
    tj["violation"] = r.result.worst.violation;
    tj["feasible"] = r.result.worst.feasible;
    tj["worst_plant"] = r.result.worst_plant;
    if (r.result.f_per_plant.size() > 1) tj["f_per_plant"] = r.result.f_per_plant;
    tj["metrics"] = score_json(r.result.worst);
    tj["wall_s"] = r.result.wall_s;
    trials.push_back(tj);
  }
  return trials;
}

// DIR/baseline/: the run of the baseline trial (the scenario's own design, clamped into the ranges),
// so the tuning view (`armctl plot DIR`) shows what the search started from beside verify/ without
// simulating again, and without the source scenario (which may have changed since). "" when written,
// else why not (no baseline trial, or it could not be run).
std::string write_baseline_run(const std::string& dir, const io::Scenario& sc, const TuningSpec& spec,
                               const Evaluator& ev, const OptimizerResult& res, const Records& records) {
  const auto t = std::find_if(res.trials.begin(), res.trials.end(),
                              [](const Trial& x) { return x.stage == "baseline"; });
  if (t == res.trials.end()) return "no baseline trial finished";
  try {
    const io::Scenario base = with_design(sc, spec, records.by_id.at(t->id).design);
    io::RunResult run;
    const TrialResult r = ev.evaluate_scenario(base, &run);
    if (run.log.rows() == 0) return "the baseline run " + r.worst.status + ": " + r.worst.message;
    io::write_run_dir(dir, base, run);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TuneOutcome tune(const io::Scenario& sc, const TuningSpec& spec, const TuneOptions& opt) {
  const Evaluator ev(sc, spec);
  OptimizerOptions oo = spec.optimizer;
  oo.stop = opt.interrupt;
  io::ensure_directory(opt.out_dir);
  const io::DirLock dir_lock(opt.out_dir);  // a second writer is refused while this one searches

  Records records;
  const OptimizerResult res = search(spec, ev, oo, opt, records);
  if (res.trials.empty())
    throw InputError(opt.out_dir, "no trial finished within the budget (--budget-s or tuning.optimizer.budget_s); "
                                  "give it more time");
  // The best design, written out as a plain scenario. tuned.yaml, verify/ and tune.json are one
  // unit: manifest.json is marked incomplete first and written last.
  io::begin_outputs(opt.out_dir);
  const Trial& best = res.trials[res.best];
  const Record& best_rec = records.by_id.at(best.id);
  const std::string tuned_path = opt.out_dir + "/tuned.yaml";
  write_tuned_yaml(tuned_path, sc, spec, oo, res, best_rec);

  // Verification: reload tuned.yaml and rerun it from scratch on every plant.
  const io::Scenario again = io::load_scenario(tuned_path);
  io::RunResult run;
  const TrialResult check = ev.evaluate_scenario(again, &run);
  io::write_run_dir(opt.out_dir + "/verify", again, run);
  const bool reproduced = check.worst.f == best_rec.result.worst.f;
  const std::string no_baseline = write_baseline_run(opt.out_dir + "/baseline", sc, spec, ev, res, records);

  TuneOutcome out;
  out.evaluations = static_cast<long>(res.trials.size());
  out.wall_s = res.wall_s;
  out.stop = res.stop;
  out.feasible = check.worst.feasible;
  out.verdict = verdict_text(ev, check, tuned_path);
  out.summary = summary_text(res, best_rec, again, run, check.worst, reproduced);

  io::Json j = io::Json::object();
  j["tool"] = "armctl tune";
  j["version"] = kVersion;
  j["git_revision"] = kGitRevision;
  j["scenario_file"] = sc.file;
  j["command"] = opt.command;
  j["seed"] = oo.seed;
  j["threads"] = oo.threads > 0 ? oo.threads : tbb::this_task_arena::max_concurrency();
  j["budget"] = {{"evals", oo.max_evals}, {"budget_s", oo.budget_s}};
  j["stop_reason"] = to_string(res.stop);
  j["wall_s"] = res.wall_s;
  j["evaluations"] = res.trials.size();
  j["tuning"] = spec.resolved;
  j["free"] = free_json(spec);
  j["plants"] = plants_json(ev);
  j["trials"] = trials_json(res, records, oo.seed);
  j["best"] = {{"id", best.id}, {"params", design_json(best_rec.design)}, {"f", best.f}};
  j["verification"] = {{"scenario", tuned_path},
                       {"reproduced_trial", reproduced},
                       {"worst_plant", check.worst_plant},
                       {"f_per_plant", check.f_per_plant},
                       {"score", score_json(check.worst)},
                       {"run", io::summary_json(again, run)["metrics"]}};
  if (no_baseline.empty()) j["baseline_run"] = "baseline";  // the run directory, relative to DIR
  else j["baseline_run_error"] = no_baseline;
  j["feasible"] = out.feasible;
  j["verdict"] = out.verdict;
  out.json = j;
  io::write_file_atomically(opt.out_dir + "/tune.json", [&](std::ostream& o) { o << j.dump(1) << '\n'; });
  io::write_manifest(opt.out_dir, {"tuned.yaml", "tune.json"});
  return out;
}

}  // namespace armctl::tuning

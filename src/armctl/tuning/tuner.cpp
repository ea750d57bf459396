#include "armctl/tuning/tuner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>

#include <fmt/format.h>
#include <tbb/task_arena.h>

#include "armctl/app/run.hpp"
#include "armctl/error.hpp"
#include "armctl/io/files.hpp"
#include "armctl/io/scenario.hpp"
#include "armctl/tuning/journal.hpp"
#include "armctl/version.hpp"

namespace armctl::tuning {
namespace {

struct Record {
  Design design;
  TrialResult result;
  bool replayed = false;  // answered from the journal, not simulated
};

std::string clock_text(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--";
  const long t = std::lround(s);
  return t >= 3600 ? fmt::format("{}:{:02}:{:02}", t / 3600, t / 60 % 60, t % 60)
                   : fmt::format("{:02}:{:02}", t / 60, t % 60);
}

std::string settle_text(double t) {
  return std::isfinite(t) ? fmt::format("{:.3f} s", t) : "never";
}

io::Json design_json(const Design& d) {
  io::Json j = io::Json::object();
  for (const auto& [name, vals] : d.values)
    j[name] = vals.size() == 1 ? io::Json(vals[0]) : io::Json(vals);
  return j;
}

std::string design_text(const Design& d) {
  std::string s;
  for (const auto& [name, vals] : d.values) {
    std::string v;
    for (double x : vals) v += (v.empty() ? "" : ", ") + format_value(x);
    s +=
        fmt::format("{}{} = {}", s.empty() ? "" : ", ", name, vals.size() == 1 ? v : "[" + v + "]");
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
    *opt_.progress << line(static_cast<long>(res.trials.size())) << " (" << to_string(res.stop)
                   << ")\n";
  }

 private:
  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start_).count();
  }
  std::string line(long done) const {
    const std::string evals =
        oo_.max_evals > 0 ? fmt::format("{}/{}", done, oo_.max_evals) : fmt::format("{}", done);
    const std::string viol =
        std::isfinite(best_violation_) ? fmt::format("{:.3e}", best_violation_) : "-";
    const double left = oo_.budget_s > 0 ? oo_.budget_s - elapsed() : std::nan("");
    return fmt::format("tune: {} evals | best violation {} | best settling {} | {} elapsed{}",
                       evals, viol, settle_text(best_settle_), clock_text(elapsed()),
                       oo_.budget_s > 0 ? ", " + clock_text(std::max(0.0, left)) + " left" : "");
  }

  const OptimizerOptions& oo_;
  const TuneOptions& opt_;
  double best_f_ = std::numeric_limits<double>::infinity(), best_violation_ = best_f_,
         best_settle_ = best_f_;
  const std::chrono::steady_clock::time_point t_start_ = std::chrono::steady_clock::now();
  double last_print_ = -1e9;
};

// Every trial's design and result, by id (filled from the optimiser's parallel evaluations).
struct Records {
  std::mutex mu;
  std::map<long, Record> by_id;
};

// The journal of this search: the results an earlier, interrupted search of the same problem
// recorded (by unit-box point; the objective's answers there, so the optimiser takes the same
// path), and the writer of this search's own trials.
struct Journal {
  std::string path;
  std::map<std::vector<double>, TrialResult> done;
  bool resumed = false;
  long journal_trials = 0;
  double spent_s = 0;  // wall time of the earlier searches
  std::vector<std::string> notes;
  std::optional<JournalWriter> writer;
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();

  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  void note(const TuneOptions& opt, const std::string& text) {
    notes.push_back(text);
    if (opt.progress) *opt.progress << "note: " << text << "\n" << std::flush;
  }
  // A journal that could not be written to the end (e.g. a full disk) is said once, after the search.
  void note_write_error(const TuneOptions& opt) {
    if (writer->error().empty()) return;
    note(opt, fmt::format("{}: {}; later trials are in tune.json only, and a --resume from it "
                          "simulates them again",
                          path, writer->error()));
  }
};

// A fresh search: a new journal holding only its header.
void start_journal(Journal& j, const io::Scenario& sc, const TuningSpec& spec,
                   const TuneOptions& opt) {
  std::error_code ec;
  if (std::filesystem::exists(std::filesystem::symlink_status(j.path, ec)))
    j.note(opt, j.path + " replaced by a new journal (--resume continues the search it recorded)");
  io::begin_outputs(opt.out_dir);  // the directory's old outputs no longer match its journal
  j.writer.emplace(j.path, journal_header(sc, spec, journal_key(sc, spec)));
}

// --resume: the journal's trials, if it was written for this problem; the time it already used
// comes off the time budget.
void resume_journal(Journal& j, const io::Scenario& sc, const TuningSpec& spec,
                    const TuneOptions& opt, OptimizerOptions& oo) {
  std::error_code ec;
  if (!std::filesystem::exists(std::filesystem::symlink_status(j.path, ec)))
    throw InputError(j.path, "missing: nothing to resume (run without --resume to start a search)");
  JournalContents c = read_journal(j.path);
  const std::string diff = key_difference(c.header["key"], journal_key(sc, spec));
  if (!diff.empty())
    throw InputError(j.path,
                     "written for another tuning problem: " + diff +
                         "; resume with the scenario, --set and --seed that wrote it, or start "
                         "afresh without --resume");
  if (c.header.value("git_revision", "") != kGitRevision ||
      c.header.value("version", "") != kVersion)
    j.note(opt,
           fmt::format("{} was written by armctl {} ({}), this is {} ({}): its trials keep the "
                       "results that build computed",
                       j.path, c.header.value("version", "?"), c.header.value("git_revision", "?"),
                       kVersion, kGitRevision));
  if (!c.dropped.empty()) j.note(opt, c.dropped);
  if (oo.budget_s > 0) {
    if (c.spent_s >= oo.budget_s)
      throw InputError(
          j.path,
          fmt::format("its searches already used {:.1f} s of the time budget of {:g} s "
                      "(--budget-s or tuning.optimizer.budget_s): give a larger budget to continue",
                      c.spent_s, oo.budget_s));
    oo.budget_s -= c.spent_s;
  }
  j.resumed = true;
  j.journal_trials = static_cast<long>(c.trials.size());
  j.spent_s = c.spent_s;
  for (auto& t : c.trials) j.done.emplace(std::move(t.trial.u), std::move(t.result));
  io::begin_outputs(opt.out_dir);
  const io::Json line = {{"resume",
                          {{"segment", c.segments},
                           {"journal_trials", j.journal_trials},
                           {"spent_s", c.spent_s},
                           {"evals", oo.max_evals},
                           {"budget_s", spec.optimizer.budget_s}}}};
  j.writer.emplace(j.path, c.valid_bytes, line);
}

// The search itself: every trial evaluated on every plant (or answered from the journal),
// appended to the journal as it finishes, progress shown as it goes.
OptimizerResult search(const TuningSpec& spec, const Evaluator& ev, const OptimizerOptions& oo,
                       const TuneOptions& opt, Records& records, Journal& journal) {
  Progress progress(oo, opt);
  const Objective objective = [&](const std::vector<double>& u, long id) {
    Record r{design_at(spec, u), {}};
    const auto hit = journal.done.find(u);
    r.replayed = hit != journal.done.end();
    r.result = r.replayed ? hit->second : ev.evaluate(r.design);
    const double f = r.result.worst.f;
    std::lock_guard<std::mutex> lock(records.mu);
    records.by_id.emplace(id, std::move(r));
    return f;
  };
  // Serialised by the optimiser: one journal line at a time, in order of completion.
  const TrialCallback on_trial = [&](const Trial& t, long done) {
    const Record* r = nullptr;
    {
      std::lock_guard<std::mutex> lock(records.mu);
      r = &records.by_id.at(t.id);
    }
    if (!r->replayed)
      journal.writer->append(journal_line(t, design_json(r->design), r->result, journal.elapsed()));
    progress.trial(r->result.worst, t.f, done);
  };
  const OptimizerResult res = minimise(spec.dim, baseline_point(spec), objective, oo, on_trial);
  progress.finish(res);
  return res;
}

// tuned.yaml: the scenario with the best design written in, headed by where it came from.
void write_tuned_yaml(const std::string& path, const io::Scenario& sc, const TuningSpec& spec,
                      const OptimizerOptions& oo, const OptimizerResult& res,
                      const Record& best_rec) {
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
std::string verdict_text(const Evaluator& ev, const TrialResult& check,
                         const std::string& tuned_path) {
  const Score& w = check.worst;
  const std::string plant_note = ev.plants().size() > 1
                                     ? fmt::format(" (worst of {} plants: {})", ev.plants().size(),
                                                   ev.plants()[check.worst_plant].label)
                                     : "";
  if (w.feasible)
    return fmt::format(
        "feasible: rerun of {} stays inside the envelope{}; settling {}, max |e|/bound {:.3g}",
        tuned_path, plant_note, settle_text(w.settling_time), w.max_error_ratio);
  if (w.status != "ok")
    return fmt::format("best infeasible: rerun of {} {}{}: {}", tuned_path, w.status, plant_note,
                       w.message);
  return fmt::format(
      "best infeasible: rerun of {} leaves the envelope{}; remaining violation {:.4g} "
      "(envelope {:.4g} rad s, saturation {:.4g} s, constraints {:.4g})",
      tuned_path, plant_note, w.violation, w.violation_envelope, w.violation_saturation,
      w.violation_constraints);
}

// The human summary: the best trial, the rerun's summary and the per-joint envelope figures.
std::string summary_text(const OptimizerResult& res, const Record& best_rec,
                         const io::Scenario& again, const io::RunResult& run, const Score& w,
                         bool reproduced) {
  const Trial& best = res.trials[res.best];
  std::string s =
      fmt::format("best trial {} of {} ({}, {:.1f} s wall): {}\n", best.id, res.trials.size(),
                  to_string(res.stop), res.wall_s, design_text(best_rec.design));
  s += app::human_summary(again, run);
  for (std::size_t i = 0; i < w.joints.size(); ++i)
    s += fmt::format(
        "  joint {}: max |e| in envelope window {:.4e} rad, settling {}, peak |tau| {:.2f} / {:g} "
        "N m\n",
        i + 1, w.joints[i].metrics.max_abs_e_after,
        settle_text(
            w.joints[i].metrics.settling_time.value_or(std::numeric_limits<double>::infinity())),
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

// tune.json's record of the journal.
io::Json journal_json(const Journal& j, long replayed) {
  io::Json o = {{"file", kJournalFile}, {"resumed", j.resumed}};
  if (j.resumed) {
    o["journal_trials"] = j.journal_trials;
    o["replayed"] = replayed;
    o["spent_s"] = j.spent_s;
  }
  if (!j.writer->error().empty()) o["write_error"] = j.writer->error();
  return o;
}

// No trial finished: a time budget too short (bad input), or a signal before the first one ended.
TuneOutcome nothing_finished(const OptimizerResult& res, const Journal& journal,
                             const TuneOptions& opt) {
  if (res.stop != StopReason::interrupted)
    throw InputError(
        opt.out_dir,
        "no trial finished within the budget (--budget-s or tuning.optimizer.budget_s); "
        "give it more time");
  TuneOutcome out;
  out.stop = res.stop;
  out.verdict = "interrupted before the first trial finished";
  out.summary =
      "interrupted before the first trial finished: nothing written but " + journal.path + "\n";
  return out;
}

// DIR/baseline/: the run of the baseline trial (the scenario's own design, clamped into the ranges),
// so the tuning view (`armctl plot DIR`) shows what the search started from beside verify/ without
// simulating again, and without the source scenario (which may have changed since). "" when written,
// else why not (no baseline trial, or it could not be run).
std::string write_baseline_run(const std::string& dir, const io::Scenario& sc,
                               const TuningSpec& spec, const Evaluator& ev,
                               const OptimizerResult& res, const Records& records) {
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

// The verification rerun of tuned.yaml, and what tune.json says of it.
struct TuneVerification {
  const std::string& tuned_path;
  const io::Scenario& again;
  const io::RunResult& run;
  const TrialResult& check;
  bool reproduced;
  const std::string& no_baseline;
  const std::string& verdict;
};

// tune.json: the search's settings, every trial, the best design and its verification rerun.
io::Json tune_json(const io::Scenario& sc, const TuningSpec& spec, const TuneOptions& opt,
                   const OptimizerOptions& oo, const Evaluator& ev, const OptimizerResult& res,
                   const Records& records, const Journal& journal, long replayed,
                   const TuneVerification& v) {
  const Trial& best = res.trials[res.best];
  const Record& best_rec = records.by_id.at(best.id);
  io::Json j = io::Json::object();
  j["tool"] = "armctl tune";
  j["version"] = kVersion;
  j["git_revision"] = kGitRevision;
  j["scenario_file"] = sc.file;
  j["command"] = opt.command;
  j["seed"] = oo.seed;
  j["threads"] = oo.threads > 0 ? oo.threads : tbb::this_task_arena::max_concurrency();
  j["budget"] = {{"evals", oo.max_evals}, {"budget_s", spec.optimizer.budget_s}};
  j["stop_reason"] = to_string(res.stop);
  j["wall_s"] = res.wall_s;
  j["evaluations"] = res.trials.size();
  j["tuning"] = spec.resolved;
  j["free"] = free_json(spec);
  j["plants"] = plants_json(ev);
  j["journal"] = journal_json(journal, replayed);
  j["trials"] = trials_json(res, records, oo.seed);
  j["best"] = {{"id", best.id}, {"params", design_json(best_rec.design)}, {"f", best.f}};
  j["verification"] = {
      {"scenario", v.tuned_path},           {"reproduced_trial", v.reproduced},
      {"worst_plant", v.check.worst_plant}, {"f_per_plant", v.check.f_per_plant},
      {"score", score_json(v.check.worst)}, {"run", io::summary_json(v.again, v.run)["metrics"]}};
  if (v.no_baseline.empty())
    j["baseline_run"] = "baseline";  // the run directory, relative to DIR
  else
    j["baseline_run_error"] = v.no_baseline;
  j["feasible"] = v.check.worst.feasible;
  j["verdict"] = v.verdict;
  return j;
}

}  // namespace

TuneOutcome tune(const io::Scenario& sc, const TuningSpec& spec, const TuneOptions& opt) {
  const Evaluator ev(sc, spec);
  OptimizerOptions oo = spec.optimizer;
  oo.stop = opt.interrupt;
  io::ensure_directory(opt.out_dir);
  const io::DirLock dir_lock(opt.out_dir);  // a second writer is refused while this one searches

  Journal journal;
  journal.path = opt.out_dir + "/" + kJournalFile;
  if (opt.resume)
    resume_journal(journal, sc, spec, opt, oo);
  else
    start_journal(journal, sc, spec, opt);
  journal.t0 = std::chrono::steady_clock::now();
  Records records;
  const OptimizerResult res = search(spec, ev, oo, opt, records, journal);
  journal.note_write_error(opt);
  if (res.trials.empty()) return nothing_finished(res, journal, opt);
  long replayed = 0;
  for (const auto& t : res.trials) replayed += records.by_id.at(t.id).replayed ? 1 : 0;
  // The best design, written out as a plain scenario. tuned.yaml, verify/, tune.json and the
  // journal are one unit: manifest.json was marked incomplete before the journal changed and is
  // written last.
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
  const std::string no_baseline =
      write_baseline_run(opt.out_dir + "/baseline", sc, spec, ev, res, records);

  TuneOutcome out;
  out.evaluations = static_cast<long>(res.trials.size());
  out.replayed = replayed;
  out.wall_s = res.wall_s;
  out.stop = res.stop;
  out.feasible = check.worst.feasible;
  out.verdict = verdict_text(ev, check, tuned_path);
  out.summary = summary_text(res, best_rec, again, run, check.worst, reproduced);
  if (journal.resumed)
    out.summary +=
        fmt::format("  resumed: {} trials answered from {} ({} recorded, {:.1f} s spent before)\n",
                    replayed, journal.path, journal.journal_trials, journal.spent_s);
  for (const auto& n : journal.notes) out.summary += "  note: " + n + "\n";

  out.json = tune_json(sc, spec, opt, oo, ev, res, records, journal, replayed,
                       {tuned_path, again, run, check, reproduced, no_baseline, out.verdict});
  io::write_file_atomically(opt.out_dir + "/tune.json",
                            [&](std::ostream& o) { o << out.json.dump(1) << '\n'; });
  io::write_manifest(opt.out_dir, {"tuned.yaml", "tune.json", kJournalFile});
  return out;
}

}  // namespace armctl::tuning

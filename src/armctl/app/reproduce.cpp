#include "armctl/app/reproduce.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <ctime>
#include <exception>
#include <filesystem>
#include <mutex>
#include <optional>
#include <ostream>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "armctl/analysis/metrics.hpp"
#include "armctl/app/claims.hpp"
#include "armctl/app/figure_queue.hpp"
#include "armctl/app/mismatch.hpp"
#include "armctl/error.hpp"
#include "armctl/io/enum_names.hpp"
#include "armctl/io/files.hpp"
#include "armctl/io/gnuplot.hpp"
#include "armctl/names.hpp"
#include "armctl/version.hpp"

namespace armctl::app {

namespace fs = std::filesystem;

const ReproRun* Reproduction::find(const std::string& file) const {
  for (const auto& r : runs)
    if (r.spec.file == file && r.ran()) return &r;
  return nullptr;
}

std::string shown_path(const std::string& p) {
  const std::string rel = fs::proximate(p).generic_string();
  return rel.rfind("..", 0) == 0 ? fs::absolute(p).lexically_normal().generic_string() : rel;
}

std::string run_command(const ReproRun& r) {
  std::string c = "armctl run " + shown_path(r.path);
  for (const auto& o : r.overrides) c += " --set " + o;
  return c;
}

namespace {

std::string out_path(const ReproduceOptions& o, const std::string& rel) {
  return (fs::path(o.out_dir) / rel).string();
}

// Before any run: say at once that figures cannot be made.
void require_gnuplot() {
  try {
    io::find_gnuplot();
  } catch (const InputError& e) {
    throw InputError(e.where(), std::string(e.what()).substr(e.where().size() + 2) +
                                    "; or skip the figures with --no-figures");
  }
}

// Quick mode shortens a run: the claims need t > 6 s, the figures do not need 1 ms rows.
std::vector<std::string> quick_overrides(const ReproduceOptions& o, const std::string& path) {
  std::vector<std::string> out;
  const io::Scenario full = io::load_scenario(path);
  if (full.simulation.duration > o.quick_duration)
    out.push_back(fmt::format("simulation.duration={:g}", o.quick_duration));
  if (full.simulation.log_dt < o.quick_log_dt)  // sampled mode too: it logs every k-th sample
    out.push_back(fmt::format("simulation.log_dt={:g}", o.quick_log_dt));
  return out;
}

// Finds and loads one scenario of the list; false (with r.skipped set) when it is skipped.
std::string arms_dir(const ReproduceOptions& o) {
  return o.arms_dir.empty() ? o.scenarios_dir : o.arms_dir;
}

bool load_run(const ReproduceOptions& o, ReproRun& r) {
  r.path = (fs::path(r.spec.arm.empty() ? o.scenarios_dir : arms_dir(o)) / r.spec.file).string();
  r.present = fs::exists(r.path);
  if (!r.present) {
    if (r.spec.required) throw InputError(r.path, "missing: the reproduction needs it");
    r.skipped = "not present in " + shown_path(fs::path(r.path).parent_path().string()) + " (" +
                r.spec.if_absent + ")";
    return false;
  }
  try {
    if (o.quick) r.overrides = quick_overrides(o, r.path);
    r.scenario = io::load_scenario(r.path, r.overrides);
  } catch (const InputError& e) {
    if (r.spec.required) throw;
    r.skipped = std::string("could not be loaded: ") + e.what();
    return false;
  }
  return true;
}

// The paper's figure numbers of a run's figures (ReproScenario::PaperFigures); plot_run's own
// numbers are the case study's.
void assign_paper_figures(ReproScenario::PaperFigures which, std::vector<Figure>& figs) {
  using P = ReproScenario::PaperFigures;
  for (auto& f : figs) {
    if (which == P::none) f.paper_ref.clear();
    if (which != P::comparison) continue;
    const bool errors_or_torques = f.id == "errors" || f.id.rfind("torque", 0) == 0;
    f.paper_ref = errors_or_torques ? "Fig. 9" : f.id == "theta_hat" ? "Fig. 10" : "";
  }
}

// Runs a loaded scenario and writes its run directory; false when it logged nothing.
bool run_and_write(const ReproduceOptions& o, ReproRun& r) {
  std::ostream* log = o.progress;
  if (log) *log << "run  " << run_command(r) << "\n" << std::flush;
  try {
    r.result = run_scenario(*r.scenario, o.stop);
  } catch (const Interrupted& e) {
    throw Interrupted(std::string(e.what()) + " in the run of " + r.spec.file);
  } catch (const NumericalFailure& e) {
    r.result.log.status = simulation::Status::diverged;
    r.result.log.message = e.what();
  }
  if (r.result.log.rows() == 0) {
    r.skipped = "the run produced no log (" + r.result.log.message + ")";
    return false;
  }
  // An arm's runs are named by their file (unique; scenario names of arm files may repeat).
  const std::string name =
      r.spec.arm.empty() ? r.scenario->name : fs::path(r.spec.file).stem().string();
  r.run_dir = "runs/" + name;
  r.figure_dir = o.figures ? "figures/" + name : "";
  io::write_run_dir(out_path(o, r.run_dir), *r.scenario, r.result);
  if (log) *log << "     " << human_summary(*r.scenario, r.result);
  return true;
}

// One gnuplot process per drawing: the queue's workers are the processes at once.
FigureOptions queued_figure_options(const ReproduceOptions& o) {
  FigureOptions fo;
  fo.format = o.format;
  fo.jobs = 1;
  fo.stop = o.stop;
  return fo;
}

// The drawings handed to the queue, in order: which run's figures (or which comparison) each is.
struct Drawings {
  enum class Kind { run, compare, compare_all, arm };
  struct Item {
    Kind kind;
    std::size_t index;  // rep.runs for a run; the arm's name's place in `arms` for an arm
    std::size_t ticket;
  };
  std::vector<Item> items;
  std::size_t taken = 0;
  std::vector<std::string> arms;
};

std::size_t submit_run_figures(const ReproduceOptions& o, const ReproRun& r, FigureQueue& q) {
  return q.submit(
      [run_dir = out_path(o, r.run_dir), fig_dir = out_path(o, r.figure_dir),
       fo = queued_figure_options(o)] { return plot_run(load_run_dir(run_dir), fig_dir, fo); });
}

// Stores one drawing's figures where the report looks for them.
void store_figures(Reproduction& rep, const Drawings& d, const Drawings::Item& it,
                   std::vector<Figure> figs) {
  using K = Drawings::Kind;
  switch (it.kind) {
    case K::run: {
      ReproRun& r = rep.runs[it.index];
      r.figures = std::move(figs);
      assign_paper_figures(r.spec.paper_figures, r.figures);
      if (rep.options.progress)
        *rep.options.progress << "     " << r.figures.size()
                              << (r.figures.size() == 1 ? " figure in " : " figures in ")
                              << shown_path(out_path(rep.options, r.figure_dir)) << "\n";
      return;
    }
    case K::compare: rep.compare_figures = std::move(figs); return;
    case K::compare_all:
    case K::arm:
      // The paper's Fig. 9 is its controller against its comparison: not the grid with the tuned
      // runs, nor an arm the paper does not have.
      for (auto& f : figs) f.paper_ref.clear();
      if (it.kind == K::compare_all)
        rep.compare_all_figures = std::move(figs);
      else if (!figs.empty())
        rep.arm_compare_figures.push_back({d.arms[it.index], std::move(figs)});
      return;
  }
}

// Takes the drawings back in order, up to the first one not drawn yet (all of them when `wait`):
// a drawing's error is raised here, the earliest one's first, as when each was drawn in turn.
void take_figures(Reproduction& rep, FigureQueue& q, Drawings& d, bool wait) {
  for (; d.taken < d.items.size(); ++d.taken) {
    const Drawings::Item& it = d.items[d.taken];
    if (!wait && !q.ready(it.ticket)) return;
    store_figures(rep, d, it, q.take(it.ticket));
  }
}

// One scenario loaded, simulated and its run directory written (by a worker thread), with the
// progress lines it would have printed; `ran`: it has a run directory whose figures are drawn.
struct Simulated {
  ReproRun run;
  std::string progress;
  bool ran = false;
};

Simulated simulate(const ReproduceOptions& o, const ReproScenario& spec) {
  Simulated s;
  s.run.spec = spec;
  std::ostringstream lines;
  ReproduceOptions local = o;  // the lines are printed when the run is taken back, in order
  local.progress = o.progress ? &lines : nullptr;
  if (!load_run(local, s.run)) {
    if (o.progress) lines << "skip " << spec.file << ": " << s.run.skipped << "\n";
  } else {
    s.ran = run_and_write(local, s.run);
  }
  s.progress = lines.str();
  return s;
}

unsigned simulation_jobs(int requested) {
  if (requested > 0) return static_cast<unsigned>(requested);
  return std::clamp(std::thread::hardware_concurrency(), 1u, 2u);
}

// The scenarios of the list simulated by `jobs` worker threads, each taking the next scenario of
// the list when it is free (a long run does not hold the others back); the owner waits for them by
// index. After a scenario failed, or halt(), no further scenario is started.
class Simulations {
 public:
  Simulations(const ReproduceOptions& o, const std::vector<ReproScenario>& specs, std::size_t jobs)
      : o_(o), specs_(specs), done_(specs.size()), errors_(specs.size()) {
    for (std::size_t k = 0; k < std::min(jobs, specs.size()); ++k)
      workers_.emplace_back([this] { work(); });
  }
  ~Simulations() { halt(); }  // the workers finish the runs they started and are joined
  Simulations(const Simulations&) = delete;
  Simulations& operator=(const Simulations&) = delete;
  void halt() { halt_ = true; }
  // Waits until scenario k is finished, or another one not yet seen (returned in `fresh`).
  // True when k is finished.
  bool wait(std::size_t k, std::vector<std::size_t>& fresh) {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return finished(k) || !unseen_.empty(); });
    fresh.swap(unseen_);
    unseen_.clear();
    return finished(k);
  }
  // The finished scenario k; rethrows its error.
  Simulated& result(std::size_t k) {
    if (errors_[k]) std::rethrow_exception(errors_[k]);
    return *done_[k];
  }
  const Simulated* peek(std::size_t k) const { return done_[k] ? &*done_[k] : nullptr; }

 private:
  bool finished(std::size_t k) const { return done_[k] || errors_[k]; }
  void work() {
    for (;;) {
      const std::size_t k = next_++;
      if (k >= specs_.size() || halt_) return;
      std::optional<Simulated> s;
      std::exception_ptr error;
      try {
        s = simulate(o_, specs_[k]);
      } catch (...) {
        error = std::current_exception();
        halt_ = true;
      }
      const std::lock_guard lock(mutex_);
      done_[k] = std::move(s);
      errors_[k] = error;
      unseen_.push_back(k);
      changed_.notify_all();
    }
  }
  const ReproduceOptions& o_;
  const std::vector<ReproScenario>& specs_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<std::optional<Simulated>> done_;  // by index, set under mutex_
  std::vector<std::exception_ptr> errors_;
  std::vector<std::size_t> unseen_;  // finished since the owner last looked
  std::atomic<std::size_t> next_{0};
  std::atomic<bool> halt_{false};
  std::vector<std::jthread> workers_;  // last: joined first
};

// Simulates the scenarios, up to simulation_jobs at once, and takes each back in the list's order:
// its progress printed and its run stored. Each run's figures are handed to the queue (when there
// is one) as soon as its run directory is written, even ahead of an earlier run still simulating,
// but taken back in the list's order. An error (or Ctrl-C) is raised for the first scenario in
// order that has one, after the runs already started have finished (their run directories stay,
// complete); no run starts after a scenario or a drawing failed (take_figures raises the latter).
void run_scenarios(Reproduction& rep, const std::vector<ReproScenario>& specs, FigureQueue* q,
                   Drawings& d) {
  const ReproduceOptions& o = rep.options;
  Simulations sims(o, specs, simulation_jobs(o.simulation_jobs));
  std::vector<std::optional<std::size_t>> tickets(specs.size());
  std::vector<std::size_t> fresh;
  for (std::size_t k = 0; k < specs.size(); ++k) {
    if (q && q->failed()) return sims.halt();
    if (o.stop && *o.stop) {
      sims.halt();
      throw Interrupted("interrupted before the run of " + specs[k].file);
    }
    for (bool ready = false; !ready;) {
      ready = sims.wait(k, fresh);
      for (std::size_t j : fresh)  // a run directory written: its figures can be drawn
        if (const Simulated* s = sims.peek(j); s && s->ran && q && !(q->failed()))
          tickets[j] = submit_run_figures(o, s->run, *q);
    }
    Simulated& s = sims.result(k);
    if (o.progress) *o.progress << s.progress << std::flush;
    if (tickets[k]) d.items.push_back({Drawings::Kind::run, rep.runs.size(), *tickets[k]});
    rep.runs.push_back(std::move(s.run));
    if (q) take_figures(rep, *q, d, false);
  }
}

// The runs' figures compared, in out/figures/<dir>, drawn by the queue; none for fewer than two.
void compare_runs(const Reproduction& rep, const std::vector<const ReproRun*>& runs,
                  const std::string& dir, Drawings::Kind kind, std::size_t index, FigureQueue& q,
                  Drawings& d) {
  if (runs.size() < 2) return;
  std::vector<std::string> run_dirs;
  for (const auto* r : runs) run_dirs.push_back(out_path(rep.options, r->run_dir));
  const std::size_t ticket = q.submit([run_dirs, fig_dir = out_path(rep.options, "figures/" + dir),
                                       fo = queued_figure_options(rep.options)] {
    std::vector<RunData> data;
    for (const auto& r : run_dirs) data.push_back(load_run_dir(r));
    return plot_compare(data, fig_dir, fo);
  });
  d.items.push_back({kind, index, ticket});
}

// The paper's Fig. 9 compares its controller with one other: the proposed run from the comparison's
// initial state (else paper.yaml) against the comparison controllers (compare/, overlaid), and
// every proposed and comparison run of the 2-link arm in compare-all/ (small multiples).
void compare_figures(Reproduction& rep, FigureQueue& q, Drawings& d) {
  using K = Drawings::Kind;
  std::vector<const ReproRun*> all, comparisons;
  for (const auto& r : rep.runs)  // the paper's figures compare controllers, not plants
    if (r.ran() && r.spec.arm.empty() &&
        (r.spec.role == "proposed" || r.spec.role == "comparison")) {
      all.push_back(&r);
      if (r.spec.role == "comparison") comparisons.push_back(&r);
    }
  if (!comparisons.empty()) {
    bool same_start = false;
    if (const ReproRun* prop = proposed_for(rep, *comparisons.front(), same_start)) {
      comparisons.insert(comparisons.begin(), prop);
      compare_runs(rep, comparisons, "compare", K::compare, 0, q, d);
    }
  }
  if (all.size() > comparisons.size())
    compare_runs(rep, all, "compare-all", K::compare_all, 0, q, d);
  d.arms = reproduction_arms();
  for (std::size_t a = 0; a < d.arms.size(); ++a) {
    std::vector<const ReproRun*> runs;
    for (const auto& r : rep.runs)  // the arm's controllers, not its plant variants
      if (r.ran() && r.spec.arm == d.arms[a] &&
          (r.spec.role == "proposed" || r.spec.role == "comparison"))
        runs.push_back(&r);
    compare_runs(rep, runs, "compare-" + d.arms[a], K::arm, a, q, d);
  }
}

// --arms: every arm file must be there before anything runs (nothing half-written).
void require_arm_files(const ReproduceOptions& o) {
  for (const auto& spec : arm_scenarios()) {
    const fs::path p = fs::path(arms_dir(o)) / spec.file;
    if (!fs::exists(p))
      throw InputError(p.string(), "missing: `armctl reproduce --arms` runs " + spec.what +
                                       " from it (give the directory with --arms-scenarios DIR)");
  }
}

}  // namespace

Reproduction reproduce(const ReproduceOptions& o) {
  Reproduction rep;
  rep.options = o;
  if (!fs::is_directory(o.scenarios_dir))
    throw InputError(o.scenarios_dir, "scenarios directory not found (give --scenarios DIR)");
  if (o.figures) require_gnuplot();
  if (o.arms) require_arm_files(o);
  io::ensure_directory(o.out_dir);
  std::vector<ReproScenario> specs = reproduction_scenarios();
  if (o.arms) {
    for (auto& s : arm_scenarios()) specs.push_back(std::move(s));
    for (const auto& s : arm_plant_scenarios()) specs.push_back(s);
  }
  // Each run's figures are drawn (gnuplot, child processes) while the next scenario simulates.
  std::optional<FigureQueue> queue;
  if (o.figures) {
    io::ensure_directory(out_path(o, "figures"));
    queue.emplace(figure_workers(o.figure_jobs));
  }
  FigureQueue* q = queue ? &*queue : nullptr;
  Drawings drawings;
  try {
    run_scenarios(rep, specs, q, drawings);
  } catch (...) {  // an earlier run's figure error first, as when each was drawn in turn
    if (q) take_figures(rep, *q, drawings, true);
    throw;
  }
  if (q) {
    take_figures(rep, *q, drawings, true);
    compare_figures(rep, *q, drawings);
    take_figures(rep, *q, drawings, true);
  }
  if (o.stop && *o.stop) throw Interrupted("interrupted before the report");
  rep.claims = evaluate_claims(rep);
  rep.report_path = out_path(o, "report.md");
  const std::string text = report_markdown(rep);
  io::write_file_atomically(rep.report_path, [&](std::ostream& os) { os << text; });
  rep.html_path = out_path(o, "report.html");
  const std::string html = report_html(rep);
  io::write_file_atomically(rep.html_path, [&](std::ostream& os) { os << html; });
  return rep;
}

namespace {

std::string md(std::string s) {  // a markdown table cell
  std::string out;
  for (char ch : s) {
    if (ch == '|')
      out += "\\|";
    else if (ch == '\n')
      out += ' ';
    else
      out += ch;
  }
  return out;
}

std::string deg_list(const Vec& q) {
  return per_joint(
      static_cast<int>(q.size()), [&](int i) { return fmt::format("{:.4g}", q[i] * 180 / M_PI); },
      ", ");
}

std::string now_utc() {
  const std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", std::gmtime(&t));
  return buf;
}

std::string report_head(const ReproduceOptions& o) {
  std::string s =
      "# Reproduction report: adaptive output-feedback tracking with bounded torque\n\n";
  s += fmt::format(
      "Made by `armctl reproduce{}{}` (armctl {}, revision {}) on {}, from the scenarios in "
      "`{}`{}.\n\n",
      o.quick ? " --quick" : "", o.arms ? " --arms" : "", kVersion, kGitRevision, now_utc(),
      shown_path(o.scenarios_dir),
      o.arms && !o.arms_dir.empty() ? " and the arm scenarios in `" + shown_path(o.arms_dir) + "`"
                                    : "");
  if (o.quick)
    s += fmt::format(
        "**Quick mode**: runs cut to {:g} s and logged every {:g} s (continuous mode). Verdicts "
        "marked *(quick)* come from these short runs; `armctl reproduce` makes the full 20 s "
        "runs.\n\n",
        o.quick_duration, o.quick_log_dt);
  return s;
}

std::string scenario_row(const ReproRun& r) {
  const auto& sc = *r.scenario;
  const auto& m = r.result.metrics;
  std::string status = simulation::to_string(r.result.log.status);
  if (r.result.log.status != simulation::Status::ok)
    status += fmt::format(" at t = {:.3g} s", r.result.log.t_failure);
  const std::string settling = per_joint(static_cast<int>(m.joints.size()), [&](int i) {
    const auto& t = m.joints[i].settling_time;
    return t ? fmt::format("{:.2f} s", *t) : std::string("never");
  });
  return fmt::format(
      "| {} | `{}` | {}: {} | {} | {} | {}, {:g} s | {} | {} | {} | {:.3g} |\n", sc.name,
      shown_path(r.path), r.spec.role, md(r.spec.what), sc.controller->type(),
      deg_list(sc.initial.q), io::to_string(sc.simulation.mode), sc.simulation.duration, status,
      per_joint(static_cast<int>(m.joints.size()),
                [&](int i) { return fmt::format("{:.3g}", m.joints[i].max_abs_e_after); }),
      settling, r.result.stats.wall_s);
}

std::string scenarios_section(const Reproduction& rep) {
  std::string s = "## Scenarios\n\n";
  s += "| scenario | file | role | controller | q(0) [deg] | mode, duration | status | max \\|e\\| "
       "after settle_after [rad] | settling | wall [s] |\n";
  s += "|---|---|---|---|---|---|---|---|---|---|\n";
  std::string skipped;
  for (const auto& r : rep.runs) {
    if (r.ran())
      s += scenario_row(r);
    else
      skipped += "- `" + r.spec.file + "` (" + r.spec.what + "): " + r.skipped + "\n";
  }
  if (!skipped.empty()) s += "\nNot run:\n\n" + skipped;
  s += "\nEach run directory (`runs/<scenario>/`) holds `log.csv` and `summary.json`.\n\n";
  return s;
}

std::string claims_section(const Reproduction& rep) {
  std::string s = "## Claims\n\n";
  s += "| # | claim of the paper | judged on | paper | measured | verdict | why / caveat | "
       "reproduce with |\n";
  s += "|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : rep.claims) {
    std::string v = std::string("**") + to_string(c.verdict) + "**";
    if (c.quick && c.verdict != Verdict::not_evaluated) v += " *(quick)*";
    s += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", c.id, md(c.claim),
                     md(c.scenario), md(c.paper_value), md(c.measured), v, md(c.why),
                     c.command.empty() ? "" : "`" + md(c.command) + "`");
  }
  s += "\nVerdicts: *holds* = our run meets the paper's stated value; *does not hold* = it does "
       "not; "
       "*not evaluated* = the run or the tool needed is missing (the caveat says which). The "
       "paper's values "
       "are from its Section 7 and Conclusion; settling uses each scenario's `settle_band`.\n\n";
  return s;
}

std::string number_list(const std::vector<double>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += fmt::format("{}{:.4g}", i ? ", " : "", v[i]);
  return v.empty() ? "-" : s;
}

// The worst joint's saturated fraction before and after the change.
std::string saturation_cell(const MismatchResult& m) {
  double before = 0, after = 0;
  for (const auto& j : m.joints)
    before = std::max(before, j.saturated_before), after = std::max(after, j.saturated_after);
  return fmt::format("{:.1f} % / {:.1f} %", 100 * before, 100 * after);
}

// A parameter vector in a table cell: its values when short, else only how many.
std::string theta_cell(const std::vector<double>& v) {
  return v.size() <= 10 ? number_list(v) : fmt::format("({} values)", v.size());
}

// ||theta_plant - theta_hat|| (the metrics' param_error), "-" when either is unknown.
std::string theta_distance(const std::vector<double>& plant, const std::vector<double>& hat) {
  if (plant.empty() || plant.size() != hat.size()) return "-";
  using Map = Eigen::Map<const Eigen::VectorXd>;
  const auto n = static_cast<Eigen::Index>(plant.size());
  return fmt::format("{:.3g}", (Map(plant.data(), n) - Map(hat.data(), n)).norm());
}

std::string seconds_or_never(const std::optional<double>& t) {
  return t ? fmt::format("{:.2f} s", *t) : std::string("not by the end");
}

// The mismatch runs: what the change of the plant did, joint by joint (app/mismatch.hpp).
std::string mismatch_section(const Reproduction& rep) {
  std::string rows;
  for (const auto& r : rep.runs) {
    if (!r.ran()) continue;
    const auto m = measure_mismatch(*r.scenario, r.result.log);
    if (!m) continue;
    const int n = static_cast<int>(m->joints.size());
    rows += fmt::format(
        "| {} | {} | {:g} s | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.3g} |\n",
        r.scenario->name, md(r.spec.what), m->t_change,
        per_joint(n, [&](int i) { return fmt::format("{:.3g}", m->joints[i].error_before); }),
        per_joint(n, [&](int i) { return fmt::format("{:.3g}", m->joints[i].peak_after); }),
        per_joint(n, [&](int i) { return fmt::format("{:.3g}", m->joints[i].error_end); }),
        per_joint(n, [&](int i) { return seconds_or_never(m->joints[i].reconverged); }),
        per_joint(n, [&](int i) { return seconds_or_never(m->joints[i].recovered); }),
        saturation_cell(*m), theta_cell(m->theta_hat_end), theta_cell(m->theta_plant),
        theta_distance(m->theta_plant, m->theta_hat_before) + " / " +
            theta_distance(m->theta_plant, m->theta_hat_end),
        r.result.stats.wall_s);
  }
  if (rows.empty()) return "";
  std::string s = "## Model mismatch\n\n";
  s += "The plant changes at t_change while the controller keeps its nominal model. |e| before: "
       "max over "
       "the 2 s before the change; peak after: max after it; end: max over the last 2 s; back in "
       "band: time after "
       "the change from which |e_i| stays within settle_band to the end (0 = it never left); back "
       "to 2x before: "
       "the same for twice the error before the change. Per joint, joint 1 first. Saturated: "
       "the share of logged samples with \\|tau_cmd_i\\| > tau_max_i, over the 2 s before the "
       "change and from it to the end, worst joint. \\|\\|theta - theta_hat\\|\\|: the plant's "
       "theta after the change against the estimate just before the "
       "change and at the end (- when the plant's theta is not known).\n\n";
  s += "| scenario | change | t_change | max \\|e\\| before [rad] | peak \\|e\\| after [rad] | max "
       "\\|e\\| end [rad] | "
       "back in band | back to 2x before | saturated before / after (worst joint) | "
       "theta_hat(T) | plant theta after | \\|\\|theta - "
       "theta_hat\\|\\|, before / end | wall [s] |\n";
  s += "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  return s + rows + "\n";
}

// --arms: per arm run the claims' numbers at a glance (the rows themselves are in the claims table).
std::string arms_section(const Reproduction& rep) {
  if (!rep.options.arms) return "";
  std::string s = "## Arms from URDF (`--arms`)\n\n";
  s += "The paper's claims judged on multi-joint arms read from URDF: max |e_i| for t >= "
       "settle_after (claim C1), "
       "settling (C2), peak |tau_cmd_i| against tau_max_i (C3b; C3, the applied torque, holds by "
       "the saturation). "
       "The claim rows are C1-<file>, C2-<file>, C3-<file>, C3b-<file>.\n\n";
  s += "| arm | file | role | status | max_i max \\|e_i\\| after settle_after [rad] | slowest "
       "settling | "
       "max_i peak \\|tau_cmd_i\\| / tau_max_i | saturated (max over joints) | wall [s] |\n";
  s += "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rep.runs) {
    if (r.spec.arm.empty() || !r.ran()) continue;
    const auto& js = r.result.metrics.joints;
    double e = 0, ratio = 0, sat = 0;
    for (std::size_t i = 0; i < js.size(); ++i) {
      e = std::max(e, js[i].max_abs_e_after);
      ratio = std::max(ratio, js[i].peak_tau_cmd / r.scenario->tau_max[static_cast<int>(i)]);
      sat = std::max(sat, js[i].saturated_fraction);
    }
    const bool ok = r.result.log.status == simulation::Status::ok;
    const auto ts = analysis::slowest_settling(js);
    s += fmt::format(
        "| {} | `{}` | {} | {} | {} | {} | {:.3g} | {:.1f} % | {:.3g} |\n", r.spec.arm,
        shown_path(r.path), r.spec.role,
        ok ? std::string("ok") : fmt::format("diverged at t = {:.3g} s", r.result.log.t_failure),
        ok ? fmt::format("{:.3g}", e) : std::string("-"),
        ok && ts ? fmt::format("{:.2f} s", *ts) : std::string("never"), ratio, 100 * sat,
        r.result.stats.wall_s);
  }
  return s + "\n";
}

std::string figure_list(const std::vector<Figure>& figs, const std::string& out_dir) {
  std::string s;
  for (const auto& f : figs) {
    const std::string img = fs::relative(f.image, out_dir).generic_string();
    const std::string gp = fs::relative(f.script, out_dir).generic_string();
    s += fmt::format("![{}]({})\n\n*{}*{}. Script: [`{}`]({})\n\n", f.id, img, md(f.caption),
                     f.paper_ref.empty() ? "" : " (paper " + f.paper_ref + ")", gp, gp);
  }
  return s;
}

std::string figures_section(const Reproduction& rep) {
  const auto& o = rep.options;
  std::string s = "## Figures\n\n";
  s += "Each image has its gnuplot script next to it (`.gp`, reading the run's `log.csv`): edit it "
       "and run "
       "`gnuplot NAME.gp` in that directory. See docs/figures.md.\n\n";
  for (const auto& r : rep.runs) {
    if (!r.ran() || r.figures.empty()) continue;
    s += "### " + r.scenario->name + "\n\n" + r.spec.what + ".\n\n";
    s += figure_list(r.figures, o.out_dir);
  }
  if (!rep.compare_figures.empty()) {
    s += "### The proposed controller against the comparisons (paper Fig. 9 style)\n\n";
    s += figure_list(rep.compare_figures, o.out_dir);
  }
  if (!rep.compare_all_figures.empty()) {
    s += "### All proposed and comparison runs of the 2-link arm\n\n";
    s += figure_list(rep.compare_all_figures, o.out_dir);
  }
  for (const auto& a : rep.arm_compare_figures) {
    s += "### " + a.arm + ": the four controllers compared\n\n";
    s += figure_list(a.figures, o.out_dir);
  }
  if (!o.figures) s += "(figures not made: --no-figures)\n";
  return s;
}

}  // namespace

std::string report_markdown(const Reproduction& rep) {
  return report_head(rep.options) + scenarios_section(rep) + claims_section(rep) +
         arms_section(rep) + mismatch_section(rep) + figures_section(rep);
}

std::string claims_text(const std::vector<Claim>& claims) {
  std::string s;
  for (const auto& c : claims) {
    s += fmt::format("  {:<5} {:<14} {:<24} {}\n", c.id,
                     std::string(to_string(c.verdict)) +
                         (c.quick && c.verdict != Verdict::not_evaluated ? "*" : ""),
                     c.scenario.substr(0, 24), c.measured.empty() ? c.why : c.measured);
  }
  return s;
}

}  // namespace armctl::app

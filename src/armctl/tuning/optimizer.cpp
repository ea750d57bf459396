#include "armctl/tuning/optimizer.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <nlopt.hpp>

namespace armctl::tuning {

std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

namespace {

nlopt::algorithm nlopt_of(LocalAlgorithm a) {
  switch (a) {
    case LocalAlgorithm::sbplx: return nlopt::LN_SBPLX;
    case LocalAlgorithm::bobyqa: return nlopt::LN_BOBYQA;
    case LocalAlgorithm::cobyla: return nlopt::LN_COBYLA;
    case LocalAlgorithm::neldermead: return nlopt::LN_NELDERMEAD;
  }
  return nlopt::LN_SBPLX;
}

std::uint64_t splitmix(std::uint64_t& x) { return splitmix64(x); }
double unit(std::uint64_t& state) { return (splitmix(state) >> 11) * 0x1.0p-53; }

// A Latin-hypercube batch of `count` points in [0,1]^dim.
std::vector<std::vector<double>> latin_hypercube(int count, int dim, std::uint64_t seed) {
  std::uint64_t s = seed;
  std::vector<std::vector<double>> pts(count, std::vector<double>(dim));
  std::vector<int> perm(count);
  for (int d = 0; d < dim; ++d) {
    for (int i = 0; i < count; ++i) perm[i] = i;
    for (int i = count - 1; i > 0; --i)
      std::swap(perm[i], perm[static_cast<int>(splitmix(s) % static_cast<std::uint64_t>(i + 1))]);
    for (int i = 0; i < count; ++i) pts[i][d] = (perm[i] + unit(s)) / count;
  }
  return pts;
}

double distance(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s / static_cast<double>(a.size()));  // RMS over coordinates
}

bool better(const Trial& a, const Trial& b) { return a.f < b.f || (a.f == b.f && a.id < b.id); }

using Clock = std::chrono::steady_clock;

// One call of minimise(): the options resolved against the dimension, the shared trial list, the
// stop conditions, and one method per stage of the search.
class Search {
 public:
  Search(int dim, const std::vector<double>& u0, const Objective& f, const OptimizerOptions& o,
         const TrialCallback& on_trial)
      : dim_(dim),
        u0_(u0),
        f_(f),
        o_(o),
        on_trial_(on_trial),
        max_evals_(o.max_evals > 0 ? o.max_evals : std::numeric_limits<long>::max() / 4),
        samples_(o.samples > 0 ? o.samples : std::max(16, 8 * dim)),
        starts_(std::max(1, o.starts)),
        local_evals_(o.local_evals > 0 ? o.local_evals : std::max(30, 25 * dim)),
        arena_(o.threads > 0 ? o.threads : tbb::this_task_arena::max_concurrency()),
        seed_state_(o.seed) {}

  OptimizerResult run() {
    for (int round = 0; used_ < max_evals_ && !should_stop(); ++round) {
      global_stage(round);
      if (should_stop() || used_ >= max_evals_) break;
      local_stage(round);
    }
    return finish();
  }

 private:
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - t_start_).count(); }

  bool should_stop() {
    if (o_.stop && o_.stop->load()) return true;
    if (o_.budget_s > 0 && elapsed() > o_.budget_s) {
      timed_out_ = true;
      return true;
    }
    return false;
  }

  void record(Trial t) {
    if (!std::isfinite(t.f))
      throw std::logic_error("minimise: objective returned a non-finite value");
    std::lock_guard<std::mutex> lock(mu_);
    res_.trials.push_back(std::move(t));
    if (on_trial_) on_trial_(res_.trials.back(), static_cast<long>(res_.trials.size()));
  }

  // 1. Global stage: one seeded Latin-hypercube batch (the baseline first in round 0), in parallel.
  void global_stage(int round) {
    const std::uint64_t batch_seed = splitmix(seed_state_);
    const int g = static_cast<int>(std::min<long>(samples_, max_evals_ - used_));
    std::vector<std::vector<double>> batch = latin_hypercube(g, dim_, batch_seed);
    const bool with_baseline = round == 0 && static_cast<int>(u0_.size()) == dim_;
    if (with_baseline) batch[0] = u0_;
    const long base = next_id_;
    arena_.execute([&] {
      tbb::parallel_for(0, g, [&](int i) {
        if (should_stop()) return;
        Trial t;
        t.id = base + i;
        t.u = batch[i];
        t.stage = with_baseline && i == 0 ? "baseline" : "global";
        t.round = round;
        t.f = f_(t.u, t.id);
        record(std::move(t));
      });
    });
    next_id_ += g;
    used_ += g;
  }

  // The best distinct points so far (sorted by f, then id), away from earlier starts.
  std::vector<std::vector<double>> choose_starts() {
    std::vector<Trial> ranked;
    {
      std::lock_guard<std::mutex> lock(mu_);
      ranked = res_.trials;
    }
    std::sort(ranked.begin(), ranked.end(), better);
    std::vector<std::vector<double>> chosen;
    for (const auto& t : ranked) {
      if (static_cast<int>(chosen.size()) == starts_) break;
      bool near = false;
      for (const auto& s : used_starts_) near = near || distance(s, t.u) < 0.05;
      for (const auto& s : chosen) near = near || distance(s, t.u) < 0.05;
      if (!near) chosen.push_back(t.u);
    }
    return chosen;
  }

  // How many local runs of how many trials fit in what is left of the budget.
  void plan_local_runs(int& k_runs, int& per_run) const {
    const long left = max_evals_ - used_;
    per_run = local_evals_;
    if (static_cast<long>(k_runs) * per_run <= left) return;
    per_run = static_cast<int>(std::max<long>(1, left / std::max(1, k_runs)));
    if (per_run < 2 * dim_ + 2) {  // too few for a local model: fewer, longer runs
      per_run = static_cast<int>(std::min<long>(left, 2 * dim_ + 2));
      k_runs = static_cast<int>(std::max<long>(1, std::min<long>(k_runs, left / per_run)));
    }
  }

  // 2. Local stage: derivative-free NLopt runs from the chosen starts, in parallel.
  void local_stage(int round) {
    std::vector<std::vector<double>> chosen = choose_starts();
    int k_runs = static_cast<int>(chosen.size());
    int per_run = 0;
    plan_local_runs(k_runs, per_run);
    if (k_runs == 0) return;
    chosen.resize(k_runs);
    used_starts_.insert(used_starts_.end(), chosen.begin(), chosen.end());
    std::vector<long> counts(k_runs, 0);
    const long lbase = next_id_;
    arena_.execute([&] {
      tbb::parallel_for(0, k_runs, [&](int k) {
        local_run(LocalRun{lbase + static_cast<long>(k) * per_run, &counts[k], per_run, round, k},
                  chosen[k]);
      });
    });
    next_id_ += static_cast<long>(k_runs) * per_run;
    for (long c : counts) used_ += c;
  }

  struct LocalRun {
    long base;  // id of its first trial
    long* count;
    int per_run, round, k;
  };
  struct LocalContext {
    Search* search;
    LocalRun run;
    std::exception_ptr error;  // what the objective threw (NLopt would turn it into a failure)
  };

  static double local_objective(unsigned n, const double* x, double*, void* data) {
    auto& c = *static_cast<LocalContext*>(data);
    if (*c.run.count >= c.run.per_run || c.search->should_stop()) throw nlopt::forced_stop();
    Trial t;
    t.id = c.run.base + (*c.run.count)++;
    t.u.assign(x, x + n);
    for (auto& v : t.u) v = std::clamp(v, 0.0, 1.0);
    t.stage = "local";
    t.round = c.run.round;
    t.start = c.run.k;
    try {  // kept for local_run to rethrow: NLopt would turn it into its generic failure
      t.f = c.search->f_(t.u, t.id);
      const double fx = t.f;
      c.search->record(std::move(t));
      return fx;
    } catch (...) {
      c.error = std::current_exception();
      throw nlopt::forced_stop();
    }
  }

  void local_run(const LocalRun& run, std::vector<double> x) {
    nlopt::opt opt(nlopt_of(o_.local), static_cast<unsigned>(dim_));
    opt.set_lower_bounds(std::vector<double>(dim_, 0.0));
    opt.set_upper_bounds(std::vector<double>(dim_, 1.0));
    opt.set_maxeval(run.per_run);
    opt.set_xtol_abs(o_.xtol);
    opt.set_initial_step(o_.initial_step);
    LocalContext ctx{this, run, nullptr};
    opt.set_min_objective(&Search::local_objective, &ctx);
    double fx = 0;
    try {
      opt.optimize(x, fx);
    } catch (const nlopt::forced_stop&) {
    } catch (const nlopt::roundoff_limited&) {
    } catch (const std::runtime_error&) {  // NLopt's own generic failure: this run ends
    }
    if (ctx.error) std::rethrow_exception(ctx.error);  // the objective's error is the search's
  }

  OptimizerResult finish() {
    std::sort(res_.trials.begin(), res_.trials.end(),
              [](const Trial& a, const Trial& b) { return a.id < b.id; });
    for (std::size_t i = 1; i < res_.trials.size(); ++i)
      if (better(res_.trials[i], res_.trials[res_.best])) res_.best = i;
    res_.wall_s = elapsed();
    if (o_.stop && o_.stop->load())
      res_.stop = StopReason::interrupted;
    else if (timed_out_)
      res_.stop = StopReason::budget;
    else
      res_.stop = StopReason::evals;
    return std::move(res_);
  }

  const int dim_;
  const std::vector<double>& u0_;
  const Objective& f_;
  const OptimizerOptions& o_;
  const TrialCallback& on_trial_;
  const long max_evals_;
  const int samples_, starts_, local_evals_;
  tbb::task_arena arena_;
  const Clock::time_point t_start_ = Clock::now();
  std::uint64_t seed_state_;
  OptimizerResult res_;
  std::mutex mu_;
  std::atomic<bool> timed_out_{false};
  long used_ = 0, next_id_ = 0;
  std::vector<std::vector<double>> used_starts_;
};

}  // namespace

OptimizerResult minimise(int dim, const std::vector<double>& u0, const Objective& f,
                         const OptimizerOptions& o, const TrialCallback& on_trial) {
  if (dim < 1) throw std::invalid_argument("minimise: no free coordinates");
  if (o.max_evals <= 0 && o.budget_s <= 0)
    throw std::invalid_argument("minimise: neither an evaluation nor a time budget");
  return Search(dim, u0, f, o, on_trial).run();
}

}  // namespace armctl::tuning

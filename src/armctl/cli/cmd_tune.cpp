// armctl tune SCENARIO.yaml --out DIR [--budget-s S] [--evals N] [--seed K] [--threads T]
//                            [--robust N] [--set key.path=value ...]
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <iostream>

#include "armctl/cli/command.hpp"
#include "armctl/error.hpp"
#include "armctl/io/scenario.hpp"
#include "armctl/tuning/tuner.hpp"

namespace armctl::cli {
namespace {

std::atomic<bool> g_interrupted{false};
// First Ctrl-C: finish the running trials and write the best so far; a second one aborts.
extern "C" void on_sigint(int) {
  g_interrupted = true;
  std::signal(SIGINT, SIG_DFL);
}

struct TuneArgs {
  std::string scenario, out;
  std::vector<std::string> set;
  double budget_s = -1;
  long evals = -1, seed = -1;
  int threads = 0, robust = -1;
  bool quiet = false;
  std::string command;
};

Registration reg{"tune", "Tune controller parameters to meet an error envelope; writes tuned.yaml and tune.json",
                 [](CLI::App& sub) {
  auto a = std::make_shared<TuneArgs>();
  sub.add_option("scenario", a->scenario, "scenario file with a tuning section (YAML)")->required();
  sub.add_option("--out", a->out, "output directory (default: runs/<scenario name>-tune)");
  sub.add_option("--budget-s", a->budget_s, "wall-clock budget in seconds (alone: evaluations unlimited)")
      ->check(CLI::PositiveNumber);
  sub.add_option("--evals", a->evals, "number of trials (default tuning.optimizer.evals, 200)")
      ->check(CLI::PositiveNumber);
  sub.add_option("--seed", a->seed, "seed of the search (default tuning.optimizer.seed, 1)")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--threads", a->threads, "worker threads (default: all cores); results do not depend on it")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--robust", a->robust, "score each trial on the worst of N perturbed arms (tuning.robust)")
      ->check(CLI::NonNegativeNumber);
  add_set_option(sub, a->set, "tuning.envelope.points=[[5,0.002]]");
  sub.add_flag("--quiet", a->quiet, "no progress line");
  return Action([a] {
    const io::Scenario sc = io::load_scenario(a->scenario, a->set);
    tuning::TuningSpec spec = tuning::read_tuning_spec(sc);
    auto& o = spec.optimizer;
    if (a->evals > 0) o.max_evals = a->evals;
    else if (a->budget_s > 0) o.max_evals = 0;  // a time budget alone: run until it is used
    if (a->budget_s > 0) o.budget_s = a->budget_s;
    if (a->seed >= 0) {
      o.seed = static_cast<std::uint64_t>(a->seed);
      if (!sc.source["tuning"]["robust"] || !sc.source["tuning"]["robust"]["seed"])
        spec.robust.seed = o.seed;
    }
    o.threads = a->threads;
    if (a->robust >= 0) spec.robust.variations = a->robust;
    spec.resolved["optimizer"]["evals"] = o.max_evals;
    spec.resolved["optimizer"]["budget_s"] = o.budget_s;
    spec.resolved["optimizer"]["seed"] = o.seed;
    spec.resolved["robust"]["variations"] = spec.robust.variations;
    spec.resolved["robust"]["seed"] = spec.robust.seed;

    tuning::TuneOptions opt;
    opt.out_dir = a->out.empty() ? "runs/" + sc.name + "-tune" : a->out;
    opt.command = "armctl tune " + a->scenario + " --out " + opt.out_dir;
    if (a->budget_s > 0) opt.command += " --budget-s " + std::to_string(a->budget_s);
    if (a->evals > 0) opt.command += " --evals " + std::to_string(a->evals);
    if (a->seed >= 0) opt.command += " --seed " + std::to_string(a->seed);
    if (a->robust >= 0) opt.command += " --robust " + std::to_string(a->robust);
    for (const auto& s : a->set) opt.command += " --set " + s;
    if (!a->quiet) opt.progress = &std::cerr;
    opt.tty = isatty(STDERR_FILENO) != 0;
    g_interrupted = false;
    opt.interrupt = &g_interrupted;
    auto previous = std::signal(SIGINT, on_sigint);
    tuning::TuneOutcome r;
    try {
      r = tuning::tune(sc, spec, opt);
    } catch (...) {
      std::signal(SIGINT, previous);
      throw;
    }
    std::signal(SIGINT, previous);
    std::cout << r.summary << "  wrote " << opt.out_dir << "/tuned.yaml, " << opt.out_dir
              << "/tune.json, " << opt.out_dir << "/verify/\n"
              << "verdict: " << r.verdict << "\n";
    return r.feasible ? kExitOk : kExitCheckFailed;
  });
}};

}  // namespace
}  // namespace armctl::cli

// armctl tune SCENARIO.yaml --out DIR [--budget-s S] [--evals N] [--seed K] [--threads T]
//                            [--robust N] [--set key.path=value ...] [--resume]
#include <unistd.h>

#include <iostream>

#include "armctl/app/tune.hpp"
#include "armctl/cli/command.hpp"
#include "armctl/cli/interrupt.hpp"
#include "armctl/error.hpp"

namespace armctl::cli {
namespace {

struct TuneArgs {
  std::string scenario, out;
  std::vector<std::string> set;
  double budget_s = -1;
  long evals = -1, seed = -1;
  int threads = 0, robust = -1;
  bool quiet = false, resume = false;
};

Registration reg{
    "tune", "Tune controller parameters to meet an error envelope; writes tuned.yaml and tune.json",
    [](CLI::App& sub) {
      auto a = std::make_shared<TuneArgs>();
      sub.add_option("scenario", a->scenario, "scenario file with a tuning section (YAML)")
          ->required();
      sub.add_option("--out", a->out, "output directory (default: runs/<scenario name>-tune)");
      sub.add_option("--budget-s", a->budget_s,
                     "wall-clock budget in seconds (alone: evaluations unlimited)")
          ->check(finite_in(0.01, 1e9));
      sub.add_option("--evals", a->evals, "number of trials (default tuning.optimizer.evals, 200)")
          ->check(CLI::PositiveNumber);
      sub.add_option("--seed", a->seed, "seed of the search (default tuning.optimizer.seed, 1)")
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--threads", a->threads,
                     "worker threads (default: all cores); results do not depend on it")
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--robust", a->robust,
                     "score each trial on the worst of the nominal arm and N perturbed arms "
                     "(tuning.robust)")
          ->check(CLI::NonNegativeNumber);
      add_set_option(sub, a->set, "tuning.envelope.points=[[5,0.002]]");
      sub.add_flag("--quiet", a->quiet, "no progress line");
      sub.add_flag(
          "--resume", a->resume,
          "continue the search journaled in OUT/trials.jsonl (same scenario, --set and --seed; "
          "a larger --evals or --budget-s extends it)");
      set_examples(
          sub, {"armctl tune scenarios/paper-tune.yaml --out runs/tune --budget-s 600",
                "armctl tune scenarios/paper-tune.yaml --out runs/tune --resume   # after a kill",
                "armctl plot runs/tune    # the tuning view"});
      return Action([a] {
        app::TuneRequest rq{a->scenario, a->set,  a->out,     a->budget_s,
                            a->evals,    a->seed, a->threads, a->robust};
        if (!a->quiet) rq.progress = &std::cerr;
        rq.tty = isatty(STDERR_FILENO) != 0;
        rq.resume = a->resume;
        app::TuneFileOutcome r;
        {
          const InterruptGuard guard;  // Ctrl-C: finish the running trials, write the best
          rq.interrupt = guard.flag();
          r = app::tune_file(rq);
        }
        const std::string& out = r.out_dir;
        if (r.outcome.evaluations == 0) {  // interrupted before the first trial finished
          std::cerr << "armctl tune: " << r.outcome.summary;
          return kExitCheckFailed;
        }
        std::cout << r.outcome.summary << "  wrote " << out << "/tuned.yaml, " << out
                  << "/tune.json, " << out << "/verify/"
                  << (r.outcome.json.contains("baseline_run") ? ", " + out + "/baseline/" : "")
                  << "\n"
                  << "verdict: " << r.outcome.verdict << "\n";
        return r.outcome.feasible ? kExitOk : kExitCheckFailed;
      });
    }};

}  // namespace
}  // namespace armctl::cli

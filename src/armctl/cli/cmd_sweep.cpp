// armctl sweep plan SPEC.yaml --out DIR
// armctl sweep run DIR [--shard K/N] [--threads T] [--mpi]
// armctl sweep merge DIR
#include <atomic>
#include <csignal>
#include <iostream>

#include <fmt/format.h>
#ifdef ARMCTL_HAVE_MPI
#include <mpi.h>
#endif

#include "armctl/app/sweep.hpp"
#include "armctl/cli/command.hpp"
#include "armctl/cli/interrupt.hpp"
#include "armctl/error.hpp"

namespace armctl::cli {
namespace {

std::atomic<bool> g_stop{false};
// SIGINT or SIGTERM (Slurm's warning before a time limit): running tasks finish and are written,
// no new ones start; a second signal kills at once. Unfinished tasks run on the next `sweep run`.
extern "C" void on_stop(int sig) {
  g_stop = true;
  std::signal(sig, SIG_DFL);
}

struct SweepArgs {
  std::string spec, out, dir, shard;
  int threads = 0;
  bool mpi = false, quiet = false;
};

int do_plan(const SweepArgs& a) {
  const app::SweepSpec spec = app::read_sweep_spec(a.spec);
  long n = 0;
  try {
    const InterruptGuard guard;  // Ctrl-C: the plan is not written (a million tasks take minutes)
    n = app::plan_sweep(spec, a.out, guard.flag());
  } catch (const Interrupted& e) {
    std::cerr << "armctl sweep plan: " << e.what() << "; nothing written (no sweep.json, "
              << "tasks.jsonl or scenario copies in " << a.out << ")\n";
    return kExitCheckFailed;
  }
  std::cout << fmt::format("planned {} tasks ({}, {} parameter{}) in {}/tasks.jsonl\n", n,
                           app::to_string(spec.method), spec.params.size(),
                           spec.params.size() == 1 ? "" : "s", a.out);
  return kExitOk;
}

std::string report_line(const app::SweepRunReport& r, const std::string& who) {
  return fmt::format(
      "{}: ran {} task{} ({} failed), {} already done, of {}; {:.3g} s, {:.3g} tasks/s\n", who,
      r.ran, r.ran == 1 ? "" : "s", r.failed, r.done_before, r.in_shard, r.wall_s,
      r.wall_s > 0 ? static_cast<double>(r.ran) / r.wall_s : 0.0);
}

int finish_code(const app::SweepRunReport& r) {
  return r.done_before + r.ran == r.in_shard ? kExitOk : kExitCheckFailed;  // 1: interrupted
}

#ifdef ARMCTL_HAVE_MPI
// One shard per rank; threads per rank default to 1 (ranks are the parallelism).
int do_run_mpi(const SweepArgs& a, app::SweepRunOptions o) {
  int provided = 0, rank = 0, size = 1;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  o.shard = {rank, size};
  if (a.threads == 0) o.threads = 1;
  app::SweepRunReport r;
  try {
    r = app::run_sweep(a.dir, o);
  } catch (const InputError& e) {  // one rank failing must not leave the others waiting
    std::cerr << fmt::format("armctl: error (rank {}): {}\n", rank, e.what());
    MPI_Abort(MPI_COMM_WORLD, kExitBadInput);
  } catch (const std::exception& e) {
    std::cerr << fmt::format("armctl: internal error (rank {}): {}\n", rank, e.what());
    MPI_Abort(MPI_COMM_WORLD, 4);
  }
  long mine[4] = {r.in_shard, r.done_before, r.ran, r.failed}, all[4] = {0, 0, 0, 0};
  MPI_Reduce(mine, all, 4, MPI_LONG, MPI_SUM, 0, MPI_COMM_WORLD);
  double wall = 0;
  MPI_Reduce(&r.wall_s, &wall, 1, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
  int code = finish_code(r), worst = 0;
  MPI_Allreduce(&code, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (rank == 0 && !a.quiet) {
    const app::SweepRunReport total{all[0], all[1], all[2], all[3], wall};
    std::cout << report_line(total, fmt::format("{} MPI ranks", size));
  }
  MPI_Finalize();
  return worst;
}
#endif

int do_run(const SweepArgs& a) {
  app::SweepRunOptions o;
  o.threads = a.threads;
  o.interrupt = &g_stop;
  if (!a.quiet) o.progress = &std::cerr;
  g_stop = false;
  std::signal(SIGINT, on_stop);
  std::signal(SIGTERM, on_stop);
  if (a.mpi) {
    if (!a.shard.empty())
      throw InputError("--shard", "not with --mpi (the MPI rank and size are the shard)");
#ifdef ARMCTL_HAVE_MPI
    return do_run_mpi(a, o);
#else
    throw InputError("--mpi",
                     "this armctl was built without MPI (install libopenmpi-dev and rebuild)");
#endif
  }
  if (!a.shard.empty()) o.shard = app::parse_shard(a.shard);
  const app::SweepRunReport r = app::run_sweep(a.dir, o);
  if (!a.quiet) std::cout << report_line(r, fmt::format("shard {}/{}", o.shard.k, o.shard.n));
  return finish_code(r);
}

int do_merge(const SweepArgs& a) {
  app::MergeReport r;
  try {
    const InterruptGuard guard;  // Ctrl-C: the results are not merged
    r = app::merge_sweep(a.dir, guard.flag());
  } catch (const Interrupted& e) {
    std::cerr << "armctl sweep merge: " << e.what() << "; results.csv, results.jsonl and "
              << "summary.json not written (those of an earlier merge are left as they were)\n";
    return kExitCheckFailed;
  }
  std::cout << r.text << "  wrote " << a.dir << "/results.csv, results.jsonl, summary.json\n";
  if (r.missing > 0)
    std::cerr << fmt::format(
        "armctl: {} of {} tasks have no result yet (status 'missing'); run "
        "armctl sweep run {} to finish them\n",
        r.missing, r.tasks, a.dir);
  return r.missing > 0 ? kExitCheckFailed : kExitOk;
}

Registration reg{
    "sweep",
    "Monte Carlo studies and grids over scenario keys: plan, run (shards, threads, MPI), merge",
    [](CLI::App& sub) {
      auto a = std::make_shared<SweepArgs>();
      sub.require_subcommand(1);
      CLI::App* plan = sub.add_subcommand("plan", "Expand a sweep spec into DIR/tasks.jsonl");
      plan->add_option("spec", a->spec, "sweep spec (YAML, docs/sweep.md)")->required();
      plan->add_option("--out", a->out, "sweep directory to create")->required();
      CLI::App* run =
          sub.add_subcommand("run", "Run the unfinished tasks of a planned sweep (resumable)");
      run->add_option("dir", a->dir, "planned sweep directory")->required();
      run->add_option("--shard", a->shard,
                      "run only tasks with index % N == K (K/N, e.g. $SLURM_ARRAY_TASK_ID/8)");
      run->add_option("--threads", a->threads,
                      "worker threads (default: all cores; 1 per rank with --mpi)")
          ->check(CLI::NonNegativeNumber);
      run->add_flag("--mpi", a->mpi,
                    "one shard per MPI rank (mpirun -n P armctl sweep run DIR --mpi)");
      run->add_flag("--quiet", a->quiet, "no progress or report lines");
      CLI::App* merge = sub.add_subcommand(
          "merge", "Merge DIR/results/ into results.csv, results.jsonl, summary.json");
      merge->add_option("dir", a->dir, "sweep directory")->required();
      set_examples(sub,
                   {"armctl sweep plan sweeps/paper-robustness.yaml --out runs/rob",
                    "armctl sweep run runs/rob --threads 2          # resumable",
                    "armctl sweep merge runs/rob                    # results.csv, summary.json",
                    "armctl plot runs/rob --x 'robot.m[1]'          # the sweep view"});
      set_examples(*plan, {"armctl sweep plan sweeps/paper-robustness.yaml --out runs/rob"});
      set_examples(*run, {"armctl sweep run runs/rob                  # every unfinished task",
                          "armctl sweep run runs/rob --shard 0/4      # one of four shards",
                          "mpirun -n 4 armctl sweep run runs/rob --mpi"});
      set_examples(*merge,
                   {"armctl sweep merge runs/rob   # exit 1 while some task has no result"});
      for (CLI::App* s : {plan, run, merge})  // main.cpp adds them to the top-level commands only
        s->footer(s->get_footer() + "\n" + kExitCodesHelp);
      return Action([a, plan, run] {
        if (plan->parsed()) return do_plan(*a);
        if (run->parsed()) return do_run(*a);
        return do_merge(*a);
      });
    }};

}  // namespace
}  // namespace armctl::cli

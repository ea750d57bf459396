// armctl run SCENARIO.yaml [--out DIR] [--set key.path=value ...]
#include <iostream>

#include "armctl/app/run.hpp"
#include "armctl/cli/command.hpp"
#include "armctl/cli/interrupt.hpp"
#include "armctl/error.hpp"
#include "armctl/io/run_dir.hpp"
#include "armctl/registry/registry.hpp"

namespace armctl::cli {
namespace {

// "DIR/log.csv, DIR/summary.json" and the like.
std::string written_files(const std::string& dir, io::LogFormat format) {
  std::string out;
  for (const auto& f : io::RunLogFiles::files(format)) out += dir + "/" + f + ", ";
  return out + dir + "/summary.json";
}

struct RunArgs {
  std::string scenario, out;
  std::vector<std::string> set;
  std::string log_format;
  bool quiet = false;
};

Registration reg{
    "run", "Simulate one scenario; writes log.csv (or log.npy) and summary.json",
    [](CLI::App& sub) {
      auto a = std::make_shared<RunArgs>();
      sub.add_option("scenario", a->scenario, "scenario file (YAML)")->required();
      sub.add_option("--out", a->out, "output directory (default: runs/<scenario name>)");
      add_set_option(sub, a->set);
      sub.add_option("--log-format", a->log_format,
                     "csv (default), npy (log.npy + log.columns.json, NumPy binary) or both; "
                     "the same as --set output.log_format=...");
      sub.add_flag("--quiet", a->quiet, "print nothing on success");
      sub.footer("Scenario types and their keys (docs/scenario.md):\n" +
                 registry::describe_types());
      set_examples(
          sub,
          {"armctl run scenarios/paper.yaml --out runs/paper",
           "armctl run scenarios/paper-zero-error.yaml --set simulation.mode=sampled --set "
           "simulation.rate_hz=10000",
           "armctl run my.yaml --set 'controller.Kp=[50,20]'    # quote lists: zsh globs [...]"});
      return Action([a] {
        app::RunOutcome r;
        try {
          const InterruptGuard guard;  // Ctrl-C: the run stops at the next sample, writes nothing
          std::vector<std::string> set = a->set;  // checked with the scenario's keys
          if (!a->log_format.empty()) set.push_back("output.log_format=" + a->log_format);
          r = app::run_file({a->scenario, set, a->out, guard.flag()}, &std::cerr);
        } catch (const Interrupted& e) {
          std::cerr << "armctl run: " << e.what() << "; nothing written (the log and "
                    << "summary.json of an earlier run are left as they were)\n";
          return kExitCheckFailed;
        }
        if (!a->quiet || r.diverged())
          std::cout << app::human_summary(r.scenario, r.result) << "  wrote "
                    << written_files(r.out_dir, r.scenario.log_format) << "\n";
        if (r.diverged()) {
          std::cerr << "armctl: run diverged: " << r.result.log.message
                    << " (log kept up to then, status "
                    << "'diverged' in summary.json)\n";
          return kExitDiverged;
        }
        return kExitOk;
      });
    }};

}  // namespace
}  // namespace armctl::cli

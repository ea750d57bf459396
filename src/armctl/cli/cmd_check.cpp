// armctl check SCENARIO.yaml [--json FILE] [--set key.path=value ...] [--d D] [--quick | --warning]
// The paper's admissibility conditions (16)-(19) before a run (docs/admissibility.md).
// Exit 0: all hold; 1: some fail; 2: bad input.
#include <cmath>
#include <iostream>

#include "armctl/app/check.hpp"
#include "armctl/cli/command.hpp"
#include "armctl/cli/interrupt.hpp"
#include "armctl/error.hpp"
#include "armctl/io/files.hpp"

namespace armctl::cli {
namespace {

struct CheckArgs {
  std::string scenario, json;
  std::vector<std::string> set;
  double d = 1.0;
  bool quiet = false;
  bool quick = false;
  bool warning = false;
};

// The warning's cheap report of `armctl run`, with a note when it would fall back.
analysis::AdmissibilityReport warning_estimate(const io::Scenario& sc,
                                               const analysis::AdmissibilityOptions& opt) {
  app::WarningReport w = app::warning_report(sc, "", opt, false);
  if (w.near_edge)
    w.report.notes.push_back(
        "a verdict is near its edge (it changes with the estimates raised by their slack, "
        "docs/admissibility.md): armctl run's warning takes the estimate of armctl check --quick");
  return w.report;
}

Registration reg{
    "check", "Check the paper's admissibility conditions (16)-(19) for a scenario",
    [](CLI::App& sub) {
      auto a = std::make_shared<CheckArgs>();
      sub.add_option("scenario", a->scenario, "scenario file (YAML)")->required();
      sub.add_option("--json", a->json, "also write the report as JSON to FILE");
      add_set_option(sub, a->set);
      sub.add_option("--d", a->d, "bound d > 0 on |vartheta_i| of the region of (19) (default 1)");
      sub.add_flag("--quiet", a->quiet, "print nothing; the exit code tells");
      sub.add_flag("--quick", a->quick,
                   "the quick, less conservative estimate that armctl run warns with (3+ joints: "
                   "fewer samples, no refinement)");
      sub.add_flag("--warning", a->warning,
                   "the cheaper estimate of armctl run's warning (before its fallback near a "
                   "verdict's edge, which a note names)")
          ->excludes("--quick");
      set_examples(sub,
                   {"armctl check scenarios/paper.yaml", "armctl check my.yaml --json check.json"});
      return Action([a] {
        if (!(a->d > 0) || !std::isfinite(a->d))
          throw InputError("--d",
                           "must be a positive number (the bound on |vartheta_i| of Section 5)");
        // Ctrl-C: the sampling stops at its next poll; no report, no --json file.
        const InterruptGuard guard;
        const io::Scenario sc = io::load_scenario(a->scenario, a->set);
        analysis::AdmissibilityOptions opt;
        opt.d = a->d;
        if (a->quick) opt = analysis::quick_options(sc.robot->dof(), opt);
        opt.constants.stop = opt.trajectory.stop = guard.flag();
        analysis::AdmissibilityReport r;
        try {
          r = a->warning ? warning_estimate(sc, opt) : app::check_scenario(sc, opt);
        } catch (const Interrupted& e) {
          std::cerr << "armctl check: " << e.what() << "; no report"
                    << (a->json.empty() ? "" : " and no " + a->json + " written") << "\n";
          return kExitCheckFailed;
        }
        if (!a->json.empty()) {
          const auto j = analysis::to_json(r);
          io::write_file_atomically(a->json, [&](std::ostream& out) { out << j.dump(2) << '\n'; });
        }
        if (!a->quiet)
          std::cout << sc.name << " (" << sc.file << ")\n" << analysis::format_report(r);
        return r.all_pass() ? kExitOk : kExitCheckFailed;
      });
    }};

}  // namespace
}  // namespace armctl::cli

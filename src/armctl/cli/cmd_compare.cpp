// armctl compare A.yaml B.yaml [...] --out DIR [--allow-different] [--jobs N] [--set key=value ...]
#include <iostream>

#include "armctl/app/compare.hpp"
#include "armctl/cli/command.hpp"
#include "armctl/error.hpp"

namespace armctl::cli {
namespace {

struct CompareArgs {
  std::vector<std::string> scenarios, set;
  std::string out;
  bool allow_different = false, quiet = false;
  int jobs = 1;
};

Registration reg{
    "compare",
    "Run several scenarios on the same arm, trajectory, limits and initial state; writes "
    "DIR/<name>/, DIR/compare.md and DIR/compare.json",
    [](CLI::App& sub) {
      auto a = std::make_shared<CompareArgs>();
      sub.add_option("scenarios", a->scenarios, "scenario files (YAML), two or more")
          ->type_name("A.yaml B.yaml ...")
          ->required()
          ->expected(-1);  // at least two: checked below (CLI11 would print `scenarios(2x)`)
      sub.add_option("--out", a->out, "output directory")->required();
      sub.add_flag(
          "--allow-different", a->allow_different,
          "compare even if robot, trajectory, limits, initial state or settling window differ");
      sub.add_option("--jobs", a->jobs, "runs at once (wall times then include contention)")
          ->check(CLI::Range(1, 64));
      add_set_option(sub, a->set, "initial.q_deg=[-90,-90] (applied to every scenario)");
      sub.add_flag("--quiet", a->quiet, "print nothing on success");
      set_examples(
          sub, {"armctl compare scenarios/paper.yaml scenarios/compare-dcal.yaml --out runs/cmp",
                "armctl compare a.yaml b.yaml c.yaml --out runs/abc --jobs 2"});
      return Action([a] {
        if (a->scenarios.size() < 2)
          throw InputError("armctl compare", "needs two or more scenario files, got " +
                                                 std::to_string(a->scenarios.size()));
        const app::CompareOutcome r = app::compare_files(
            {a->scenarios, a->set, a->out, a->allow_different, a->jobs}, &std::cerr);
        if (!a->quiet || r.diverged)
          std::cout << r.markdown << "\nwrote " << a->out << "/compare.md, " << a->out
                    << "/compare.json and one directory per run\n";
        if (r.diverged) {
          std::cerr << "armctl: at least one run diverged (see compare.md, Messages)\n";
          return kExitDiverged;
        }
        return kExitOk;
      });
    }};

}  // namespace
}  // namespace armctl::cli

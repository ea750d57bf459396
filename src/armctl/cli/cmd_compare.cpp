// armctl compare A.yaml B.yaml [...] --out DIR [--allow-different] [--jobs N] [--set key=value ...]
#include <algorithm>
#include <iostream>
#include <set>

#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "armctl/analysis/compare.hpp"
#include "armctl/cli/command.hpp"
#include "armctl/error.hpp"
#include "armctl/io/files.hpp"
#include "armctl/io/run.hpp"
#include "armctl/io/scenario.hpp"

namespace armctl::cli {
namespace {

struct CompareArgs {
  std::vector<std::string> scenarios, set;
  std::string out;
  bool allow_different = false, quiet = false;
  int jobs = 1;
};

// A directory name per run: the scenario name, made unique ("name", "name-2", ...).
std::vector<std::string> run_names(const std::vector<io::Scenario>& scs) {
  std::vector<std::string> names;
  std::set<std::string> used;
  for (const auto& sc : scs) {
    std::string base = sc.name;
    std::replace_if(base.begin(), base.end(), [](char c) { return c == '/' || c == ' '; }, '_');
    if (base.empty() || base == "." || base == "..") base = "run";
    std::string name = base;
    for (int k = 2; used.count(name); ++k) name = fmt::format("{}-{}", base, k);
    used.insert(name);
    names.push_back(name);
  }
  return names;
}

Registration reg{
    "compare",
    "Run several scenarios on the same arm, trajectory, limits and initial state; writes "
    "DIR/<name>/, DIR/compare.md and DIR/compare.json",
    [](CLI::App& sub) {
      auto a = std::make_shared<CompareArgs>();
      sub.add_option("scenarios", a->scenarios, "scenario files (YAML), two or more")
          ->required()
          ->expected(2, 1 << 20);
      sub.add_option("--out", a->out, "output directory")->required();
      sub.add_flag("--allow-different", a->allow_different,
                   "compare even if robot, trajectory, limits, initial state or settling window differ");
      sub.add_option("--jobs", a->jobs, "runs at once (wall times then include contention)")
          ->check(CLI::Range(1, 64));
      add_set_option(sub, a->set, "initial.q_deg=[-90,-90] (applied to every scenario)");
      sub.add_flag("--quiet", a->quiet, "print nothing on success");
      return Action([a] {
        std::vector<io::Scenario> scs;
        for (const auto& f : a->scenarios) scs.push_back(io::load_scenario(f, a->set));
        for (std::size_t i = 1; i < scs.size(); ++i) {
          const auto m = analysis::find_mismatch(scs[0].resolved, scs[i].resolved);
          if (!m) continue;
          const std::string what = fmt::format(
              "section '{}' differs from {} ({}); a comparison needs the same robot, trajectory, "
              "limits, initial state and simulation duration/settle_after/settle_band "
              "(pass --allow-different to compare anyway)",
              m->section, scs[0].file, m->detail);
          if (!a->allow_different) throw InputError(scs[i].file, what);
          std::cerr << "armctl: warning: " << scs[i].file << ": " << what << "\n";
        }
        const auto names = run_names(scs);
        std::vector<io::RunResult> runs(scs.size());
        tbb::task_arena arena(a->jobs);
        arena.execute([&] {
          tbb::parallel_for(std::size_t{0}, scs.size(),
                            [&](std::size_t i) { runs[i] = io::run_scenario(scs[i]); });
        });

        io::ensure_directory(a->out);
        std::vector<analysis::CompareEntry> entries;
        bool diverged = false;
        for (std::size_t i = 0; i < scs.size(); ++i) {
          io::write_run_dir(a->out + "/" + names[i], scs[i], runs[i]);
          analysis::CompareEntry e;
          e.name = names[i];
          e.file = scs[i].file;
          e.controller = scs[i].controller->type();
          e.gains = scs[i].resolved.contains("controller") ? scs[i].resolved["controller"]
                                                          : analysis::Json::object();
          e.status = simulation::to_string(runs[i].log.status);
          e.message = runs[i].log.message;
          if (runs[i].log.rows()) e.metrics = runs[i].metrics;
          e.wall_s = runs[i].stats.wall_s;
          diverged |= runs[i].log.status != simulation::Status::ok;
          entries.push_back(std::move(e));
        }
        const analysis::CompareSettings settings{scs[0].metrics.settle_after,
                                                 scs[0].metrics.settle_band, a->allow_different};
        const std::string md = analysis::compare_markdown(entries, settings);
        const analysis::Json js = analysis::compare_json(entries, settings);
        io::write_file_atomically(a->out + "/compare.md", [&](std::ostream& o) { o << md; });
        io::write_file_atomically(a->out + "/compare.json",
                                  [&](std::ostream& o) { o << js.dump(2) << '\n'; });
        if (!a->quiet || diverged)
          std::cout << md << "\nwrote " << a->out << "/compare.md, " << a->out
                    << "/compare.json and one directory per run\n";
        if (diverged) {
          std::cerr << "armctl: at least one run diverged (see compare.md, Messages)\n";
          return kExitDiverged;
        }
        return kExitOk;
      });
    }};

}  // namespace
}  // namespace armctl::cli

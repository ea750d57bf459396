#include "armctl/app/tune.hpp"

#include "armctl/io/limits.hpp"
#include "armctl/io/scenario.hpp"

namespace armctl::app {
namespace {

// The command line's settings win over the tuning section's.
void apply_request(const TuneRequest& a, const io::Scenario& sc, tuning::TuningSpec& spec) {
  auto& o = spec.optimizer;
  if (a.evals > 0)
    o.max_evals = a.evals;
  else if (a.budget_s > 0)
    o.max_evals = 0;  // a time budget alone: run until it is used
  if (a.budget_s > 0) o.budget_s = a.budget_s;
  if (a.seed >= 0) {
    o.seed = static_cast<std::uint64_t>(a.seed);
    if (!sc.source["tuning"]["robust"] || !sc.source["tuning"]["robust"]["seed"])
      spec.robust.seed = o.seed;
  }
  o.threads = a.threads;
  if (a.robust >= 0) {
    io::enforce_limit(io::kMaxRobustVariations, a.robust, "--robust");
    spec.robust.variations = a.robust;
  }
  if (a.evals > 0) io::enforce_limit(io::kMaxTuneSamples, static_cast<double>(a.evals), "--evals");
  spec.resolved["optimizer"]["evals"] = o.max_evals;
  spec.resolved["optimizer"]["budget_s"] = o.budget_s;
  spec.resolved["optimizer"]["seed"] = o.seed;
  spec.resolved["robust"]["variations"] = spec.robust.variations;
  spec.resolved["robust"]["seed"] = spec.robust.seed;
}

// The command recorded in tune.json.
std::string command_line(const TuneRequest& a, const std::string& out_dir) {
  std::string c = "armctl tune " + a.scenario + " --out " + out_dir;
  if (a.budget_s > 0) c += " --budget-s " + std::to_string(a.budget_s);
  if (a.evals > 0) c += " --evals " + std::to_string(a.evals);
  if (a.seed >= 0) c += " --seed " + std::to_string(a.seed);
  if (a.robust >= 0) c += " --robust " + std::to_string(a.robust);
  for (const auto& s : a.overrides) c += " --set " + s;
  if (a.resume) c += " --resume";
  return c;
}

}  // namespace

tuning::TuningSpec apply_tune_request(const TuneRequest& a, const io::Scenario& sc,
                                      tuning::TuningSpec spec) {
  apply_request(a, sc, spec);
  return spec;
}

TuneFileOutcome tune_file(const TuneRequest& a) {
  const io::Scenario sc = io::load_scenario(a.scenario, a.overrides);
  return tune_scenario(a, sc, apply_tune_request(a, sc, tuning::read_tuning_spec(sc)));
}

TuneFileOutcome tune_scenario(const TuneRequest& a, const io::Scenario& sc,
                              const tuning::TuningSpec& spec) {
  tuning::TuneOptions opt;
  // name: a safe path component
  opt.out_dir = a.out_dir.empty() ? "runs/" + sc.name + "-tune" : a.out_dir;
  opt.command = a.command.empty() ? command_line(a, opt.out_dir) : a.command;
  opt.progress = a.progress;
  opt.tty = a.tty;
  opt.interrupt = a.interrupt;
  opt.resume = a.resume;
  return {tuning::tune(sc, spec, opt), opt.out_dir};
}

}  // namespace armctl::app

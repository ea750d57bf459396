// armctl plot RUNDIR|TUNEDIR|SWEEPDIR [--format png|svg|pdf] [--out DIR] [--x KEY]
// armctl plot --compare DIR1 DIR2 ... [--out DIR] [--overlay-max N]
#include <iostream>

#include "armctl/app/figures.hpp"
#include "armctl/cli/command.hpp"
#include "armctl/cli/interrupt.hpp"
#include "armctl/error.hpp"
#include "armctl/io/gnuplot.hpp"

namespace armctl::cli {
namespace {

struct PlotArgs {
  std::string run_dir, out, format = "png", x;
  std::vector<std::string> compare;
  bool scripts_only = false;
  int every = 1, overlay_max = 3;
};

// After the tuning view's figures: the violation's unit, the parameters at a bound, the notes.
void print_tune_view(const app::TuneView& v) {
  std::cout << "violation V in " << v.violation_unit << "\n";
  if (v.at_bounds.empty())
    std::cout << "no free parameter within " << 100 * app::kBoundTolerance
              << " % of a range bound\n";
  // Names come from tune.json: control characters are replaced before they reach a terminal.
  for (const auto& h : v.at_bounds)
    std::cout << "at a bound: " << io::gnuplot_text(app::bound_text(h)) << "\n";
  for (const auto& n : v.notes) std::cout << "note: " << io::gnuplot_text(n) << "\n";
}

// The figures PlotArgs asks for, into `out` (set to the directory used).
std::vector<app::Figure> draw(const PlotArgs& a, const app::FigureOptions& o, std::string& out) {
  out = a.out;
  if (!a.run_dir.empty()) {
    if (out.empty()) out = a.run_dir + "/figures";
    const app::PlotDirKind kind = app::plot_dir_kind(a.run_dir);
    if (!a.x.empty() && kind != app::PlotDirKind::sweep)
      throw InputError("armctl plot", "--x is for a merged sweep directory (results.csv)");
    if (kind == app::PlotDirKind::tune) {
      const app::TuneView v = app::plot_tune(a.run_dir, out, o);
      print_tune_view(v);
      return v.figures;
    } else if (kind == app::PlotDirKind::sweep) {
      return app::plot_sweep(a.run_dir, out, o, a.x);
    } else {
      return app::plot_run(app::load_run_dir(a.run_dir), out, o);
    }
  } else {
    if (out.empty()) out = "runs/compare-figures";
    std::vector<app::RunData> runs;
    for (const auto& d : a.compare) runs.push_back(app::load_run_dir(d));
    return app::plot_compare(runs, out, o);
  }
}

Registration reg{
    "plot",
    "Figures of a run, a tuning (TUNEDIR from `armctl tune`) or several runs (--compare) with "
    "gnuplot; keeps each .gp script",
    [](CLI::App& sub) {
      auto a = std::make_shared<PlotArgs>();
      sub.add_option("rundir", a->run_dir,
                     "run directory (log.csv, summary.json) from `armctl run`, or tune directory "
                     "(tune.json) from `armctl tune`");
      sub.add_option("--compare", a->compare,
                     "overlay the errors and torques of these run directories")
          ->expected(2, -1);
      sub.add_option("--format", a->format, "png (default), svg or pdf");
      sub.add_option(
          "--out", a->out,
          "output directory (default: RUNDIR/figures or TUNEDIR/figures, or runs/compare-figures)");
      sub.add_option("--every", a->every, "plot every N-th logged row (faster drafts; drops peaks)")
          ->check(CLI::PositiveNumber);
      sub.add_option("--overlay-max", a->overlay_max,
                     "--compare: overlay up to N runs per panel (default 3); more become a joints "
                     "x runs grid")
          ->check(CLI::PositiveNumber);
      sub.add_flag("--scripts-only", a->scripts_only, "write the .gp scripts, do not run gnuplot");
      sub.add_option("--x", a->x,
                     "merged sweep directory: also plot max |e| against this column of "
                     "results.csv (a swept key, e.g. robot.m[1])");
      set_examples(
          sub,
          {"armctl plot runs/paper                       # runs/paper/figures/*.png and *.gp",
           "armctl plot runs/paper --format svg --out runs/paper-svg",
           "armctl plot runs/paper-tune                  # the tuning view: envelope, convergence",
           "armctl plot runs/rob --x 'robot.m[1]'        # a merged sweep: CDFs, max |e| vs a key",
           "armctl plot --compare runs/cmp/paper runs/cmp/compare-dcal --out runs/cmp/figures"});
      return Action([a] {
        if (a->run_dir.empty() == a->compare.empty())
          throw InputError("armctl plot", "give either one RUNDIR or --compare DIR1 DIR2 ...");
        app::FigureOptions o;
        o.format = app::parse_figure_format(a->format);
        o.render = !a->scripts_only;
        o.every = a->every;
        o.overlay_max = a->overlay_max;
        // One line per figure as it is drawn.
        o.progress = [&](const app::Figure& f) {
          std::cout << (o.render ? f.image : f.script) << "  " << f.caption
                    << (f.paper_ref.empty() ? "" : " (paper " + f.paper_ref + ")") << std::endl;
        };
        std::string out;
        std::vector<app::Figure> figs;
        try {
          const InterruptGuard guard;  // Ctrl-C: no more figures, a running gnuplot killed
          o.stop = guard.flag();
          figs = draw(*a, o, out);
        } catch (const Interrupted& e) {
          std::cerr << "armctl plot: " << e.what() << "; the figures being drawn were not written "
                    << "(figures and .gp scripts that were complete are kept)\n";
          return kExitCheckFailed;
        }
        std::cout << figs.size() << (figs.size() == 1 ? " figure in " : " figures in ") << out
                  << "\n";
        return kExitOk;
      });
    }};

}  // namespace
}  // namespace armctl::cli

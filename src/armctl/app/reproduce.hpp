#pragma once
/// @file
/// `armctl reproduce`: run the paper's scenarios, draw every figure, and judge each claim of the
/// paper against the runs in a claims table, written to OUT/report.md (and OUT/report.html):
///   `OUT/runs/<scenario>/{log.csv,summary.json}`, `OUT/figures/<scenario>/*.{png,gp}`,
///   OUT/figures/compare/* (proposed vs comparison), OUT/figures/compare-all/*, OUT/report.md
/// With --arms also the arms read from URDF (panda, puma560; claims.hpp): `OUT/runs/<file stem>/`,
/// `OUT/figures/<file stem>/`, `OUT/figures/compare-<arm>/`, their rows in the claims table.
/// Which scenarios, which thresholds and which claims: app/claims.hpp (data). Each run's figures
/// are drawn in the background while the next scenario simulates (app/figure_queue.hpp).
#include <atomic>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "armctl/app/figures.hpp"
#include "armctl/app/run.hpp"
#include "armctl/io/scenario.hpp"
#include "armctl/names.hpp"

namespace armctl::app {

/// One scenario file of the reproduction, looked up in the scenarios directory.
struct ReproScenario {
  std::string file;       ///< e.g. "paper.yaml"
  std::string role;       ///< "proposed" or "comparison"
  std::string what;       ///< one line for the report
  bool required = false;  ///< absent required file: InputError; absent optional: skipped, reported
  std::string if_absent;  ///< why an optional file may be missing
  /// Which of the paper's figures this run's figures stand for: its case study (Figs. 4-8), its
  /// comparison controller (errors and torques Fig. 9, estimates Fig. 10), or none (our own runs,
  /// e.g. tuning verification).
  enum class PaperFigures {
    none,                                ///< our own runs
    case_study,                          ///< Figs. 4-8
    comparison                           ///< Figs. 9-10
  } paper_figures = PaperFigures::none;  ///< which of the paper's figures
  std::string arm{};  ///< an arm of `--arms` (e.g. "panda"); empty for the paper's 2-link arm
};

/// One scenario of the reproduction and what became of it.
struct ReproRun {
  ReproScenario spec;    ///< which file, what for
  std::string path;      ///< the file, when present
  bool present = false;  ///< the file exists
  std::string skipped;   ///< why it was not run (absent, unloadable, ...); empty if run
  std::vector<std::string> overrides;    ///< --set overrides applied (quick mode)
  std::optional<io::Scenario> scenario;  ///< as loaded, when it could be
  RunResult result;                      ///< the run (in memory)
  std::string run_dir;                   ///< relative to the output directory
  std::string figure_dir;                ///< relative to the output directory
  std::vector<Figure> figures;           ///< its figures
  /// It was run (not skipped).
  bool ran() const { return skipped.empty() && scenario.has_value(); }
};

/// A claim's verdict.
enum class Verdict {
  holds,          ///< the measurement meets the paper's statement
  does_not_hold,  ///< it does not
  not_evaluated   ///< no run to judge it on (Claim::why says why)
};
/// The verdicts' names in the report.
inline constexpr EnumTable<Verdict, 3> kVerdictNames{{{Verdict::holds, "holds"},
                                                      {Verdict::does_not_hold, "does not hold"},
                                                      {Verdict::not_evaluated, "not evaluated"}}};
/// "holds", "does not hold", "not evaluated".
inline const char* to_string(Verdict v) { return enum_name(kVerdictNames, v); }

/// One row of the claims table.
struct Claim {
  std::string id;                            ///< "C1", "C1z", ...
  std::string claim;                         ///< the paper's claim, short
  std::string scenario;                      ///< which run(s) it is judged on
  std::string paper_value;                   ///< what the paper states
  std::string measured;                      ///< what we measured
  Verdict verdict = Verdict::not_evaluated;  ///< holds, does not hold, not evaluated
  std::string why;                           ///< reason / caveat (always set for not_evaluated)
  std::string command;                       ///< the command that reproduces the row
  bool quick = false;                        ///< judged on quick-mode (shortened) runs
};

/// What `armctl reproduce` is asked.
struct ReproduceOptions {
  std::string out_dir = "reproduction";  ///< OUT
  std::string scenarios_dir;             ///< where paper.yaml etc. are
  bool quick = false;                    ///< short runs (CI): quick_duration s, coarse log_dt
  double quick_duration = 10;            ///< s; must exceed the 6 s settling claim
  double quick_log_dt = 0.01;            ///< s
  bool arms = false;     ///< also the arm scenarios of reproduction_arms() (claims.hpp)
  std::string arms_dir;  ///< where their files are; empty: scenarios_dir
  bool figures = true;   ///< false: no gnuplot (report without images)
  /// Drawings (one gnuplot process each) at once, while the next scenario simulates; 0: one per
  /// core. The report is the same for any number (figures are taken back in the runs' order).
  int figure_jobs = 0;
  /// Scenarios simulated at once (each writes its run directory); 0: 2, or 1 on a single core.
  /// Runs are taken back in the list's order, so the report, the progress lines, the figures'
  /// order and the error reproduce() stops on (the first failing scenario in the list) are those of
  /// simulating them one after another.
  int simulation_jobs = 0;
  FigureFormat format = FigureFormat::png;  ///< image format of the figures
  std::ostream* progress = nullptr;         ///< one line per step, or nothing
  /// Set (Ctrl-C): the running simulation stops at its next sample, running drawings are killed
  /// (their images removed), and reproduce() throws armctl::Interrupted without writing report.md
  /// or report.html; run directories and figures that were complete stay.
  const std::atomic<bool>* stop = nullptr;
};

/// What `armctl reproduce` did.
struct Reproduction {
  ReproduceOptions options;                 ///< as asked
  std::vector<ReproRun> runs;               ///< every scenario, in run order
  std::vector<Figure> compare_figures;      ///< the proposed run vs the comparison controllers
  std::vector<Figure> compare_all_figures;  ///< every proposed and comparison run (small multiples)
  /// The comparison figures of one arm of --arms.
  struct ArmFigures {
    std::string arm;              ///< e.g. "panda"
    std::vector<Figure> figures;  ///< its runs compared
  };
  std::vector<ArmFigures> arm_compare_figures;          ///< per arm of --arms: its runs compared
  std::vector<Claim> claims;                            ///< the claims table
  std::string report_path;                              ///< OUT/report.md
  std::string html_path;                                ///< OUT/report.html
  const ReproRun* find(const std::string& file) const;  ///< a run that ran, or nullptr
};

/// Runs everything and writes the report.
/// @throws InputError when the scenarios directory or a required file is missing, or OUT cannot
///         be written
Reproduction reproduce(const ReproduceOptions& options);
std::string report_markdown(const Reproduction& r);         ///< What OUT/report.md holds.
std::string report_html(const Reproduction& r);             ///< report_html.cpp
std::string claims_text(const std::vector<Claim>& claims);  ///< for the terminal

/// Shown form of a path: relative to the working directory when below it, else absolute.
std::string shown_path(const std::string& path);
/// "armctl run FILE --set ..." for a run of the reproduction.
std::string run_command(const ReproRun& r);

}  // namespace armctl::app

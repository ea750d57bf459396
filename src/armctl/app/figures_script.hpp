#pragma once
// The pieces the figure builders share (app/figures.cpp: runs and comparisons; app/figures_tune.cpp:
// the tuning view): a figure's gnuplot script before its preamble, the small-multiples layout
// (one panel per row, one shared time axis, one legend above), and rendering scripts to images.
#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "armctl/app/figures.hpp"

namespace armctl::app::figures_detail {

struct Script {
  std::string id, caption, paper_ref, body;
  int rows = 1, cols = 1, panels = 0;
  int height = 0, width = 0;  // px; 0: from rows (row_height each) and FigureOptions::width
  // preamble's line on reusing the script; "" : the run figures' logfile hint
  std::string hint = {};
  std::string data_vars = {};  // this figure's data variables; "": render()'s common ones
  // For the figure's data file (app/figures_data.hpp): derived values whose extrema must survive
  // (e.g. qd_dot - qdot), and time windows kept row by row (a zoom panel).
  std::vector<std::function<double(std::size_t)>> series = {};
  std::vector<std::pair<double, double>> keep_all = {};
};

std::string fmt_num(double x);  // %.10g: numbers written into scripts
std::string ls(int k);          // line style of joint/run k (from 0)
std::string rel(const std::string& path,
                const std::string& from_dir);                      // path relative to a directory
std::string multiplot(const Script& s, const std::string& title);  // `set multiplot layout` + title

// ---- Small multiples ----
inline constexpr int kHeadPx = 80;  // multiplot title and the shared legend
inline constexpr int kFootPx = 55;  // bottom tic labels and the t label
inline constexpr const char* kKeyOff = "unset key\n";

struct Stack {
  int rows = 1;
  bool zoom = false;
  int panel_px = 170;
  int height() const { return kHeadPx + rows * panel_px + kFootPx; }
};
Stack stack_of(int rows, const FigureOptions& o, bool zoom = false);
// Margins (and x tics) for the panel in row `row`, column 0 (main) or 1 (zoom).
std::string panel_at(const Stack& st, int row, int col = 0);
// Before the first panel: title, the legend above the panels; after it the legend is dropped.
std::string stack_begin(const Stack& st, const std::string& title);
std::string panel_label(const std::string& text);  // a label in the panel's top-left corner
Script stack_script(std::string id, std::string caption, std::string ref, const Stack& st);

// Each script's data written once beside it (out_dir/<id>.csv: the columns it names, the rows that
// keep every extremum per pixel column; app/figures_data.hpp) and its `logfile` pointed there.
// Not with o.every > 1 (drafts thin log.csv itself).
void attach_data(std::vector<Script>& scripts, const RunData& run, const std::string& out_dir,
                 const FigureOptions& o);

// Writes each script (preamble: header, `data_vars`, terminal, styles) to out_dir/<id>.gp and,
// when options.render, runs gnuplot on it into out_dir/<id>.<format> (atomically). `source`
// names the data in the header and in errors.
std::vector<Figure> render(const std::vector<Script>& scripts, const std::string& out_dir,
                           const FigureOptions& o, const std::string& source,
                           const std::string& data_vars);

}  // namespace armctl::app::figures_detail

#pragma once
/// @file
/// The pieces the figure builders share (app/figures.cpp: runs and comparisons; app/figures_tune.cpp:
/// the tuning view): a figure's gnuplot script before its preamble, the small-multiples layout
/// (one panel per row, one shared time axis, one legend above), and rendering scripts to images.
/// Internal to the figure builders (namespace figures_detail); installed with the other headers
/// but not an interface to build on.
#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "armctl/app/figures.hpp"

namespace armctl::app::figures_detail {

/// A value derived from a log row that a curve draws (an expression of several columns).
struct Series {
  std::string column;                        ///< a log column the curve's expression reads
  std::function<double(std::size_t)> value;  ///< row -> value
};

/// A figure's gnuplot script before its preamble, with its layout.
struct Script {
  std::string id;         ///< file stem
  std::string caption;    ///< what it shows
  std::string paper_ref;  ///< "Fig. 5", or empty
  std::string body;       ///< the plot commands
  int rows = 1;           ///< multiplot rows
  int cols = 1;           ///< multiplot columns
  int panels = 0;         ///< number of panels
  int height = 0;         ///< px; 0: from rows (row_height each)
  int width = 0;          ///< px; 0: FigureOptions::width
  /// preamble's line on reusing the script; "" : the run figures' logfile hint
  std::string hint = {};
  std::string data_vars = {};  ///< this figure's data variables; "": render()'s common ones
  /// For the figure's data file (app/figures_data.hpp): derived values whose extrema must survive
  /// (e.g. qd_dot - qdot), each kept in the block of a curve that reads its `column` and at least
  /// one more, and time windows kept row by row (a zoom panel).
  std::vector<Series> series = {};
  std::vector<std::pair<double, double>> keep_all = {};  ///< [t0, t1] windows kept row by row
};

std::string fmt_num(double x);  ///< %.10g: numbers written into scripts
std::string ls(int k);          ///< line style of joint/run k (from 0)
std::string rel(const std::string& path,
                const std::string& from_dir);  ///< path relative to a directory
/// The run's log.csv, which drafts (o.every > 1) hand to gnuplot whole; InputError for a run
/// that has only log.npy (gnuplot does not read it by column name).
const std::string& csv_log_path(const RunData& run);
std::string multiplot(const Script& s,
                      const std::string& title);  ///< `set multiplot layout` + title

// ---- Small multiples ----
inline constexpr int kHeadPx = 80;                     ///< multiplot title and the shared legend
inline constexpr int kFootPx = 55;                     ///< bottom tic labels and the t label
inline constexpr const char* kKeyOff = "unset key\n";  ///< gnuplot: no legend

/// The small-multiples layout: one panel per row, optionally a zoom column.
struct Stack {
  int rows = 1;        ///< panels
  bool zoom = false;   ///< a second column zooming into the end
  int panel_px = 170;  ///< px per panel
  int height() const { return kHeadPx + rows * panel_px + kFootPx; }  ///< px, the whole figure
};
/// The layout of `rows` panels with the options' panel height.
Stack stack_of(int rows, const FigureOptions& o, bool zoom = false);
/// Margins (and x tics) for the panel in row `row`, column 0 (main) or 1 (zoom).
std::string panel_at(const Stack& st, int row, int col = 0);
/// Before the first panel: title, the legend above the panels; after it the legend is dropped.
std::string stack_begin(const Stack& st, const std::string& title);
std::string panel_label(const std::string& text);  ///< a label in the panel's top-left corner
/// An empty script laid out as `st`.
Script stack_script(std::string id, std::string caption, std::string ref, const Stack& st);

/// Each script's data written once beside it (`out_dir/<id>.bin`: one block of float64 records per
/// curve, t and the columns that curve names, with the rows that keep its extrema per pixel column;
/// app/figures_data.hpp), its `logfile` pointed there and each plot command written twice: under
/// `if (blocks)` each curve reading its own block (`binary skip=... record=...`), else (logfile
/// set to a whole log.csv) reading logfile by column names. Not with o.every > 1 (drafts thin
/// log.csv itself).
void attach_data(std::vector<Script>& scripts, const RunData& run, const std::string& out_dir,
                 const FigureOptions& o);

/// Writes each script (preamble: header, `data_vars`, terminal, styles) to `out_dir/<id>.gp` and,
/// when options.render, runs gnuplot on it into `out_dir/<id>.<format>` (atomically). `source`
/// names the data in the header and in errors.
std::vector<Figure> render(const std::vector<Script>& scripts, const std::string& out_dir,
                           const FigureOptions& o, const std::string& source,
                           const std::string& data_vars);

}  // namespace armctl::app::figures_detail

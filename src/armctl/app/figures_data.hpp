#pragma once
/// @file
/// The data a figure draws: for each curve the rows of a log that keep its extrema per pixel
/// column, written once beside the script (`out_dir/<figure>.csv`, one data block per curve) with
/// the columns the script uses, so gnuplot reads a few rows per pixel column per curve instead of
/// the whole log.csv.
///
/// Bucket rule: the log's time span [t_first, t_last] is cut into `buckets` equal intervals (at
/// least one per pixel column: buckets = the image width in px, wider than any plot area). In each
/// bucket, for every column (and every extra series) of a curve the rows of its first and last
/// sample, its minimum and its maximum are kept, and its smallest |value| when asked (a curve of
/// |x| on a log axis keeps its dips); rows with a non-finite value and rows inside a keep-all
/// window (a zoom panel) are all kept. So each pixel column draws the same vertical extent as the
/// full log, and the global max/min of every column and the first and last rows are always in the
/// file. (M4 aggregation, Jugel et al., VLDB 2014, plus the |value| minimum.)
#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "armctl/simulation/log.hpp"

namespace armctl::app {

/// Which rows of a log a figure keeps: per bucket of time the extrema of each column and series.
struct Decimation {
  int buckets = 1200;        ///< time buckets (about the figure's width in px)
  std::vector<int> columns;  ///< log columns whose extrema are kept
  std::vector<std::function<double(std::size_t)>>
      series;                                       ///< derived values (row -> value), also kept
  std::vector<std::pair<double, double>> keep_all;  ///< [t0, t1] windows kept row by row
  bool keep_small =
      true;  ///< keep each bucket's smallest |value| too (a curve of |x| on a log axis)
};

/// One data block of a figure's file: the rows one curve keeps and the log columns it fills.
struct Block {
  std::vector<int> columns;       ///< log columns (t excluded) this block's rows fill
  std::vector<std::size_t> rows;  ///< ascending row indices (decimate_rows)
  /// When set, each record of the binary block is t and value(row), the curve's drawn value,
  /// instead of t and `columns`.
  std::function<double(std::size_t)> value{};
};

/// Ascending row indices.
std::vector<std::size_t> decimate_rows(const simulation::Log& log, const Decimation& d);

/// Writes `t` and `columns` (log column indices, t excluded) of `rows` as CSV with a header,
/// numbers in log.csv's format, atomically.
void write_figure_data(const std::string& path, const simulation::Log& log,
                       const std::vector<int>& columns, const std::vector<std::size_t>& rows);

/// Where a block of a binary figure data file lies (write_figure_blocks): gnuplot reads it as
/// `binary skip=offset record=rows format='%Nfloat64'`, N = fields.
struct BinaryBlock {
  std::size_t offset = 0;  ///< bytes before the block's first value
  std::size_t rows = 0;    ///< records (one per kept row)
  int fields = 1;          ///< float64 values per record: t, then the block's columns
};

/// Writes the blocks one after another as raw float64 in the machine's byte order (no header, no
/// separators; gnuplot's `binary format=`), each row of block b as `t` and then `blocks[b].columns`
/// in that order (or `t` and `value(row)` for a block with a value), atomically. The values are the log's doubles as they are. Returns each block's
/// offset, row count and fields.
std::vector<BinaryBlock> write_figure_blocks(const std::string& path, const simulation::Log& log,
                                             const std::vector<Block>& blocks);

/// "little" or "big": the byte order write_figure_blocks writes (gnuplot's `endian=`).
const char* figure_data_endian();

/// The log columns a gnuplot script names in quotes ('e1', column('q2')), in log order, t excluded.
std::vector<int> columns_named(const simulation::Log& log, const std::string& script);

}  // namespace armctl::app

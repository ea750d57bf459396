#pragma once
/// @file
/// log.csv: a header row of column names, then one row per logged instant, full precision.
#include <cstdint>
#include <istream>
#include <memory>
#include <string>
#include <vector>

#include "armctl/io/files.hpp"
#include "armctl/simulation/log.hpp"

namespace armctl::io {

/// log.csv written as the rows come (a LogSink for simulate_into): each row is formatted into one
/// buffer of fixed size, which goes to a temporary file beside `path` whenever it cannot take
/// another row; commit() writes what is left and renames the file onto `path`. So a run of any
/// length holds one buffer, and a run that ends by an exception (destroyed uncommitted) leaves
/// nothing under the final name. The file may not grow past the limit max_log_bytes
/// (io/limits.hpp): InputError naming it, the temporary removed.
class LogCsvWriter final : public simulation::LogSink {
 public:
  static constexpr std::size_t kDefaultBufferBytes = 1 << 20;  ///< 1 MiB
  static constexpr std::size_t kCellBytes = 32;  ///< room for one number and its separator
  /// Opens the temporary beside `path` and allocates the buffer (begin() enlarges it once when a
  /// row would not fit; row() never allocates).
  /// @throws InputError naming `path` as io::TemporaryFile does
  explicit LogCsvWriter(const std::string& path, std::size_t buffer_bytes = kDefaultBufferBytes);

  void begin(const simulation::LogLayout& layout, std::size_t expected_rows) override;
  void row(const double* values) override;
  void end(const simulation::LogEnd&) override {}  ///< nothing: the file is finished by commit()
  /// Writes the buffered rows and renames the file onto `path`.
  /// @throws InputError naming `path` when a write or the rename fails (file removed)
  void commit();

  /// Bytes of the buffer: what the writer holds in memory, at most.
  std::size_t buffer_bytes() const { return capacity_; }
  /// The finished file's name, size and hash (for the run directory's manifest).
  FileDigest digest(const std::string& name) const { return {name, file_.bytes(), file_.xxh64()}; }

 private:
  void flush();
  TemporaryFile file_;
  std::unique_ptr<char[]> buf_;
  std::size_t capacity_ = 0, row_bytes_ = 0;
  char* p_ = nullptr;
  int width_ = 0;
  double max_bytes_;
};

/// Appends [p, p + n) to a log file (log.csv or log.npy) unless the file would then hold more
/// than `max_bytes` (the value of max_log_bytes).
/// @throws InputError naming the file's target with the limit's message (nothing written), or
///   as TemporaryFile::write does
void write_within_log_limit(TemporaryFile& file, const char* p, std::size_t n, double max_bytes);

/// The whole in-memory log at once (through LogCsvWriter).
void write_log_csv(const simulation::Log& log, const std::string& path);
/// Reads a log written by write_log_csv; InputError (naming the file, line and column) on a
/// missing column, a ragged row or a non-number.
/// Column names must be [A-Za-z_][A-Za-z0-9_]* (they reach gnuplot scripts and file names); size,
/// columns and rows are bounded by io/limits.hpp.
simulation::Log read_log_csv(const std::string& path);
/// The same from a stream; `path` names it in errors.
simulation::Log read_log_csv(std::istream& in, const std::string& path);
/// An empty log of the columns a header names (log.csv's first row, log.npy's log.columns.json),
/// with read_log_csv's checks of the names and their order; `path` names the file in errors.
simulation::Log log_of_columns(const std::vector<std::string>& cols, const std::string& path);

}  // namespace armctl::io

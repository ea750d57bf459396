#pragma once
/// @file
/// log.npy: the log as a NumPy array file (`np.load("log.npy")`), the binary alternative to
/// log.csv (`output.log_format: npy | both`, docs/scenario.md). Format version 1.0: the magic
/// "\x93NUMPY", version 1 0, a little-endian uint16 header length, the header dict
/// {'descr': '<f8', 'fortran_order': False, 'shape': (rows, columns), } padded with spaces and a
/// newline so that the data start at byte kNpyHeaderBytes (a multiple of 64); then the rows,
/// little-endian IEEE float64 in C order: the same doubles log.csv holds in decimal, bit for bit.
/// The column names are in log.columns.json beside it ({"columns": [...]}), the same list as
/// log.csv's header (both come from simulation::LogLayout::columns()).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "armctl/io/files.hpp"
#include "armctl/simulation/log.hpp"

namespace armctl::io {

/// Bytes before the first value: the header always takes this many, whatever the row count (the
/// dict ends in spaces that take up what the digits of the counts leave), so the row count can be
/// written into it when the run is over without moving the data.
inline constexpr std::size_t kNpyHeaderBytes = 128;

/// The kNpyHeaderBytes of a version-1.0 .npy header for a C-order float64 array of `rows` x
/// `columns` (any row count a uint64 holds).
std::string npy_header(std::uint64_t rows, std::uint64_t columns);

/// The shape a .npy header gives, as read back.
struct NpyShape {
  std::uint64_t rows = 0;       ///< the first dimension
  std::uint64_t columns = 0;    ///< the second dimension
  std::size_t data_offset = 0;  ///< bytes before the first value
};
/// Parses the header at the start of `bytes` (version 1.0 or 2.0; '<f8', C order, two dimensions:
/// what log.npy holds). InputError naming `path` and what is wrong otherwise.
NpyShape parse_npy_header(const std::string& bytes, const std::string& path);

/// log.npy written as the rows come (a LogSink, as io::LogCsvWriter): the header with the row
/// count begin() announces, then the rows copied into one buffer of fixed size that goes to a
/// temporary file beside `path` whenever it is full. commit() writes what is left, writes the true
/// row count into the header when the run gave another number (a diverged run; the manifest hash,
/// taken on the way, is then taken again from the file) and renames it onto `path`. Destroyed
/// uncommitted (an exception, Ctrl-C) it leaves nothing under the final name. Bounded by
/// max_log_bytes (io/limits.hpp) as log.csv.
class LogNpyWriter final : public simulation::LogSink {
 public:
  static constexpr std::size_t kDefaultBufferBytes = 1 << 20;  ///< 1 MiB
  /// Opens the temporary beside `path` and allocates the buffer.
  /// @throws InputError naming `path` as io::TemporaryFile does
  explicit LogNpyWriter(const std::string& path, std::size_t buffer_bytes = kDefaultBufferBytes);

  void begin(const simulation::LogLayout& layout, std::size_t expected_rows) override;
  void row(const double* values) override;
  void end(const simulation::LogEnd&) override {}  ///< nothing: the file is finished by commit()
  /// Writes the buffered rows, the row count, and renames the file onto `path`.
  /// @throws InputError naming `path` when a write or the rename fails (file removed)
  void commit();

  std::size_t rows() const { return rows_; }  ///< rows given so far
  /// The column names begin() was given (for log.columns.json).
  const std::vector<std::string>& columns() const { return columns_; }
  /// The finished file's name, size and hash (for the run directory's manifest).
  FileDigest digest(const std::string& name) const { return {name, file_.bytes(), file_.xxh64()}; }

 private:
  void flush();
  TemporaryFile file_;
  std::unique_ptr<double[]> buf_;
  std::size_t capacity_ = 0, used_ = 0;  ///< in doubles
  std::size_t width_ = 0, announced_ = 0, rows_ = 0;
  std::vector<std::string> columns_;
  double max_bytes_;
};

/// Writes `columns` to `path` (a run directory's log.columns.json) as {"columns": [...]},
/// atomically.
void write_log_columns(const std::string& path, const std::vector<std::string>& columns);
/// Reads log.npy and its column names (log.columns.json); InputError naming the file on a bad
/// header, a size that does not match the shape, a column count that differs from the names, or a
/// column name that log.csv would refuse (io::read_log_csv's rules and limits).
simulation::Log read_log_npy(const std::string& npy_path, const std::string& columns_path);

}  // namespace armctl::io

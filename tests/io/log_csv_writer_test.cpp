// The streaming log.csv writer (io/log_csv.hpp LogCsvWriter): what it writes, that it holds one
// buffer whatever the run's length, and that a stopped run leaves nothing under the final name.
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "armctl/error.hpp"
#include "armctl/io/log_csv.hpp"
#include "malloc_counter.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using armctl::io::LogCsvWriter;
using armctl::simulation::LogLayout;

namespace {

const LogLayout kLayout(2, {{"theta_hat", 5}, {"vartheta", 2}});  // the paper's 22 columns

// Row r of a made-up log: its time, then numbers of every kind the shortest format meets
// (integers, tiny, huge, negative, subnormal, zero), from a fixed seed.
std::vector<double> make_row(std::mt19937_64& rng, int r) {
  std::vector<double> v(kLayout.width());
  v[0] = r * 1e-3;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> e(-320, 300);
  for (int c = 1; c < kLayout.width(); ++c) {
    const int kind = (r + c) % 5;
    v[c] = kind == 0   ? u(rng)
           : kind == 1 ? std::ldexp(u(rng), e(rng) / 3)
           : kind == 2 ? r * c
                       : 0.0;
    if (kind == 4) v[c] = std::numeric_limits<double>::denorm_min() * (r % 7);
  }
  return v;
}

// The oracle: header, then each number by std::to_chars (the shortest round trip), ',' and '\n'.
std::string expected_text(const std::vector<std::vector<double>>& rows) {
  std::string s;
  for (int c = 0; c < kLayout.width(); ++c) s += (c ? "," : "") + kLayout.columns()[c];
  s += '\n';
  char buf[64];
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c) s += ',';
      s.append(buf, std::to_chars(buf, buf + sizeof buf, row[c]).ptr);
    }
    s += '\n';
  }
  return s;
}

std::vector<std::vector<double>> rows_of(int n) {
  std::mt19937_64 rng(7);
  std::vector<std::vector<double>> rows;
  for (int r = 0; r < n; ++r) rows.push_back(make_row(rng, r));
  return rows;
}

int files_in(const fs::path& dir) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

}  // namespace

// Bug caught: a lost or duplicated row at a buffer boundary, a last buffer never flushed, or a
// number formatted other than the shortest round trip. Buffers from one row's size (a flush
// before every row) to the default (few flushes) all give the oracle's bytes.
TEST(LogCsvWriter, EveryBufferSizeWritesTheSameBytes) {
  const auto dir = armctl::test::scratch_dir("csv-writer-bytes");
  fs::create_directories(dir);
  const auto rows = rows_of(3000);
  const std::string want = expected_text(rows);
  const std::size_t one_row = kLayout.width() * LogCsvWriter::kCellBytes + 1;
  for (const std::size_t buffer : {one_row, one_row + 7, std::size_t{4096}, std::size_t{1} << 20}) {
    const std::string path = (dir / ("log-" + std::to_string(buffer) + ".csv")).string();
    LogCsvWriter w(path, buffer);
    w.begin(kLayout, rows.size());
    for (const auto& r : rows) w.row(r.data());
    w.end({});
    w.commit();
    EXPECT_EQ(armctl::test::slurp(path), want) << "buffer " << buffer;
    EXPECT_EQ(w.digest("log.csv").bytes, want.size());
  }
}

// Bug caught: a writer that keeps the file in memory (a growing string or vector) instead of
// streaming it: 20 000 rows (~9 MB) through a 64 KiB buffer allocate nothing after begin() and
// the writer's buffer never grows.
TEST(LogCsvWriter, HoldsOnlyItsBuffer) {
  const auto dir = armctl::test::scratch_dir("csv-writer-bounded");
  fs::create_directories(dir);
  std::mt19937_64 rng(3);
  std::vector<double> row = make_row(rng, 1);
  LogCsvWriter w((dir / "log.csv").string(), 1 << 16);
  w.begin(kLayout, 20000);
  const long before = allocations.load();
  for (int r = 0; r < 20000; ++r) {
    row[0] = r * 1e-3;
    row[1] = r * 0.1;
    w.row(row.data());
  }
  EXPECT_EQ(allocations.load() - before, 0);
  EXPECT_EQ(w.buffer_bytes(), std::size_t{1} << 16);
  w.commit();
  EXPECT_GT(fs::file_size(dir / "log.csv"), std::uintmax_t{20} << 16);  // it did reach the disk
}

// Bug caught: a run stopped part-way (the size limit here; any exception alike) leaving a
// half-written log.csv, or a temporary file, behind; and the limit's message not naming it.
TEST(LogCsvWriter, StoppedWriterLeavesNothing) {
  const auto dir = armctl::test::scratch_dir("csv-writer-stopped");
  fs::create_directories(dir);
  const auto rows = rows_of(2000);
  ::setenv("ARMCTL_LIMIT_MAX_LOG_BYTES", "100000", 1);
  std::string message;
  try {
    LogCsvWriter w((dir / "log.csv").string(), 4096);
    w.begin(kLayout, rows.size());
    for (const auto& r : rows) w.row(r.data());
    w.commit();
  } catch (const armctl::InputError& e) {
    message = e.what();
  }
  ::unsetenv("ARMCTL_LIMIT_MAX_LOG_BYTES");
  EXPECT_NE(message.find("max_log_bytes"), std::string::npos) << message;
  EXPECT_NE(message.find("ARMCTL_LIMIT_MAX_LOG_BYTES"), std::string::npos) << message;
  EXPECT_EQ(files_in(dir), 0);
  {  // destroyed without commit(): removed too
    LogCsvWriter w((dir / "log.csv").string(), 4096);
    w.begin(kLayout, rows.size());
    for (const auto& r : rows) w.row(r.data());
  }
  EXPECT_EQ(files_in(dir), 0);
}

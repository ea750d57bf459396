// The streaming log.npy writer and reader (io/log_npy.hpp): the header a NumPy reader expects, the
// row count written into it at commit without moving the data, the manifest hash of what is on
// disk, bit-exact values, and that a stopped run leaves nothing. (That NumPy itself loads the file
// is tested from Python: python/tests/test_log_npy.py.)
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "armctl/error.hpp"
#include "armctl/io/log_npy.hpp"
#include "armctl/io/xxh64.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using armctl::io::kNpyHeaderBytes;
using armctl::io::LogNpyWriter;
using armctl::io::npy_header;
using armctl::io::parse_npy_header;
using armctl::simulation::LogLayout;

namespace {

const LogLayout kLayout(2, {{"theta_hat", 5}, {"vartheta", 2}});  // the paper's 22 columns

// Row r: values of every kind (negative zero, subnormal, NaN, infinities, random bits).
std::vector<std::vector<double>> rows_of(int n) {
  std::mt19937_64 rng(11);
  std::vector<std::vector<double>> rows;
  for (int r = 0; r < n; ++r) {
    std::vector<double> v(kLayout.width());
    v[0] = r * 1e-3;
    for (int c = 1; c < kLayout.width(); ++c) v[c] = std::bit_cast<double>(rng());
    v[1] = -0.0, v[2] = std::numeric_limits<double>::denorm_min() * r;
    v[3] = r % 3 ? std::numeric_limits<double>::infinity() : std::nan("");
    rows.push_back(v);
  }
  return rows;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int files_in(const fs::path& dir) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

// Writes `rows` announcing `announced` rows; returns the file's bytes, the digest in `d`.
std::string write(const fs::path& dir, const std::vector<std::vector<double>>& rows,
                  std::size_t announced, armctl::io::FileDigest& d, std::size_t buffer = 4096) {
  LogNpyWriter w((dir / "log.npy").string(), buffer);
  w.begin(kLayout, announced);
  for (const auto& r : rows) w.row(r.data());
  w.commit();
  d = w.digest("log.npy");
  return slurp(dir / "log.npy");
}

}  // namespace

// Bug caught: a header NumPy refuses (wrong magic/version, a length not making the data start on
// a 64-byte boundary, no closing newline) or a shape field whose width changes with the count
// (so that writing the final count would move the data). Checked for 0, small and the largest
// uint64 counts: every header is kNpyHeaderBytes long and reads back to its counts.
TEST(LogNpy, HeaderIsFixedLengthForAnyRowCount) {
  for (const std::uint64_t rows :
       {std::uint64_t{0}, std::uint64_t{1}, std::uint64_t{20001}, std::uint64_t{1} << 31,
        std::numeric_limits<std::uint64_t>::max()}) {
    const std::string h = npy_header(rows, 100);
    ASSERT_EQ(h.size(), kNpyHeaderBytes);
    EXPECT_EQ(h.compare(0, 8, std::string("\x93NUMPY\x01\x00", 8)), 0);
    const std::size_t len = static_cast<unsigned char>(h[8]) |
                            (static_cast<std::size_t>(static_cast<unsigned char>(h[9])) << 8);
    EXPECT_EQ(10 + len, kNpyHeaderBytes);
    EXPECT_EQ(kNpyHeaderBytes % 64, 0u);
    EXPECT_EQ(h.back(), '\n');
    EXPECT_EQ(h.substr(10, 16), "{'descr': '<f8',");
    const auto s = parse_npy_header(h, "x.npy");
    EXPECT_EQ(s.rows, rows);
    EXPECT_EQ(s.columns, 100u);
    EXPECT_EQ(s.data_offset, kNpyHeaderBytes);
  }
}

// Bug caught: a lost row at a buffer boundary, a value altered on the way (NaN payloads, -0,
// subnormals), or rows in the wrong order: the data after the header are the rows' bytes, and
// read_log_npy gives them back bit for bit, for buffers from one row to many.
TEST(LogNpy, WritesTheRowsBitForBit) {
  const auto dir = armctl::test::scratch_dir("npy-writer-bits");
  fs::create_directories(dir);
  const auto rows = rows_of(1500);
  std::string data;
  for (const auto& r : rows) data.append(reinterpret_cast<const char*>(r.data()), r.size() * 8);
  const std::size_t row_bytes = 8 * static_cast<std::size_t>(kLayout.width());
  for (const std::size_t buffer : {std::size_t{1}, 7 * row_bytes, std::size_t{1} << 20}) {
    armctl::io::FileDigest d;
    const std::string bytes = write(dir, rows, rows.size(), d, buffer);
    ASSERT_EQ(bytes.size(), kNpyHeaderBytes + data.size()) << buffer;
    EXPECT_EQ(bytes.substr(0, kNpyHeaderBytes), npy_header(rows.size(), kLayout.width()));
    EXPECT_TRUE(bytes.substr(kNpyHeaderBytes) == data) << buffer;
    EXPECT_EQ(d.bytes, bytes.size());
    EXPECT_EQ(d.xxh64, armctl::io::xxh64(bytes.data(), bytes.size()));
  }
  armctl::io::write_log_columns((dir / "log.columns.json").string(), kLayout.columns());
  const auto log =
      armctl::io::read_log_npy((dir / "log.npy").string(), (dir / "log.columns.json").string());
  ASSERT_EQ(log.rows(), rows.size());
  EXPECT_EQ(log.columns(), kLayout.columns());
  for (std::size_t r = 0; r < rows.size(); ++r)
    EXPECT_EQ(std::memcmp(log.row_data(r), rows[r].data(), rows[r].size() * 8), 0) << r;
}

// Bug caught: a run that stops early (a diverged one) keeping the announced count in the header
// (NumPy would refuse the file, or read rows that are not there), a patch that changes the
// header's length (the data shifted), or a manifest hash of the bytes before the patch. Announced
// counts of 20 digits (2^64 - 1) and 0 both end as the true count.
TEST(LogNpy, TrueRowCountWrittenAtCommit) {
  const auto dir = armctl::test::scratch_dir("npy-writer-patch");
  fs::create_directories(dir);
  const auto rows = rows_of(37);
  for (const std::size_t announced :
       {std::numeric_limits<std::size_t>::max(), std::size_t{0}, std::size_t{1} << 40}) {
    armctl::io::FileDigest d;
    const std::string bytes = write(dir, rows, announced, d);
    ASSERT_EQ(bytes.size(), kNpyHeaderBytes + rows.size() * kLayout.width() * 8);
    const auto s = parse_npy_header(bytes, "log.npy");
    EXPECT_EQ(s.rows, rows.size());
    EXPECT_EQ(s.data_offset, kNpyHeaderBytes);
    EXPECT_EQ(bytes.substr(0, kNpyHeaderBytes), npy_header(rows.size(), kLayout.width()));
    EXPECT_EQ(std::memcmp(bytes.data() + kNpyHeaderBytes, rows[0].data(), 8 * rows[0].size()), 0);
    EXPECT_EQ(d.xxh64, armctl::io::xxh64(bytes.data(), bytes.size())) << announced;
  }
}

// Bug caught: a header of another array read as a log: other dtype, Fortran order, one or three
// dimensions, a count past 64 bits; and NumPy's own spellings (no spaces, a trailing comma) refused.
TEST(LogNpy, HeaderParserAcceptsOnlyTwoDimensionalCOrderFloat64) {
  const auto with_dict = [](const std::string& dict) {
    std::string h = std::string("\x93NUMPY\x01\x00", 8) + "  " + dict;
    h[8] = static_cast<char>(dict.size() & 0xff), h[9] = static_cast<char>(dict.size() >> 8);
    return h;
  };
  const auto s = parse_npy_header(
      with_dict("{'descr':'<f8','fortran_order':False,'shape':(3,4,),}\n"), "x.npy");
  EXPECT_EQ(s.rows, 3u);
  EXPECT_EQ(s.columns, 4u);
  for (const char* bad :
       {"{'descr': '<f4', 'fortran_order': False, 'shape': (3, 4), }",
        "{'descr': '>f8', 'fortran_order': False, 'shape': (3, 4), }",
        "{'descr': '<f8', 'fortran_order': True, 'shape': (3, 4), }",
        "{'descr': '<f8', 'fortran_order': False, 'shape': (12,), }",
        "{'descr': '<f8', 'fortran_order': False, 'shape': (3, 4, 1), }",
        "{'descr': '<f8', 'fortran_order': False, 'shape': (18446744073709551616, 4), }",
        "{'descr': '<f8', 'fortran_order': False}"})
    EXPECT_THROW(parse_npy_header(with_dict(bad), "x.npy"), armctl::InputError) << bad;
}

// Bug caught: a file cut short or a header lying about its shape read as a log (rows of garbage
// or a read past the end), or columns that do not match their names accepted.
TEST(LogNpy, ReaderRefusesInconsistentFiles) {
  const auto dir = armctl::test::scratch_dir("npy-reader-bad");
  fs::create_directories(dir);
  const auto rows = rows_of(10);
  armctl::io::FileDigest d;
  const std::string bytes = write(dir, rows, rows.size(), d);
  const std::string npy = (dir / "log.npy").string(), cols = (dir / "log.columns.json").string();
  armctl::io::write_log_columns(cols, kLayout.columns());
  EXPECT_NO_THROW(armctl::io::read_log_npy(npy, cols));
  std::ofstream(npy, std::ios::binary) << bytes.substr(0, bytes.size() - 8);  // cut short
  EXPECT_THROW(armctl::io::read_log_npy(npy, cols), armctl::InputError);
  std::ofstream(npy, std::ios::binary) << "not a numpy file at all, long enough to parse";
  EXPECT_THROW(armctl::io::read_log_npy(npy, cols), armctl::InputError);
  std::ofstream(npy, std::ios::binary) << bytes;
  auto fewer = kLayout.columns();
  fewer.pop_back();
  armctl::io::write_log_columns(cols, fewer);
  EXPECT_THROW(armctl::io::read_log_npy(npy, cols), armctl::InputError);
}

// Bug caught: a run stopped part-way (the size limit, or any exception: destroyed uncommitted)
// leaving a half-written log.npy or its temporary behind.
TEST(LogNpy, StoppedWriterLeavesNothing) {
  const auto dir = armctl::test::scratch_dir("npy-writer-stopped");
  fs::create_directories(dir);
  const auto rows = rows_of(2000);
  ::setenv("ARMCTL_LIMIT_MAX_LOG_BYTES", "100000", 1);
  std::string message;
  try {
    armctl::io::FileDigest d;
    write(dir, rows, rows.size(), d);
  } catch (const armctl::InputError& e) {
    message = e.what();
  }
  ::unsetenv("ARMCTL_LIMIT_MAX_LOG_BYTES");
  EXPECT_NE(message.find("max_log_bytes"), std::string::npos) << message;
  EXPECT_EQ(files_in(dir), 0);
  {
    LogNpyWriter w((dir / "log.npy").string(), 4096);
    w.begin(kLayout, rows.size());
    for (const auto& r : rows) w.row(r.data());
  }
  EXPECT_EQ(files_in(dir), 0);
}

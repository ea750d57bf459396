#include "armctl/io/log_csv.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include <fmt/format.h>

#include "armctl/error.hpp"
#include "armctl/io/files.hpp"
#include "armctl/io/limits.hpp"
#include "armctl/io/shortest_double.hpp"

namespace armctl::io {

// The shortest decimal that reads back to x, laid out exactly as std::to_chars(first, last, x)
// writes it (C++17 plain format: fixed or scientific, whichever is shorter, fixed on a tie;
// exponent of at least two digits; integers of 2^53 or more exactly), from fmt's Dragonbox digits
// (faster than libstdc++'s). Infinities, NaN and integers of 2^53 or more go to std::to_chars
// itself. Agreement with std::to_chars is tested on ~4.2 x 10^6 doubles and on every layout
// (digit count x place of the point, tests/io/log_csv_test.cpp).
namespace {
static_assert(std::endian::native == std::endian::little, "digits8 lays digits out little-endian");
constexpr char kPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";
constexpr std::uint64_t kPow10[18] = {1ULL,
                                      10ULL,
                                      100ULL,
                                      1000ULL,
                                      10000ULL,
                                      100000ULL,
                                      1000000ULL,
                                      10000000ULL,
                                      100000000ULL,
                                      1000000000ULL,
                                      10000000000ULL,
                                      100000000000ULL,
                                      1000000000000ULL,
                                      10000000000000ULL,
                                      100000000000000ULL,
                                      1000000000000000ULL,
                                      10000000000000000ULL,
                                      100000000000000000ULL};
// v < 10^8 as its eight ASCII digits in one word, the first digit in the lowest byte (so that a
// little-endian store writes them in order), without a division in the loop: two 4-digit lanes,
// split into 2-digit lanes (x 10486 / 2^20 is x / 100 for x < 10^4), then into digits
// (x 103 / 2^10 is x / 10 for x < 100); both exact over those whole ranges.
std::uint64_t digits8(std::uint32_t v) {
  const std::uint64_t x = (v / 10000) | (static_cast<std::uint64_t>(v % 10000) << 32);
  const std::uint64_t hundreds = ((x * 10486) >> 20) & 0x0000007F0000007FULL;
  const std::uint64_t pairs = hundreds | ((x - hundreds * 100) << 16);
  const std::uint64_t tens = ((pairs * 103) >> 10) & 0x000F000F000F000FULL;
  return (tens | ((pairs - tens * 10) << 8)) + 0x3030303030303030ULL;
}
void store8(char* p, std::uint64_t w) { std::memcpy(p, &w, 8); }
// Decimal digits of 0 < v < 10^17: the bit length gives the count to within one (1233 / 4096 ~
// log10 2), a table comparison settles it.
int digit_count(std::uint64_t v) {
  const int t = ((64 - __builtin_clzll(v)) * 1233) >> 12;
  return t + (v >= kPow10[t]);
}
// "e+dd", "e-ddd": the exponent as std::to_chars writes it (at least two digits).
char* write_exponent(char* p, int e10) {
  *p++ = 'e', *p++ = e10 < 0 ? '-' : '+';
  const int a = e10 < 0 ? -e10 : e10;
  if (a >= 100) {
    *p++ = static_cast<char>('0' + a / 100);
    std::memcpy(p, kPairs + 2 * (a % 100), 2);
  } else {
    std::memcpy(p, kPairs + 2 * a, 2);
  }
  return p + 2;
}
}  // namespace

char* write_shortest(char* p, double x) {
  if (x == 0) {  // "0" or "-0"
    if (std::signbit(x)) *p++ = '-';
    *p = '0';
    return p + 1;
  }
  if (!std::isfinite(x)) return std::to_chars(p, p + 32, x).ptr;
  if (x < 0) *p++ = '-', x = -x;
  const auto dec = fmt::detail::dragonbox::to_decimal(x);
  std::uint64_t sig = dec.significand;
  int e = dec.exponent;  // x = sig 10^e
  while (sig % 10 == 0) sig /= 10, ++e;
  const int nd = digit_count(sig);
  // The digits left-aligned in 17 places, zero-filled on the right: the first, then two words of
  // eight (W1: places 1-8, W2: 9-16). Kept in registers and stored whole (reading back stored
  // bytes with a wider load would stall the store buffer).
  const std::uint64_t left = sig * kPow10[17 - nd];
  const char d0 = static_cast<char>('0' + left / 10000000000000000ULL);
  const std::uint64_t W1 = digits8(static_cast<std::uint32_t>(left / 100000000ULL % 100000000ULL));
  const std::uint64_t W2 = digits8(static_cast<std::uint32_t>(left % 100000000ULL));
  const int e10 = e + nd - 1;  // scientific exponent
  const int abs_e10 = e10 < 0 ? -e10 : e10;
  const int sci_len = nd + (nd > 1 ? 1 : 0) + 2 + (abs_e10 >= 100 ? 3 : 2);
  const int point = nd + e;  // digits before the point in the fixed form
  const int fix_len = e >= 0 ? point : (point > 0 ? nd + 1 : 2 - e);
  // Whole-word stores; past the number they leave scratch (kShortestScratch).
  if (fix_len <= sci_len) {
    if (e >= 0) {
      // std::to_chars writes a fixed-form integer of 2^53 or more with its exact digits, not the
      // shortest ones padded with zeros (below 2^53, at most 16 digits, the two agree).
      if (e > 0 && x >= 9007199254740992.0) return std::to_chars(p, p + 32, x).ptr;
      p[0] = d0, store8(p + 1, W1), store8(p + 9, W2);  // the digits, then zeros: point <= 17
      return p + point;
    }
    if (point > 0) {  // ddd.ddd: the digits after the point moved one place right
      p[0] = d0;
      if (point <= 8) {
        store8(p + 1, W1);
        p[point] = '.';
        store8(p + point + 1, W1 >> (8 * (point - 1)));
        store8(p + 10, W2);
      } else {
        store8(p + 1, W1);
        store8(p + 9, W2);
        p[point] = '.';
        store8(p + point + 1, W2 >> (8 * (point - 9)));
      }
      return p + nd + 1;
    }
    // 0.00ddd: at most three zeros after the point (more makes the scientific form shorter)
    std::memcpy(p, "0.000000", 8);
    p += 2 - point;
    p[0] = d0, store8(p + 1, W1), store8(p + 9, W2);
    return p + nd;
  }
  p[0] = d0;
  p[1] = '.';
  store8(p + 2, W1);
  store8(p + 10, W2);
  return write_exponent(p + (nd > 1 ? nd + 1 : 1), e10);
}

LogCsvWriter::LogCsvWriter(const std::string& path, std::size_t buffer_bytes)
    : file_(path),
      buf_(new char[buffer_bytes]),
      capacity_(buffer_bytes),
      p_(buf_.get()),
      max_bytes_(limit_value(kMaxLogBytes)) {}

void write_within_log_limit(TemporaryFile& file, const char* p, std::size_t n, double max_bytes) {
  const double total = static_cast<double>(file.bytes() + n);
  if (total > max_bytes) throw InputError(file.target(), limit_message(kMaxLogBytes, total));
  file.write(p, n);
}

void LogCsvWriter::flush() {
  write_within_log_limit(file_, buf_.get(), static_cast<std::size_t>(p_ - buf_.get()), max_bytes_);
  p_ = buf_.get();
}

void LogCsvWriter::begin(const simulation::LogLayout& layout, std::size_t) {
  width_ = layout.width();
  row_bytes_ = static_cast<std::size_t>(width_) * kCellBytes + kShortestScratch;
  std::string header;
  for (const auto& c : layout.columns()) {
    if (!header.empty()) header += ',';
    header += c;
  }
  header += '\n';
  const std::size_t need = std::max(row_bytes_, header.size());
  if (need > capacity_) {  // once, before any row: a buffer always holds a whole row
    flush();
    buf_.reset(new char[need]);
    capacity_ = need;
    p_ = buf_.get();
  }
  if (static_cast<std::size_t>(buf_.get() + capacity_ - p_) < header.size()) flush();
  p_ = std::copy(header.begin(), header.end(), p_);
}

void LogCsvWriter::row(const double* v) {
  // Shortest representation that reads back to the same double.
  if (static_cast<std::size_t>(buf_.get() + capacity_ - p_) < row_bytes_) flush();
  char* p = p_;
  for (int c = 0; c < width_; ++c) {
    if (c) *p++ = ',';
    p = write_shortest(p, v[c]);
  }
  *p++ = '\n';
  p_ = p;
}

void LogCsvWriter::commit() {
  flush();
  file_.commit();
}

void write_log_csv(const simulation::Log& log, const std::string& path) {
  LogCsvWriter w(path);
  w.begin(log.layout(), log.rows());
  for (std::size_t r = 0; r < log.rows(); ++r) w.row(log.row_data(r));
  w.end(log.end_state());
  w.commit();
}

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

std::string stem(const std::string& col) {
  std::size_t end = col.size();
  while (end > 0 && std::isdigit(static_cast<unsigned char>(col[end - 1]))) --end;
  return col.substr(0, end);
}

// The log's shape from its header: joints (the q block), then the fixed blocks in order, then the
// controller channels name1..namek, then (new logs) the velocity blocks.
simulation::Log log_of_header(const std::vector<std::string>& cols, const std::string& path) {
  // Count joints from the q block, then check the fixed blocks are complete and in order.
  int n = 0;
  while (1 + n < static_cast<int>(cols.size()) && cols[1 + n] == fmt::format("q{}", n + 1)) ++n;
  if (cols.empty() || cols[0] != "t") throw InputError(path + ": header", "missing column 't'");
  if (n == 0) throw InputError(path + ": header", "missing columns q1..qn");
  int c = 1;
  for (const char* block : {"q", "qd", "e", "tau", "tau_cmd"})
    for (int i = 0; i < n; ++i, ++c) {
      const std::string want = fmt::format("{}{}", block, i + 1);
      if (c >= static_cast<int>(cols.size()) || cols[c] != want)
        throw InputError(path + ": header",
                         fmt::format("missing column '{}' (column {})", want, c + 1));
    }
  // The ground-truth velocity blocks qdot1..n, qd_dot1..n close the header (absent in old logs).
  int end = static_cast<int>(cols.size());
  bool velocity = end - c >= 2 * n;
  for (int i = 0; velocity && i < n; ++i)
    velocity = cols[end - 2 * n + i] == fmt::format("qdot{}", i + 1) &&
               cols[end - n + i] == fmt::format("qd_dot{}", i + 1);
  if (velocity) end -= 2 * n;
  std::vector<control::Channel> channels;
  for (; c < end; ++c) {
    const std::string s = stem(cols[c]);
    if (s.empty() || s == cols[c])
      throw InputError(path + ": header", "column '" + cols[c] + "' is not of the form name<k>");
    if (!channels.empty() && channels.back().name == s)
      ++channels.back().size;
    else
      channels.push_back({s, 1});
  }
  return simulation::Log(n, channels, velocity);
}

// Column names reach gnuplot scripts and figure file names: only [A-Za-z_][A-Za-z0-9_]* passes.
void check_column_names(const std::vector<std::string>& cols, const std::string& path) {
  enforce_limit(kMaxLogColumns, static_cast<double>(cols.size()), path + ": header");
  for (std::size_t k = 0; k < cols.size(); ++k) {
    const std::string& c = cols[k];
    bool ok = !c.empty() && !std::isdigit(static_cast<unsigned char>(c[0]));
    for (unsigned char ch : c) ok = ok && (std::isalnum(ch) || ch == '_');
    if (!ok)
      throw InputError(fmt::format("{}: header, column {}", path, k + 1),
                       "a column name is letters, digits and '_' (as armctl run writes them)");
  }
}

double parse_cell(const std::string& cell, bool& ok) {
  double v = 0;
  const char* end = cell.data() + cell.size();
  // std::from_chars reads subnormals (5e-324, as run writes them) where std::stod refuses them.
  const auto r = std::from_chars(cell.data(), end, v);
  ok = r.ec == std::errc() && r.ptr == end;
  return v;
}

}  // namespace

simulation::Log log_of_columns(const std::vector<std::string>& cols, const std::string& path) {
  check_column_names(cols, path);
  return log_of_header(cols, path);
}

simulation::Log read_log_csv(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path, "is a directory, not a log file");
  if (!std::filesystem::is_regular_file(path, ec))  // a device or FIFO would be read forever
    throw InputError(path, std::filesystem::exists(path, ec) ? "not a regular file"
                                                             : "cannot open the log file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open the log file");
  const auto bytes = std::filesystem::file_size(path, ec);
  if (!ec) enforce_limit(kMaxLogBytes, static_cast<double>(bytes), path);
  return read_log_csv(in, path);
}

simulation::Log read_log_csv(std::istream& in, const std::string& path) {
  const double max_rows = limit_value(kMaxLogRows);
  std::string header;
  if (!std::getline(in, header)) throw InputError(path, "empty file: expected a header row");
  if (!header.empty() && header.back() == '\r') header.pop_back();
  const auto cols = split(header);
  simulation::Log log = log_of_columns(cols, path);
  std::string line;
  std::vector<double> row(cols.size());
  long line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const auto cells = split(line);
    if (cells.size() != cols.size())
      throw InputError(fmt::format("{}: line {}", path, line_no),
                       fmt::format("expected {} values, got {}", cols.size(), cells.size()));
    for (std::size_t k = 0; k < cells.size(); ++k) {
      bool ok = false;
      row[k] = parse_cell(cells[k], ok);
      if (!ok)
        throw InputError(fmt::format("{}: line {}, column '{}'", path, line_no, cols[k]),
                         "expected a number, got '" + cells[k].substr(0, 40) + "'");
    }
    if (static_cast<double>(log.rows()) >= max_rows)
      throw InputError(fmt::format("{}: line {}", path, line_no),
                       limit_message(kMaxLogRows, max_rows + 1));
    log.append_raw(row);
  }
  if (log.rows() == 0) throw InputError(path, "no data rows");
  return log;
}

}  // namespace armctl::io

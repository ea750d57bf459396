#include "armctl/io/log_npy.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

#include <fmt/format.h>

#include "armctl/error.hpp"
#include "armctl/io/limits.hpp"
#include "armctl/io/log_csv.hpp"
#include "armctl/json.hpp"

namespace armctl::io {

static_assert(std::endian::native == std::endian::little, "log.npy holds '<f8' as in memory");

namespace {
constexpr char kMagic[] = "\x93NUMPY";
constexpr std::size_t kMagicBytes = 6;
constexpr std::size_t kMaxDictBytes = 10000;  // numpy.lib.format's max_header_size

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// The text of the value of 'key' in the header dict, up to the next ',' outside parentheses (or
// the closing '}'), spaces trimmed; "" when the key is not there.
std::string value_of(const std::string& dict, const std::string& key) {
  std::size_t p = dict.find("'" + key + "'");
  if (p == std::string::npos) return "";
  p += key.size() + 2;
  while (p < dict.size() && is_space(dict[p])) ++p;
  if (p >= dict.size() || dict[p] != ':') return "";
  std::size_t b = p + 1, depth = 0, e = b;
  for (; e < dict.size(); ++e) {
    if (dict[e] == '(') ++depth;
    if (dict[e] == ')' && depth) --depth;
    if (!depth && (dict[e] == ',' || dict[e] == '}')) break;
  }
  while (b < e && is_space(dict[b])) ++b;
  while (e > b && is_space(dict[e - 1])) --e;
  return dict.substr(b, e - b);
}

// "(rows, columns)": two decimal counts that fit in 64 bits.
bool read_shape(const std::string& v, NpyShape& s) {
  if (v.size() < 5 || v.front() != '(' || v.back() != ')') return false;
  const char* p = v.data() + 1;
  const char* end = v.data() + v.size() - 1;
  std::uint64_t n[2];
  for (int k = 0; k < 2; ++k) {
    while (p < end && is_space(*p)) ++p;
    const auto r = std::from_chars(p, end, n[k]);
    if (r.ec != std::errc()) return false;
    p = r.ptr;
    while (p < end && is_space(*p)) ++p;
    if (k == 0 && (p == end || *p++ != ',')) return false;
  }
  if (p < end && *p == ',') ++p;  // (rows, columns,) is a tuple too
  while (p < end && is_space(*p)) ++p;
  if (p != end) return false;
  s.rows = n[0], s.columns = n[1];
  return true;
}
}  // namespace

std::string npy_header(std::uint64_t rows, std::uint64_t columns) {
  std::string h(kNpyHeaderBytes, ' ');
  std::memcpy(h.data(), kMagic, kMagicBytes);
  h[6] = '\x01', h[7] = '\x00';                         // format version 1.0
  const std::size_t dict_bytes = kNpyHeaderBytes - 10;  // after the uint16 length
  h[8] = static_cast<char>(dict_bytes & 0xff), h[9] = static_cast<char>(dict_bytes >> 8);
  // 51 + 20 + 2 + 20 + 4 = 97 characters at most (uint64 counts), < dict_bytes - 1
  const std::string dict =
      fmt::format("{{'descr': '<f8', 'fortran_order': False, 'shape': ({}, {}), }}", rows, columns);
  std::copy(dict.begin(), dict.end(), h.begin() + 10);
  h.back() = '\n';
  return h;
}

NpyShape parse_npy_header(const std::string& bytes, const std::string& path) {
  const auto bad = [&](const std::string& why) {
    return InputError(path, why + " (log.npy is written by `armctl run` with log_format npy)");
  };
  if (bytes.size() < 10 || bytes.compare(0, kMagicBytes, kMagic, kMagicBytes) != 0)
    throw bad("not a NumPy .npy file (no \\x93NUMPY magic)");
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(bytes[k]); };
  const int major = byte(6);
  if (major != 1 && major != 2) throw bad(fmt::format("npy format version {} unknown", major));
  std::size_t len = byte(8) | (std::size_t{byte(9)} << 8), start = 10;
  if (major == 2) {
    if (bytes.size() < 12) throw bad("truncated header");
    len |= (std::size_t{byte(10)} << 16) | (std::size_t{byte(11)} << 24);
    start = 12;
  }
  if (len > kMaxDictBytes) throw bad("header longer than NumPy's own limit of 10000 bytes");
  if (bytes.size() < start + len) throw bad("truncated header");
  const std::string dict = bytes.substr(start, len);
  if (value_of(dict, "descr") != "'<f8'")
    throw bad("expected 'descr': '<f8' (little-endian float64)");
  if (value_of(dict, "fortran_order") != "False")
    throw bad("expected 'fortran_order': False (C order)");
  NpyShape s;
  if (!read_shape(value_of(dict, "shape"), s))
    throw bad("expected a two-dimensional 'shape': (rows, columns) of 64-bit counts");
  s.data_offset = start + len;
  return s;
}

LogNpyWriter::LogNpyWriter(const std::string& path, std::size_t buffer_bytes)
    : file_(path),
      buf_(new double[std::max<std::size_t>(buffer_bytes / sizeof(double), 1)]),
      capacity_(std::max<std::size_t>(buffer_bytes / sizeof(double), 1)),
      max_bytes_(limit_value(kMaxLogBytes)) {}

void LogNpyWriter::flush() {
  write_within_log_limit(file_, reinterpret_cast<const char*>(buf_.get()), used_ * sizeof(double),
                         max_bytes_);
  used_ = 0;
}

void LogNpyWriter::begin(const simulation::LogLayout& layout, std::size_t expected_rows) {
  width_ = static_cast<std::size_t>(layout.width());
  columns_ = layout.columns();
  announced_ = expected_rows;
  rows_ = 0;
  if (width_ > capacity_) {  // once, before any row: the buffer always holds a whole row
    buf_.reset(new double[width_]);
    capacity_ = width_;
  }
  const std::string h = npy_header(announced_, width_);
  file_.write(h.data(), h.size());
}

void LogNpyWriter::row(const double* v) {
  if (capacity_ - used_ < width_) flush();
  std::memcpy(buf_.get() + used_, v, width_ * sizeof(double));
  used_ += width_;
  ++rows_;
}

void LogNpyWriter::commit() {
  flush();
  if (rows_ != announced_) {  // a run that stopped early: the true count, same header length
    const std::string h = npy_header(rows_, width_);
    file_.rewrite(0, h.data(), h.size());
  }
  file_.commit();
}

void write_log_columns(const std::string& path, const std::vector<std::string>& columns) {
  const Json j = {{"columns", columns}};
  write_file_atomically(path, [&](std::ostream& out) { out << j.dump() << '\n'; });
}

namespace {

std::vector<std::string> read_columns(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(path, "missing: log.npy's column names (written with it by `armctl run`)");
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec) enforce_limit(kMaxInputBytes, static_cast<double>(size), path);
  std::ifstream in(path);
  Json j;
  try {
    j = Json::parse(in);
  } catch (const std::exception& e) {
    throw InputError(path, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("columns") || !j["columns"].is_array())
    throw InputError(path, "expected {\"columns\": [names...]} (as armctl run writes it)");
  std::vector<std::string> cols;
  for (const auto& c : j["columns"]) {
    if (!c.is_string()) throw InputError(path + ": columns", "expected column names (strings)");
    cols.push_back(c.get<std::string>());
  }
  return cols;
}

}  // namespace

simulation::Log read_log_npy(const std::string& npy_path, const std::string& columns_path) {
  const std::vector<std::string> cols = read_columns(columns_path);
  simulation::Log log = log_of_columns(cols, columns_path);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(npy_path, ec))
    throw InputError(npy_path, "not a regular file");
  const std::uint64_t size = std::filesystem::file_size(npy_path, ec);
  enforce_limit(kMaxLogBytes, static_cast<double>(size), npy_path);
  std::ifstream in(npy_path, std::ios::binary);
  std::string head(std::min<std::uint64_t>(size, 1 << 16), '\0');
  if (!in || !in.read(head.data(), static_cast<std::streamsize>(head.size())))
    throw InputError(npy_path, "cannot read the file");
  const NpyShape s = parse_npy_header(head, npy_path);
  if (s.columns != cols.size())
    throw InputError(npy_path, fmt::format("has {} columns but {} names {}", s.columns,
                                           columns_path, cols.size()));
  const std::uint64_t data = size - std::min<std::uint64_t>(size, s.data_offset);
  if (s.columns == 0 || s.rows > data / 8 / s.columns || data != s.rows * s.columns * 8)
    throw InputError(npy_path, fmt::format("holds {} bytes of data, not the {} x {} float64 its "
                                           "header gives (a file cut short?)",
                                           data, s.rows, s.columns));
  if (s.rows == 0) throw InputError(npy_path, "no data rows");
  enforce_limit(kMaxLogRows, static_cast<double>(s.rows), npy_path);
  in.seekg(static_cast<std::streamoff>(s.data_offset));
  log.reserve(s.rows);
  std::vector<double> row(cols.size());
  for (std::uint64_t r = 0; r < s.rows; ++r) {
    if (!in.read(reinterpret_cast<char*>(row.data()),
                 static_cast<std::streamsize>(row.size() * sizeof(double))))
      throw InputError(npy_path, fmt::format("cannot read row {}", r + 1));
    log.append_raw(row);
  }
  return log;
}

}  // namespace armctl::io

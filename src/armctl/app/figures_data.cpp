#include "armctl/app/figures_data.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <regex>

#include "armctl/io/files.hpp"
#include "armctl/io/shortest_double.hpp"

namespace armctl::app {

namespace {

// Per bucket and series: the rows of the first, last, min, max and min |value| samples.
struct Extrema {
  std::size_t first = 0, last = 0, lo = 0, hi = 0, small = 0;
  double vlo = 0, vhi = 0, vsmall = 0;
  bool any = false;
  void add(std::size_t row, double v) {
    if (!any) {
      first = last = lo = hi = small = row;
      vlo = vhi = v, vsmall = std::abs(v);
      any = true;
      return;
    }
    last = row;
    if (v < vlo) vlo = v, lo = row;
    if (v > vhi) vhi = v, hi = row;
    if (std::abs(v) < vsmall) vsmall = std::abs(v), small = row;
  }
};

}  // namespace

std::vector<std::size_t> decimate_rows(const simulation::Log& log, const Decimation& d) {
  const std::size_t rows = log.rows();
  if (rows == 0) return {};
  const int B = std::max(1, d.buckets);
  const double t0 = log.t(0), span = log.t(rows - 1) - t0;
  const auto bucket = [&](std::size_t r) {
    if (!(span > 0)) return 0;
    return std::clamp(static_cast<int>((log.t(r) - t0) / span * B), 0, B - 1);
  };
  std::vector<char> keep(rows, 0);
  keep.front() = keep.back() = 1;
  for (std::size_t r = 0; r < rows; ++r)
    for (const auto& [a, b] : d.keep_all)
      if (log.t(r) >= a && log.t(r) <= b) keep[r] = 1;
  const std::size_t nseries = d.columns.size() + d.series.size();
  std::vector<Extrema> ex(nseries);
  const auto flush = [&] {
    for (auto& e : ex) {
      if (e.any) keep[e.first] = keep[e.last] = keep[e.lo] = keep[e.hi] = 1;
      if (e.any && d.keep_small) keep[e.small] = 1;
      e = Extrema{};
    }
  };
  int current = bucket(0);
  for (std::size_t r = 0; r < rows; ++r) {
    if (const int b = bucket(r); b != current) flush(), current = b;
    for (std::size_t k = 0; k < nseries; ++k) {
      const double v =
          k < d.columns.size() ? log.at(r, d.columns[k]) : d.series[k - d.columns.size()](r);
      if (std::isfinite(v))
        ex[k].add(r, v);
      else
        keep[r] = 1;  // a gap or an overflow shows as in the full log
    }
  }
  flush();
  std::vector<std::size_t> out;
  for (std::size_t r = 0; r < rows; ++r)
    if (keep[r]) out.push_back(r);
  return out;
}

void write_figure_data(const std::string& path, const simulation::Log& log,
                       const std::vector<int>& columns, const std::vector<std::size_t>& rows) {
  io::write_file_atomically(path, [&](std::ostream& os) {
    os << "t";
    for (int c : columns) os << ',' << log.columns()[c];
    os << '\n';
    char buf[io::kShortestScratch];
    for (std::size_t r : rows) {
      os.write(buf, io::write_shortest(buf, log.t(r)) - buf);
      for (int c : columns) {
        os << ',';
        os.write(buf, io::write_shortest(buf, log.at(r, c)) - buf);
      }
      os << '\n';
    }
  });
}

std::vector<BinaryBlock> write_figure_blocks(const std::string& path, const simulation::Log& log,
                                             const std::vector<Block>& blocks) {
  std::vector<BinaryBlock> out;
  io::write_file_atomically(path, [&](std::ostream& os) {
    std::vector<double> values;
    std::size_t offset = 0;
    for (const Block& b : blocks) {
      values.clear();
      for (std::size_t r : b.rows) {
        values.push_back(log.t(r));
        if (b.value)
          values.push_back(b.value(r));
        else
          for (int c : b.columns) values.push_back(log.at(r, c));
      }
      const std::size_t bytes = values.size() * sizeof(double);
      os.write(reinterpret_cast<const char*>(values.data()), static_cast<std::streamsize>(bytes));
      out.push_back({offset, b.rows.size(), b.value ? 2 : static_cast<int>(b.columns.size()) + 1});
      offset += bytes;
    }
  });
  return out;
}

const char* figure_data_endian() {
  return std::endian::native == std::endian::little ? "little" : "big";
}

std::vector<int> columns_named(const simulation::Log& log, const std::string& script) {
  std::vector<char> used(log.width(), 0);
  static const std::regex quoted("'([A-Za-z_][A-Za-z0-9_]*)'");
  for (auto it = std::sregex_iterator(script.begin(), script.end(), quoted);
       it != std::sregex_iterator(); ++it)
    if (const int c = log.col((*it)[1].str()); c > 0) used[c] = 1;
  std::vector<int> out;
  for (int c = 1; c < log.width(); ++c)
    if (used[c]) out.push_back(c);
  return out;
}

}  // namespace armctl::app

// A figure's data file (app/figures_data.hpp): the rows kept for drawing hold every column's
// extrema per bucket (so per pixel column), hence the global max/min of every column, and the
// first and last rows; derived series and keep-all windows survive; the file reads back exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <sstream>

#include "../support/test_support.hpp"
#include "armctl/app/figures_data.hpp"
#include "armctl/io/log_csv.hpp"

namespace fs = std::filesystem;
using namespace armctl;

namespace {

// A 2-joint log of 20001 rows (20 s at 1 ms, as the paper's runs): chattering torques (random
// sign every row), a smooth position, an error crossing zero, and single-row spikes.
simulation::Log chattering_log() {
  simulation::Log log(2, {});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k <= 20000; ++k) {
    const double t = k * 1e-3;
    std::vector<double> row(log.width(), 0.0);
    row[0] = t;
    for (int i = 0; i < 2; ++i) {
      row[log.col_q(i)] = std::sin(t + i);
      row[log.col_qd(i)] = std::sin(t + i) + 1e-3 * u(rng);
      // a one-row peak
      row[log.col_e(i)] = 1e-3 * std::sin(37 * t + i) + (k == 12345 + i ? 5.0 : 0.0);
      row[log.col_tau(i)] = 30 * u(rng);
      row[log.col_tau_cmd(i)] = 100 * u(rng) - (k == 777 ? 1e4 : 0.0);
    }
    log.append_raw(row);
  }
  return log;
}

std::vector<int> all_columns(const simulation::Log& log) {
  std::vector<int> c;
  for (int k = 1; k < log.width(); ++k) c.push_back(k);
  return c;
}

}  // namespace

// Bugs caught: a bucket keeping only min and max (first/last row lost), a peak dropped by
// plain every-k-th thinning, an off-by-one at the last bucket, nothing decimated at all.
TEST(FigureData, KeepsEveryExtremumPerBucketAndTheEnds) {
  const simulation::Log log = chattering_log();
  const app::Decimation d{1200, all_columns(log), {}, {}};
  const auto rows = app::decimate_rows(log, d);
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows.front(), 0u);
  EXPECT_EQ(rows.back(), log.rows() - 1);
  EXPECT_TRUE(std::is_sorted(rows.begin(), rows.end()));
  EXPECT_LT(rows.size(), log.rows());  // 16 rows per bucket, at most 5 per column kept
  for (int c : d.columns) {
    double lo = INFINITY, hi = -INFINITY, klo = INFINITY, khi = -INFINITY, small = INFINITY,
           ksmall = INFINITY;
    for (std::size_t r = 0; r < log.rows(); ++r)
      lo = std::min(lo, log.at(r, c)), hi = std::max(hi, log.at(r, c)),
      small = std::min(small, std::abs(log.at(r, c)));
    for (std::size_t r : rows)
      klo = std::min(klo, log.at(r, c)), khi = std::max(khi, log.at(r, c)),
      ksmall = std::min(ksmall, std::abs(log.at(r, c)));
    EXPECT_EQ(klo, lo) << log.columns()[c];  // exact: the same samples
    EXPECT_EQ(khi, hi) << log.columns()[c];
    EXPECT_EQ(ksmall, small) << log.columns()[c];
  }
  // Per bucket (the bucket rule of the header, recomputed here): the same max and min.
  const double t0 = log.t(0), span = log.t(log.rows() - 1) - t0;
  const auto bucket = [&](std::size_t r) {
    return std::min(1199, static_cast<int>((log.t(r) - t0) / span * 1200));
  };
  const int c = log.col_tau(0);
  std::vector<double> full(1200, -INFINITY), kept(1200, -INFINITY);
  for (std::size_t r = 0; r < log.rows(); ++r)
    full[bucket(r)] = std::max(full[bucket(r)], log.at(r, c));
  for (std::size_t r : rows) kept[bucket(r)] = std::max(kept[bucket(r)], log.at(r, c));
  EXPECT_EQ(full, kept);
}

// Bugs caught: the extremum of a derived quantity (qd_dot - qdot, a norm) lost because only the
// raw columns were considered; a zoom window thinned.
TEST(FigureData, KeepsDerivedSeriesAndZoomWindows) {
  const simulation::Log log = chattering_log();
  const int a = log.col_q(0), b = log.col_qd(0);
  const auto diff = [&](std::size_t r) { return log.at(r, b) - log.at(r, a); };
  const app::Decimation d{300, {a, b}, {diff}, {{5.0, 5.1}}};
  const auto rows = app::decimate_rows(log, d);
  double hi = -INFINITY, khi = -INFINITY;
  for (std::size_t r = 0; r < log.rows(); ++r) hi = std::max(hi, diff(r));
  for (std::size_t r : rows) khi = std::max(khi, diff(r));
  EXPECT_EQ(khi, hi);
  const auto zoom = [&](std::size_t r) { return log.t(r) >= 5.0 && log.t(r) <= 5.1; };
  std::vector<std::size_t> all(log.rows());
  for (std::size_t r = 0; r < all.size(); ++r) all[r] = r;
  const auto in_zoom = std::count_if(rows.begin(), rows.end(), zoom);
  EXPECT_EQ(in_zoom, std::count_if(all.begin(), all.end(), zoom));  // every row of the window
  EXPECT_GE(in_zoom, 100);  // 5.000 to 5.100 s at 1 ms (5.1 itself rounds either way)
  EXPECT_LT(rows.size(), log.rows() / 4);  // and thinned elsewhere (67 rows per bucket)
}

// Bug caught: numbers written with fewer digits than log.csv (a peak moved), a column or the
// header lost. The file is read back with the log reader.
TEST(FigureData, FileReadsBackExactly) {
  const simulation::Log log = chattering_log();
  const std::vector<int> cols{log.col_e(0), log.col_tau_cmd(1)};
  const auto rows = app::decimate_rows(log, {1200, cols, {}, {}});
  const fs::path dir = armctl::test::scratch_dir("figure-data");
  fs::create_directories(dir);
  app::write_figure_data((dir / "x.csv").string(), log, cols, rows);
  std::istringstream in(armctl::test::slurp(dir / "x.csv"));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t,e1,tau_cmd2");
  for (std::size_t r : rows) {
    ASSERT_TRUE(std::getline(in, line));
    double t, e, tc;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf", &t, &e, &tc), 3);
    EXPECT_EQ(t, log.t(r));  // shortest round-trip digits: exact
    EXPECT_EQ(e, log.at(r, cols[0]));
    EXPECT_EQ(tc, log.at(r, cols[1]));
  }
  EXPECT_FALSE(std::getline(in, line));
  // The columns a script names, in log order, t excluded; titles that are not columns ignored.
  EXPECT_EQ(
      app::columns_named(
          log, "plot f using 't':(abs(column('e2'))) title 'e (x)', f using 't':'q1' title 'q1'"),
      (std::vector<int>{log.col_q(0), log.col_e(1)}));
}

// The binary blocks hold the log's doubles bit for bit, each block's records `t` and then its own
// columns in the order given, one block after another at the offsets returned. Bug caught: values
// narrowed (float32) or rounded, a block's columns swapped or another block's written, an offset or
// row count that points gnuplot at the wrong records.
TEST(FigureData, BinaryBlocksHoldTheLogsDoubles) {
  const simulation::Log log = chattering_log();
  std::vector<app::Block> blocks;
  for (const std::vector<int>& cols :
       {std::vector<int>{log.col_tau_cmd(1), log.col_e(0)}, {log.col_q(1)}}) {
    blocks.push_back({cols, app::decimate_rows(log, {1200, cols, {}, {}})});
  }
  const fs::path dir = armctl::test::scratch_dir("figure-data");
  fs::create_directories(dir);
  const auto at = app::write_figure_blocks((dir / "x.bin").string(), log, blocks);
  const std::string bytes = armctl::test::slurp(dir / "x.bin");
  ASSERT_EQ(at.size(), blocks.size());
  std::size_t end = 0;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    SCOPED_TRACE(b);
    EXPECT_EQ(at[b].offset, end);
    EXPECT_EQ(at[b].rows, blocks[b].rows.size());
    EXPECT_EQ(at[b].fields, static_cast<int>(blocks[b].columns.size()) + 1);
    std::size_t pos = at[b].offset;
    const auto next = [&] {
      double v;
      std::memcpy(&v, bytes.data() + pos, sizeof v);
      pos += sizeof v;
      return v;
    };
    for (std::size_t r : blocks[b].rows) {
      ASSERT_LE(pos + at[b].fields * sizeof(double), bytes.size());
      EXPECT_EQ(next(), log.t(r));
      for (int c : blocks[b].columns) EXPECT_EQ(next(), log.at(r, c)) << "row " << r;
    }
    end = pos;
  }
  EXPECT_EQ(end, bytes.size());
  EXPECT_GT(blocks[0].rows.size(), 1000u);
}

// Parameter projection in closed loop, through `armctl run`: the estimate stays in the box, an
// untouched box changes nothing, and a bad box is bad input.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "scenario_fixture.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using armctl::test::run_armctl;
using armctl::test::slurp;

namespace {

// theta of the paper's arm (Table I, two_link_planar): the box tests are built around it.
const std::vector<double> kTheta = {1.6666666666666667, 2.5, 8.333333333333334, 10.0, 2.5};

struct ThetaLog {
  std::vector<double> lo, hi;  // per theta_hat column over the run
  bool ok = false;
};

ThetaLog theta_range(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<int> cols;
  {
    std::stringstream h(line);
    std::string name;
    for (int c = 0; std::getline(h, name, ','); ++c)
      if (name.rfind("theta_hat", 0) == 0) cols.push_back(c);
  }
  ThetaLog r;
  r.lo.assign(cols.size(), 1e300);
  r.hi.assign(cols.size(), -1e300);
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string cell;
    for (int c = 0, k = 0; std::getline(row, cell, ','); ++c)
      if (k < static_cast<int>(cols.size()) && c == cols[k]) {
        const double v = std::stod(cell);
        r.lo[k] = std::min(r.lo[k], v);
        r.hi[k] = std::max(r.hi[k], v);
        ++k;
      }
    r.ok = true;
  }
  return r;
}

std::string list(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + fmt::format("{}", v[i]);
  return s + "]";
}

std::string box_set(const std::vector<double>& lo, const std::vector<double>& hi) {
  return "--set 'controller.projection={theta_min: " + list(lo) + ", theta_max: " + list(hi) + "}'";
}

}  // namespace

// Bug caught: a projection that lets the estimate out (a face test with the wrong sign, the
// integrator or a sampled forward-Euler step overshooting, the log showing the raw estimate).
// The box [0, theta] is tight: theta_hat0 = 0 sits on its lower face and every law pushes past it.
TEST(ProjectionClosedLoop, EstimateNeverLeavesTheBox) {
  const std::vector<double> lo(5, 0.0);
  const auto root = armctl::test::scratch_dir("projection-box");
  for (const std::string f : {"paper-tuned.yaml", "compare-dcal.yaml", "compare-slotine-li.yaml"})
    for (const std::string mode : {"continuous", "sampled"}) {
      const fs::path dir = root / (f + "-" + mode);
      const auto r = run_armctl(
          "run " + armctl::fixture::scenario_path(f) + " --quiet --set simulation.duration=8 " +
          "--set simulation.mode=" + mode + " " + box_set(lo, kTheta) + " --out " + dir.string());
      ASSERT_TRUE(r.code == 0 || r.code == 3) << f << ": " << r.output;
      const ThetaLog t = theta_range(dir / "log.csv");
      ASSERT_TRUE(t.ok) << f;
      int on_face = 0;
      for (int j = 0; j < 5; ++j) {
        EXPECT_GE(t.lo[j], 0.0) << f << " " << mode << " theta_hat" << j + 1;
        EXPECT_LE(t.hi[j], kTheta[j]) << f << " " << mode << " theta_hat" << j + 1;
        on_face += t.hi[j] == kTheta[j] || t.lo[j] == 0.0;
      }
      EXPECT_GT(on_face, 0) << f << ": the box was never reached; the test proves nothing";
    }
}

// Bug caught: a projection that changes the law while inactive (a rate or clamp applied to the
// wrong state entry, an offset error between z and theta_hat). The box holds the true parameters
// and the whole range the unprojected estimate visits, with a margin, so it is never reached: the
// logs must be identical byte for byte. paper-tuned-nosat never saturates (docs/reproduction.md).
TEST(ProjectionClosedLoop, UntouchedBoxGivesTheUnprojectedRun) {
  const auto root = armctl::test::scratch_dir("projection-inactive");
  for (const std::string f :
       {"paper-tuned-nosat.yaml", "compare-dcal.yaml", "compare-slotine-li.yaml"}) {
    const std::string zero =
        f == "paper-tuned-nosat.yaml" ? "" : " --set 'initial.q_deg=[-90,-90]'";
    const std::string base =
        "run " + armctl::fixture::scenario_path(f) + " --quiet --set simulation.duration=6" + zero;
    const fs::path a = root / (f + "-none"), b = root / (f + "-box");
    ASSERT_EQ(run_armctl(base + " --out " + a.string()).code, 0) << f;
    const ThetaLog t = theta_range(a / "log.csv");
    std::vector<double> lo(5), hi(5);
    for (int j = 0; j < 5; ++j) {
      const double l = std::min(t.lo[j], kTheta[j]), h = std::max(t.hi[j], kTheta[j]);
      lo[j] = l - 0.01 * (h - l) - 1e-9;  // 1 % margin: never touched, yet a real box
      hi[j] = h + 0.01 * (h - l) + 1e-9;
    }
    const auto r = run_armctl(base + " " + box_set(lo, hi) + " --out " + b.string());
    ASSERT_EQ(r.code, 0) << f << ": " << r.output;
    EXPECT_EQ(slurp(a / "log.csv"), slurp(b / "log.csv")) << f;
  }
}

// Bug caught: a box that cannot hold the estimate accepted silently.
TEST(ProjectionClosedLoop, BadBoxIsBadInput) {
  const std::string paper = armctl::fixture::scenario_path("paper-tuned.yaml");
  auto r = run_armctl("run " + paper + " " + box_set({0, 0, 0, 0, 0}, {1, 1, 0, 1, 1}));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("controller.projection.theta_max: entry 3: 0 is not above theta_min = 0"),
            std::string::npos)
      << r.output;
  r = run_armctl("run " + paper + " " + box_set({1, 1, 1, 1, 1}, {2, 2, 2, 2, 2}));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(
      r.output.find("controller.theta_hat0: entry 1 = 0 is outside the projection box [1, 2]"),
      std::string::npos)
      << r.output;
  r = run_armctl("run " + paper + " --set 'controller.projection={theta_min: [0, 0]}'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("controller.projection.theta_min"), std::string::npos) << r.output;
  r = run_armctl("run " + paper + " --set controller.projection=nothing");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("controller.projection"), std::string::npos) << r.output;
  r = run_armctl("run " + armctl::fixture::scenario_path("compare-pd-gravity.yaml") +
                 " --set controller.projection=none");
  EXPECT_EQ(r.code, 2) << "pd_gravity does not adapt: projection is an unknown key there";
}

// The model constants over the joint-limit box (Manipulator::position_limits()): the URDF 2-link
// arm against TwoLinkPlanar, the box honoured on the grid (n = 2) and Sobol (n >= 3) paths against
// brute-force evaluations of closed forms, and the lower/upper marking of every Estimate.
#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include <boost/random/sobol.hpp>

#include "armctl/analysis/admissibility.hpp"
#include "armctl/analysis/model_constants.hpp"
#include "armctl/model/serial_chain.hpp"
#include "armctl/model/two_link_planar.hpp"
#include "armctl/model/urdf_loader.hpp"

using namespace armctl;

namespace {

model::ChainDescription two_link_urdf() {
  return model::load_urdf(std::string(ARMCTL_SOURCE_DIR) + "/models/two_link_planar.urdf");
}

void expect_rel(double got, double want, double rel, const std::string& what) {
  EXPECT_NEAR(got, want, rel * std::abs(want)) << what;
}

std::vector<std::pair<std::string, const analysis::Estimate*>> all(
    const analysis::ModelConstants& c) {
  return {{"lambda_min_M", &c.lambda_min_M},
          {"lambda_max_M", &c.lambda_max_M},
          {"kM", &c.kM},
          {"kC1", &c.kC1},
          {"kC2", &c.kC2},
          {"kG", &c.kG},
          {"k1", &c.k1},
          {"k2", &c.k2}};
}

// The sampling as the method text names it, e.g. "grid 48^2" or "8192 Sobol points".
std::string fmt_samples(const analysis::Estimate& e, int n) {
  return e.sampling == "grid" ? "grid " + std::to_string(e.grid_per_axis) + "^" + std::to_string(n)
                              : std::to_string(e.samples) + " Sobol points";
}

}  // namespace

// Catches: SerialChain's position_limits() treating continuous joints as limited (or as the
// description's +-inf), and any constant that the URDF arm's dynamics get differently from the
// closed-form arm (a wrong gravity axis, inertia about the wrong point). Both arms are sampled on
// the same 48^2 torus grid and refined from equivalent starts; their M, Vm, G agree to round-off
// (~1e-15 relative, tests/model/serial_chain_test.cpp), which central differences (h = 1e-5) raise
// to ~1e-11 and which NLopt (xtol 1e-10) converges through to the same maximiser: 1e-7 relative
// bounds that with margin, while a wrong model or a different box changes a constant by > 1 %.
TEST(ModelConstantsBox, UrdfTwoLinkEqualsTwoLinkPlanar) {
  const model::SerialChain urdf(two_link_urdf());
  const model::TwoLinkPlanar planar;
  const auto L = urdf.position_limits();
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(L.lower(i), -M_PI);
    EXPECT_EQ(L.upper(i), M_PI);
  }
  const analysis::ModelConstants a = analysis::model_constants(urdf),
                                 b = analysis::model_constants(planar);
  const auto ea = all(a), eb = all(b);
  for (std::size_t i = 0; i < ea.size(); ++i) {
    expect_rel(ea[i].second->value, eb[i].second->value, 1e-7, ea[i].first);
    EXPECT_EQ(ea[i].second->sampling, "grid") << ea[i].first;
    EXPECT_NE(ea[i].second->method.find("on the torus"), std::string::npos) << ea[i].second->method;
  }
  const Vec sa = analysis::gravity_component_sup(urdf),
            sb = analysis::gravity_component_sup(planar);
  for (int i = 0; i < 2; ++i)
    expect_rel(sa(i), sb(i), 1e-7, "sup|G_i| joint " + std::to_string(i + 1));
}

namespace {

// The Table I arm through the URDF with both joints limited to a box that excludes the torus
// maximisers: q1 = 0 (both links level: sup |G_1|, k1) and q2 = 0 (lambda_max_M, lambda_min_M).
constexpr double kLo1 = -2.0, kHi1 = -1.3, kLo2 = 0.4, kHi2 = 1.1;

model::SerialChain limited_two_link() {
  model::ChainDescription c = two_link_urdf();
  c.joints[0].lower = kLo1, c.joints[0].upper = kHi1;
  c.joints[1].lower = kLo2, c.joints[1].upper = kHi2;
  return model::SerialChain(c);
}

// Brute force over the box with the closed-form arm: a 1201^2 grid including the edges. Its
// spacing is 5.8e-4 rad, so at a smooth interior extremum it misses by <= |f''| h^2 / 8 ~ 1e-7
// relative; at an edge or a corner (where these extrema are) it is exact.
struct BruteForce {
  double g1 = 0, g2 = 0, normG = 0, lmin = 1e300, lmax = 0;
};
BruteForce brute_force() {
  const model::TwoLinkPlanar planar;
  BruteForce r;
  constexpr int N = 1200;
  for (int a = 0; a <= N; ++a)
    for (int b = 0; b <= N; ++b) {
      Vec q(2);
      q << kLo1 + (kHi1 - kLo1) * a / N, kLo2 + (kHi2 - kLo2) * b / N;
      const Vec G = planar.G(q);
      r.g1 = std::max(r.g1, std::abs(G(0)));
      r.g2 = std::max(r.g2, std::abs(G(1)));
      r.normG = std::max(r.normG, G.norm());
      const Eigen::Matrix2d M = planar.M(q);
      const Eigen::Vector2d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(M).eigenvalues();
      r.lmin = std::min(r.lmin, ev(0));
      r.lmax = std::max(r.lmax, ev(1));
    }
  return r;
}

}  // namespace

// Catches: the suprema taken over the torus whatever the limits (sup |G_1| would be the level-arm
// value, ~1.5x the in-box one), the grid not reaching the upper limits, and a refinement that
// leaves the box (every extremum here is on an edge where the function grows outward, so an
// unclipped NLopt step of 1.5 grid cells overshoots by ~1e-3 relative). Tolerance 1e-6 relative:
// the estimator and the brute force both hit the edge maximiser exactly up to NLopt's xtol 1e-10
// and the model's round-off; the brute force's own error is ~1e-7 (above).
TEST(ModelConstantsBox, GridHonoursTheBox) {
  const model::SerialChain arm = limited_two_link();
  const BruteForce bf = brute_force();
  const analysis::ModelConstants c = analysis::model_constants(arm);
  const Vec s = analysis::gravity_component_sup(arm);
  expect_rel(s(0), bf.g1, 1e-6, "sup |G_1| in the box");
  expect_rel(s(1), bf.g2, 1e-6, "sup |G_2| in the box");
  expect_rel(c.k1.value, bf.normG, 1e-6, "k1 in the box");
  expect_rel(c.lambda_max_M.value, bf.lmax, 1e-6, "lambda_max_M in the box");
  expect_rel(c.lambda_min_M.value, bf.lmin, 1e-6, "lambda_min_M in the box");
  // The test discriminates: the torus values are off by far more than the tolerance.
  const model::SerialChain torus(two_link_urdf());
  const analysis::ModelConstants ct = analysis::model_constants(torus);
  EXPECT_GT(analysis::gravity_component_sup(torus)(0), 1.2 * bf.g1);
  EXPECT_GT(ct.k1.value, 1.2 * bf.normG);
  EXPECT_GT(ct.lambda_max_M.value, 1.01 * bf.lmax);  // q2 = 0 vs the limit 0.4: ~3 %
  EXPECT_LT(ct.lambda_min_M.value, 0.99 * bf.lmin);
  EXPECT_EQ(c.k1.sampling, "grid");
  EXPECT_NE(c.k1.method.find("joint-limit box"), std::string::npos) << c.k1.method;
}

namespace {

// Three decoupled pendulums: M = diag(J), Vm = 0, G_i = P_i cos(q_i), with limits of their own
// (the n >= 3, Sobol path, and a Manipulator overriding position_limits() outside SerialChain).
class LimitedPendulums final : public model::Manipulator {
 public:
  static constexpr double J[3] = {0.5, 0.2, 0.9}, P[3] = {40.0, 10.0, 25.0};
  // joint 1 excludes q = 0 (|cos| largest at its lower limit), joint 2 is a full turn, joint 3
  // excludes q = +-pi (|cos| largest at its lower limit, sin largest at its upper one).
  static constexpr double lo[3] = {0.5, -M_PI, -2.6}, hi[3] = {1.2, M_PI, -1.9};
  std::string type() const override { return "limited_pendulums"; }
  int dof() const override { return 3; }
  int num_params() const override { return 3; }
  std::vector<std::string> param_names() const override { return {"P1", "P2", "P3"}; }
  PositionLimits position_limits() const override {
    return {Eigen::Vector3d(lo[0], lo[1], lo[2]), Eigen::Vector3d(hi[0], hi[1], hi[2])};
  }
  void M(const Vec&, model::ManipulatorData&, Mat& m) const override {
    m = Eigen::Vector3d(J[0], J[1], J[2]).asDiagonal();
  }
  void Vm(const Vec&, const Vec&, model::ManipulatorData&, Mat& v) const override {
    v = Mat::Zero(3, 3);
  }
  void G(const Vec& q, model::ManipulatorData&, Vec& g) const override {
    g.resize(3);
    for (int i = 0; i < 3; ++i) g(i) = P[i] * std::cos(q(i));
  }
  const Vec& Fd() const override { return fd_; }
  const ParamVec& theta() const override { return theta_; }
  void Y(const Vec&, const Vec&, const Vec&, model::ManipulatorData&, Regressor& y) const override {
    y = Regressor::Zero(3, 3);
  }
  void Y_dot(const Vec&, const Vec&, const Vec&, const Vec&, model::ManipulatorData&,
             Regressor& y) const override {
    y = Regressor::Zero(3, 3);
  }
  double potential_energy(const Vec& q) const override {
    double e = 0;
    for (int i = 0; i < 3; ++i) e += P[i] * std::sin(q(i));
    return e;
  }

 private:
  Vec fd_ = Vec::Zero(3);
  ParamVec theta_ = ParamVec::Constant(3, 1.0);
};

}  // namespace

// Catches: the Sobol path ignoring the box (sup |G_1| would be P1 = 40 at q1 = 0, not P1 cos 0.5;
// kG would be P1 at q1 = pi/2), Sobol points scaled to [0, 1) instead of the box, the default
// Manipulator::gravity_bound() sampling the torus (gravity_component_sup takes the larger), and a
// refinement crossing a limit. Closed forms: sup |G_i| = P_i max |cos| over [lo_i, hi_i];
// k1 = sqrt(sum_i sup G_i^2) (separable); kG = max_i P_i max |sin| (diagonal Jacobian); all at box
// edges or q2 = 0, pi (on a grid-free Sobol set only NLopt reaches them exactly: 1e-6 relative is
// its xtol 1e-10 plus central differences ~1e-10, with margin; a box ignored is off by > 10 %).
TEST(ModelConstantsBox, SobolHonoursTheBox) {
  const LimitedPendulums arm;
  const double* P = LimitedPendulums::P;
  const double g1 = P[0] * std::cos(0.5), g2 = P[1], g3 = P[2] * std::abs(std::cos(-2.6));
  const analysis::ModelConstants c = analysis::model_constants(arm);
  const Vec s = analysis::gravity_component_sup(arm);
  expect_rel(s(0), g1, 1e-6, "sup |G_1|");
  expect_rel(s(1), g2, 1e-6, "sup |G_2| (full turn)");
  expect_rel(s(2), g3, 1e-6, "sup |G_3|");
  expect_rel(c.k1.value, std::sqrt(g1 * g1 + g2 * g2 + g3 * g3), 1e-6, "k1");
  const double kG = std::max({P[0] * std::sin(1.2), P[1], P[2] * std::abs(std::sin(-1.9))});
  expect_rel(c.kG.value, kG, 1e-6, "kG");
  expect_rel(c.lambda_min_M.value, 0.2, 1e-12, "lambda_min_M (constant M)");
  expect_rel(c.lambda_max_M.value, 0.9, 1e-12, "lambda_max_M (constant M)");
  EXPECT_EQ(c.kG.sampling, "sobol");
  EXPECT_GT(c.kG.samples, 0);
  EXPECT_EQ(c.kG.grid_per_axis, 0);
  EXPECT_NE(c.kG.method.find(std::to_string(c.kG.samples) + " Sobol points in the joint-limit box"),
            std::string::npos)
      << c.kG.method;
}

// Catches: a swapped lower/upper marking (the kind says on which side the true value can lie), a
// sampled supremum above the true one (points outside the box, or a lambda_max taken for
// lambda_min), and method texts that omit the sample and refinement counts check reports.
TEST(ModelConstantsBox, EstimatesAreMarkedAndOnTheirSide) {
  const model::SerialChain arm = limited_two_link();
  const BruteForce bf = brute_force();
  const analysis::ModelConstants c = analysis::model_constants(arm);
  for (const auto& [name, e] : all(c)) {
    EXPECT_EQ(e->kind, name == "lambda_min_M" ? "upper estimate of an infimum"
                                              : "lower estimate of a supremum")
        << name;
    EXPECT_GT(e->samples, 0) << name;
    EXPECT_GT(e->refined_starts, 0) << name;
    EXPECT_NE(e->method.find(fmt_samples(*e, 2)), std::string::npos) << e->method;
    EXPECT_NE(e->method.find("from the best " + std::to_string(e->refined_starts)),
              std::string::npos)
        << e->method;
  }
  // On their side of the true extremum, which lies within the brute force's ~1e-7 miss (above):
  // lambda(M) depends on cos q2 only, so its extremes are at the q2 limits, on the brute-force grid.
  // Round-off of M and its eigenvalues: 1e-12 relative.
  EXPECT_LE(c.k1.value, bf.normG * (1 + 1e-6));
  EXPECT_LE(c.lambda_max_M.value, bf.lmax * (1 + 1e-12));
  EXPECT_GE(c.lambda_min_M.value, bf.lmin * (1 - 1e-12));
}

// Catches: a quick estimate (armctl run's warning, analysis::quick_options) that samples points
// check does not (another Sobol skip or scaling, other random directions) or refines off them, so
// that it could report a supremum above check's (or an infimum below). Independent computation:
// sup ||G(q)|| and sup lambda_max(M(q)) over the first 512 points of the 3-D Sobol sequence, mapped
// into the box here, must equal the quick k1 and lambda_max_M exactly (the same points, the same
// arithmetic, no refinement), and check's values (8192 points + NLopt) can only be at least those.
TEST(ModelConstantsBox, QuickEstimateIsASubsetOfChecks) {
  const model::SerialChain arm(
      model::load_urdf(std::string(ARMCTL_SOURCE_DIR) + "/models/three_link_planar.urdf"));
  const analysis::AdmissibilityOptions quick = analysis::quick_options(3);
  const analysis::ModelConstants q = analysis::model_constants(arm, quick.constants);
  const analysis::ModelConstants f = analysis::model_constants(arm);
  const auto qa = all(q), fa = all(f);
  for (std::size_t i = 0; i < qa.size(); ++i) {
    const auto& [name, e] = qa[i];
    const analysis::Estimate& full = *fa[i].second;
    if (name == "lambda_min_M")
      EXPECT_GE(e->value, full.value) << name;
    else
      EXPECT_LE(e->value, full.value) << name;
    EXPECT_EQ(e->refined_starts, 0) << name;
    EXPECT_NE(e->method.find("no refinement"), std::string::npos) << e->method;
    EXPECT_LT(e->samples, full.samples) << name;
    EXPECT_LE(e->directions, full.directions) << name;
  }
  EXPECT_EQ(q.kC2.samples, 64);
  EXPECT_EQ(q.kC2.directions, 8);
  const auto L = arm.position_limits();
  boost::random::sobol engine(3);
  double k1 = 0, lmax = 0;
  for (int k = 0; k < 512; ++k) {
    Vec x(3);
    for (int i = 0; i < 3; ++i)
      x(i) =
          L.lower(i) + (L.upper(i) - L.lower(i)) * std::ldexp(static_cast<double>(engine()), -64);
    k1 = std::max(k1, arm.G(x).norm());
    Eigen::SelfAdjointEigenSolver<Mat> es(arm.M(x), Eigen::EigenvaluesOnly);
    lmax = std::max(lmax, es.eigenvalues()(2));
  }
  EXPECT_EQ(q.k1.value, k1);
  EXPECT_EQ(q.lambda_max_M.value, lmax);
  EXPECT_GE(f.k1.value, k1);
  EXPECT_GE(f.lambda_max_M.value, lmax);
}

// Catches: a quick budget for the 2-joint arms, whose full grid estimate costs milliseconds and
// whose direction grid would become random directions below 12 per sphere.
TEST(ModelConstantsBox, QuickOptionsLeaveTwoJointsAlone) {
  const analysis::AdmissibilityOptions full, q = analysis::quick_options(2);
  EXPECT_EQ(q.constants.sobol_max, full.constants.sobol_max);
  EXPECT_EQ(q.constants.max_directions, full.constants.max_directions);
  EXPECT_EQ(q.constants.eval_budget, full.constants.eval_budget);
  EXPECT_EQ(q.constants.refine_starts, full.constants.refine_starts);
}

// Catches: a cheap estimate of run's warning (analysis::warning_options) that is not a lower
// estimate of check's suprema (an infimum above it for lambda_min_M) within kWarningTolerance, e.g.
// a constant halved, a grid that is not a subset of check's or a refinement that runs off. On the
// 2-link arms (closed form and URDF) the 16 x 16 grid and 6 directions are a subset of check's
// 48 x 48 and 12, and one refinement of 100 evaluations from the best sample converges, as check's
// does, to the maximiser (to ~1e-9, model_constants_test): the cheap value then lies within 1e-6
// of check's from below. The tolerance 1e-3 is the measured gap (docs/admissibility.md, at most
// 1.1e-13 on the committed 2-link scenarios) with a wide margin, and a tenth of the 1 % slack of
// app::warning_slack that the fallback assumes; halving a constant exceeds it 500 times.
TEST(ModelConstantsBox, WarningEstimateIsALowerEstimateNearChecks) {
  constexpr double kWarningTolerance = 1e-3;
  const model::SerialChain urdf(two_link_urdf());
  const model::TwoLinkPlanar planar;
  const analysis::ConstantsOptions cheap = analysis::warning_options(2).constants;
  for (const model::Manipulator* arm : {static_cast<const model::Manipulator*>(&planar),
                                        static_cast<const model::Manipulator*>(&urdf)}) {
    const analysis::ModelConstants w = analysis::model_constants(*arm, cheap);
    const analysis::ModelConstants f = analysis::model_constants(*arm);
    const auto wa = all(w), fa = all(f);
    for (std::size_t i = 0; i < wa.size(); ++i) {
      const auto& [name, e] = wa[i];
      const double full = fa[i].second->value, rel = (e->value - full) / full;
      if (name == "lambda_min_M") {
        EXPECT_GE(rel, -1e-6) << arm->type() << " " << name;
        EXPECT_LE(rel, kWarningTolerance) << arm->type() << " " << name;
      } else {
        EXPECT_LE(rel, 1e-6) << arm->type() << " " << name;
        EXPECT_GE(rel, -kWarningTolerance) << arm->type() << " " << name;
      }
      EXPECT_LT(e->samples, fa[i].second->samples) << name;
    }
    const Vec gw = analysis::gravity_component_sup(*arm, cheap);
    const Vec gf = analysis::gravity_component_sup(*arm);
    for (int j = 0; j < 2; ++j) {
      EXPECT_LE(gw(j), gf(j) * (1 + 1e-6)) << j;
      EXPECT_GE(gw(j), gf(j) * (1 - kWarningTolerance)) << j;
    }
  }
}

// Catches: Christoffel symbols of dM/dq (ConstantsOptions::vm_from_inertia, the warning's path on
// 3+ joints) that are not the arm's Vm: a transposed or sign-swapped term, a wrong step of the
// nested differences. The same Sobol points and directions with and without it: kC1 and kC2 must
// agree to 1e-6 relative (central differences: truncation ~1e-10 and ~1e-8 with the 10x step of
// the nested ones, round-off ~1e-11 and ~1e-9), on the 3-link planar arm and the 7-joint Panda.
TEST(ModelConstantsBox, CoriolisFromInertiaDerivativesIsTheArmsVm) {
  for (const char* file : {"/models/three_link_planar.urdf", "/models/panda.urdf"}) {
    const model::SerialChain arm(model::load_urdf(std::string(ARMCTL_SOURCE_DIR) + file));
    analysis::ConstantsOptions o = analysis::warning_options(arm.dof()).constants;
    const analysis::ModelConstants a = analysis::model_constants(arm, o);
    o.vm_from_inertia = false;
    const analysis::ModelConstants b = analysis::model_constants(arm, o);
    expect_rel(a.kC1.value, b.kC1.value, 1e-6, std::string(file) + " kC1");
    expect_rel(a.kC2.value, b.kC2.value, 1e-6, std::string(file) + " kC2");
    EXPECT_EQ(a.kM.value, b.kM.value) << file;  // untouched
    EXPECT_NE(a.kC1.method.find("from dM/dq"), std::string::npos) << a.kC1.method;
  }
}

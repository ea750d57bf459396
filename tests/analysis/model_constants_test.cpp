// Model constants of Section 5 against closed forms for the 2-link arm (derivations in
// docs/admissibility.md). Catches: a wrong norm (Frobenius for 2-norm), a missed supremum on the
// torus (grid or refinement), a wrong finite-difference Jacobian, a swapped min/max.
#include <cmath>

#include <gtest/gtest.h>

#include "armctl/analysis/model_constants.hpp"
#include "armctl/model/two_link_planar.hpp"

using namespace armctl;

namespace {

// Not the paper's numbers, so that no coincidence of Table I hides a mistake.
model::TwoLinkParams odd_arm() {
  model::TwoLinkParams p;
  p.m1 = 7.0, p.m2 = 3.0, p.l1 = 0.8, p.lc1 = 0.35, p.lc2 = 0.45, p.I1 = 0.4, p.I2 = 0.15,
  p.g = 9.81;
  return p;
}

// Eigenvalues of M at cos(q2) = c, closed form of the 2x2 symmetric matrix.
std::pair<double, double> eig_M(const ParamVec& th, double c) {
  const double a = th(0) + th(2) + 2 * th(1) * c, b = th(0) + th(1) * c, d = th(0);
  const double m = 0.5 * (a + d), r = std::sqrt(0.25 * (a - d) * (a - d) + b * b);
  return {m - r, m + r};
}

// sup over unit x of ||[[x2, x1+x2], [-x1, 0]]||_2 by the 2x2 singular-value formula, dense angles.
double nu() {
  double best = 0;
  for (int k = 0; k <= 200000; ++k) {
    const double phi = M_PI * k / 200000.0, x1 = std::cos(phi), x2 = std::sin(phi);
    const double fro2 = x2 * x2 + (x1 + x2) * (x1 + x2) + x1 * x1, det = x1 * (x1 + x2);
    best = std::max(best, std::sqrt(0.5 * (fro2 + std::sqrt(fro2 * fro2 - 4 * det * det))));
  }
  return best;
}

void expect_rel(double got, double want, double rel, const char* what) {
  EXPECT_NEAR(got, want, rel * std::abs(want)) << what;
}

// Central differences (h = 1e-5: error ~1e-10) and NLopt xtol 1e-10: 1e-6 relative is ample, yet
// far below any modelling mistake (a wrong norm changes these by > 10 %).
constexpr double kRel = 1e-6;

}  // namespace

TEST(ModelConstants, TwoLinkClosedForms) {
  for (const model::TwoLinkParams& p : {model::TwoLinkParams{}, odd_arm()}) {
    const model::TwoLinkPlanar arm(p);
    const ParamVec& th = arm.theta();
    const analysis::ModelConstants c = analysis::model_constants(arm);

    // lambda(M) depends on q2 only: dense closed-form scan of c = cos(q2) in [-1, 1].
    double lmin = 1e300, lmax = 0;
    for (int k = 0; k <= 100000; ++k) {
      const auto [lo, hi] = eig_M(th, -1.0 + 2.0 * k / 100000.0);
      lmin = std::min(lmin, lo);
      lmax = std::max(lmax, hi);
    }
    expect_rel(c.lambda_min_M.value, lmin, kRel, "lambda_min_M");
    expect_rel(c.lambda_max_M.value, lmax, kRel, "lambda_max_M");
    // ... and both extremes sit at q2 = 0 for these arms.
    expect_rel(c.lambda_max_M.value, eig_M(th, 1.0).second, kRel, "lambda_max at q2 = 0");
    expect_rel(c.lambda_min_M.value, eig_M(th, 1.0).first, kRel, "lambda_min at q2 = 0");
    EXPECT_GT(eig_M(th, -1.0).first, c.lambda_min_M.value);  // q2 = pi is not the minimum
    expect_rel(c.k2.value, c.lambda_max_M.value, 1e-15, "k2 = lambda_max_M");

    // ||G|| is largest at q = 0, where both cosines are 1.
    const double g = p.g;
    expect_rel(c.k1.value, g * std::hypot(th(3) + th(4), th(4)), kRel, "k1");
    // dG/dq = -g (theta4 sin q1 E11 + theta5 sin(q1+q2) ones): its norm is convex in the two sines,
    // so the sup is at a vertex: sin q1 = sin(q1+q2) = 1, matrix g [[th4+th5, th5], [th5, th5]].
    {
      const double a = th(3) + th(4), b = th(4), d = th(4);
      expect_rel(c.kG.value, g * (0.5 * (a + d) + std::sqrt(0.25 * (a - d) * (a - d) + b * b)),
                 kRel, "kG");
    }
    // d/dq (M z) = [0, -theta2 sin q2 [[2,1],[1,0]] z]: kM = theta2 ||[[2,1],[1,0]]|| = theta2 (1 + sqrt 2).
    expect_rel(c.kM.value, th(1) * (1.0 + std::sqrt(2.0)), kRel, "kM");
    // Vm(q,x) = -theta2 sin q2 N(x): kC1 = theta2 nu; d/dq2 swaps sin for cos, so kC2 = kC1.
    expect_rel(c.kC1.value, th(1) * nu(), kRel, "kC1");
    expect_rel(c.kC2.value, th(1) * nu(), kRel, "kC2");

    EXPECT_EQ(c.kM.kind, "lower estimate of a supremum");
    EXPECT_EQ(c.lambda_min_M.kind, "upper estimate of an infimum");
    EXPECT_GT(c.kC2.grid_per_axis, 8);
    EXPECT_GT(c.kC2.directions, 0);
  }
}

TEST(ModelConstants, GravityComponentSup) {
  const model::TwoLinkPlanar arm(odd_arm());
  const ParamVec& th = arm.theta();
  const Vec s = analysis::gravity_component_sup(arm);
  EXPECT_NEAR(s(0), 9.81 * (th(3) + th(4)), 1e-9);
  EXPECT_NEAR(s(1), 9.81 * th(4), 1e-9);
}

// The refinement matters: with a grid too coarse to contain the maximiser of kM's direction, the
// grid alone is low, and the NLopt step must recover the closed form.
TEST(ModelConstants, RefinementRecoversOffGridMaximum) {
  const model::TwoLinkPlanar arm;
  analysis::ConstantsOptions o;
  o.q_budget = 16;  // 4 x 4 grid on the torus: q2 = pi/2 is on it, the best z direction is not
  o.angle_points = 2;
  const analysis::ModelConstants c = analysis::model_constants(arm, o);
  expect_rel(c.kM.value, arm.theta()(1) * (1.0 + std::sqrt(2.0)), kRel,
             "kM, coarse grid + refinement");
}

namespace {
// A 3-joint arm for the n >= 3 code paths: the Table I arm plus a decoupled pendulum joint q3 with
// inertia J3 and gravity torque P cos(q3). Its constants follow from the 2-link ones.
class ArmPlusPendulum final : public model::Manipulator {
 public:
  static constexpr double J3 = 0.3, P = 50.0;
  std::string type() const override { return "arm_plus_pendulum"; }
  int dof() const override { return 3; }
  int num_params() const override { return 5; }
  std::vector<std::string> param_names() const override { return arm_.param_names(); }
  void M(const Vec& q, model::ManipulatorData&, Mat& m) const override {
    m = Mat::Zero(3, 3);
    m.topLeftCorner(2, 2) = arm_.M(q.head(2));
    m(2, 2) = J3;
  }
  void Vm(const Vec& q, const Vec& qdot, model::ManipulatorData&, Mat& v) const override {
    v = Mat::Zero(3, 3);
    v.topLeftCorner(2, 2) = arm_.Vm(q.head(2), qdot.head(2));
  }
  void G(const Vec& q, model::ManipulatorData&, Vec& g) const override {
    g.resize(3);
    g.head(2) = arm_.G(q.head(2));
    g(2) = P * std::cos(q(2));
  }
  const Vec& Fd() const override { return fd_; }
  const ParamVec& theta() const override { return arm_.theta(); }
  void Y(const Vec&, const Vec&, const Vec&, model::ManipulatorData&, Regressor& y) const override {
    y = Regressor::Zero(3, 5);
  }
  void Y_dot(const Vec&, const Vec&, const Vec&, const Vec&, model::ManipulatorData&,
             Regressor& y) const override {
    y = Regressor::Zero(3, 5);
  }
  double potential_energy(const Vec& q) const override {
    return arm_.potential_energy(q.head(2)) + P * std::sin(q(2));
  }
  const model::TwoLinkPlanar& planar() const { return arm_; }

 private:
  model::TwoLinkPlanar arm_;
  Vec fd_ = Vec::Zero(3);
};
}  // namespace

TEST(ModelConstants, ThreeJointArm) {
  const ArmPlusPendulum arm;
  const analysis::ModelConstants two = analysis::model_constants(arm.planar());
  const analysis::ModelConstants c = analysis::model_constants(arm);
  const ParamVec& th = arm.theta();
  expect_rel(c.lambda_min_M.value, ArmPlusPendulum::J3, kRel, "lambda_min_M = J3");
  expect_rel(c.lambda_max_M.value, two.lambda_max_M.value, kRel, "lambda_max_M");
  expect_rel(c.kM.value, th(1) * (1.0 + std::sqrt(2.0)), kRel, "kM");
  expect_rel(c.kC1.value, th(1) * nu(), kRel, "kC1");
  expect_rel(c.kC2.value, th(1) * nu(), kRel, "kC2");
  expect_rel(c.kG.value, two.kG.value, kRel, "kG = max(kG of the planar arm, P)");
  expect_rel(c.k1.value, std::hypot(two.k1.value, ArmPlusPendulum::P), kRel, "k1");
  const Vec s = analysis::gravity_component_sup(arm);
  EXPECT_NEAR(s(2), ArmPlusPendulum::P, 1e-9);
  EXPECT_NE(c.kC2.method.find("seeded random directions"), std::string::npos) << c.kC2.method;
}

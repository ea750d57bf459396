// The reuse of a q sample's direction values (ConstantsOptions::reuse_equal_samples) gives the
// constants of the full evaluation bit for bit. Catches: values reused for a q whose M or Vm differ
// (a key missing some of the numbers, compared approximately, or stale from an earlier sample), a
// skipped scan that drops a later sample's tie (the refinement then starts elsewhere).
#include <cstring>

#include <gtest/gtest.h>

#include "armctl/analysis/model_constants.hpp"
#include "armctl/model/two_link_planar.hpp"

using namespace armctl;

namespace {

// The 2-link arm with M and Vm scaled by 1 + a cos(q1): the per-q numbers now differ from one grid
// point to the next along q1, by a relative ~a (1e-3: far above the last bits, so a reuse that
// compared approximately would take wrong values).
class ScaledArm final : public model::Manipulator {
 public:
  explicit ScaledArm(double a) : a_(a) {}
  std::string type() const override { return "scaled_two_link"; }
  int dof() const override { return 2; }
  int num_params() const override { return 5; }
  std::vector<std::string> param_names() const override { return arm_.param_names(); }
  void M(const Vec& q, model::ManipulatorData&, Mat& m) const override {
    m = arm_.M(q) * (1.0 + a_ * std::cos(q(0)));
  }
  void Vm(const Vec& q, const Vec& qdot, model::ManipulatorData&, Mat& v) const override {
    v = arm_.Vm(q, qdot) * (1.0 + a_ * std::cos(q(0)));
  }
  void G(const Vec& q, model::ManipulatorData&, Vec& g) const override { g = arm_.G(q); }
  const Vec& Fd() const override { return fd_; }
  const ParamVec& theta() const override { return arm_.theta(); }
  void Y(const Vec&, const Vec&, const Vec&, model::ManipulatorData&, Regressor& y) const override {
    y = Regressor::Zero(2, 5);
  }
  void Y_dot(const Vec&, const Vec&, const Vec&, const Vec&, model::ManipulatorData&,
             Regressor& y) const override {
    y = Regressor::Zero(2, 5);
  }
  double potential_energy(const Vec& q) const override { return arm_.potential_energy(q); }

 private:
  double a_;
  model::TwoLinkPlanar arm_;
  Vec fd_ = Vec::Zero(2);
};

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same(const analysis::ModelConstants& a, const analysis::ModelConstants& b) {
  const analysis::Estimate analysis::ModelConstants::*all[] = {
      &analysis::ModelConstants::lambda_min_M, &analysis::ModelConstants::lambda_max_M,
      &analysis::ModelConstants::kM,           &analysis::ModelConstants::kC1,
      &analysis::ModelConstants::kC2,          &analysis::ModelConstants::kG,
      &analysis::ModelConstants::k1,           &analysis::ModelConstants::k2};
  for (auto e : all) {
    EXPECT_TRUE(same_bits((a.*e).value, (b.*e).value))
        << (a.*e).method << ": " << (a.*e).value << " vs " << (b.*e).value;
    EXPECT_EQ((a.*e).method, (b.*e).method);
    EXPECT_EQ((a.*e).refined_starts, (b.*e).refined_starts);
  }
}

analysis::ModelConstants constants(const model::Manipulator& arm, bool reuse,
                                   analysis::ConstantsOptions o = {}) {
  o.reuse_equal_samples = reuse;
  return analysis::model_constants(arm, o);
}

}  // namespace

// M and Vm of the closed-form arm depend on q2 only: 47 of every 48 grid points along q1 reuse.
TEST(ModelConstantsReuse, TwoLinkArmBitIdentical) {
  model::TwoLinkParams odd;
  odd.m1 = 7.0, odd.m2 = 3.0, odd.l1 = 0.8, odd.lc1 = 0.35, odd.lc2 = 0.45, odd.I1 = 0.4;
  for (const model::TwoLinkParams& p : {model::TwoLinkParams{}, odd}) {
    const model::TwoLinkPlanar arm(p);
    expect_same(constants(arm, true), constants(arm, false));
  }
}

// Nothing to reuse: every q's numbers differ; the result must still be the full evaluation's (a
// reuse keyed on too little, e.g. on q2 or on the first matrix only, gives other values).
TEST(ModelConstantsReuse, NumbersThatDifferAreNotReused) {
  const ScaledArm arm(1e-3);
  const analysis::ModelConstants with = constants(arm, true), without = constants(arm, false);
  expect_same(with, without);
  // The scaling is felt: kC1 is not the plain 2-link arm's (so the test is not about a q1-free arm).
  const analysis::ModelConstants plain = constants(model::TwoLinkPlanar(), false);
  EXPECT_GT(with.kC1.value, plain.kC1.value * (1.0 + 0.5e-3));
}

// A coarse grid with few directions and many refinement starts: ties among reused samples decide
// which samples the refinement starts from.
TEST(ModelConstantsReuse, TiesOfReusedSamplesKeepTheirOrder) {
  analysis::ConstantsOptions o;
  o.q_budget = 64;  // 8 x 8: eight equal samples along q1 for every q2
  o.angle_points = 2;
  o.refine_starts = 12;
  const model::TwoLinkPlanar arm;
  expect_same(constants(arm, true, o), constants(arm, false, o));
}

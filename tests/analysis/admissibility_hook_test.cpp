// A controller states its own admissibility conditions through Controller::admissibility and
// Controller::gain_conditions; check_admissibility reports them without knowing the type.
#include <gtest/gtest.h>

#include "armctl/analysis/admissibility.hpp"
#include "armctl/model/two_link_planar.hpp"
#include "armctl/trajectory/cosine.hpp"

using namespace armctl;

namespace {

// A controller unknown to analysis/: one gain, one condition on it, one derived number.
class OneGain final : public control::Controller {
 public:
  explicit OneGain(double k) : Controller(Vec::Constant(2, 50.0)), k_(k) {}
  std::string type() const override { return "one_gain"; }
  int dof() const override { return 2; }
  int state_size() const override { return 0; }
  std::vector<control::Channel> channels() const override { return {}; }
  void initial_state(double, const Vec&, StateVec& s) const override { s.resize(0); }
  void law(double, const Vec&, const Vec&, const StateVec&, model::ManipulatorData&, Vec& tau,
           StateVec& s_dot) const override {
    tau = Vec::Zero(2);
    s_dot.resize(0);
  }
  void signals(double, const Vec&, const StateVec&, model::ManipulatorData&,
               SignalVec& out) const override {
    out.resize(0);
  }
  bool admissibility(const control::AdmissibilityContext& ctx,
                     control::AdmissibilityResult& out) const override {
    // k above lambda_max(M): uses a model constant computed by analysis.
    out.conditions.push_back(control::make_condition("k_above_lambda_max_M", "(test)", std::nullopt,
                                                     k_, ">", ctx.lambda_max_M,
                                                     "k > lambda_max(M)"));
    out.derived["k"] = k_;
    out.notes.push_back("one_gain note");
    return true;
  }

 private:
  double k_;
};

analysis::AdmissibilityReport check(double k) {
  const model::TwoLinkPlanar arm;
  const trajectory::Cosine qd(Vec::Constant(2, -1.5), Vec::Constant(2, 0.5), Vec::Constant(2, 1.0));
  const OneGain c(k);
  analysis::AdmissibilityInput in;
  in.arm = &arm;
  in.desired = &qd;
  in.controller = &c;
  in.tau_max = Vec::Constant(2, 150.0);
  in.q0 = in.qdot0 = Vec::Zero(2);
  in.duration = 2.0;
  analysis::AdmissibilityOptions o;
  o.constants.q_budget = 64;  // coarse: lambda_max(M) of this arm is far from both k below
  o.constants.eval_budget = 4000;
  return analysis::check_admissibility(in, o);
}

}  // namespace

// Catches a check that ignores the hook (e.g. a type switch that knows only bounded_adaptive_ofb):
// the test controller's condition is evaluated against analysis' lambda_max(M) (about 12.3 for
// Table I), passes for k = 100 and fails for k = 1, and its derived value and note are reported.
TEST(AdmissibilityHook, ControllerUnknownToAnalysisStatesItsConditions) {
  for (const double k : {100.0, 1.0}) {
    const auto r = check(k);
    EXPECT_TRUE(r.controller_conditions);
    ASSERT_EQ(r.conditions.size(), 3u);  // (16) per joint, then the controller's own
    const auto& c = r.conditions.back();
    EXPECT_EQ(c.name, "k_above_lambda_max_M");
    EXPECT_EQ(c.required, r.constants.lambda_max_M.value);
    EXPECT_EQ(c.pass, k == 100.0);
    EXPECT_EQ(r.derived["k"].get<double>(), k);
    EXPECT_TRUE(r.derived.contains("delta"));  // the residual constants stay analysis' own
    ASSERT_FALSE(r.notes.empty());
    EXPECT_EQ(r.notes.back(), "one_gain note");
  }
}

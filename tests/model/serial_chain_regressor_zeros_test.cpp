// SerialChain's Y and Y_and_Y_dot write every entry of their outputs: the recursion writes the
// entries it forms and the rest (row j of a body before joint j, the other rows of an extra
// column) must be zeroed. Catches an entry that is neither written nor zeroed (zeroing only part
// of the output, e.g. only the rows the recursion skips, off by one): it keeps whatever the
// caller's matrix held, here NaN, and the outputs differ from those into zero-filled matrices.
#include <gtest/gtest.h>
#include <limits>

#include "urdf_models.hpp"

namespace {

using namespace armctl;

// a equals c entry by entry (== is false on NaN, so an entry left at NaN fails).
void expect_same(const Regressor& a, const Regressor& c, const std::string& what) {
  ASSERT_EQ(a.rows(), c.rows()) << what;
  ASSERT_EQ(a.cols(), c.cols()) << what;
  for (int i = 0; i < a.rows(); ++i)
    for (int j = 0; j < a.cols(); ++j)
      ASSERT_TRUE(a(i, j) == c(i, j)) << what << " entry (" << i << ", " << j << ")";
}

std::vector<std::pair<std::string, std::shared_ptr<const model::SerialChain>>> arms() {
  std::vector<std::pair<std::string, std::shared_ptr<const model::SerialChain>>> out;
  for (const auto& file : test::model_files())
    for (auto kind : {model::ParameterSetKind::base, model::ParameterSetKind::full})
      out.emplace_back(file, test::load_model(file, kind));
  // Prismatic joints and viscous and Coulomb columns (an extra column has one entry per column).
  const auto c = model::parse_urdf(test::prismatic_arm_urdf(), "prismatic test arm");
  for (auto kind : {model::ParameterSetKind::base, model::ParameterSetKind::full})
    out.emplace_back("prismatic", std::make_shared<model::SerialChain>(c, kind));
  return out;
}

TEST(SerialChainRegressorZeros, EveryEntryIsWrittenOrZeroed) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& [name, arm] : arms()) {
    const int n = arm->dof(), r = arm->num_params();
    test::ChainStates states(arm->description(), 21);
    for (int k = 0; k < 10; ++k) {
      const auto s = states.next();
      // Fresh workspaces each time: Y must run its own pass, not copy the cached Y.
      Regressor Y = Regressor::Constant(n, r, nan), Yd = Regressor::Constant(n, r, nan);
      Regressor Y0 = Regressor::Zero(n, r), Yd0 = Regressor::Zero(n, r);
      arm->Y_and_Y_dot(s.q, s.qdot, s.qddot, s.qdddot, *arm->make_data(), Y, Yd);
      arm->Y_and_Y_dot(s.q, s.qdot, s.qddot, s.qdddot, *arm->make_data(), Y0, Yd0);
      expect_same(Y, Y0, name + " Y_and_Y_dot: Y");
      expect_same(Yd, Yd0, name + " Y_and_Y_dot: Y'");
      Regressor Yp = Regressor::Constant(n, r, nan), Yp0 = Regressor::Zero(n, r);
      arm->Y(s.q, s.qdot, s.qddot, *arm->make_data(), Yp);
      arm->Y(s.q, s.qdot, s.qddot, *arm->make_data(), Yp0);
      expect_same(Yp, Yp0, name + " Y");
    }
  }
}

}  // namespace

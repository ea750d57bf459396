// Y_sl(q,q',qr',qr'') theta = M(q) qr'' + Vm(q,q') qr' + G(q) + Fd qr', for the closed form of
// TwoLinkPlanar and for the generic default built from Y (polarisation).
#include <random>

#include <gtest/gtest.h>

#include "armctl/model/two_link_planar.hpp"

using namespace armctl;

namespace {

Vec random_vec(std::mt19937& g, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Vec v(2);
  v << u(g), u(g);
  return v;
}

void check(const model::TwoLinkPlanar& arm) {
  std::mt19937 g(7);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec q = random_vec(g, M_PI), qd = random_vec(g, 3), qr_d = random_vec(g, 3),
              qr_dd = random_vec(g, 10);
    const Vec want =
        arm.M(q) * qr_dd + arm.Vm(q, qd) * qr_d + arm.G(q) + arm.Fd().cwiseProduct(qr_d);
    const Vec closed = arm.Y_sl(q, qd, qr_d, qr_dd) * arm.theta();
    const Vec generic = arm.model::Manipulator::Y_sl(q, qd, qr_d, qr_dd) * arm.theta();
    // Values are O(100) N m; 1e-10 is round-off of a few dozen flops.
    EXPECT_LT((closed - want).norm(), 1e-10) << "closed form, trial " << trial;
    EXPECT_LT((generic - want).norm(), 1e-10) << "generic default, trial " << trial;
    // With qr = q it is the ordinary regressor.
    EXPECT_LT((arm.Y_sl(q, qd, qd, qr_dd) - arm.Y(q, qd, qr_dd)).norm(), 1e-12);
  }
}

}  // namespace

TEST(YSl, MatchesDynamicsWithoutFriction) { check(model::TwoLinkPlanar{}); }

TEST(YSl, MatchesDynamicsWithFrictionInRegressor) {
  model::TwoLinkParams p;
  p.fd1 = 2.0;
  p.fd2 = 0.7;
  p.friction_in_regressor = true;
  check(model::TwoLinkPlanar{p});
}

// The Christoffel property Y_sl relies on: M' - 2 Vm is skew, i.e. x^T (M' - 2 Vm) x = 0.
TEST(YSl, VmIsChristoffelConsistent) {
  const model::TwoLinkPlanar arm;
  std::mt19937 g(3);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec q = random_vec(g, M_PI), qd = random_vec(g, 3), x = random_vec(g, 1);
    const double h = 1e-6;
    const Mat M_dot = (arm.M(q + h * qd) - arm.M(q - h * qd)) / (2 * h);
    // Central difference of M (entries O(10)): truncation ~h^2, round-off ~1e-16/h = 1e-10.
    EXPECT_NEAR(x.dot((M_dot - 2 * arm.Vm(q, qd)) * x), 0.0, 1e-8);
  }
}

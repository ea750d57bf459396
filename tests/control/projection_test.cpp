// The box projection operator on its own: the property the stability argument needs, and the
// faces. The closed-loop tests (estimate stays in the box, inactive box changes nothing) are in
// the controllers' tests.
#include <random>

#include <gtest/gtest.h>

#include "armctl/control/projection.hpp"

using armctl::ParamVec;
using armctl::control::ParameterBox;

namespace {
ParameterBox unit_box(int r, double layer = 0.0) {
  ParameterBox b;
  b.theta_min = ParamVec::Constant(r, -1.0);
  b.theta_max = ParamVec::Constant(r, 2.0);
  b.layer = ParamVec::Constant(r, layer);
  return b;
}
}  // namespace

// Bug caught: a face test with the wrong sign (stopping inward motion or letting outward through),
// or an inactive box that still changes the rate.
TEST(ParameterBox, StopsOnlyOutwardMotionOnAFace) {
  const ParameterBox b = unit_box(1);
  EXPECT_EQ(b.rate(0, 2.0, +3.0), 0.0);   // on the upper face, pushed out
  EXPECT_EQ(b.rate(0, 2.0, -3.0), -3.0);  // on the upper face, pushed in
  EXPECT_EQ(b.rate(0, -1.0, -3.0), 0.0);
  EXPECT_EQ(b.rate(0, -1.0, +3.0), 3.0);
  EXPECT_EQ(b.rate(0, 0.5, +3.0), 3.0);  // inside: unchanged
  EXPECT_EQ(b.rate(0, 2.5, +3.0), 0.0);  // beyond the face (a clamped estimate's raw value)
  EXPECT_EQ(b.clamp(0, 2.5), 2.0);
  EXPECT_EQ(b.clamp(0, -7.0), -1.0);
  const ParameterBox none;
  EXPECT_EQ(none.rate(0, 1e9, 5.0), 5.0);
  EXPECT_EQ(none.clamp(0, 1e9), 1e9);
}

// The projection property (Ioannou & Sun): for every true theta in the box and every estimate in
// it, -(theta - theta_hat)^T Gamma^-1 (Proj(theta_hat, Gamma tau) - Gamma tau) <= 0, i.e. the
// projection never adds to the Lyapunov derivative. Bug caught: a projection that does (e.g. one
// that zeroes a whole vector instead of the offending entries, with a non-diagonal effect).
TEST(ParameterBox, NeverIncreasesTheLyapunovDerivative) {
  const int r = 5;
  for (const double layer : {0.0, 0.03}) {
    const ParameterBox b = unit_box(r, layer);
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> in_box(-1.0, 2.0), any(-10.0, 10.0), gain(0.01, 100.0);
    std::bernoulli_distribution on_face(0.5);
    for (int trial = 0; trial < 10000; ++trial) {
      double sum = 0;
      for (int j = 0; j < r; ++j) {
        const double theta = in_box(rng), Gamma = gain(rng), tau = any(rng);
        // On a face, inside the layer beyond it, or inside the box.
        const double past = std::uniform_real_distribution<double>(0.0, layer)(rng);
        const double x = on_face(rng) ? (tau > 0 ? 2.0 + past : -1.0 - past) : in_box(rng);
        const double f = Gamma * tau;
        sum += -(theta - x) / Gamma * (b.rate(j, x, f) - f);
      }
      ASSERT_LE(sum, 0.0) << "trial " << trial << " layer " << layer;
    }
  }
}

// Bug caught: a smooth projection that is not continuous at the face (the integrator would chatter)
// or that lets the estimate through the layer's outer edge.
TEST(ParameterBox, SmoothFormIsContinuousAndStopsAtTheLayerEdge) {
  const ParameterBox b = unit_box(1, 0.1);
  EXPECT_EQ(b.rate(0, 2.0, 4.0), 4.0);                 // on the face: full rate
  EXPECT_NEAR(b.rate(0, 2.0 + 1e-9, 4.0), 4.0, 1e-7);  // just past it: continuous
  EXPECT_NEAR(b.rate(0, 2.05, 4.0), 2.0, 1e-12);       // half-way through the layer: half
  EXPECT_EQ(b.rate(0, 2.1, 4.0), 0.0);                 // the outer edge: stopped
  EXPECT_EQ(b.rate(0, 2.3, 4.0), 0.0);
  EXPECT_EQ(b.rate(0, 2.05, -4.0), -4.0);            // inward: untouched
  EXPECT_NEAR(b.rate(0, -1.05, -4.0), -2.0, 1e-12);  // the lower face alike
  EXPECT_EQ(b.clamp(0, 2.05), 2.0);
}

#pragma once
// Check shared by the paper's controller's tests on the 2-link arm and on URDF arms: the logged
// signals an update fuses into its own pass (update_and_signals) must be signals() at the same
// (t, q, s) bit for bit, and the torque and state derivative those of a plain update().
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "armctl/control/controller.hpp"
#include "test_support.hpp"

namespace armctl::test {

// `samples` samples 1 ms apart along a random walk of every joint from q (steps uniform in
// [-step, step], seeded by `seed`).
inline void expect_fused_signals_are_signals(const control::Controller& c, Vec q, unsigned seed,
                                             int samples, double step, const std::string& label) {
  control::ControllerData a = c.make_data(), b = c.make_data();
  c.reset(0.0, q, a);
  c.reset(0.0, q, b);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> dq(-step, step);
  for (int k = 0; k < samples; ++k) {
    for (int i = 0; i < q.size(); ++i) q(i) += dq(rng);
    const double t = k * 1e-3;
    SignalVec fused, separate;
    const Vec tau_fused = c.update_and_signals(t, q, nullptr, a, fused);
    const Vec tau = c.update(t, q, b);
    c.signals(t, q, b.s, *b.model_data, separate);
    ASSERT_EQ(first_bit_difference(fused, separate), -1) << label << " sample " << k;
    ASSERT_EQ(first_bit_difference(tau_fused, tau), -1) << label << " sample " << k;
    ASSERT_EQ(first_bit_difference(a.s_dot, b.s_dot), -1) << label << " sample " << k;
  }
}

}  // namespace armctl::test

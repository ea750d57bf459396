// The waypoints trajectory's evaluate() allocates nothing (it runs in every controller update).
// Catches a segment lookup that copies the times, a temporary Eigen vector per joint, or a resize
// of the caller's Desired (fixed-capacity vectors) that reaches the heap.
#include <gtest/gtest.h>

#include "armctl/trajectory/waypoints.hpp"
#include "malloc_counter.hpp"

using armctl::trajectory::Desired;
using armctl::trajectory::Waypoints;

TEST(WaypointsNoAllocation, EvaluateAllocatesNothing) {
  Eigen::MatrixXd p = Eigen::MatrixXd::Random(40, 7);
  const Waypoints w(p, Eigen::VectorXd::LinSpaced(40, 0.5, 40.0));
  Desired d;
  w.evaluate(1.0, d);  // the caller's Desired, set up once
  double sum = 0;
  const long before = allocations.load();
  for (int k = 0; k < 5000; ++k) {  // before the start, on every segment, in the hold
    w.evaluate(-1.0 + 45.0 * k / 5000.0, d);
    sum += d.q(0) + d.qdot(1) + d.qddot(2) + d.qdddot(6);
  }
  EXPECT_EQ(allocations.load() - before, 0);
  EXPECT_TRUE(std::isfinite(sum));
}

// The optimiser core on analytic functions with known minima.
#include <atomic>
#include <cmath>

#include <gtest/gtest.h>

#include "armctl/tuning/optimizer.hpp"

using namespace armctl::tuning;

namespace {

double quadratic(const std::vector<double>& u) {
  const double c[3] = {0.3, 0.7, 0.55};
  double s = 0;
  for (int i = 0; i < 3; ++i) s += (u[i] - c[i]) * (u[i] - c[i]);
  return s;
}

// Two basins: a wide local minimum f = 0.1 at 0.2 and a narrow global one f = 0 at 0.83.
double two_basins(const std::vector<double>& u) {
  return std::min((u[0] - 0.2) * (u[0] - 0.2) + 0.1, 40 * (u[0] - 0.83) * (u[0] - 0.83));
}

}  // namespace

TEST(Optimizer, FindsTheMinimumOfAQuadratic) {
  for (auto alg : {LocalAlgorithm::sbplx, LocalAlgorithm::bobyqa, LocalAlgorithm::cobyla,
                   LocalAlgorithm::neldermead}) {
    OptimizerOptions o;
    o.max_evals = 400;
    o.local = alg;
    o.threads = 2;
    const auto r = minimise(
        3, {}, [](const std::vector<double>& u, long) { return quadratic(u); }, o);
    const auto& best = r.trials[r.best];
    // 1e-6 in f is a distance of 1e-3 in the unit box: far tighter than the global stage alone
    // (24 Latin-hypercube points) reaches, so the local NLopt stage must have worked.
    EXPECT_LT(best.f, 1e-6) << to_string(alg);
    EXPECT_LE(static_cast<long>(r.trials.size()), o.max_evals);
  }
}

TEST(Optimizer, GlobalStageFindsTheNarrowBasin) {
  OptimizerOptions o;
  o.max_evals = 60;
  o.samples = 16;
  o.starts = 2;
  o.local_evals = 20;
  // Start in the wrong basin: a purely local search from u0 would stop at f = 0.1.
  const auto r = minimise(
      1, {0.2}, [](const std::vector<double>& u, long) { return two_basins(u); }, o);
  EXPECT_EQ(r.trials.front().stage, "baseline");
  EXPECT_NEAR(r.trials[r.best].u[0], 0.83, 1e-3);
  EXPECT_LT(r.trials[r.best].f, 1e-4);
}

TEST(Optimizer, TrialsDoNotDependOnTheThreadCount) {
  const auto run = [](int threads) {
    OptimizerOptions o;
    o.max_evals = 150;
    o.seed = 7;
    o.threads = threads;
    return minimise(
        3, {0.5, 0.5, 0.5},
        [](const std::vector<double>& u, long) {
          return quadratic(u) + 0.01 * std::sin(40 * u[0]);
        },
        o);
  };
  const auto a = run(1), b = run(2);
  ASSERT_EQ(a.trials.size(), b.trials.size());
  for (std::size_t i = 0; i < a.trials.size(); ++i) {
    EXPECT_EQ(a.trials[i].id, b.trials[i].id);
    EXPECT_EQ(a.trials[i].u, b.trials[i].u);
    EXPECT_EQ(a.trials[i].f, b.trials[i].f);
  }
  EXPECT_EQ(a.best, b.best);
}

TEST(Optimizer, DifferentSeedsSampleDifferently) {
  const auto run = [](std::uint64_t seed) {
    OptimizerOptions o;
    o.max_evals = 16;
    o.seed = seed;
    return minimise(
        2, {}, [](const std::vector<double>& u, long) { return u[0] + u[1]; }, o);
  };
  EXPECT_NE(run(1).trials[3].u, run(2).trials[3].u);
}

TEST(Optimizer, StopFlagEndsTheSearch) {
  std::atomic<bool> stop{false};
  std::atomic<long> calls{0};
  OptimizerOptions o;
  o.max_evals = 100000;
  o.stop = &stop;
  o.threads = 2;
  const auto r = minimise(
      2, {},
      [&](const std::vector<double>& u, long) {
        if (++calls == 50) stop = true;
        return quadratic({u[0], u[1], 0.55});
      },
      o);
  EXPECT_EQ(r.stop, StopReason::interrupted);
  EXPECT_LT(r.trials.size(), 100u);  // at most the trials already running when the flag was set
}

TEST(Optimizer, RejectsNonFiniteObjective) {
  OptimizerOptions o;
  o.max_evals = 10;
  EXPECT_THROW(minimise(
                   1, {}, [](const std::vector<double>&, long) { return std::nan(""); }, o),
               std::logic_error);
}

// Bug caught: an error of the objective inside a local NLopt run swallowed (NLopt turns any
// exception of its callback into a generic failure, which ended that run silently and let the
// search report a result without the failed trial).
TEST(Optimizer, ObjectiveErrorInTheLocalStageEndsTheSearch) {
  OptimizerOptions o;
  o.max_evals = 24;  // one round: no later global stage to meet the error instead
  o.samples = 16;    // trials 0-15 are the global stage; the local runs start at 16
  o.threads = 1;
  EXPECT_THROW(minimise(
                   1, {},
                   [](const std::vector<double>& u, long id) {
                     return id == 16 ? std::nan("") : two_basins(u);  // only that trial fails
                   },
                   o),
               std::logic_error);
}

#pragma once
// Shared by the MuJoCo and KDL cross-checks of TwoLinkPlanar: tolerance, random states, error measure.
#include <cmath>
#include <random>

#include "armctl/model/two_link_planar.hpp"
#include "armctl/types.hpp"

namespace armctl::crosscheck {

using armctl::Mat;
using armctl::Vec;
using armctl::model::TwoLinkParams;
using armctl::model::TwoLinkPlanar;

// Both sides evaluate the same rigid-body equations in double precision (closed form in the model;
// composite inertia and recursive Newton-Euler in MuJoCo/KDL), so they differ by round-off, ~1e-15
// relative to the magnitude of the quantity. 1e-9 relative keeps six orders of margin and is far below
// any modelling error (a wrong inertia axis, lc, sign or angle convention changes results by >= 1e-2).
inline constexpr double kRelTol = 1e-9;

inline constexpr int kStates = 200;
inline constexpr unsigned kSeed = 20260613;

struct State {
  Vec q, qdot, qddot, tau;
};

// Random states: angles over the whole circle, speeds and accelerations well beyond the paper's run,
// torques within tau_max = (150, 35).
class StateGenerator {
 public:
  explicit StateGenerator(unsigned seed) : rng_(seed) {}
  State next() {
    std::uniform_real_distribution<double> angle(-M_PI, M_PI), speed(-5.0, 5.0), acc(-20.0, 20.0),
        tau1(-150.0, 150.0), tau2(-35.0, 35.0);
    State s{Vec(2), Vec(2), Vec(2), Vec(2)};
    s.q << angle(rng_), angle(rng_);
    s.qdot << speed(rng_), speed(rng_);
    s.qddot << acc(rng_), acc(rng_);
    s.tau << tau1(rng_), tau2(rng_);
    return s;
  }

 private:
  std::mt19937_64 rng_;
};

// max |a - b| / (1 + max |b|): relative for large entries, absolute near zero (e.g. G at cos q = 0).
template <typename A, typename B>
double scaled_error(const A& a, const B& b) {
  return (a - b).cwiseAbs().maxCoeff() / (1.0 + b.cwiseAbs().maxCoeff());
}

}  // namespace armctl::crosscheck

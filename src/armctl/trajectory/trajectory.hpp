#pragma once
// A desired joint trajectory qd(t), three times differentiable (Section 2): the update law (13)
// needs Yd' and hence qd'''.
#include <string>

#include "armctl/types.hpp"

namespace armctl::trajectory {

struct Desired {
  Vec q, qdot, qddot, qdddot;  // qd, qd', qd'', qd'''
};

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  virtual std::string type() const = 0;
  virtual int dof() const = 0;
  // Fills all four derivatives at time t (no allocation: Desired holds fixed-capacity vectors).
  virtual void evaluate(double t, Desired& out) const = 0;
  // How many derivatives are continuous everywhere (C^k); kSmooth for C-infinity.
  virtual int continuity() const = 0;
  static constexpr int kSmooth = 1000;

  Desired at(double t) const {
    Desired d;
    evaluate(t, d);
    return d;
  }
};

}  // namespace armctl::trajectory

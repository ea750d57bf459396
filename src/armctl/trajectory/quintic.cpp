#include "armctl/trajectory/quintic.hpp"

#include <algorithm>

namespace armctl::trajectory {

Quintic::Quintic(Vec q_start, Vec q_end, double t_start, double duration)
    : q_start_(std::move(q_start)),
      q_end_(std::move(q_end)),
      t_start_(t_start),
      duration_(duration) {}

void Quintic::evaluate(double t, Desired& out) const {
  const int n = dof();
  const double T = duration_;
  const double tau = std::clamp((t - t_start_) / T, 0.0, 1.0);
  const bool moving = t > t_start_ && t < t_start_ + T;
  // s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 and its derivatives in t.
  const double t2 = tau * tau, t3 = t2 * tau, t4 = t3 * tau, t5 = t4 * tau;
  const double s = 10 * t3 - 15 * t4 + 6 * t5;
  const double ds = moving ? (30 * t2 - 60 * t3 + 30 * t4) / T : 0.0;
  const double dds = moving ? (60 * tau - 180 * t2 + 120 * t3) / (T * T) : 0.0;
  const double ddds = moving ? (60 - 360 * tau + 360 * t2) / (T * T * T) : 0.0;
  out.q.resize(n);
  out.qdot.resize(n);
  out.qddot.resize(n);
  out.qdddot.resize(n);
  for (int i = 0; i < n; ++i) {
    const double d = q_end_(i) - q_start_(i);
    out.q(i) = q_start_(i) + d * s;
    out.qdot(i) = d * ds;
    out.qddot(i) = d * dds;
    out.qdddot(i) = d * ddds;
  }
}

}  // namespace armctl::trajectory

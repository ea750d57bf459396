#include "armctl/trajectory/waypoints.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "armctl/error.hpp"

namespace armctl::trajectory {
namespace {

void check_data(const Eigen::MatrixXd& p, const Eigen::VectorXd& t) {
  const auto rows = p.rows();
  if (rows < 2)
    throw InputError("waypoints", fmt::format("expected at least 2 waypoints, got {}", rows));
  if (rows > Waypoints::kMaxWaypoints)
    throw InputError(
        "waypoints",
        fmt::format("expected at most {} waypoints (the limit of one trajectory), got {}",
                    Waypoints::kMaxWaypoints, rows));
  if (p.cols() < 1 || p.cols() > kMaxDof)
    throw InputError("waypoints", fmt::format("expected 1 to {} entries per waypoint, got {}",
                                              kMaxDof, p.cols()));
  if (t.size() != rows)
    throw InputError("times",
                     fmt::format("expected {} entries, got {} (one per waypoint)", rows, t.size()));
  for (Eigen::Index k = 0; k < rows; ++k) {
    for (Eigen::Index j = 0; j < p.cols(); ++j)
      if (!std::isfinite(p(k, j)))
        throw InputError(fmt::format("waypoints[{}][{}]", k, j), "expected a finite number");
    const std::string at = fmt::format("times[{}]", k);
    if (!std::isfinite(t(k))) throw InputError(at, "expected a finite number");
    if (k == 0 && t(0) < 0)
      throw InputError(at, fmt::format("expected a non-negative start time, got {:g}", t(0)));
    if (k > 0 && !(t(k) > t(k - 1)))
      throw InputError(at,
                       fmt::format("{:g} s is not after times[{}] = {:g} s; times must be strictly "
                                   "increasing",
                                   t(k), k - 1, t(k - 1)));
  }
}

// Velocity at an interior waypoint from the slopes s1 (before) and s2 (after): zero where the
// joint turns or stops, else the harmonic mean, capped so both segments stay monotone.
double interior_velocity(double s1, double s2) {
  if (!(s1 * s2 > 0)) return 0.0;
  const double harmonic = 2.0 * s1 * s2 / (s1 + s2);
  const double cap = Waypoints::kVelocityCap * std::min(std::abs(s1), std::abs(s2));
  return std::copysign(std::min(std::abs(harmonic), cap), s1);
}

}  // namespace

Waypoints::Waypoints(const Eigen::MatrixXd& points, const Eigen::VectorXd& times) {
  check_data(points, times);
  n_ = static_cast<int>(points.cols());
  p_ = points;
  t_.assign(times.data(), times.data() + times.size());
  const int N = static_cast<int>(points.rows()), S = N - 1;
  v_ = Eigen::MatrixXd::Zero(N, n_);  // zero at the first and last waypoint
  for (int k = 1; k + 1 < N; ++k)
    for (int j = 0; j < n_; ++j)
      v_(k, j) = interior_velocity((p_(k, j) - p_(k - 1, j)) / (t_[k] - t_[k - 1]),
                                   (p_(k + 1, j) - p_(k, j)) / (t_[k + 1] - t_[k]));
  // Septic Hermite segment in tau in [0, 1], q(0) = p0, q(1) = p1, q'(0) = h v0, q'(1) = h v1
  // (d/dtau), q'' = q''' = 0 at both ends: c0 = p0, c1 = h v0, c2 = c3 = 0, and c4..c7 solve
  // [1 1 1 1; 4 5 6 7; 12 20 30 42; 24 60 120 210] c = [R0; R1; 0; 0] with R0 = p1 - p0 - h v0,
  // R1 = h (v1 - v0).
  c_.assign(static_cast<std::size_t>(S) * n_ * 8, 0.0);
  for (int s = 0; s < S; ++s) {
    const double h = t_[s + 1] - t_[s];
    for (int j = 0; j < n_; ++j) {
      double* c = &c_[(static_cast<std::size_t>(s) * n_ + j) * 8];
      const double R0 = p_(s + 1, j) - p_(s, j) - h * v_(s, j), R1 = h * (v_(s + 1, j) - v_(s, j));
      c[0] = p_(s, j);
      c[1] = h * v_(s, j);
      c[4] = 35 * R0 - 15 * R1;
      c[5] = -84 * R0 + 39 * R1;
      c[6] = 70 * R0 - 34 * R1;
      c[7] = -20 * R0 + 10 * R1;
    }
  }
}

void Waypoints::evaluate(double t, Desired& out) const {
  out.q.resize(n_);
  out.qdot.resize(n_);
  out.qddot.resize(n_);
  out.qdddot.resize(n_);
  const bool before = !(t > t_.front()), after = t >= t_.back();
  if (before || after) {  // at rest on the first or the last waypoint
    out.q = p_.row(before ? 0 : p_.rows() - 1).transpose();
    out.qdot.setZero();
    out.qddot.setZero();
    out.qdddot.setZero();
    return;
  }
  const auto s =
      static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin() - 1);
  const double h = t_[s + 1] - t_[s], tau = (t - t_[s]) / h;
  for (int j = 0; j < n_; ++j) {
    const double* c = &c_[(s * n_ + j) * 8];
    // Horner with derivatives: d1 = q_tau, 2 d2 = q_tautau, 6 d3 = q_tautautau.
    double q = c[7], d1 = 0, d2 = 0, d3 = 0;
    for (int k = 6; k >= 0; --k) {
      d3 = d3 * tau + d2;
      d2 = d2 * tau + d1;
      d1 = d1 * tau + q;
      q = q * tau + c[k];
    }
    out.q(j) = q;
    out.qdot(j) = d1 / h;
    out.qddot(j) = 2 * d2 / (h * h);
    out.qdddot(j) = 6 * d3 / (h * h * h);
  }
}

void Waypoints::check_position_limits(const Vec& lower, const Vec& upper) const {
  for (int j = 0; j < n_ && j < lower.size() && j < upper.size(); ++j) {
    if (!(upper(j) - lower(j) < 2.0 * M_PI)) continue;  // a full turn: no limit
    for (Eigen::Index k = 0; k < p_.rows(); ++k)
      if (p_(k, j) < lower(j) || p_(k, j) > upper(j))
        throw InputError(
            fmt::format("waypoints[{}]", k),
            fmt::format("joint {}: {:g} rad ({:g} deg) is outside the joint's position limits "
                        "[{:g}, {:g}] rad ([{:g}, {:g}] deg)",
                        j + 1, p_(k, j), p_(k, j) * 180 / M_PI, lower(j), upper(j),
                        lower(j) * 180 / M_PI, upper(j) * 180 / M_PI));
  }
}

}  // namespace armctl::trajectory

#include "armctl/analysis/trajectory_bounds.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include <fmt/format.h>
#include <nlopt.hpp>

#include "armctl/error.hpp"

namespace armctl::analysis {
namespace {

void poll_stop(const std::atomic<bool>* stop) {
  if (stop && stop->load(std::memory_order_relaxed))
    throw Interrupted("interrupted while computing the trajectory bounds");
}

// sup over [t0,t1] of f, from samples f_k at t_k, refined around the best `starts` samples.
double refine_sup(const std::function<double(double)>& f, const std::vector<double>& t,
                  const std::vector<double>& v, int starts) {
  std::vector<std::size_t> idx(v.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  const std::size_t k = std::min<std::size_t>(starts, idx.size());
  std::partial_sort(idx.begin(), idx.begin() + k, idx.end(),
                    [&](std::size_t a, std::size_t b) { return v[a] > v[b]; });
  double best = v[idx[0]];
  const double dt = t.size() > 1 ? t[1] - t[0] : 0.0;
  if (dt <= 0) return best;
  for (std::size_t s = 0; s < k; ++s) {
    const std::size_t i = idx[s];
    nlopt::opt opt(nlopt::LN_COBYLA, 1);
    opt.set_lower_bounds(std::vector<double>{std::max(t.front(), t[i] - dt)});
    opt.set_upper_bounds(std::vector<double>{std::min(t.back(), t[i] + dt)});
    auto obj = [](unsigned, const double* x, double*, void* d) {
      return (*static_cast<const std::function<double(double)>*>(d))(x[0]);
    };
    opt.set_max_objective(obj, const_cast<std::function<double(double)>*>(&f));
    opt.set_xtol_abs(1e-12);
    opt.set_maxeval(100);
    std::vector<double> x{t[i]};
    double val = v[i];
    try {
      opt.optimize(x, val);
    } catch (const std::exception&) {}
    best = std::max(best, val);
  }
  return best;
}

}  // namespace

TrajectoryBounds trajectory_bounds(const trajectory::Trajectory& traj,
                                   const model::Manipulator& arm, double t0, double t1,
                                   const TrajectoryBoundsOptions& o) {
  const int n = arm.dof();
  TrajectoryBounds b;
  b.t0 = t0;
  b.t1 = t1;
  b.continuity = traj.continuity();
  // Clamped as a double before the cast: a long run (2.15e6 s at dt 1e-3) overflowed int to 2.
  const double wanted = std::ceil((t1 - t0) / o.dt) + 1;
  const int N = static_cast<int>(std::clamp(wanted, 2.0, static_cast<double>(o.max_samples)));
  b.samples = N;
  std::vector<double> ts(N);
  for (int k = 0; k < N; ++k) ts[k] = t0 + (t1 - t0) * k / (N - 1);

  // Quantities 0..2: norms of qd', qd'', qd'''; 3..3+n-1: row norms of Yd.
  const int Q = 3 + n;
  const auto ws = arm.make_data();
  Regressor Y;
  auto value = [&](double t, int which) {
    const trajectory::Desired d = traj.at(t);
    if (which == 0) return d.qdot.norm();
    if (which == 1) return d.qddot.norm();
    if (which == 2) return d.qdddot.norm();
    arm.Y(d.q, d.qdot, d.qddot, *ws, Y);
    return Y.row(which - 3).norm();
  };
  std::vector<std::vector<double>> vals(Q, std::vector<double>(N));
  trajectory::Desired d;
  for (int k = 0; k < N; ++k) {
    if (k % 1024 == 0) poll_stop(o.stop);
    traj.evaluate(ts[k], d);
    vals[0][k] = d.qdot.norm();
    vals[1][k] = d.qddot.norm();
    vals[2][k] = d.qdddot.norm();
    arm.Y(d.q, d.qdot, d.qddot, *ws, Y);
    for (int i = 0; i < n; ++i) vals[3 + i][k] = Y.row(i).norm();
  }
  std::vector<double> sup(Q);
  for (int w = 0; w < Q; ++w) {
    poll_stop(o.stop);
    std::function<double(double)> f = [&, w](double t) { return value(t, w); };
    sup[w] = refine_sup(f, ts, vals[w], o.refine_starts);
  }
  b.qd_dot_max = sup[0];
  b.qd_ddot_max = sup[1];
  b.qd_dddot_max = sup[2];
  b.Yd_row_max.resize(n);
  for (int i = 0; i < n; ++i) b.Yd_row_max(i) = sup[3 + i];
  b.method = fmt::format(
      "{} samples on [{:g}, {:g}] s, then NLopt LN_COBYLA from the best {} of each "
      "(lower estimates of the suprema)",
      N, t0, t1, o.refine_starts);
  return b;
}

}  // namespace armctl::analysis

#include "armctl/model/base_parameters.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <fmt/format.h>
#include <Eigen/QR>

#include "armctl/model/serial_chain_recursion.hpp"

namespace armctl::model {
namespace {

namespace rc = recursion;

// K random states stacked: rows K n, columns the full parameters.
Eigen::MatrixXd stacked_regressor(const ChainDescription& c, int states, unsigned seed) {
  const int n = c.dof(), p = c.num_full_params();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd W(states * n, p);
  rc::Kinematics<double> k;
  rc::JointArray<double> q{}, qdot{}, qddot{};
  rc::RegressorOf<double> Y;
  for (int s = 0; s < states; ++s) {
    for (int i = 0; i < n; ++i) {
      const ChainJoint& j = c.joints[i];
      const double lo = j.limited() ? j.lower : -M_PI, hi = j.limited() ? j.upper : M_PI;
      q[i] = lo + (hi - lo) * 0.5 * (u(rng) + 1.0);
      qdot[i] = 2.0 * u(rng);
      qddot[i] = 5.0 * u(rng);
    }
    rc::forward_pass(c, q, qdot, qddot, true, k);
    rc::regressor(c, k, qdot, qddot, Y);
    W.middleRows(s * n, n) = Y;
  }
  return W;
}

// Rank of W's columns `cols` after scaling them to unit norm.
struct Split {
  std::vector<int> independent, dependent;
  Eigen::MatrixXd beta;
};

Split split_columns(const Eigen::MatrixXd& W, const std::vector<int>& cols) {
  const int m = static_cast<int>(cols.size());
  Eigen::MatrixXd Ws(W.rows(), m);
  Eigen::VectorXd scale(m);
  for (int k = 0; k < m; ++k) {
    scale(k) = W.col(cols[k]).norm();
    Ws.col(k) = W.col(cols[k]) / scale(k);
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Ws);
  const Eigen::MatrixXd R = qr.matrixR().topRows(m).triangularView<Eigen::Upper>();
  // The gap between |R_kk| of independent columns and round-off is many orders of magnitude
  // (docs/model.md), so 1e-8 relative to the largest is not delicate.
  const double tol = 1e-8 * std::abs(R(0, 0));
  int b = 0;
  while (b < m && std::abs(R(b, b)) > tol) ++b;
  const auto& perm = qr.colsPermutation().indices();
  Split s;
  // beta in scaled coordinates, R11^-1 R12, then unscaled: beta = D_b^-1 beta_s D_d.
  const Eigen::MatrixXd beta_s =
      R.topLeftCorner(b, b).triangularView<Eigen::Upper>().solve(R.topRightCorner(b, m - b));
  std::vector<int> order(b);
  for (int k = 0; k < b; ++k) order[k] = k;
  std::sort(order.begin(), order.end(),
            [&](int x, int y) { return cols[perm(x)] < cols[perm(y)]; });
  s.beta.resize(b, m - b);
  for (int r = 0; r < b; ++r) {
    const int kb = perm(order[r]);
    s.independent.push_back(cols[kb]);
    for (int k = 0; k < m - b; ++k)
      s.beta(r, k) = beta_s(order[r], k) * scale(perm(b + k)) / scale(kb);
  }
  for (int k = 0; k < m - b; ++k) s.dependent.push_back(cols[perm(b + k)]);
  return s;
}

}  // namespace

BaseParameters compute_base_parameters(const ChainDescription& c, int states, unsigned seed) {
  const int n = c.dof(), p = c.num_full_params();
  if (states <= 0) states = std::max(20, 4 * p / n + 10);
  const Eigen::MatrixXd W = stacked_regressor(c, states, seed);
  const double largest = W.colwise().norm().maxCoeff();
  std::vector<int> nonzero, inertial;
  for (int k = 0; k < p; ++k)
    if (W.col(k).norm() > 1e-10 * largest) {
      nonzero.push_back(k);
      if (k < 10 * n) inertial.push_back(k);
    }
  Split s = split_columns(W, nonzero);
  BaseParameters bp;
  bp.independent = std::move(s.independent);
  bp.dependent = std::move(s.dependent);
  bp.beta = std::move(s.beta);
  bp.rank_inertial = static_cast<int>(split_columns(W, inertial).independent.size());
  return bp;
}

Eigen::VectorXd BaseParameters::map(const Eigen::VectorXd& pi) const {
  Eigen::VectorXd out(independent.size());
  for (std::size_t r = 0; r < independent.size(); ++r) {
    double v = pi(independent[r]);
    for (std::size_t k = 0; k < dependent.size(); ++k) v += beta(r, k) * pi(dependent[k]);
    out(r) = v;
  }
  return out;
}

std::vector<std::string> BaseParameters::names(const std::vector<std::string>& full) const {
  std::vector<std::string> out;
  for (std::size_t r = 0; r < independent.size(); ++r) {
    std::string s = full[independent[r]];
    for (std::size_t k = 0; k < dependent.size(); ++k) {
      const double b = beta(r, k);
      if (std::abs(b) < 1e-9) continue;
      const std::string name = full[dependent[k]];
      if (std::abs(std::abs(b) - 1.0) < 1e-9)
        s += fmt::format(" {} {}", b > 0 ? "+" : "-", name);
      else
        s += fmt::format(" {} {:.6g}*{}", b > 0 ? "+" : "-", std::abs(b), name);
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace armctl::model

// The serial chain's dual-number products written out (recursion::dual_ops, body_row_dual) against
// Eigen's own expressions on Dual, bit for bit: they replace those expressions in the one-pass
// regressor and its forward pass, and every committed run of an adaptive controller on a `urdf`
// arm depends on their last bits. Catches a sum regrouped ((x0 + x1) + x2 instead of Eigen's
// x0 + (x1 + x2)), a cross product's terms swapped, or a transposed matrix-vector product.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "armctl/model/serial_chain_recursion.hpp"
#include "urdf_models.hpp"

using armctl::model::Dual;
namespace rc = armctl::model::recursion;

namespace {

std::mt19937_64 rng(42);

Dual random_dual() {
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  return {u(rng), u(rng)};
}
rc::V3<Dual> random_v3() { return {random_dual(), random_dual(), random_dual()}; }
rc::M3<Dual> random_m3() {
  rc::M3<Dual> m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = random_dual();
  return m;
}

// Bitwise equality (a test of ==, not a tolerance: the same operations in the same order).
bool same_bits(const Dual& a, const Dual& b) { return std::memcmp(&a, &b, sizeof(Dual)) == 0; }

// Every committed model's chain and the prismatic test arm.
std::vector<armctl::model::ChainDescription> every_chain() {
  std::vector<armctl::model::ChainDescription> chains;
  for (const auto& file : armctl::test::model_files())
    chains.push_back(armctl::test::load_model(file)->description());
  chains.push_back(armctl::test::load_prismatic_arm()->description());
  return chains;
}
::testing::AssertionResult same_bits(const rc::V3<Dual>& a, const rc::V3<Dual>& b) {
  for (int i = 0; i < 3; ++i)
    if (!same_bits(a(i), b(i)))
      return ::testing::AssertionFailure() << "component " << i << ": " << a(i).v << " + eps "
                                           << a(i).d << " vs " << b(i).v << " + eps " << b(i).d;
  return ::testing::AssertionSuccess();
}

constexpr int kSamples = 20000;

}  // namespace

TEST(SerialChainDualProducts, CrossDotAndTransposedProductMatchEigenBitForBit) {
  for (int k = 0; k < kSamples; ++k) {
    const rc::V3<Dual> a = random_v3(), b = random_v3();
    const rc::M3<Dual> R = random_m3();
    ASSERT_TRUE(same_bits(rc::dual_ops::cross(a, b), rc::V3<Dual>(a.cross(b))));
    ASSERT_TRUE(same_bits(rc::dual_ops::dot(a, b), a.dot(b)));
    const rc::M3<Dual> Rt = R.transpose();
    ASSERT_TRUE(same_bits(rc::dual_ops::mul_t(R, a), rc::V3<Dual>(Rt * a)));
    ASSERT_TRUE(same_bits(rc::dual_ops::mul_t(R, rc::dual_ops::add(a, rc::dual_ops::cross(b, a))),
                          rc::V3<Dual>(Rt * (a + b.cross(a)))));
  }
}

TEST(SerialChainDualProducts, BodyRowMatchesTheEigenFormBitForBit) {
  for (int k = 0; k < kSamples; ++k) {
    const rc::V3<Dual> u = random_v3(), v = random_v3(), w = random_v3(), wd = random_v3(),
                       a = random_v3();
    Eigen::Matrix<Dual, 1, 10> eigen_row, row;
    rc::body_row(u, v, w, wd, a, eigen_row);
    rc::body_row_dual(u, v, w, wd, a, 0x3FFu, row.data());
    for (int t = 0; t < 10; ++t) ASSERT_TRUE(same_bits(row(t), eigen_row(t))) << "column " << t;
    // One column at a time (the base-parameter map forms only some).
    for (int t = 0; t < 10; ++t) {
      Eigen::Matrix<Dual, 1, 10> one;
      one.setConstant(Dual(7.0, 7.0));
      rc::body_row_dual(u, v, w, wd, a, 1u << t, one.data());
      ASSERT_TRUE(same_bits(one(t), eigen_row(t))) << "column " << t << " alone";
    }
  }
}

// The forward pass's motion (velocities and accelerations of every link on dual numbers) written
// out against the Eigen form, on every model and the prismatic test arm, at random states.
TEST(SerialChainDualProducts, MotionMatchesTheEigenFormBitForBit) {
  for (const auto& c : every_chain()) {
    for (int k = 0; k < 200; ++k) {
      rc::JointArray<Dual> q, qdot, qddot;
      for (int i = 0; i < c.dof(); ++i)
        q[i] = random_dual(), qdot[i] = random_dual(), qddot[i] = random_dual();
      rc::Kinematics<Dual> mine, eigen;
      rc::placements(c, q, mine);
      eigen = mine;
      rc::motion_dual(c, qdot, qddot, k % 2 == 0, mine);
      rc::motion_eigen(c, qdot, qddot, k % 2 == 0, eigen);
      for (int i = 0; i < c.dof(); ++i) {
        ASSERT_TRUE(same_bits(mine.w[i], eigen.w[i])) << c.source << " link " << i;
        ASSERT_TRUE(same_bits(mine.wd[i], eigen.wd[i])) << c.source << " link " << i;
        ASSERT_TRUE(same_bits(mine.a[i], eigen.a[i])) << c.source << " link " << i;
      }
    }
  }
}

namespace {

// Norms of a dual 3-vector's value and derivative parts, and of the derivative of |x|.
double norm_v(const rc::V3<Dual>& x) { return std::hypot(x(0).v, x(1).v, x(2).v); }
double norm_d(const rc::V3<Dual>& x) { return std::hypot(x(0).d, x(1).d, x(2).d); }

// The size of the terms an entry of body b's row for joint j sums: the entries are bilinear in
// the selector (u, v) and the body's motion terms (a, wd, w w^T), so |Y(j, 10 b + t)| <=
// 3 (|u| + |v|) (|a| + |wd| + |w|^2), and likewise for the derivative parts by the product rule.
struct TermScale {
  double v = 0.0, d = 0.0;
};
TermScale term_scale(const rc::V3<Dual>& u, const rc::V3<Dual>& v, const rc::Kinematics<Dual>& k,
                     int b) {
  const double sv = norm_v(u) + norm_v(v), sd = norm_d(u) + norm_d(v);
  const double w = norm_v(k.w[b]);
  const double mv = norm_v(k.a[b]) + norm_v(k.wd[b]) + w * w;
  const double md = norm_d(k.a[b]) + norm_d(k.wd[b]) + 2.0 * w * norm_d(k.w[b]);
  return {sv * mv, sd * mv + sv * md};
}

// The dual regressor as it was before each body's terms were formed once: joint by joint, every
// body's row from body_row_dual (the reference of the body-terms form), with each entry's
// TermScale.
void regressor_per_pair(const armctl::model::ChainDescription& c, const rc::Kinematics<Dual>& k,
                        rc::RegressorOf<Dual>& Y, Eigen::MatrixXd& scale_v,
                        Eigen::MatrixXd& scale_d) {
  const int n = c.dof();
  Y.setZero(n, c.num_full_params());
  scale_v.setZero(n, c.num_full_params()), scale_d.setZero(n, c.num_full_params());
  for (int j = 0; j < n; ++j) {
    rc::V3<Dual> u = rc::V3<Dual>::Zero(), v = rc::V3<Dual>::Zero();
    (c.joints[j].kind == armctl::model::JointKind::revolute ? v : u) =
        c.joints[j].axis.template cast<Dual>();
    for (int b = j; b < n; ++b) {
      if (b > j) rc::carry_selector(k, b, u, v);
      Dual row[10];
      rc::body_row_dual(u, v, k.w[b], k.wd[b], k.a[b], 0x3FFu, row);
      const TermScale ts = term_scale(u, v, k, b);
      for (int t = 0; t < 10; ++t)
        Y(j, 10 * b + t) = row[t], scale_v(j, 10 * b + t) = ts.v, scale_d(j, 10 * b + t) = ts.d;
    }
  }
}

// max over the entries of |x - y| / (eps scale), value and derivative parts on their own scales.
double term_ulps(const rc::RegressorOf<Dual>& X, const rc::RegressorOf<Dual>& Y,
                 const Eigen::MatrixXd& scale_v, const Eigen::MatrixXd& scale_d) {
  const double eps = std::numeric_limits<double>::epsilon();
  double worst = 0.0;
  for (int j = 0; j < Y.rows(); ++j)
    for (int col = 0; col < Y.cols(); ++col) {
      if (scale_v(j, col) > 0)
        worst = std::max(worst, std::abs(X(j, col).v - Y(j, col).v) / (eps * scale_v(j, col)));
      if (scale_d(j, col) > 0)
        worst = std::max(worst, std::abs(X(j, col).d - Y(j, col).d) / (eps * scale_d(j, col)));
    }
  return worst;
}

}  // namespace

// The regressor on Dual from each body's terms formed once (recursion::body_terms: Mf = w w^T -
// |w|^2 E - [wd]x and the inertia columns' coefficients of v, then 36 products per joint-body pair)
// against the row per pair (body_row_dual, 51 products), on the prepared kinematics of every model
// and the prismatic test arm at random states. The regrouped sums round differently, each entry by
// a few ulps of the size of the terms it sums (TermScale; relative to the entry itself the
// difference can be large where those terms cancel). Observed over 2000 states per arm: at most
// 1.2 (Panda), 1.0 (PUMA), 0.8 or less on the others; the bound 8 allows several times that, while a term dropped or mis-signed (wd(2) in
// Mf, a w_r w_c swapped) is off by a sizeable fraction of the terms: 1e14 ulps and more.
TEST(SerialChainDualProducts, BodyTermsRegressorAgreesWithTheRowPerPair) {
  for (const auto& c : every_chain()) {
    rc::Kinematics<Dual> k;
    rc::prepare(c, k);
    rc::RegressorOf<Dual> Y_terms, Y_pairs;
    Eigen::MatrixXd scale_v, scale_d;
    rc::JointArray<Dual> q, qdot, qddot;
    double worst = 0.0;
    for (int s = 0; s < 2000; ++s) {
      for (int i = 0; i < c.dof(); ++i)
        q[i] = random_dual(), qdot[i] = random_dual(), qddot[i] = random_dual();
      rc::forward_pass(c, q, qdot, qddot, true, k);
      rc::regressor(c, k, qdot, qddot, Y_terms);
      regressor_per_pair(c, k, Y_pairs, scale_v, scale_d);
      worst = std::max(worst, term_ulps(Y_terms, Y_pairs, scale_v, scale_d));
    }
    EXPECT_LE(worst, 8.0) << c.source;
    std::printf("%s: %.2f ulps of the terms\n", c.source.c_str(), worst);
  }
}

#include "armctl/analysis/model_constants.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <memory>
#include <random>
#include <vector>

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <boost/random/sobol.hpp>
#include <nlopt.hpp>

#include "armctl/error.hpp"

namespace armctl::analysis {
namespace {

double norm2(const Mat& A) {  // induced 2-norm = largest singular value
  // 2x2 (the planar arms): the same Jacobi SVD at fixed size, which skips the dynamic-size
  // bookkeeping (~5x fewer instructions) and gives bit-identical singular values.
  if (A.rows() == 2 && A.cols() == 2)
    return Eigen::JacobiSVD<Eigen::Matrix2d>(Eigen::Matrix2d(A)).singularValues()(0);
  // Larger: sqrt(lambda_max(A^T A)), the symmetric eigenvalue solver (several times cheaper than a
  // Jacobi SVD at n = 7). Its absolute error ~eps ||A||^2 in lambda_max is a relative ~eps/2 in the
  // norm, far below the sampling error.
  const Mat AtA = A.transpose() * A;
  Eigen::SelfAdjointEigenSolver<Mat> es(AtA, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, es.eigenvalues()(es.eigenvalues().size() - 1)));
}

// Unit vector of R^n from n-1 hyperspherical angles.
Vec unit_from_angles(const double* phi, int n) {
  Vec u(n);
  double s = 1.0;
  for (int i = 0; i < n - 1; ++i) {
    u(i) = s * std::cos(phi[i]);
    s *= std::sin(phi[i]);
  }
  u(n - 1) = s;
  return u;
}

// The model evaluated in one workspace. A workspace serves one thread: each block of samples and
// each refinement makes its own.
struct ArmEval {
  const model::Manipulator& arm;
  std::shared_ptr<model::ManipulatorData> ws;
  explicit ArmEval(const model::Manipulator& a) : arm(a), ws(a.make_data()) {}
  Mat M(const Vec& q) const {
    Mat out;
    arm.M(q, *ws, out);
    return out;
  }
  Vec G(const Vec& q) const {
    Vec out;
    arm.G(q, *ws, out);
    return out;
  }
  Mat Vm(const Vec& q, const Vec& x) const {
    Mat out;
    arm.Vm(q, x, *ws, out);
    return out;
  }
};

// The joint-limit box B (Manipulator::position_limits()). An axis spanning a full turn is a circle:
// there the refinement may cross the ends (the functions are 2 pi-periodic in that joint).
struct Box {
  Vec lo, hi;
  std::vector<bool> periodic;
  bool torus = true;  // every axis a full turn
};

Box box_of(const model::Manipulator& arm) {
  const model::Manipulator::PositionLimits L = arm.position_limits();
  const int n = arm.dof();
  if (L.lower.size() != n || L.upper.size() != n)
    throw std::logic_error(
        fmt::format("{}: position_limits() gives {} lower and {} upper values for {} joints",
                    arm.type(), L.lower.size(), L.upper.size(), n));
  Box B{L.lower, L.upper, std::vector<bool>(static_cast<std::size_t>(n)), true};
  const std::vector<std::string> names = arm.joint_names();
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(B.lo(i)) || !std::isfinite(B.hi(i)) || !(B.lo(i) < B.hi(i)))
      throw InputError(
          "",
          fmt::format("robot joint {} ('{}'): position limits [{}, {}] are not a bounded "
                      "range (the model constants are suprema over the joint-limit box)",
                      i + 1, i < static_cast<int>(names.size()) ? names[i] : "", B.lo(i), B.hi(i)));
    B.periodic[i] = B.hi(i) - B.lo(i) >= 2.0 * M_PI * (1.0 - 1e-12);
    B.torus = B.torus && B.periodic[i];
  }
  return B;
}

// What every constant's search shares: the arm, its box, the options.
struct Setting {
  const model::Manipulator& arm;
  Box box;
  ConstantsOptions o;
};

// sup (or inf) over q in the box and `spheres` unit vectors of R^n of f(q, u_1..u_s). `at(eval, q,
// data)` does the per-q work once (in eval's workspace) and returns the function of the directions;
// when `data` is given, a problem with directions appends to it every number that function depends
// on, so that a q whose numbers equal the previous q's bit for bit can reuse its values.
using DirFn = std::function<double(const std::vector<Vec>&)>;
struct Problem {
  int n = 0, spheres = 0;
  bool maximize = true;
  std::function<DirFn(const ArmEval&, const Vec&, std::vector<double>*)> at;
};

// Appends the entries of `mats` to `data` (when given): the numbers a function of the directions
// depends on.
void append_data(const std::vector<Mat>& mats, std::vector<double>* data) {
  if (!data) return;
  for (const Mat& m : mats) data->insert(data->end(), m.data(), m.data() + m.size());
}

struct Candidate {
  double value;
  long q_index, combo;    // sample order: ties go to the earlier sample
  std::vector<double> x;  // q then the angles of each sphere
};

// Direction set of one sphere: first n-2 angles m points on [0, pi], the last 2m on [0, 2pi);
// above max_directions (n >= 3), that many seeded random angle tuples instead.
struct Directions {
  int m = 0;
  long count = 0;
  bool random = false;
  std::vector<std::vector<double>> angle_sets;
  std::vector<Vec> dirs;
};

Directions make_directions(const Problem& p, const ConstantsOptions& o) {
  std::mt19937 rng(12345);  // seeded: the same arm always gives the same numbers
  std::uniform_real_distribution<double> unif(0.0, 1.0);
  const int n = p.n, na = n - 1;
  Directions D;
  const int m = D.m = std::max(2, o.angle_points);
  D.count = na > 0 ? 1 : 0;
  for (int i = 0; i < na; ++i) D.count *= (i == na - 1 ? 2 * m : m);
  D.random = D.count > o.max_directions;
  if (D.random) D.count = o.max_directions;
  for (long k = 0; k < D.count; ++k) {
    std::vector<double> phi(na);
    long rest = k;
    for (int i = 0; i < na; ++i) {
      const double span = i == na - 1 ? 2.0 * M_PI : M_PI;
      if (D.random) {
        phi[i] = span * unif(rng);
      } else {
        const int cnt = i == na - 1 ? 2 * m : m;
        const long j = rest % cnt;
        rest /= cnt;
        phi[i] = i == na - 1 ? span * j / cnt : span * j / (m - 1);
      }
    }
    D.dirs.push_back(unit_from_angles(phi.data(), n));
    D.angle_sets.push_back(phi);
  }
  if (na == 0 && p.spheres > 0) {  // n = 1: the sphere is {+1, -1}
    Vec one(1);
    one(0) = 1.0;
    D.dirs = {one};
    D.angle_sets = {{}};
    D.count = 1;
  }
  return D;
}

// q samples in the box. n <= 2: a regular grid, per axis a multiple of 4 within q_budget and
// eval_budget; on a full turn the ends coincide, so N points 2 pi / N apart (0 and +-pi/2 among
// them), on a limited axis N points from the lower to the upper limit. n >= 3, or when even 4 per
// axis is too many: Sobol points, a power of 2 of them within eval_budget and sobol_max.
struct QSamples {
  bool grid = true;
  int per_axis = 4;
  long total = 0;
  Vec step;                   // per axis: the grid spacing, or the Sobol points' mean spacing
  std::vector<double> sobol;  // total x n in [0, 1), row-major (grid points are made on the fly)

  Vec point(long k, const Box& B) const {
    const int n = static_cast<int>(B.lo.size());
    Vec q(n);
    long rest = k;
    for (int i = 0; i < n; ++i) {
      if (!grid) {
        q(i) = B.lo(i) + (B.hi(i) - B.lo(i)) * sobol[static_cast<std::size_t>(k * n + i)];
        continue;
      }
      const long j = rest % per_axis;
      rest /= per_axis;
      q(i) = !B.periodic[i] && j == per_axis - 1 ? B.hi(i)
                                                 : B.lo(i) + step(i) * static_cast<double>(j);
    }
    return q;
  }
};

QSamples plan_q_samples(const Box& B, long combos, const ConstantsOptions& o) {
  const int n = static_cast<int>(B.lo.size());
  auto ipow = [](long b, int e) {
    long r = 1;
    for (int i = 0; i < e; ++i) r *= b;
    return r;
  };
  QSamples Q;
  while (ipow(Q.per_axis + 4, n) <= o.q_budget) Q.per_axis += 4;
  while (Q.per_axis > 4 && ipow(Q.per_axis, n) * combos > o.eval_budget) Q.per_axis -= 4;
  Q.grid = n <= 2 && ipow(Q.per_axis, n) * combos <= o.eval_budget;
  Q.step.resize(n);
  if (Q.grid) {
    Q.total = ipow(Q.per_axis, n);
    for (int i = 0; i < n; ++i)
      Q.step(i) = (B.hi(i) - B.lo(i)) / (B.periodic[i] ? Q.per_axis : Q.per_axis - 1);
    return Q;
  }
  Q.per_axis = 0;
  Q.total = std::max(1L, o.sobol_min);
  while (2 * Q.total <= std::min(o.sobol_max, o.eval_budget / combos)) Q.total *= 2;
  boost::random::sobol engine(static_cast<std::size_t>(n));  // fixed sequence: no seed to vary
  Q.sobol.resize(static_cast<std::size_t>(Q.total * n));
  for (double& u : Q.sobol) u = std::ldexp(static_cast<double>(engine()), -64);  // 64-bit integers
  for (int i = 0; i < n; ++i)
    Q.step(i) = (B.hi(i) - B.lo(i)) / std::pow(static_cast<double>(Q.total), 1.0 / n);
  return Q;
}

// a before b: the better value; ties go to the earlier sample (the order of a serial scan).
bool better(const Candidate& a, const Candidate& b, double sign) {
  if (sign * a.value != sign * b.value) return sign * a.value > sign * b.value;
  return a.q_index != b.q_index ? a.q_index < b.q_index : a.combo < b.combo;
}

// Keeps the best K candidates offered, best first.
void offer(std::vector<Candidate>& best, Candidate c, int K, double sign) {
  if (static_cast<int>(best.size()) == K && !better(c, best.back(), sign)) return;
  best.push_back(std::move(c));
  std::sort(best.begin(), best.end(),
            [sign](const Candidate& a, const Candidate& b) { return better(a, b, sign); });
  if (static_cast<int>(best.size()) > K) best.pop_back();
}

// The stop request of the options: armctl::Interrupted when set.
void poll_stop(const std::atomic<bool>* stop) {
  if (stop && stop->load(std::memory_order_relaxed))
    throw Interrupted("interrupted while computing the model constants");
}

// The values f(u) of every direction tuple (index c: sphere s takes direction (c / count^s) % count).
void direction_values(const DirFn& f, const Directions& D, int spheres, long combos,
                      std::vector<Vec>& u, std::vector<double>& values) {
  values.resize(static_cast<std::size_t>(combos));
  for (long c = 0; c < combos; ++c) {
    long r2 = c;
    for (int s = 0; s < spheres; ++s) {
      u[s] = D.dirs[r2 % D.count];
      r2 /= D.count;
    }
    values[static_cast<std::size_t>(c)] = f(u);
  }
}

// The per-q numbers of the previous q sample of a block, the direction values they gave, and the
// best of those values.
struct Reuse {
  std::vector<double> data, last;
  std::vector<double> values;
  double best = 0;
  bool valid = false;
  // true when `data` (this q's) equals `last` bit for bit: the values are those of the last q (f
  // is a function of these numbers and the directions only). Otherwise this q's become the last.
  bool same_as_last() {
    const bool same = valid && data.size() == last.size() &&
                      std::memcmp(data.data(), last.data(), data.size() * sizeof(double)) == 0;
    if (!same) last.swap(data), valid = !last.empty();
    data.clear();
    return same;
  }
};

// The largest (maximize) or smallest value; NaN when one is NaN (a NaN is offered like any value,
// so it must not let the scan be skipped).
double best_of(const std::vector<double>& values, bool maximize) {
  double top = values.front();
  for (double v : values) {
    if (std::isnan(v)) return v;
    top = maximize ? std::max(top, v) : std::min(top, v);
  }
  return top;
}

// Offers the candidates of q sample k (values of every direction tuple) to a block's best K.
// `top`: the best of the values; when the full best K already holds one at least as good, no value
// of this sample can enter (a later sample loses ties), and the scan of the values is skipped.
void offer_sample(std::vector<Candidate>& best, const Problem& p, const Directions& D, long k,
                  const Vec& q, const std::vector<double>& values, double top, int K) {
  const double sign = p.maximize ? 1.0 : -1.0;
  if (static_cast<int>(best.size()) == K && sign * top <= sign * best.back().value) return;
  for (long c = 0; c < static_cast<long>(values.size()); ++c) {
    const double v = values[static_cast<std::size_t>(c)];
    if (static_cast<int>(best.size()) == K && sign * v <= sign * best.back().value) continue;
    Candidate cand{v, k, c, std::vector<double>(q.data(), q.data() + p.n)};
    long r2 = c;
    for (int s = 0; s < p.spheres; ++s) {
      const auto& a = D.angle_sets[r2 % D.count];
      r2 /= D.count;
      cand.x.insert(cand.x.end(), a.begin(), a.end());
    }
    offer(best, std::move(cand), K, sign);
  }
}

// The best K of the q samples x direction tuples, best first. Blocks of samples run in parallel
// (oneTBB), each range with its own workspace; the blocks' best K merge in block order, so the
// result is the serial scan's whatever the thread count. With reuse_equal_samples, a q sample whose
// per-q numbers equal the previous sample's bit for bit (an arm whose M and Vm do not depend on
// q_1, on a grid whose first axis varies fastest) takes that sample's direction values: the same
// bits the evaluation would give, without the evaluation.
std::vector<Candidate> sample_search(const Setting& S, const Problem& p, const Directions& D,
                                     const QSamples& Q, long combos, int K) {
  constexpr long kBlock = 32;
  const long blocks = (Q.total + kBlock - 1) / kBlock;
  std::vector<std::vector<Candidate>> per_block(static_cast<std::size_t>(blocks));
  const bool reuse = S.o.reuse_equal_samples && p.spheres > 0;
  tbb::parallel_for(tbb::blocked_range<long>(0, blocks), [&](const tbb::blocked_range<long>& r) {
    const ArmEval eval(S.arm);
    std::vector<Vec> u(static_cast<std::size_t>(p.spheres));
    Reuse memo;
    for (long b = r.begin(); b != r.end(); ++b) {
      if (S.o.stop && S.o.stop->load(std::memory_order_relaxed)) return;  // thrown below
      std::vector<Candidate>& best = per_block[static_cast<std::size_t>(b)];
      for (long k = b * kBlock; k < std::min(Q.total, (b + 1) * kBlock); ++k) {
        const Vec q = Q.point(k, S.box);
        const DirFn f = p.at(eval, q, reuse ? &memo.data : nullptr);
        if (!(reuse && memo.same_as_last())) {
          direction_values(f, D, p.spheres, combos, u, memo.values);
          memo.best = best_of(memo.values, p.maximize);
        }
        offer_sample(best, p, D, k, q, memo.values, memo.best, K);
      }
    }
  });
  poll_stop(S.o.stop);
  std::vector<Candidate> best;
  const double sign = p.maximize ? 1.0 : -1.0;
  for (auto& block : per_block)
    for (auto& c : block) offer(best, std::move(c), K, sign);
  return best;
}

// Local NLopt refinement of one candidate within +-1.5 sample spacings (q) and angle steps (da),
// clipped to the box on its limited axes; the value it reaches.
double refine(const Setting& S, const Problem& p, const Candidate& c, const Vec& dq, double da) {
  const int n = p.n, na = n - 1, dims = n + p.spheres * na;
  nlopt::opt opt(dims >= 2 ? nlopt::LN_BOBYQA : nlopt::LN_COBYLA, dims);
  std::vector<double> lo(dims), hi(dims);
  for (int i = 0; i < dims; ++i) {
    const double h = 1.5 * (i < n ? dq(i) : da);
    lo[i] = c.x[i] - h;
    hi[i] = c.x[i] + h;
    if (i < n && !S.box.periodic[i])
      lo[i] = std::max(lo[i], S.box.lo(i)), hi[i] = std::min(hi[i], S.box.hi(i));
  }
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  const ArmEval eval(S.arm);
  struct Ctx {
    const Problem* p;
    const ArmEval* eval;
    int n, na;
  } ctx{&p, &eval, n, na};
  auto obj = [](unsigned, const double* x, double*, void* data) -> double {
    const auto& c = *static_cast<Ctx*>(data);
    Vec qq = Eigen::Map<const Eigen::VectorXd>(x, c.n);
    std::vector<Vec> uu(c.p->spheres);
    for (int s = 0; s < c.p->spheres; ++s) {
      if (c.na == 0) {
        uu[s] = Vec::Ones(1);
      } else {
        uu[s] = unit_from_angles(x + c.n + s * c.na, c.n);
      }
    }
    return c.p->at(*c.eval, qq, nullptr)(uu);
  };
  if (p.maximize)
    opt.set_max_objective(obj, &ctx);
  else
    opt.set_min_objective(obj, &ctx);
  opt.set_xtol_abs(1e-10);
  opt.set_maxeval(S.o.refine_evals);
  std::vector<double> x = c.x;
  double v = c.value;
  try {
    opt.optimize(x, v);
  } catch (const std::exception&) {
    // roundoff_limited and friends: keep the best value NLopt reached (v holds it).
  }
  return v;
}

std::string sampling_text(const Box& B, const QSamples& Q) {
  const std::string where = B.torus ? "on the torus" : "in the joint-limit box";
  if (Q.grid) return fmt::format("grid {}^{} {}", Q.per_axis, B.lo.size(), where);
  return fmt::format("{} Sobol points {}", Q.total, where);
}

Estimate solve(const Setting& S, const Problem& p, const std::string& what) {
  const int n = p.n, na = n - 1, dims = n + p.spheres * na;
  const Directions D = make_directions(p, S.o);
  long combos = 1;
  for (int s = 0; s < p.spheres; ++s) combos *= D.count;
  const QSamples Q = plan_q_samples(S.box, combos, S.o);
  const std::vector<Candidate> best =
      sample_search(S, p, D, Q, combos, std::max(1, S.o.refine_starts));

  const double sign = p.maximize ? 1.0 : -1.0;
  const double da = na > 0 ? M_PI / (D.m - 1) : 0.0;
  const bool refining = S.o.refine_starts > 0;  // 0: the best sample is the estimate
  std::vector<double> refined(refining ? best.size() : 0);
  tbb::parallel_for(std::size_t{0}, refined.size(), [&](std::size_t i) {
    if (!(S.o.stop && S.o.stop->load(std::memory_order_relaxed)))
      refined[i] = refine(S, p, best[i], Q.step, da);
  });
  poll_stop(S.o.stop);
  double result = best.front().value;
  for (double v : refined)
    if (sign * v > sign * result) result = v;

  Estimate e;
  e.value = result;
  e.kind = p.maximize ? "lower estimate of a supremum" : "upper estimate of an infimum";
  e.sampling = Q.grid ? "grid" : "sobol";
  e.samples = Q.total;
  e.grid_per_axis = Q.per_axis;
  e.directions = p.spheres > 0 ? static_cast<int>(D.count) : 0;
  e.refined_starts = static_cast<int>(refined.size());
  const std::string sampled =
      fmt::format("{}: {}{}", what, sampling_text(S.box, Q),
                  p.spheres > 0 ? fmt::format(" x {} {}directions on each of {} unit sphere(s)",
                                              D.count, D.random ? "seeded random " : "", p.spheres)
                                : std::string());
  e.method =
      refining ? fmt::format(
                     "{}, then NLopt {} (at most {} evaluations each, within the "
                     "box) from the best {} samples",
                     sampled, dims >= 2 ? "LN_BOBYQA" : "LN_COBYLA", S.o.refine_evals, best.size())
               : sampled + ", no refinement";
  return e;
}

// q with q_k moved by s h (central differences).
Vec shifted(const Vec& q, int k, double s, double h) {
  Vec x = q;
  x(k) += s * h;
  return x;
}

// lambda_min_M, lambda_max_M and k2 = lambda_max_M (5).
void inertia_constants(const Setting& S, ModelConstants& c) {
  Problem p{S.arm.dof(), 0, false, nullptr};
  p.at = [](const ArmEval& arm, const Vec& q, std::vector<double>*) {
    Eigen::SelfAdjointEigenSolver<Mat> es(arm.M(q), Eigen::EigenvaluesOnly);
    const double v = es.eigenvalues()(0);
    return DirFn([v](const std::vector<Vec>&) { return v; });
  };
  c.lambda_min_M = solve(S, p, "lambda_min(M(q))");

  p.maximize = true;
  p.at = [](const ArmEval& arm, const Vec& q, std::vector<double>*) {
    Eigen::SelfAdjointEigenSolver<Mat> es(arm.M(q), Eigen::EigenvaluesOnly);
    const double v = es.eigenvalues()(es.eigenvalues().size() - 1);
    return DirFn([v](const std::vector<Vec>&) { return v; });
  };
  c.lambda_max_M = solve(S, p, "lambda_max(M(q))");
  c.k2 = c.lambda_max_M;
  c.k2.method =
      "k2 = sup ||M(q)|| = lambda_max_M (M symmetric positive definite); " + c.lambda_max_M.method;
}

// k1 = sup ||G||, kG = sup ||dG/dq||.
void gravity_constants(const Setting& S, ModelConstants& c) {
  const int n = S.arm.dof();
  const double h = S.o.fd_step;
  Problem p{n, 0, true, nullptr};
  p.at = [](const ArmEval& arm, const Vec& q, std::vector<double>*) {
    const double v = arm.G(q).norm();
    return DirFn([v](const std::vector<Vec>&) { return v; });
  };
  c.k1 = solve(S, p, "||G(q)||");

  p.at = [n, h](const ArmEval& arm, const Vec& q, std::vector<double>*) {
    Mat J(n, n);
    for (int k = 0; k < n; ++k)
      J.col(k) = (arm.G(shifted(q, k, 1, h)) - arm.G(shifted(q, k, -1, h))) / (2 * h);
    const double v = norm2(J);
    return DirFn([v](const std::vector<Vec>&) { return v; });
  };
  c.kG = solve(S, p, "||dG/dq|| (central differences)");
}

// kM: column k of d/dq (M z) is (dM/dq_k) z.
Estimate inertia_lipschitz(const Setting& S) {
  const int n = S.arm.dof();
  const double h = S.o.fd_step;
  Problem p{n, 1, true, nullptr};
  p.at = [n, h](const ArmEval& arm, const Vec& q, std::vector<double>* data) {
    std::vector<Mat> dM(n);
    for (int k = 0; k < n; ++k)
      dM[k] = (arm.M(shifted(q, k, 1, h)) - arm.M(shifted(q, k, -1, h))) / (2 * h);
    append_data(dM, data);
    return DirFn([dM = std::move(dM), n](const std::vector<Vec>& u) {
      Mat J(n, n);
      for (int k = 0; k < n; ++k) J.col(k) = dM[k] * u[0];
      return norm2(J);
    });
  };
  return solve(S, p, "||d/dq (M(q) z)||, |z| = 1 (central differences)");
}

// Vm(q, e_k), k = 1..n: the arm's own, or (vm_from_inertia) the Christoffel symbols of the
// central differences of M, Vm(q, e_k)_ab = (dM_ab/dq_k + dM_ak/dq_b - dM_bk/dq_a) / 2.
std::vector<Mat> coriolis_columns(const ArmEval& arm, const Vec& q, const ConstantsOptions& o) {
  const int n = static_cast<int>(q.size());
  std::vector<Mat> V(n);
  if (!o.vm_from_inertia) {
    for (int j = 0; j < n; ++j) V[j] = arm.Vm(q, Vec::Unit(n, j));
    return V;
  }
  const double h = o.fd_step;
  std::vector<Mat> dM(n);
  for (int k = 0; k < n; ++k)
    dM[k] = (arm.M(shifted(q, k, 1, h)) - arm.M(shifted(q, k, -1, h))) / (2 * h);
  for (int k = 0; k < n; ++k) {
    V[k].resize(n, n);
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) V[k](a, b) = 0.5 * (dM[k](a, b) + dM[b](a, k) - dM[a](b, k));
  }
  return V;
}

// d Vm(q, e_j) / dq_k as T[k*n+j]: central differences of the arm's Vm (step fd_step), or of the
// Christoffel columns (vm_from_inertia; step 10 fd_step, nested differences of M).
std::vector<Mat> coriolis_derivatives(const ArmEval& arm, const Vec& q, const ConstantsOptions& o) {
  const int n = static_cast<int>(q.size());
  std::vector<Mat> T(n * n);
  if (o.vm_from_inertia) {
    const double h = 10 * o.fd_step;
    for (int k = 0; k < n; ++k) {
      const std::vector<Mat> up = coriolis_columns(arm, shifted(q, k, 1, h), o);
      const std::vector<Mat> down = coriolis_columns(arm, shifted(q, k, -1, h), o);
      for (int j = 0; j < n; ++j) T[k * n + j] = (up[j] - down[j]) / (2 * h);
    }
    return T;
  }
  const double h = o.fd_step;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      T[k * n + j] = (arm.Vm(shifted(q, k, 1, h), Vec::Unit(n, j)) -
                      arm.Vm(shifted(q, k, -1, h), Vec::Unit(n, j))) /
                     (2 * h);
  return T;
}

// kC1: Vm is linear in its second argument, Vm(q,x) = sum_j x_j Vm(q, e_j).
Estimate coriolis_bound(const Setting& S) {
  const int n = S.arm.dof();
  Problem p{n, 1, true, nullptr};
  p.at = [n, o = S.o](const ArmEval& arm, const Vec& q, std::vector<double>* data) {
    std::vector<Mat> V = coriolis_columns(arm, q, o);
    append_data(V, data);
    return DirFn([V = std::move(V), n](const std::vector<Vec>& u) {
      Mat S = Mat::Zero(n, n);
      for (int j = 0; j < n; ++j) S += u[0](j) * V[j];
      return norm2(S);
    });
  };
  return solve(
      S, p, S.o.vm_from_inertia ? "||Vm(q,x)||, |x| = 1 (Vm from dM/dq)" : "||Vm(q,x)||, |x| = 1");
}

// kC2: sup_{z,w} ||d/dq (Vm(q,z) w)|| = sup_{u,z} ||sum_k u_k sum_j z_j dVm(q,e_j)/dq_k||.
Estimate coriolis_lipschitz(const Setting& S) {
  const int n = S.arm.dof();
  Problem p{n, 2, true, nullptr};
  p.at = [n, o = S.o](const ArmEval& arm, const Vec& q, std::vector<double>* data) {
    std::vector<Mat> T = coriolis_derivatives(arm, q, o);  // T[k*n+j] = d Vm(q, e_j) / dq_k
    append_data(T, data);
    return DirFn([T = std::move(T), n](const std::vector<Vec>& u) {
      Mat S = Mat::Zero(n, n);
      for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j) S += (u[0](k) * u[1](j)) * T[k * n + j];
      return norm2(S);
    });
  };
  return solve(S, p,
               S.o.vm_from_inertia
                   ? "||d/dq (Vm(q,z) w)||, |z| = |w| = 1 (central differences of Vm from dM/dq)"
                   : "||d/dq (Vm(q,z) w)||, |z| = |w| = 1 (central differences)");
}

}  // namespace

ModelConstants model_constants(const model::Manipulator& arm, const ConstantsOptions& o) {
  const Setting S{arm, box_of(arm), o};
  ModelConstants c;
  inertia_constants(S, c);
  gravity_constants(S, c);
  c.kM = inertia_lipschitz(S);
  c.kC1 = coriolis_bound(S);
  c.kC2 = coriolis_lipschitz(S);
  return c;
}

Vec gravity_component_sup(const model::Manipulator& arm, const ConstantsOptions& o) {
  const int n = arm.dof();
  const Setting S{arm, box_of(arm), o};
  Vec sup = arm.gravity_bound();
  for (int i = 0; i < n; ++i) {
    Problem p{n, 0, true, nullptr};
    p.at = [i](const ArmEval& eval, const Vec& q, std::vector<double>*) {
      const double v = std::abs(eval.G(q)(i));
      return DirFn([v](const std::vector<Vec>&) { return v; });
    };
    sup(i) = std::max(sup(i), solve(S, p, "|G_i(q)|").value);
  }
  return sup;
}

}  // namespace armctl::analysis

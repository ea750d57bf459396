#pragma once
/// @file
/// Fixed-capacity Eigen types: sizes are known only at run time (a scenario picks the arm), but are
/// bounded, so vectors and matrices live on the stack and no update step touches the heap.
#include <Eigen/Core>

namespace armctl {

inline constexpr int kMaxDof = 7;  ///< most joints an arm may have
inline constexpr int kMaxParams =
    96;  ///< most parameters of a linear parameterisation (Property 2)
inline constexpr int kMaxControllerState =
    4 * kMaxDof + 2 * kMaxParams;                                 ///< largest controller state
inline constexpr int kMaxSignals = 2 * kMaxParams + 4 * kMaxDof;  ///< most logged signals

/// A vector of run-time size up to MaxRows, stored inline (no heap).
template <int MaxRows>
using CappedVec = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, MaxRows, 1>;

using Vec = CappedVec<kMaxDof>;                   ///< joint-space vector (q, tau, e, ...)
using ParamVec = CappedVec<kMaxParams>;           ///< theta, theta_hat
using StateVec = CappedVec<kMaxControllerState>;  ///< a controller's internal state
using SignalVec = CappedVec<kMaxSignals>;         ///< a controller's logged signals
/// Joint-space matrix (M, Vm).
using Mat =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxDof, kMaxDof>;
/// Regressor Y (n x r), Property 2.
using Regressor =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxDof, kMaxParams>;

/// Element-wise tanh of a vector, the paper's hypfunc(x).
template <typename Derived>
auto tanh_of(const Eigen::MatrixBase<Derived>& v) {
  return v.array().tanh().matrix();
}

}  // namespace armctl

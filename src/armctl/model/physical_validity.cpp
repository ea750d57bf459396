#include "armctl/model/physical_validity.hpp"

#include <fmt/format.h>
#include <Eigen/Eigenvalues>

namespace armctl::model {

std::optional<std::string> physical_violation(const Vector10d& pi) {
  if (!pi.allFinite()) return std::string("an inertial parameter is not a finite number");
  if (!(pi(0) > 0)) return fmt::format("mass {:.6g} kg is not positive", pi(0));
  double m;
  Eigen::Vector3d c;
  Eigen::Matrix3d Ic;
  body_of(pi, m, c, Ic);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(Ic);
  const Eigen::Vector3d I = es.eigenvalues();  // ascending
  const double scale = I.cwiseAbs().maxCoeff();
  // Round-off of the parallel-axis shift is ~1e-15 of the moments; 1e-12 relative leaves margin
  // and still refuses any physically meaningful violation.
  const double tol = 1e-12 * std::max(scale, 1e-300);
  if (!(I(0) > tol))
    return fmt::format(
        "inertia about the centre of mass is not positive definite (principal "
        "moments {:.6g}, {:.6g}, {:.6g} kg m^2)",
        I(0), I(1), I(2));
  if (I(0) + I(1) < I(2) - tol)
    return fmt::format(
        "principal moments violate the triangle inequality: {:.6g} + {:.6g} = {:.6g} "
        "< {:.6g} kg m^2",
        I(0), I(1), I(0) + I(1), I(2));
  return std::nullopt;
}

}  // namespace armctl::model

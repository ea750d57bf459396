// A serial chain's physical parameters: the perturbation hook of robust tuning (Manipulator::
// physical_parameters). Per moving link k (1-based): mass m<k>, centre of mass cx<k> cy<k> cz<k> in
// the link frame, inertia about the centre of mass Ixx<k> Iyy<k> Izz<k> Ixy<k> Ixz<k> Iyz<k>; per
// joint the viscous friction fv<k>. These are the numbers a URDF states, not the regressor's pi.
#include <cmath>

#include <fmt/format.h>

#include "armctl/error.hpp"
#include "armctl/model/physical_validity.hpp"
#include "armctl/model/serial_chain.hpp"

namespace armctl::model {
namespace {

constexpr int kPerLink = 10;  // m, c (3), Ic (6)
const char* const kInertiaNames[6] = {"Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz"};

// (row, col) of Ic for each of kInertiaNames
constexpr int kRow[6] = {0, 1, 2, 0, 0, 1}, kCol[6] = {0, 1, 2, 1, 2, 2};

}  // namespace

std::vector<Manipulator::PhysicalParameter> SerialChain::physical_parameters() const {
  // Robust tuning perturbs masses and centres of mass by default: every such variation is a rigid
  // body again (the inertia about the centre of mass is unchanged). A perturbed inertia tensor can
  // break the triangle inequality of a thin link; name Ixx<k>.. explicitly to perturb them.
  std::vector<PhysicalParameter> out;
  for (int k = 0; k < dof(); ++k) {
    double m;
    Eigen::Vector3d c;
    Eigen::Matrix3d Ic;
    body_of(c_.pi[k], m, c, Ic);
    const int link = k + 1;
    out.push_back({fmt::format("m{}", link), m, "kg", true});
    for (int a = 0; a < 3; ++a)
      out.push_back({fmt::format("c{}{}", "xyz"[a], link), c(a), "m", true});
    for (int e = 0; e < 6; ++e)
      out.push_back({fmt::format("{}{}", kInertiaNames[e], link), Ic(kRow[e], kCol[e]), "kg m^2"});
  }
  for (int k = 0; k < dof(); ++k)
    out.push_back({fmt::format("fv{}", k + 1), c_.joints[k].damping, "N m s/rad"});
  return out;
}

std::shared_ptr<const Manipulator> SerialChain::with_physical_parameters(
    const std::vector<double>& v) const {
  const int n = dof();
  const std::size_t expected = static_cast<std::size_t>((kPerLink + 1) * n);
  if (v.size() != expected)
    throw InputError(c_.source,
                     fmt::format("{} physical parameters expected, got {}", expected, v.size()));
  ChainDescription c = c_;
  for (int k = 0; k < n; ++k) {
    const double* p = v.data() + kPerLink * k;
    Eigen::Matrix3d Ic;
    for (int e = 0; e < 6; ++e) Ic(kRow[e], kCol[e]) = Ic(kCol[e], kRow[e]) = p[4 + e];
    c.pi[k] = inertial_parameters(p[0], Eigen::Vector3d(p[1], p[2], p[3]), Ic);
    if (const auto why = physical_violation(c.pi[k]))
      throw InputError(c_.source, fmt::format("link {} ({}) is not a rigid body: {}", k + 1,
                                              c.joints[k].link, *why));
  }
  for (int k = 0; k < n; ++k) {
    const double fv = v[kPerLink * n + k];
    if (!std::isfinite(fv) || fv < 0)
      throw InputError(c_.source, fmt::format("fv{} = {} is not a non-negative number", k + 1, fv));
    c.joints[k].damping = fv;
  }
  return std::make_shared<SerialChain>(std::move(c), kind_, detection_);
}

void set_armature(ChainDescription& c, const Eigen::VectorXd& armature, const std::string& where) {
  if (armature.size() != c.dof())
    throw InputError(where, fmt::format("expected {} entries, got {} (one per joint of {})",
                                        c.dof(), armature.size(), c.source));
  for (int i = 0; i < c.dof(); ++i) {
    if (!std::isfinite(armature(i)) || armature(i) < 0)
      throw InputError(fmt::format("{}[{}]", where, i),
                       fmt::format("expected a non-negative number, got {}", armature(i)));
    c.joints[i].armature = armature(i);
  }
  c.extra.armature = true;
}

}  // namespace armctl::model

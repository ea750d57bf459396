// Cross-check of SerialChain on every URDF of models/ against MuJoCo 2.2.2, which loads the same URDF
// with its own parser and computes the dynamics with its own algorithms (composite rigid body for M,
// recursive Newton-Euler for the bias): M vs mj_fullM, Vm qdot + G vs qfrc_bias, Y theta vs
// mj_inverse's qfrc_inverse; and a 2 % change of one link's mass is detected.
#include <gtest/gtest.h>

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>

#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "urdf_models.hpp"

namespace {

using namespace armctl;
using armctl::test::ChainStates;
using armctl::test::load_model;
using armctl::test::model_files;
using armctl::test::model_path;
using armctl::test::scaled_error;

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

ModelPtr load(const std::string& path) {
  char error[1000] = "";
  ModelPtr m(mj_loadXML(path.c_str(), nullptr, error, sizeof(error)));
  if (!m) throw std::runtime_error("mj_loadXML(" + path + "): " + error);
  return m;
}

// Both sides evaluate rigid-body dynamics in double precision by different algorithms: differences
// are round-off, ~1e-14 relative; 1e-9 keeps orders of margin while a 2 % parameter change moves
// results by ~1e-3 (tested below). But MuJoCo stores each body's inertia in principal axes found by
// its own iterative eigensolver, which for a non-diagonal inertia (the Panda's) reproduces the URDF
// tensor only to ~1e-6 relative (measured below as `inertia_error`); the dynamics then differ by up to
// that much, so the tolerance is 1e-9 plus the measured reconstruction error (KDL, which keeps
// the tensor as given, agrees with the Panda to 1e-14: serial_chain_kdl_test.cpp).
constexpr double kRelTol = 1e-9;

// max over moving links of |R diag(I) R^T - I_C| / |I_C| (MuJoCo's principal-axis form vs ours).
double inertia_error(const model::SerialChain& arm, const mjModel* m) {
  double e = 0.0;
  for (int i = 0; i < arm.dof(); ++i) {
    const auto& link = arm.description().joints[i].link;
    const int b = mj_name2id(m, mjOBJ_BODY, link.c_str());
    if (b < 0) throw std::runtime_error("MuJoCo has no body " + link);
    const mjtNum* q = m->body_iquat + 4 * b;
    const Eigen::Matrix3d R = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
    const Eigen::Vector3d d(m->body_inertia[3 * b], m->body_inertia[3 * b + 1],
                            m->body_inertia[3 * b + 2]);
    double mass;
    Eigen::Vector3d c;
    Eigen::Matrix3d Ic;
    model::body_of(arm.description().pi[i], mass, c, Ic);
    e = std::max(e, (R * d.asDiagonal() * R.transpose() - Ic).cwiseAbs().maxCoeff() /
                        Ic.cwiseAbs().maxCoeff());
  }
  return e;
}

struct Errors {
  double M = 0, bias = 0, inverse = 0;
};

Errors compare(const model::SerialChain& arm, const mjModel* m, mjData* d, unsigned seed) {
  const int n = arm.dof();
  Errors e;
  ChainStates states(arm.description(), seed);
  std::vector<mjtNum> dense(n * n);
  for (int k = 0; k < 100; ++k) {
    const auto s = states.next();
    for (int i = 0; i < n; ++i)
      d->qpos[i] = s.q(i), d->qvel[i] = s.qdot(i), d->qacc[i] = s.qddot(i);
    mj_forward(m, d);
    mj_fullM(m, dense.data(), d->qM);
    Mat M_mj(n, n);
    Vec bias(n);
    for (int i = 0; i < n; ++i) {
      bias(i) = d->qfrc_bias[i];
      for (int j = 0; j < n; ++j) M_mj(i, j) = dense[i * n + j];
    }
    for (int i = 0; i < n; ++i) d->qacc[i] = s.qddot(i);
    mj_inverse(m, d);
    Vec inv(n);
    for (int i = 0; i < n; ++i) inv(i) = d->qfrc_inverse[i];
    e.M = std::max(e.M, scaled_error(arm.M(s.q), M_mj));
    e.bias = std::max(e.bias, scaled_error(Vec(arm.Vm(s.q, s.qdot) * s.qdot + arm.G(s.q)), bias));
    e.inverse =
        std::max(e.inverse, scaled_error(Vec(arm.Y(s.q, s.qdot, s.qddot) * arm.theta()), inv));
  }
  return e;
}

class MujocoUrdf : public ::testing::TestWithParam<std::string> {};
INSTANTIATE_TEST_SUITE_P(Models, MujocoUrdf, ::testing::ValuesIn(model_files()),
                         [](const auto& info) {
                           return info.param.substr(0, info.param.find('.'));
                         });

// Catches any disagreement of our URDF reading (frames, rpy, inertia rotation, lumping) or dynamics
// with an independent engine.
TEST_P(MujocoUrdf, DynamicsMatchMujocoAtRandomStates) {
  const auto arm = load_model(GetParam());
  const ModelPtr m = load(model_path(GetParam()));
  ASSERT_EQ(m->nv, arm->dof());
  const DataPtr d(mj_makeData(m.get()));
  const Errors e = compare(*arm, m.get(), d.get(), 41);
  const double ie = inertia_error(*arm, m.get()), tol = kRelTol + ie;
  std::cout << GetParam() << ": max scaled |diff| M " << e.M << ", bias " << e.bias
            << ", Y theta vs "
            << "qfrc_inverse " << e.inverse << "; MuJoCo's inertia reconstruction error " << ie
            << "\n";
  EXPECT_LE(ie, 1e-5);  // beyond that MuJoCo did not read the inertia we did
  EXPECT_LE(e.M, tol);
  EXPECT_LE(e.bias, tol);
  EXPECT_LE(e.inverse, tol);
}

// The comparison can fail: MuJoCo on the URDF with one link's mass 2 % higher disagrees.
TEST_P(MujocoUrdf, DetectsATwoPercentMassChange) {
  const auto arm = load_model(GetParam());
  std::ifstream in(model_path(GetParam()));
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  // The last link's <mass value="x"/> (every model has one on its last moving link).
  const std::regex mass(R"(<mass value="([0-9.eE+-]+)\"/>)");
  std::smatch last;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), mass); it != std::sregex_iterator();
       ++it)
    last = *it;
  ASSERT_FALSE(last.empty());
  const double value = std::stod(last[1].str()) * 1.02;
  xml.replace(last.position(0), last.length(0), "<mass value=\"" + std::to_string(value) + "\"/>");
  const auto path = std::filesystem::temp_directory_path() / ("armctl-mass-" + GetParam());
  std::ofstream(path) << xml;
  const ModelPtr m = load(path.string());
  const DataPtr d(mj_makeData(m.get()));
  const Errors e = compare(*arm, m.get(), d.get(), 42);
  std::filesystem::remove(path);
  EXPECT_GT(std::max({e.M, e.bias, e.inverse}), 1e-4);  // far above any tolerance above
}

// The PUMA 560 with its motor armature (link side G^2 Jm, Corke's Robotics Toolbox values) against
// MuJoCo with the same numbers in dof_armature: M gains diag(armature), the inverse dynamics
// armature * qddot. Catches armature left out of M or of the regressor, or put on the wrong joint.
TEST(MujocoUrdfArmature, PumaWithArmatureMatchesMujoco) {
  auto c = model::load_urdf(model_path("puma560.urdf"));
  Eigen::VectorXd armature(6);
  armature << 0.784, 2.325, 0.577, 0.191, 0.171, 0.194;
  model::set_armature(c, armature, "armature");
  const model::SerialChain arm(c);
  const ModelPtr m = load(model_path("puma560.urdf"));
  for (int i = 0; i < 6; ++i) m->dof_armature[i] = armature(i);
  const DataPtr d(mj_makeData(m.get()));
  const Errors e = compare(arm, m.get(), d.get(), 43);
  EXPECT_LE(e.M, kRelTol);
  EXPECT_LE(e.bias, kRelTol);
  EXPECT_LE(e.inverse, kRelTol);
  // Without the armature MuJoCo disagrees by far more: the comparison sees it.
  const ModelPtr bare = load(model_path("puma560.urdf"));
  const DataPtr d2(mj_makeData(bare.get()));
  EXPECT_GT(compare(arm, bare.get(), d2.get(), 43).M, 1e-2);
}

}  // namespace

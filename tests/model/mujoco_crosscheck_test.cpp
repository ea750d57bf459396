// Cross-check of TwoLinkPlanar (eq. 26, docs/model.md) against MuJoCo 2.2 on an MJCF of the same arm,
// built here as a string: M(q) vs mj_fullM, Vm q' + G vs qfrc_bias, forward dynamics vs mj_forward's
// qacc, and the regressor Y theta vs M q'' + qfrc_bias (and mj_inverse's qfrc_inverse).
#include <gtest/gtest.h>

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "crosscheck_util.hpp"

namespace {

using namespace armctl::crosscheck;

// The paper's arm in MJCF. Vertical plane = x-z, gravity -z. Zero configuration: both links along +x
// (horizontal). The hinge axis is -y so that a positive angle lifts the link (R about -y maps x to
// (cos q, 0, sin q)), i.e. angles are measured from the horizontal, counter-clockwise seen from -y, as
// in the model's potential energy g (theta4 sin q1 + theta5 sin(q1 + q2)). Joint 2 sits in link 1's
// frame, so q2 is relative to link 1. In-plane rotation is about the body's y axis, hence
// diaginertia = (Ixx, Iyy, Izz) with Iyy = I; a thin rod along x has Izz = Iyy and a small Ixx (the
// off-plane moments never enter planar motion; they only have to satisfy MuJoCo's triangle inequality).
std::string arm_mjcf(const TwoLinkParams& p) {
  std::ostringstream x;
  x.precision(17);
  auto link = [&](const char* name, double pos_x, double m, double lc, double I,
                  const char* joint) {
    x << "<body name=\"" << name << "\" pos=\"" << pos_x << " 0 0\">\n"
      << "  <joint name=\"" << joint << "\" type=\"hinge\" pos=\"0 0 0\" axis=\"0 -1 0\""
      << " damping=\"0\" armature=\"0\" frictionloss=\"0\" limited=\"false\"/>\n"
      << "  <inertial pos=\"" << lc << " 0 0\" mass=\"" << m << "\" diaginertia=\"" << I / 100.0
      << " " << I << " " << I << "\"/>\n";
  };
  x << "<mujoco model=\"two_link_planar\">\n"
    << "<compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
    << "<option gravity=\"0 0 " << -p.g << "\" integrator=\"RK4\" timestep=\"0.001\">\n"
    << "  <flag contact=\"disable\"/>\n"
    << "</option>\n"
    << "<worldbody>\n";
  link("link1", 0.0, p.m1, p.lc1, p.I1, "q1");
  link("link2", p.l1, p.m2, p.lc2, p.I2, "q2");
  x << "</body>\n</body>\n</worldbody>\n</mujoco>\n";
  return x.str();
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

ModelPtr load_from_string(const std::string& xml) {
  auto vfs = std::make_unique<mjVFS>();  // ~2 MB: never on the stack
  mj_defaultVFS(vfs.get());
  const char* name = "two_link_planar.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("mj_makeEmptyFileVFS failed");
  const int id = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[id], xml.data(), xml.size());
  char error[1000] = "";
  ModelPtr m(mj_loadXML(name, vfs.get(), error, sizeof(error)));
  mj_deleteVFS(vfs.get());
  if (!m) throw std::runtime_error(std::string("mj_loadXML: ") + error + "\n" + xml);
  return m;
}

class MujocoCrosscheck : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = load_from_string(arm_mjcf(TwoLinkParams{}));
    data_.reset(mj_makeData(model_.get()));
    ASSERT_EQ(model_->nq, 2);
    ASSERT_EQ(model_->nv, 2);
  }

  // Sets the state, runs the full forward pass and returns MuJoCo's dense M.
  Mat forward(const State& s) {
    mjData* d = data_.get();
    for (int i = 0; i < 2; ++i) {
      d->qpos[i] = s.q(i);
      d->qvel[i] = s.qdot(i);
      d->qfrc_applied[i] = s.tau(i);
    }
    mj_forward(model_.get(), d);
    mjtNum dense[4];
    mj_fullM(model_.get(), dense, d->qM);
    Mat M(2, 2);
    M << dense[0], dense[1], dense[2], dense[3];  // row-major nv x nv
    return M;
  }

  Vec vec(const mjtNum* v) const {
    Vec out(2);
    out << v[0], v[1];
    return out;
  }

  TwoLinkPlanar arm_;
  ModelPtr model_;
  DataPtr data_;
};

TEST_F(MujocoCrosscheck, ModelHasNoFrictionDampingOrArmature) {
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(model_->dof_damping[i], 0.0);
    EXPECT_EQ(model_->dof_armature[i], 0.0);
    EXPECT_EQ(model_->dof_frictionloss[i], 0.0);
  }
  EXPECT_EQ(model_->ngeom, 0);
  EXPECT_EQ(arm_.Fd().cwiseAbs().maxCoeff(), 0.0);
}

// The angle convention on its own: at q = 0 both links are horizontal and gravity's moment is largest
// and holding the arm needs positive torque, G = g (theta4 + theta5, theta5); at q1 = pi/2 link 1 is
// vertical up and only link 2 (horizontal when q2 = -pi/2) loads joint 1.
TEST_F(MujocoCrosscheck, GravityAtReferenceConfigurations) {
  State s{Vec::Zero(2), Vec::Zero(2), Vec::Zero(2), Vec::Zero(2)};
  forward(s);
  const auto& th = arm_.theta();
  const double g = arm_.params().g;
  EXPECT_NEAR(data_->qfrc_bias[0], g * (th(3) + th(4)), kRelTol * 100.0);
  EXPECT_NEAR(data_->qfrc_bias[1], g * th(4), kRelTol * 100.0);
  s.q << M_PI / 2, -M_PI / 2;
  forward(s);
  EXPECT_NEAR(data_->qfrc_bias[0], g * th(4), kRelTol * 100.0);
  EXPECT_NEAR(data_->qfrc_bias[1], g * th(4), kRelTol * 100.0);
}

TEST_F(MujocoCrosscheck, InertiaBiasAndForwardDynamicsAtRandomStates) {
  StateGenerator gen(kSeed);
  double max_M = 0.0, max_bias = 0.0, max_qacc = 0.0;
  for (int k = 0; k < kStates; ++k) {
    const State s = gen.next();
    const Mat M_mj = forward(s);
    const Mat M = arm_.M(s.q);
    const Vec bias = arm_.Vm(s.q, s.qdot) * s.qdot + arm_.G(s.q);
    const Vec qacc = arm_.forward_dynamics(s.q, s.qdot, s.tau);
    const double eM = scaled_error(M_mj, M), eb = scaled_error(vec(data_->qfrc_bias), bias),
                 ea = scaled_error(vec(data_->qacc), qacc);
    max_M = std::max(max_M, eM);
    max_bias = std::max(max_bias, eb);
    max_qacc = std::max(max_qacc, ea);
    ASSERT_LE(eM, kRelTol) << "state " << k << "\nMuJoCo M\n" << M_mj << "\nmodel M\n" << M;
    ASSERT_LE(eb, kRelTol) << "state " << k << " q = " << s.q.transpose()
                           << " qdot = " << s.qdot.transpose() << "\nMuJoCo bias "
                           << vec(data_->qfrc_bias).transpose() << "\nmodel Vm q' + G "
                           << bias.transpose();
    ASSERT_LE(ea, kRelTol) << "state " << k << "\nMuJoCo qacc " << vec(data_->qacc).transpose()
                           << "\nmodel qacc " << qacc.transpose();
  }
  std::cout << "max scaled |diff| over " << kStates << " states: M " << max_M << ", Vm q'+G "
            << max_bias << ", qacc " << max_qacc << "\n";
  RecordProperty("max_err_M", std::to_string(max_M));
  RecordProperty("max_err_bias", std::to_string(max_bias));
  RecordProperty("max_err_qacc", std::to_string(max_qacc));
}

// Property 2: Y(q,q',q'') theta = M q'' + Vm q' + G; MuJoCo's side is mj_fullM q'' + qfrc_bias and,
// independently, mj_inverse's qfrc_inverse.
TEST_F(MujocoCrosscheck, RegressorTimesThetaMatchesMujocoInverseDynamics) {
  StateGenerator gen(kSeed + 1);
  double max_fwd = 0.0, max_inv = 0.0;
  for (int k = 0; k < kStates; ++k) {
    State s = gen.next();
    s.tau.setZero();
    const Mat M_mj = forward(s);
    const Vec tau_mj = M_mj * s.qddot + vec(data_->qfrc_bias);
    const Vec Ytheta = arm_.Y(s.q, s.qdot, s.qddot) * arm_.theta();
    for (int i = 0; i < 2; ++i) data_->qacc[i] = s.qddot(i);
    mj_inverse(model_.get(), data_.get());
    const Vec tau_inv = vec(data_->qfrc_inverse);
    const double ef = scaled_error(Ytheta, tau_mj), ei = scaled_error(Ytheta, tau_inv);
    max_fwd = std::max(max_fwd, ef);
    max_inv = std::max(max_inv, ei);
    ASSERT_LE(ef, kRelTol) << "state " << k << "\nY theta " << Ytheta.transpose()
                           << "\nMuJoCo M q'' + bias " << tau_mj.transpose();
    ASSERT_LE(ei, kRelTol) << "state " << k << "\nY theta " << Ytheta.transpose()
                           << "\nMuJoCo qfrc_inverse " << tau_inv.transpose();
  }
  std::cout << "max scaled |diff| over " << kStates << " states: Y theta vs M q''+bias " << max_fwd
            << ", vs qfrc_inverse " << max_inv << "\n";
  RecordProperty("max_err_Ytheta", std::to_string(max_fwd));
  RecordProperty("max_err_Ytheta_inverse", std::to_string(max_inv));
}

// The comparison can fail: a 2% change of one physical parameter of the MJCF arm (I2; lc2; m1) must be
// detected at the tolerance above, in M or in the bias forces.
TEST_F(MujocoCrosscheck, DetectsSmallParameterChanges) {
  for (int which = 0; which < 3; ++which) {
    TwoLinkParams p;
    if (which == 0) p.I2 *= 1.02;
    if (which == 1) p.lc2 *= 1.02;
    if (which == 2) p.m1 *= 1.02;
    ModelPtr m = load_from_string(arm_mjcf(p));
    DataPtr d(mj_makeData(m.get()));
    StateGenerator gen(kSeed);
    double worst = 0.0;
    for (int k = 0; k < 20; ++k) {
      const State s = gen.next();
      for (int i = 0; i < 2; ++i) {
        d->qpos[i] = s.q(i);
        d->qvel[i] = s.qdot(i);
      }
      mj_forward(m.get(), d.get());
      mjtNum dense[4];
      mj_fullM(m.get(), dense, d->qM);
      Mat M_mj(2, 2);
      M_mj << dense[0], dense[1], dense[2], dense[3];
      const Vec bias = arm_.Vm(s.q, s.qdot) * s.qdot + arm_.G(s.q);
      worst =
          std::max({worst, scaled_error(M_mj, arm_.M(s.q)), scaled_error(vec(d->qfrc_bias), bias)});
    }
    EXPECT_GT(worst, 1e3 * kRelTol) << "perturbation " << which << " went unnoticed";
  }
}

}  // namespace

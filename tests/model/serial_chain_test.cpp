// SerialChain (model/serial_chain.hpp) on every arm in models/: the regressor against a plain
// world-frame Newton-Euler written here, Y_dot against central differences, Property 3 (M' - 2 Vm
// skew), M symmetric positive definite, the Slotine-Li regressor, energy, and the 2-link URDF
// against the closed-form TwoLinkPlanar.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "armctl/error.hpp"
#include "armctl/model/two_link_planar.hpp"
#include "urdf_models.hpp"

namespace {

using namespace armctl;
using armctl::model::ChainDescription;
using armctl::model::JointKind;
using armctl::test::ChainStates;
using armctl::test::load_model;
using armctl::test::model_files;
using armctl::test::scaled_error;

// Everything in the world frame, Euler's equations about each centre of mass, no recursion over
// body frames or regressors: independent of the templated code.
Vec plain_inverse_dynamics(const ChainDescription& c, const Vec& q, const Vec& qdot,
                           const Vec& qddot) {
  const int n = c.dof();
  std::vector<Eigen::Vector3d> z(n), o(n), com(n), f(n), nc(n);
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), w = p, wd = p, a = p;
  for (int i = 0; i < n; ++i) {
    const auto& j = c.joints[i];
    const Eigen::Matrix3d Rj = R * j.R0;
    z[i] = Rj * j.axis;
    Eigen::Vector3d origin = p + R * j.p0;
    if (j.kind == JointKind::prismatic) origin += z[i] * q(i);
    const Eigen::Vector3d r = origin - p;
    a = a + wd.cross(r) + w.cross(w.cross(r));
    if (j.kind == JointKind::revolute) {
      R = Rj * Eigen::AngleAxisd(q(i), j.axis).toRotationMatrix();
      wd = wd + z[i] * qddot(i) + w.cross(z[i] * qdot(i));
      w = w + z[i] * qdot(i);
    } else {
      R = Rj;
      a = a + z[i] * qddot(i) + 2.0 * w.cross(z[i] * qdot(i));
    }
    p = o[i] = origin;
    double m;
    Eigen::Vector3d cl;
    Eigen::Matrix3d Ic;
    model::body_of(c.pi[i], m, cl, Ic);
    const Eigen::Vector3d rc = R * cl;
    com[i] = p + rc;
    const Eigen::Vector3d a_com = a + wd.cross(rc) + w.cross(w.cross(rc));
    const Eigen::Matrix3d Iw = R * Ic * R.transpose();
    f[i] = m * (a_com - c.gravity);
    nc[i] = Iw * wd + w.cross(Iw * w);
  }
  Vec tau = Vec::Zero(n);
  for (int j = 0; j < n; ++j) {
    for (int i = j; i < n; ++i)
      tau(j) += c.joints[j].kind == JointKind::revolute
                    ? z[j].dot(nc[i] + (com[i] - o[j]).cross(f[i]))
                    : z[j].dot(f[i]);
    const auto& jt = c.joints[j];
    tau(j) += jt.armature * qddot(j) + jt.damping * qdot(j);
    if (c.extra.coulomb) tau(j) += jt.friction * std::tanh(qdot(j) / c.extra.coulomb_eps);
  }
  return tau;
}

class EveryModel : public ::testing::TestWithParam<std::string> {};
INSTANTIATE_TEST_SUITE_P(Models, EveryModel, ::testing::ValuesIn(model_files()),
                         [](const auto& info) {
                           std::string s = info.param.substr(0, info.param.find('.'));
                           return s;
                         });

// Round-off of O(n) chained rotations and products of O(1) numbers: ~1e-14 relative to the largest
// torque; 1e-10 leaves four orders of margin, while a wrong axis, sign, frame or parallel-axis term
// changes torques by >= 1e-3 relative.
constexpr double kTol = 1e-10;

// Catches: a wrong term in the forward pass (Coriolis w x s qdot, the origin's acceleration),
// a body regressor entry in the wrong column, the selector carried to the wrong frame.
TEST_P(EveryModel, RegressorTimesParametersEqualsPlainNewtonEuler) {
  for (auto kind : {model::ParameterSetKind::full, model::ParameterSetKind::base}) {
    const auto arm = load_model(GetParam(), kind);
    ChainStates states(arm->description(), 11);
    for (int k = 0; k < 100; ++k) {
      const auto s = states.next();
      const Vec tau = plain_inverse_dynamics(arm->description(), s.q, s.qdot, s.qddot);
      const Vec Ytheta = arm->Y(s.q, s.qdot, s.qddot) * arm->theta();
      ASSERT_LE(scaled_error(Ytheta, tau), kTol)
          << "state " << k << "\nY theta " << Ytheta.transpose() << "\nplain NE "
          << tau.transpose();
      // M qddot + Vm qdot + G + Fd qdot: the dynamics the simulator integrates.
      const Vec id = arm->M(s.q) * s.qddot + arm->Vm(s.q, s.qdot) * s.qdot + arm->G(s.q) +
                     arm->Fd().cwiseProduct(s.qdot);
      ASSERT_LE(scaled_error(id, tau), kTol) << "state " << k;
    }
  }
}

// Catches: Y_dot not the time derivative (a dual part dropped, qdddot not seeded). Central
// difference with h = 1e-5 along a smooth path: truncation ~h^2 |Y'''| ~ 1e-8, round-off
// ~1e-16 |Y| / h ~ 1e-11; 1e-6 relative leaves margin on both sides.
TEST_P(EveryModel, YDotIsTheCentralDifferenceOfY) {
  const auto arm = load_model(GetParam());
  ChainStates states(arm->description(), 12);
  const double h = 1e-5;
  for (int k = 0; k < 20; ++k) {
    const auto s = states.next();
    // q(t) = q + qdot t + qddot t^2/2 + qdddot t^3/6
    auto at = [&](double t, Vec& q, Vec& qd, Vec& qdd) {
      q = s.q + s.qdot * t + s.qddot * (t * t / 2) + s.qdddot * (t * t * t / 6);
      qd = s.qdot + s.qddot * t + s.qdddot * (t * t / 2);
      qdd = s.qddot + s.qdddot * t;
    };
    Vec q1, qd1, qdd1, q2, qd2, qdd2;
    at(h, q1, qd1, qdd1);
    at(-h, q2, qd2, qdd2);
    const Regressor fd = (arm->Y(q1, qd1, qdd1) - arm->Y(q2, qd2, qdd2)) / (2 * h);
    Regressor Y, Yd;
    arm->Y_and_Y_dot(s.q, s.qdot, s.qddot, s.qdddot, Y, Yd);
    ASSERT_LE(scaled_error(Yd, fd), 1e-6) << "state " << k;
    // The dual pass forms Y from each body's terms (Mf u + a x v, ...), the double pass by the row
    // per pair: their sums are grouped otherwise, by a few eps of 1 + max |Y| (1.09e-15, 5 eps,
    // where the former 1e-15 stopped; all 20 states pass 4e-15); a wrong or missing term is off by
    // O(1).
    ASSERT_LE(scaled_error(Y, arm->Y(s.q, s.qdot, s.qddot)), 4e-15);
    ASSERT_LE(scaled_error(arm->Y_dot(s.q, s.qdot, s.qddot, s.qdddot), Yd), 1e-15);
  }
}

// Property 3 and Property 1. Catches: a Vm that is not Christoffel-consistent (e.g. the transpose of
// D, or Vm from the RNEA's C qdot only), an asymmetric or indefinite M. M' by central difference
// (h = 1e-6; error ~1e-10 relative), so the skew test tolerates 1e-7 relative to |M'|.
TEST_P(EveryModel, InertiaIsSymmetricPositiveDefiniteAndMdotMinusTwoVmSkew) {
  const auto arm = load_model(GetParam());
  ChainStates states(arm->description(), 13);
  const double h = 1e-6;
  for (int k = 0; k < 50; ++k) {
    const auto s = states.next();
    const Mat M = arm->M(s.q);
    ASSERT_LE((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-14 * M.cwiseAbs().maxCoeff());
    ASSERT_GT(Eigen::SelfAdjointEigenSolver<Mat>(M).eigenvalues().minCoeff(), 0.0);
    const Mat Mdot = (arm->M(s.q + h * s.qdot) - arm->M(s.q - h * s.qdot)) / (2 * h);
    const Mat N = Mdot - 2.0 * arm->Vm(s.q, s.qdot);
    ASSERT_LE((N + N.transpose()).cwiseAbs().maxCoeff(), 1e-7 * (1.0 + Mdot.cwiseAbs().maxCoeff()))
        << "state " << k << "\nN + N^T\n"
        << N + N.transpose();
  }
}

// The Manipulator default Y_sl (polarisation) is exact for a Christoffel-consistent Vm.
// Catches: a Vm whose quadratic form matches but whose bilinear form does not.
TEST_P(EveryModel, SlotineLiRegressorMatchesItsDefinition) {
  const auto arm = load_model(GetParam());
  ChainStates states(arm->description(), 14);
  for (int k = 0; k < 30; ++k) {
    const auto s = states.next(), r = states.next();
    const Vec lhs = arm->Y_sl(s.q, s.qdot, r.qdot, r.qddot) * arm->theta();
    const Vec rhs = arm->M(s.q) * r.qddot + arm->Vm(s.q, s.qdot) * r.qdot + arm->G(s.q) +
                    arm->Fd().cwiseProduct(r.qdot);
    ASSERT_LE(scaled_error(lhs, rhs), kTol) << "state " << k;
  }
}

// Catches: forward dynamics not the inverse of inverse dynamics (a sign of the bias, a missing G).
TEST_P(EveryModel, ForwardDynamicsInvertsInverseDynamics) {
  const auto arm = load_model(GetParam());
  ChainStates states(arm->description(), 15);
  for (int k = 0; k < 30; ++k) {
    const auto s = states.next();
    const Vec tau = arm->Y(s.q, s.qdot, s.qddot) * arm->theta();
    ASSERT_LE(scaled_error(arm->forward_dynamics(s.q, s.qdot, tau), s.qddot), 1e-9)
        << "state " << k;
  }
}

// Energy: with zero torque the total energy (kinetic + potential; kinetic alone without gravity) is
// conserved by the integration, to RK4's error (dt = 1e-4 over 0.5 s: ~1e-9 relative).
// Catches: a potential energy inconsistent with G, forward dynamics that injects energy.
TEST_P(EveryModel, EnergyIsConservedWithoutTorque) {
  auto c = load_model(GetParam())->description();
  for (int gravity = 0; gravity < 2; ++gravity) {
    if (!gravity) c.gravity.setZero();
    const model::SerialChain arm(c);
    const auto d = arm.make_data();
    ChainStates states(c, 16);
    auto s = states.next();
    Vec q = s.q, v = s.qdot, tau = Vec::Zero(c.dof());
    auto f = [&](const Vec& qq, const Vec& vv) {
      Vec a;
      arm.forward_dynamics(qq, vv, tau, *d, a);
      return a;
    };
    const auto energy = [&] { return arm.kinetic_energy(q, v) + arm.potential_energy(q); };
    const double E0 = energy(), scale = arm.kinetic_energy(q, v) + arm.G(q).norm() + 1.0;
    const double dt = 1e-4;
    for (int k = 0; k < 5000; ++k) {
      const Vec k1q = v, k1v = f(q, v);
      const Vec k2q = v + 0.5 * dt * k1v, k2v = f(q + 0.5 * dt * k1q, v + 0.5 * dt * k1v);
      const Vec k3q = v + 0.5 * dt * k2v, k3v = f(q + 0.5 * dt * k2q, v + 0.5 * dt * k2v);
      const Vec k4q = v + dt * k3v, k4v = f(q + dt * k3q, v + dt * k3v);
      q += dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
      v += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    }
    EXPECT_LE(std::abs(energy() - E0), 1e-8 * scale) << "gravity " << gravity;
  }
}

// Base parameters: Y_b pi_b == Y pi on fresh states (not the ones the QR saw). Catches: beta
// unscaled wrongly, a dependent column dropped from the map, a rank too low.
TEST_P(EveryModel, BaseRegressorReproducesFullTorques) {
  const auto full = load_model(GetParam(), model::ParameterSetKind::full);
  const auto base = load_model(GetParam(), model::ParameterSetKind::base);
  ChainStates states(full->description(), 99);
  for (int k = 0; k < 50; ++k) {
    const auto s = states.next();
    const Vec a = full->Y(s.q, s.qdot, s.qddot) * full->theta();
    const Vec b = base->Y(s.q, s.qdot, s.qddot) * base->theta();
    ASSERT_LE(scaled_error(b, a), 1e-10) << "state " << k;
  }
  EXPECT_LT(base->num_params(), full->num_params());
  EXPECT_EQ(base->param_names().size(), static_cast<std::size_t>(base->num_params()));
}

// The count of base parameters does not depend on how many states are stacked or their seed.
// Catches: a rank tolerance that lets round-off look like rank (or cuts real rank).
TEST_P(EveryModel, BaseParameterCountIsStable) {
  const auto c = load_model(GetParam())->description();
  const auto ref = model::compute_base_parameters(c);
  for (int states : {30, 60, 200})
    for (unsigned seed : {2u, 3u}) {
      const auto b = model::compute_base_parameters(c, states, seed);
      EXPECT_EQ(b.independent.size(), ref.independent.size()) << states << " states, seed " << seed;
      EXPECT_EQ(b.rank_inertial, ref.rank_inertial);
    }
}

// Perturbing a dependent parameter together with the base map leaves every torque unchanged: moving
// pi along the null space (pi_d += e, pi_b -= beta e) changes no torque. Catches a wrong sign of beta.
TEST_P(EveryModel, NullSpaceDirectionChangesNoTorque) {
  const auto arm = load_model(GetParam(), model::ParameterSetKind::full);
  const auto& bp = arm->base();
  if (bp.dependent.empty()) GTEST_SKIP() << "no dependent parameters";
  Eigen::VectorXd pi = arm->pi_full(), moved = pi;
  moved(bp.dependent[0]) += 0.3;
  for (std::size_t r = 0; r < bp.independent.size(); ++r)
    moved(bp.independent[r]) -= bp.beta(r, 0) * 0.3;
  ChainStates states(arm->description(), 5);
  for (int k = 0; k < 20; ++k) {
    const auto s = states.next();
    const Regressor Y = arm->Y(s.q, s.qdot, s.qddot);
    ASSERT_LE(scaled_error(Vec(Y * moved), Vec(Y * pi)), 1e-10);
  }
  EXPECT_LE((bp.map(moved) - bp.map(pi)).cwiseAbs().maxCoeff(),
            1e-12 * (1.0 + pi.cwiseAbs().maxCoeff()));
}

// The 2-link URDF is the paper's arm: the same Y theta, M and G as the closed form to 1e-12 (both
// double-precision evaluations of the same expressions), and 6 base parameters: per link m*cx and
// m*cz (a URDF's centre of mass may sit anywhere in the plane) and Iyy, with m2 folded in.
// Catches: an angle convention, axis sign, or inertia-about-origin mistake in the URDF or loader.
TEST(TwoLinkUrdf, EqualsClosedFormTwoLinkPlanar) {
  const auto arm = load_model("two_link_planar.urdf");
  const model::TwoLinkPlanar ref;
  EXPECT_EQ(arm->num_params(), 6);
  ChainStates states(arm->description(), 21);
  for (int k = 0; k < 200; ++k) {
    const auto s = states.next();
    ASSERT_LE(scaled_error(Vec(arm->Y(s.q, s.qdot, s.qddot) * arm->theta()),
                           Vec(ref.Y(s.q, s.qdot, s.qddot) * ref.theta())),
              1e-12);
    ASSERT_LE(scaled_error(arm->M(s.q), ref.M(s.q)), 1e-12);
    ASSERT_LE(scaled_error(arm->G(s.q), ref.G(s.q)), 1e-12);
    ASSERT_LE(scaled_error(arm->Vm(s.q, s.qdot), ref.Vm(s.q, s.qdot)), 1e-12);
  }
}

// Links behind fixed joints are lumped (the Robotics Toolbox bug: a fixed link's mass ignored).
// An arm with a massive link fixed to link 2 equals the same arm with that mass merged by hand
// into link 2's inertial. Catches dropping the fixed link or placing it in the wrong frame.
TEST(FixedJointLumping, MatchesHandMergedLink) {
  const std::string head = R"(<robot name="r"><link name="base"/>
    <joint name="j1" type="continuous"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/></joint>
    <link name="l1"><inertial><origin xyz="0.2 0 0"/><mass value="2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial></link>
    <joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/>
      <origin xyz="0.4 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/></joint>)";
  // Point mass 3 kg at (0.3, 0, 0.1) in l2 (fixed joint at xyz 0.3 0 0.1, rpy 0 0 0.5, body at its origin).
  const std::string with_fixed = head + R"(
    <link name="l2"><inertial><origin xyz="0.1 0 0"/><mass value="1"/>
      <inertia ixx="0.005" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
    <joint name="f" type="fixed"><parent link="l2"/><child link="tool"/><origin xyz="0.3 0 0.1" rpy="0 0 0.5"/></joint>
    <link name="tool"><inertial><origin xyz="0 0 0"/><mass value="3"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link></robot>)";
  // By hand: total mass 4, COM (1*0.1 + 3*0.3)/4 = 0.25 in x, 3*0.1/4 = 0.075 in z; inertia about
  // the COM by the parallel-axis theorem (the tool's isotropic inertia is unchanged by its rotation).
  const double m = 4.0, cx = 0.25, cz = 0.075;
  const double ixx = 0.005 + 0.001 + 1 * (cz * cz) + 3 * ((0.1 - cz) * (0.1 - cz));
  const double iyy = 0.01 + 0.001 + 1 * ((0.1 - cx) * (0.1 - cx) + cz * cz) +
                     3 * ((0.3 - cx) * (0.3 - cx) + (0.1 - cz) * (0.1 - cz));
  const double izz = 0.01 + 0.001 + 1 * (0.1 - cx) * (0.1 - cx) + 3 * (0.3 - cx) * (0.3 - cx);
  const double ixz = -(1 * (0.1 - cx) * (0 - cz) + 3 * (0.3 - cx) * (0.1 - cz));
  const std::string merged =
      head + "<link name=\"l2\"><inertial><origin xyz=\"" + std::to_string(cx) + " 0 " +
      std::to_string(cz) + "\"/><mass value=\"4\"/><inertia ixx=\"" + fmt::format("{:.17g}", ixx) +
      "\" ixy=\"0\" ixz=\"" + fmt::format("{:.17g}", ixz) + "\" iyy=\"" +
      fmt::format("{:.17g}", iyy) + "\" iyz=\"0\" izz=\"" + fmt::format("{:.17g}", izz) +
      "\"/></inertial></link></robot>";
  (void)m;
  const model::SerialChain a(model::parse_urdf(with_fixed, "with_fixed.urdf"),
                             model::ParameterSetKind::full);
  const model::SerialChain b(model::parse_urdf(merged, "merged.urdf"),
                             model::ParameterSetKind::full);
  ASSERT_EQ(a.dof(), 2);
  ChainStates states(a.description(), 31);
  for (int k = 0; k < 50; ++k) {
    const auto s = states.next();
    ASSERT_LE(scaled_error(Vec(a.Y(s.q, s.qdot, s.qddot) * a.theta()),
                           Vec(b.Y(s.q, s.qdot, s.qddot) * b.theta())),
              1e-12);
  }
  // And the lumped mass is really there: without the tool the torques differ.
  const model::SerialChain c(
      model::parse_urdf(head + R"(<link name="l2"><inertial><origin xyz="0.1 0 0"/>
      <mass value="1"/><inertia ixx="0.005" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link></robot>)",
                        "bare.urdf"));
  const auto s = states.next();
  EXPECT_GT(scaled_error(Vec(c.G(s.q)), Vec(a.G(s.q))), 1e-3);
}

// A payload lumped into link k (with_payload) equals the URDF with that mass added to link k.
TEST(SerialChainPayload, AddsToTheLink) {
  const auto arm = load_model("three_link_planar.urdf");
  model::Payload p;
  p.mass = 0.5;
  p.com = Eigen::Vector3d(0.3, 0.0, 0.0);
  p.inertia = Eigen::Matrix3d::Identity() * 1e-3;
  const auto heavier = arm->with_payload(p);
  Vec q(3);
  q << 0.0, 0.0, 0.0;
  // Horizontal arm: the payload at x = 0.5 + 0.4 + 0.3 from joint 1 adds g m x to G_1.
  EXPECT_NEAR(heavier->G(q)(0) - arm->G(q)(0), 9.81 * 0.5 * 1.2, 1e-9);
  EXPECT_NEAR(heavier->G(q)(2) - arm->G(q)(2), 9.81 * 0.5 * 0.3, 1e-9);
  EXPECT_EQ(arm->joint_names(), (std::vector<std::string>{"q1", "q2", "q3"}));
}

}  // namespace

namespace {

std::vector<double> values_of(const std::vector<model::Manipulator::PhysicalParameter>& pp) {
  std::vector<double> v;
  for (const auto& p : pp) v.push_back(p.value);
  return v;
}

std::size_t index_of(const std::vector<model::Manipulator::PhysicalParameter>& pp,
                     const std::string& name) {
  for (std::size_t i = 0; i < pp.size(); ++i)
    if (pp[i].name == name) return i;
  ADD_FAILURE() << "no physical parameter " << name;
  return 0;
}

}  // namespace

// The physical parameters read back into an arm give the same arm, on every model (Panda links have
// all six inertia products). Catches a mixed-up product of inertia (Ixz for Iyz), a centre of mass
// not shifted back by the parallel-axis theorem, or friction dropped.
TEST_P(EveryModel, PhysicalParametersRoundTrip) {
  const auto arm = load_model(GetParam());
  const auto pp = arm->physical_parameters();
  ASSERT_EQ(pp.size(), std::size_t(11 * arm->dof()));
  const auto same = arm->with_physical_parameters(values_of(pp));
  ASSERT_EQ(same->num_params(), arm->num_params());
  // Round-off of the parallel-axis shift there and back: ~1e-16 relative per parameter.
  EXPECT_LE(scaled_error(same->theta(), arm->theta()), 1e-12);
  ChainStates states(arm->description(), 41);
  for (int k = 0; k < 20; ++k) {
    const auto s = states.next();
    ASSERT_LE(scaled_error(same->inverse_dynamics(s.q, s.qdot, s.qddot),
                           arm->inverse_dynamics(s.q, s.qdot, s.qddot)),
              1e-12);
  }
}

// A heavier, longer second link of the 2-link URDF equals the closed-form arm with the same m2,
// lc2 and I2 (an independent derivation). Catches a physical parameter applied to the wrong link
// or axis, or the inertia taken about the link origin instead of the centre of mass.
TEST(SerialChainPhysical, PerturbedTwoLinkUrdfMatchesTheClosedForm) {
  const auto arm = load_model("two_link_planar.urdf");
  auto pp = arm->physical_parameters();
  auto v = values_of(pp);
  v[index_of(pp, "m2")] = 7.0;
  v[index_of(pp, "cx2")] = 0.6;
  v[index_of(pp, "Iyy2")] = 0.5;  // the joints turn about -y: Iyy is the in-plane moment
  v[index_of(pp, "Izz2")] = 0.5;  // the thin rod again (else Ixx + Izz < Iyy: not a rigid body)
  const auto perturbed = arm->with_physical_parameters(v);
  model::TwoLinkParams p;
  p.m2 = 7.0, p.lc2 = 0.6, p.I2 = 0.5;
  const model::TwoLinkPlanar ref(p);
  ChainStates states(arm->description(), 43);
  for (int k = 0; k < 50; ++k) {
    const auto s = states.next();
    // As EqualsClosedFormTwoLinkPlanar: two double evaluations of the same expressions.
    ASSERT_LE(scaled_error(perturbed->inverse_dynamics(s.q, s.qdot, s.qddot),
                           ref.inverse_dynamics(s.q, s.qdot, s.qddot)),
              1e-12);
    ASSERT_LE(scaled_error(perturbed->M(s.q), ref.M(s.q)), 1e-12);
  }
}

// A perturbation that is no rigid body is refused with the link named. Catches robust tuning
// simulating an arm with negative kinetic energy directions.
TEST(SerialChainPhysical, RefusesANonRigidLink) {
  const auto arm = load_model("panda.urdf");
  auto pp = arm->physical_parameters();
  auto v = values_of(pp);
  v[index_of(pp, "Izz1")] = 2.0;  // > Ixx1 + Iyy1 = 1.41: breaks the triangle inequality
  try {
    arm->with_physical_parameters(v);
    FAIL() << "accepted a non-rigid link";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("link 1 (panda_link1)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("triangle inequality"), std::string::npos) << e.what();
  }
  v = values_of(pp);
  v.pop_back();
  EXPECT_THROW(arm->with_physical_parameters(v), InputError);
}

// The planar path of SerialChain (model/serial_chain_planar.hpp) against the generic 3-D pass on
// the same chain (PlanarDetection::off): Y, Y_dot, the full regressor, M, G, Vm, inverse and
// forward dynamics. And the detector: an arm whose joints do not all turn about one fixed axis must
// keep the generic pass (a wrong detector would silently drop the dynamics out of the plane).
#include <algorithm>
#include <fstream>
#include <iostream>
#include <sstream>

#include <gtest/gtest.h>

#include "armctl/model/serial_chain_recursion.hpp"
#include "urdf_models.hpp"

namespace {

using namespace armctl;
using test::scaled_error;

std::string file_text(const std::string& file) {
  std::ifstream in(test::model_path(file));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// `text` with every occurrence of `from` replaced (at least one expected).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  for (; at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

model::ChainDescription three_link_with(const std::string& from, const std::string& to) {
  return model::parse_urdf(replaced(file_text("three_link_planar.urdf"), from, to), "test arm");
}

// The chains the planar path must reproduce: the two planar arms of models/; the 3-link one with
// its second joint turned about the axis (rpy about y, so phi != 0 in the placements); with every
// axis slanted in the x-z plane (each inertial column a combination of several, gravity partly
// along the axis); and with armature, damping and Coulomb friction (the extra columns and the
// forward dynamics' friction).
std::vector<std::pair<std::string, model::ChainDescription>> planar_chains() {
  std::vector<std::pair<std::string, model::ChainDescription>> chains;
  for (const char* f : {"two_link_planar.urdf", "three_link_planar.urdf"})
    chains.emplace_back(f, model::load_urdf(test::model_path(f)));
  chains.emplace_back("turned joint",
                      three_link_with(R"(<origin xyz="0.5 0.0 0.0" rpy="0 0 0"/>)",
                                      R"(<origin xyz="0.5 0.05 0.1" rpy="0 0.7 0"/>)"));
  chains.emplace_back("slanted axes",
                      three_link_with(R"(<axis xyz="0 -1 0"/>)", R"(<axis xyz="0.6 0 0.8"/>)"));
  auto c = model::load_urdf(test::model_path("three_link_planar.urdf"));
  model::set_armature(c, Eigen::Vector3d(0.02, 0.01, 0.005), "armature");
  for (int i = 0; i < c.dof(); ++i) c.joints[i].damping = 0.3 + 0.1 * i, c.joints[i].friction = 0.2;
  c.extra.viscous = c.extra.coulomb = true;
  chains.emplace_back("friction and armature", c);
  return chains;
}

// Both passes evaluate the same sums of at most ~30 terms (|term| <= ~1e3 at these speeds) in a
// different order and with different rotations (2-D instead of 3x3): each entry differs by a few
// ulps of the largest term, ~1e-13 relative to the largest entry; 1e-12 leaves a margin, while a
// dropped or mis-signed term moves entries by far more (a link's m, h or J is >= 1e-3 of it).
constexpr double kTol = 1e-12;

TEST(SerialChainPlanar, MatchesTheGenericPassOnRandomStates) {
  // The largest differences, printed (docs/model.md quotes them): relative (scaled_error) for Y,
  // Y_dot, M, G, Vm; as a fraction of its tolerance for the forward dynamics.
  double worst = 0.0, worst_fd = 0.0;
  auto expect_close = [&](double err, const std::string& what) {
    worst = std::max(worst, err);
    ASSERT_LE(err, kTol) << what;
  };

  for (const auto& [name, c] : planar_chains()) {
    for (auto kind : {model::ParameterSetKind::base, model::ParameterSetKind::full}) {
      const model::SerialChain fast(c, kind), slow(c, kind, model::PlanarDetection::off);
      ASSERT_TRUE(fast.planar()) << name;
      ASSERT_FALSE(slow.planar()) << name;
      const auto df = fast.make_data(), ds = slow.make_data();
      test::ChainStates states(c, 11);
      for (int k = 0; k < 200; ++k) {
        const auto s = states.next();
        Regressor Yf, Ydf, Ys, Yds;
        fast.Y_and_Y_dot(s.q, s.qdot, s.qddot, s.qdddot, *df, Yf, Ydf);
        slow.Y_and_Y_dot(s.q, s.qdot, s.qddot, s.qdddot, *ds, Ys, Yds);
        expect_close(scaled_error(Yf, Ys), name + " Y");
        expect_close(scaled_error(Ydf, Yds), name + " Y_dot");
        expect_close(scaled_error(fast.Y(s.q, s.qdot, s.qddot), slow.Y(s.q, s.qdot, s.qddot)),
                     name + " Y alone");
        fast.Y_full(s.q, s.qdot, s.qddot, *df, Yf);
        slow.Y_full(s.q, s.qdot, s.qddot, *ds, Ys);
        expect_close(scaled_error(Yf, Ys), name + " Y_full");
        expect_close(scaled_error(fast.M(s.q), slow.M(s.q)), name + " M");
        expect_close(scaled_error(fast.G(s.q), slow.G(s.q)), name + " G");
        expect_close(scaled_error(fast.Vm(s.q, s.qdot), slow.Vm(s.q, s.qdot)), name + " Vm");
        const Vec tau = Ys.leftCols(c.num_full_params()) * slow.pi_full();
        const Vec x_fast = fast.forward_dynamics(s.q, s.qdot, tau);
        const Vec x_slow = slow.forward_dynamics(s.q, s.qdot, tau);
        const double err = (x_fast - x_slow).cwiseAbs().maxCoeff(),
                     tol = test::forward_dynamics_tolerance(slow, s.q, s.qdot, tau, x_slow);
        worst_fd = std::max(worst_fd, err / tol);
        ASSERT_LE(err, tol) << name << " forward dynamics";
      }
    }
  }
  std::cout << "largest relative difference " << worst << ", forward dynamics " << worst_fd
            << " of its tolerance\n";
}

// The planar inverse dynamics (rigid bodies: no armature, no friction) against the generic
// recursive Newton-Euler on the same chain.
TEST(SerialChainPlanar, InverseDynamicsMatchesGenericNewtonEuler) {
  for (const auto& [name, c] : planar_chains()) {
    const auto pc = model::planar::PlanarChain::detect(c);
    ASSERT_TRUE(pc.has_value()) << name;
    model::planar::Workspace ws;
    model::recursion::Kinematics<double> k;
    model::recursion::JointArray<double> q, qdot, qddot, tau_ref;
    test::ChainStates states(c, 5);
    for (int n = 0; n < 200; ++n) {
      const auto s = states.next();
      for (int i = 0; i < c.dof(); ++i) q[i] = s.q(i), qdot[i] = s.qdot(i), qddot[i] = s.qddot(i);
      model::recursion::rnea(c, q, qdot, qddot, true, k, tau_ref);
      Vec tau, ref(c.dof());
      pc->inverse_dynamics(s.q, s.qdot, s.qddot, ws, tau);
      for (int i = 0; i < c.dof(); ++i) ref(i) = tau_ref[i];
      ASSERT_LE(scaled_error(tau, ref), kTol) << name;
    }
  }
}

// Arms whose joints turn about different axes keep the generic pass.
TEST(SerialChainPlanar, SpatialArmsAreNotPlanar) {
  for (const char* f : {"puma560.urdf", "panda.urdf"})
    EXPECT_FALSE(test::load_model(f)->planar()) << f;
  EXPECT_FALSE(test::load_prismatic_arm()->planar());
}

// One joint tilted out of the plane (its frame turned about x by 0.2 rad, or its axis slanted):
// the chain is not planar, and the detector must say so.
TEST(SerialChainPlanar, OneTiltedAxisIsNotPlanar) {
  const std::string origin = R"(<origin xyz="0.4 0.0 0.0" rpy="0 0 0"/>)";
  const auto tilted_frame = three_link_with(origin, R"(<origin xyz="0.4 0.0 0.0" rpy="0.2 0 0"/>)");
  EXPECT_FALSE(model::SerialChain(tilted_frame).planar());
  EXPECT_FALSE(model::planar::PlanarChain::detect(tilted_frame).has_value());
  auto tilted_axis = model::load_urdf(test::model_path("three_link_planar.urdf"));
  tilted_axis.joints[2].axis = Eigen::Vector3d(0.0, -1.0, 1e-6).normalized();
  EXPECT_FALSE(model::SerialChain(tilted_axis).planar());
  // The same arm untilted is planar (the test above is not passing for another reason).
  EXPECT_TRUE(
      model::SerialChain(model::load_urdf(test::model_path("three_link_planar.urdf"))).planar());
}

}  // namespace

// A URDF arm from C++, without a scenario file: load the Franka Panda's URDF, check its
// regressor against its own inverse dynamics, then run the paper's controller (10)-(13) on it in
// a 1 kHz loop against a plant that carries a payload the model does not know.
//   urdf_arm [ARM.urdf] [seconds] [payload_kg]
// Defaults: the installed models/panda.urdf, 20 s, 1 kg at the flange. The gains are those of
// scenarios/panda-paper-tuned.yaml (tuned for the Panda by `armctl tune`); another arm needs its own.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>

#include <armctl/error.hpp>
#include <armctl/model/serial_chain.hpp>
#include <armctl/model/urdf_loader.hpp>
#include <armctl/rt/controller.hpp>
#include <armctl/trajectory/cosine.hpp>

namespace {

using armctl::Vec;
constexpr double kDeg = M_PI / 180.0;

Vec deg(std::initializer_list<double> values) {
  Vec v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) v[i++] = x * kDeg;
  return v;
}

// The arm is linear in its parameters: Y(q, q', q'') theta must equal its inverse dynamics.
double regressor_residual(const armctl::model::Manipulator& arm, const Vec& q) {
  const Vec qdot = Vec::LinSpaced(arm.dof(), 0.5, -0.5),
            qddot = Vec::LinSpaced(arm.dof(), -1.0, 2.0);
  return (arm.Y(q, qdot, qddot) * arm.theta() - arm.inverse_dynamics(q, qdot, qddot))
      .cwiseAbs()
      .maxCoeff();
}

// The paper's controller's gains for the Panda (scenarios/panda-paper-tuned.yaml).
armctl::control::BoundedAdaptiveOFBGains panda_gains(int r) {
  armctl::control::BoundedAdaptiveOFBGains g;
  g.Kp = (Vec(7) << 348.084, 348.084, 174.042, 174.042, 10.4425, 6.96167, 1.74042).finished();
  g.Kv = (Vec(7) << 436.783, 436.783, 218.391, 218.391, 13.1035, 8.73565, 2.18391).finished();
  g.A = Vec::Constant(7, 976.294);
  g.B = Vec::Constant(7, 361.617);
  g.Gamma = armctl::ParamVec::Constant(r, 0.000360573);
  g.sigma = 320.933;
  g.xi = 8.09622;
  g.theta_hat0 = armctl::ParamVec::Zero(r);
  return g;
}

// One classical RK4 step of the plant q'' = forward_dynamics(q, q', tau) over h.
void plant_step(const armctl::model::Manipulator& plant, armctl::model::ManipulatorData& d, Vec& q,
                Vec& qdot, const Vec& tau, double h) {
  Vec k1v, k2v, k3v, k4v;
  plant.forward_dynamics(q, qdot, tau, d, k1v);
  const Vec k1x = qdot;
  plant.forward_dynamics(q + 0.5 * h * k1x, qdot + 0.5 * h * k1v, tau, d, k2v);
  const Vec k2x = qdot + 0.5 * h * k1v;
  plant.forward_dynamics(q + 0.5 * h * k2x, qdot + 0.5 * h * k2v, tau, d, k3v);
  const Vec k3x = qdot + 0.5 * h * k2v;
  plant.forward_dynamics(q + h * k3x, qdot + h * k3v, tau, d, k4v);
  const Vec k4x = qdot + h * k3v;
  q += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
  qdot += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string file = argc > 1 ? argv[1] : ARMCTL_EXAMPLE_MODELS "/panda.urdf";
  const double seconds = argc > 2 ? std::atof(argv[2]) : 20.0;
  const double payload_kg = argc > 3 ? std::atof(argv[3]) : 1.0;
  try {
    // The model: the chain from the URDF's root to its single leaf, base parameters.
    auto model = std::make_shared<const armctl::model::SerialChain>(armctl::model::load_urdf(file));
    const int n = model->dof(), r = model->num_params();
    std::printf("%s: %d joints, %d base parameters, effort limits", file.c_str(), n, r);
    for (double e : model->effort_limits()) std::printf(" %.0f", e);
    std::printf(" N m\n");
    if (n != 7) {
      std::fprintf(stderr, "error: the gains in this example are the Panda's (7 joints)\n");
      return armctl::kExitBadInput;
    }
    const Vec q0 = deg({-10, -55, -10, -145, -10, 80, 35});
    std::printf("max |Y theta - inverse dynamics| at q0 = %.2g N m\n",
                regressor_residual(*model, q0));

    // The plant: the same arm with a payload at the tip link that the model does not know.
    armctl::model::Payload payload;
    payload.mass = payload_kg;
    payload.com = Eigen::Vector3d(0, 0, 0.05);
    std::shared_ptr<const armctl::model::Manipulator> plant = model;
    if (payload_kg > 0) plant = model->with_payload(payload);

    // The desired trajectory (a 30 degree swing of every joint) and the controller.
    auto desired = std::make_shared<const armctl::trajectory::Cosine>(
        deg({-15, -60, -15, -150, -15, 75, 30}), deg({15, 15, 15, 15, 15, 15, 15}),
        (Vec(7) << 1.0, 0.8, 1.2, 0.9, 1.5, 1.1, 1.3).finished());
    armctl::rt::Options options;
    options.nominal_period = 1e-3;
    auto controller = armctl::rt::Controller::bounded_adaptive_ofb(
        model, panda_gains(r), model->effort_limits(), desired, options);
    if (controller.admissibility())
      std::printf(
          "admissibility (16)-(19) of these gains: %s\n",
          controller.admissibility()->all_pass() ? "all pass" : "not all pass (armctl check)");

    // The loop in simulated time: measure q, step the controller, move the plant.
    auto plant_data = plant->make_data();
    Vec q = q0, qdot = Vec::Zero(n), tau(n);
    controller.reset(0.0, q);
    double max_e_after_6s = 0;
    long saturated = 0, held = 0;
    const long samples = std::lround(seconds / options.nominal_period);
    for (long k = 0; k <= samples; ++k) {
      const double t = static_cast<double>(k) * options.nominal_period;
      const armctl::rt::Status s = controller.step(t, q, tau);  // noexcept, no allocation
      saturated += (s.flags & armctl::rt::kSaturated) != 0;
      held += s.held();
      if (t >= 6.0)
        max_e_after_6s = std::max(max_e_after_6s, (desired->at(t).q - q).cwiseAbs().maxCoeff());
      plant_step(*plant, *plant_data, q, qdot, tau, options.nominal_period);
    }
    std::printf(
        "%.0f s at 1 kHz with %.2g kg unknown payload: max |e| after 6 s = %.3g rad, "
        "saturated in %.1f %% of samples, held %ld\n",
        seconds, payload_kg, max_e_after_6s,
        100.0 * static_cast<double>(saturated) / static_cast<double>(samples + 1), held);
    return held == 0 && std::isfinite(max_e_after_6s) ? 0 : 1;
  } catch (const armctl::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return armctl::kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

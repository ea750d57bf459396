#include "armctl/simulation/plant.hpp"

#include <cmath>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "armctl/model/two_link_dynamics.hpp"

namespace armctl::simulation {
namespace {

// splitmix64: a stateless, well-mixed hash, so noise at sample k needs no generator state.
std::uint64_t mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
double unit(std::uint64_t z) { return (static_cast<double>(mix(z) >> 11) + 0.5) * 0x1.0p-53; }

}  // namespace

void Disturbance::evaluate(double t, Vec& out) const {
  out.setZero();
  if (type == Type::none || t < t_start) return;
  const int n = static_cast<int>(amplitude.size());
  const double tau_t = t - t_start;
  for (int i = 0; i < n; ++i) {
    switch (type) {
      case Type::step: out(i) = amplitude(i); break;
      case Type::sine: out(i) = amplitude(i) * std::sin(2.0 * M_PI * frequency * tau_t); break;
      case Type::noise: {  // Box-Muller on two hashed uniforms of (seed, joint, hold index)
        const auto k = static_cast<std::uint64_t>(std::floor(tau_t / hold + 1e-9));
        const std::uint64_t key = mix(seed) ^ mix(k * 16 + static_cast<std::uint64_t>(i));
        const double u1 = unit(key), u2 = unit(key ^ 0x5555555555555555ULL);
        out(i) = amplitude(i) * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
        break;
      }
      case Type::none: break;
    }
  }
}

void Friction::evaluate(double t, const Vec& qdot, Vec& out) const {
  if (t < t_start) return;
  for (int i = 0; i < qdot.size(); ++i) {
    if (viscous.size()) out(i) -= viscous(i) * qdot(i);
    if (coulomb.size()) out(i) -= coulomb(i) * std::tanh(qdot(i) / coulomb_velocity);
  }
}

namespace {

struct ArmctlData final : PlantData {
  std::vector<double> x;  // [q; qdot], the integrated state
  std::unique_ptr<model::ManipulatorData> arm_data, loaded_data;
  Vec tau, qddot, tau_total, qs, qdots;
  double k[4][2 * kMaxDof], x_tmp[2 * kMaxDof];  // the stages of rk4_step
};

// One step of the classical Runge-Kutta method on x (m values) in place, with the arithmetic of
// Boost.Odeint's runge_kutta4 (its tableau through explicit_generic_rk: the same coefficients,
// the same sums in the same order, zero terms included), so the same bits as that stepper, which
// this replaces for its std::vector algebra's cost. f(x, dxdt) is the right-hand side; m is an
// int, or a std::integral_constant for a state size known at compile time.
template <class F, class M>
void rk4_step(F&& f, double* x, M m, double dt, double (&k)[4][2 * kMaxDof], double* xt) {
  const double a = 1.0 / 2.0 * dt, z = 0.0 * dt, one = 1.0 * dt;
  const double b0 = 1.0 / 6.0 * dt, b1 = 1.0 / 3.0 * dt, b2 = 1.0 / 3.0 * dt, b3 = 1.0 / 6.0 * dt;
  f(x, k[0]);
  for (int i = 0; i < m; ++i) xt[i] = 1.0 * x[i] + a * k[0][i];
  f(xt, k[1]);
  for (int i = 0; i < m; ++i) xt[i] = 1.0 * x[i] + z * k[0][i] + a * k[1][i];
  f(xt, k[2]);
  for (int i = 0; i < m; ++i) xt[i] = 1.0 * x[i] + z * k[0][i] + z * k[1][i] + one * k[2][i];
  f(xt, k[3]);
  for (int i = 0; i < m; ++i)
    x[i] = 1.0 * x[i] + b0 * k[0][i] + b1 * k[1][i] + b2 * k[2][i] + b3 * k[3][i];
}

}  // namespace

ArmctlPlant::ArmctlPlant(std::shared_ptr<const model::Manipulator> arm, int substeps,
                         PlantEffects effects, std::shared_ptr<const model::Manipulator> loaded,
                         double t_attach, std::optional<model::Payload> payload)
    : Plant(std::move(effects)),
      arm_(std::move(arm)),
      loaded_(std::move(loaded)),
      t_attach_(t_attach),
      substeps_(substeps),
      payload_(std::move(payload)) {
  if (!arm_ || substeps_ < 1) throw std::invalid_argument("ArmctlPlant: no arm or substeps < 1");
  if (loaded_ && loaded_->dof() != arm_->dof())
    throw std::invalid_argument("ArmctlPlant: the loaded arm's dof differs");
  if (payload_ && !loaded_) throw std::invalid_argument("ArmctlPlant: a payload but no loaded arm");
  nominal_ = !loaded_ && effects_.friction.empty() &&
             effects_.disturbance.type == Disturbance::Type::none &&
             effects_.torque_rate_max.size() == 0;
  if (nominal_) two_link_ = arm_->two_link_dynamics();
}

std::shared_ptr<const Plant> ArmctlPlant::with_arm(
    std::shared_ptr<const model::Manipulator> arm) const {
  if (loaded_ && !payload_)
    throw std::logic_error("ArmctlPlant::with_arm: the loaded arm's payload is not known");
  auto loaded = payload_ ? arm->with_payload(*payload_) : nullptr;
  return std::make_shared<ArmctlPlant>(std::move(arm), substeps_, effects_, std::move(loaded),
                                       t_attach_, payload_);
}

std::optional<ParamVec> ArmctlPlant::final_theta() const {
  return loaded_ ? loaded_->theta() : arm_->theta();
}

const model::Manipulator& ArmctlPlant::at(double t) const {
  return loaded_ && t >= t_attach_ ? *loaded_ : *arm_;
}

std::unique_ptr<PlantData> ArmctlPlant::make_data() const {
  auto d = std::make_unique<ArmctlData>();
  const int n = dof();
  d->x.assign(2 * n, 0.0);
  d->arm_data = arm_->make_data();
  if (loaded_) d->loaded_data = loaded_->make_data();
  d->q = d->qdot = d->tau = d->qddot = d->qs = d->qdots = Vec::Zero(n);
  d->tau_ext = d->tau_total = Vec::Zero(n);
  return d;
}

void ArmctlPlant::reset(double t0, const Vec& q, const Vec& qdot, PlantData& base) const {
  auto& d = static_cast<ArmctlData&>(base);  // our own make_data()'s type
  const int n = dof();
  for (int i = 0; i < n; ++i) {
    d.x[i] = q(i);
    d.x[n + i] = qdot(i);
  }
  d.q = q;
  d.qdot = qdot;
  if (!nominal()) {
    effects_.disturbance.evaluate(t0, d.tau_ext);
    effects_.friction.evaluate(t0, d.qdot, d.tau_ext);
  }
}

// The paper's arm without effects: its closed form inline, on a state of four values.
void ArmctlPlant::step_two_link(double h, const Vec& tau, PlantData& base) const {
  auto& d = static_cast<ArmctlData&>(base);
  const double dt = h / substeps_;
  d.tau = tau;
  auto rhs = [&](const double* xs, double* dxdt) {
    ++d.rhs_evals;
    dxdt[0] = xs[2];
    dxdt[1] = xs[3];
    two_link_->qddot(xs, xs + 2, d.tau.data(), dxdt + 2);
  };
  for (int j = 0; j < substeps_; ++j)
    rk4_step(rhs, d.x.data(), std::integral_constant<int, 4>{}, dt, d.k, d.x_tmp);
  d.q = Eigen::Map<const Eigen::VectorXd>(d.x.data(), 2);
  d.qdot = Eigen::Map<const Eigen::VectorXd>(d.x.data() + 2, 2);
}

std::string ArmctlPlant::step(double t, double h, const Vec& tau, PlantData& base) const {
  if (two_link_) {
    step_two_link(h, tau, base);
    return {};
  }
  auto& d = static_cast<ArmctlData&>(base);
  const int n = dof();
  const double dt = h / substeps_;
  d.tau = tau;
  const bool effects = !nominal_;
  for (int j = 0; j < substeps_; ++j) {
    const double ts = t + j * dt;
    const model::Manipulator& arm = at(ts);
    model::ManipulatorData& ad = &arm == arm_.get() ? *d.arm_data : *d.loaded_data;
    if (effects) effects_.disturbance.evaluate(ts, d.tau_ext);
    auto rhs = [&](const double* xs, double* dxdt) {
      ++d.rhs_evals;
      for (int i = 0; i < n; ++i) dxdt[i] = xs[n + i];
      if (!effects) {  // the nominal arm: straight from the stage's state (no copies)
        arm.forward_dynamics_arrays(xs, xs + n, d.tau.data(), ad, dxdt + n);
        return;
      }
      // tau + disturbance (held) + friction (at this stage's velocity)
      d.qs = Eigen::Map<const Eigen::VectorXd>(xs, n);
      d.qdots = Eigen::Map<const Eigen::VectorXd>(xs + n, n);
      d.tau_total = d.tau + d.tau_ext;
      effects_.friction.evaluate(ts, d.qdots, d.tau_total);
      arm.forward_dynamics(d.qs, d.qdots, d.tau_total, ad, d.qddot);
      for (int i = 0; i < n; ++i) dxdt[n + i] = d.qddot(i);
    };
    rk4_step(rhs, d.x.data(), 2 * n, dt, d.k, d.x_tmp);
  }
  d.q = Eigen::Map<const Eigen::VectorXd>(d.x.data(), n);
  d.qdot = Eigen::Map<const Eigen::VectorXd>(d.x.data() + n, n);
  if (effects) {  // what friction and disturbance do at the new state (for the log)
    effects_.disturbance.evaluate(t + h, d.tau_ext);
    effects_.friction.evaluate(t + h, d.qdot, d.tau_ext);
  }
  return {};
}

}  // namespace armctl::simulation

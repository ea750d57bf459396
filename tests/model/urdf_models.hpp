#pragma once
// The URDF models of models/ and random states within their joint limits, shared by the serial-chain
// tests and the MuJoCo/KDL cross-checks.
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "armctl/model/serial_chain.hpp"
#include "armctl/model/urdf_loader.hpp"

namespace armctl::test {

inline const std::vector<std::string>& model_files() {
  static const std::vector<std::string> files = {"two_link_planar.urdf", "three_link_planar.urdf",
                                                 "puma560.urdf", "panda.urdf"};
  return files;
}

inline std::string model_path(const std::string& file) {
  return std::string(ARMCTL_SOURCE_DIR) + "/models/" + file;
}

inline std::shared_ptr<const model::SerialChain> load_model(
    const std::string& file, model::ParameterSetKind kind = model::ParameterSetKind::base) {
  return std::make_shared<model::SerialChain>(model::load_urdf(model_path(file)), kind);
}

struct ChainState {
  Vec q, qdot, qddot, qdddot;
};

// Angles within the joint limits (a full turn for continuous joints), speeds up to 3 rad/s,
// accelerations up to 10 rad/s^2.
class ChainStates {
 public:
  ChainStates(const model::ChainDescription& c, unsigned seed) : c_(c), rng_(seed) {}
  ChainState next() {
    const int n = c_.dof();
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    ChainState s{Vec(n), Vec(n), Vec(n), Vec(n)};
    for (int i = 0; i < n; ++i) {
      const auto& j = c_.joints[i];
      const double lo = j.limited() ? j.lower : -M_PI, hi = j.limited() ? j.upper : M_PI;
      s.q(i) = lo + (hi - lo) * 0.5 * (1.0 + u(rng_));
      s.qdot(i) = 3.0 * u(rng_);
      s.qddot(i) = 10.0 * u(rng_);
      s.qdddot(i) = 30.0 * u(rng_);
    }
    return s;
  }

 private:
  const model::ChainDescription& c_;
  std::mt19937_64 rng_;
};

// max |a - b| / (1 + max |b|).
template <typename A, typename B>
double scaled_error(const A& a, const B& b) {
  return (a - b).cwiseAbs().maxCoeff() / (1.0 + b.cwiseAbs().maxCoeff());
}

}  // namespace armctl::test

#include "armctl/control/tracking_controller.hpp"

#include <stdexcept>
#include <string>

namespace armctl::control {

TrackingController::TrackingController(const char* who,
                                       std::shared_ptr<const model::Manipulator> model,
                                       std::shared_ptr<const trajectory::Trajectory> desired,
                                       Vec tau_max)
    : Controller(std::move(tau_max)),
      model_(std::move(model)),
      desired_(std::move(desired)),
      n_(model_->dof()),
      r_(model_->num_params()),
      who_(who) {
  require_per_joint({desired_->dof(), this->tau_max().size()});
}

void TrackingController::require_per_joint(std::initializer_list<Eigen::Index> sizes) const {
  for (const auto s : sizes)
    if (s != n_)
      throw std::invalid_argument(std::string(who_) +
                                  ": per-joint sizes differ from the arm's dof");
}

void TrackingController::require_per_parameter(std::initializer_list<Eigen::Index> sizes) const {
  for (const auto s : sizes)
    if (s != r_)
      throw std::invalid_argument(std::string(who_) + ": Gamma/theta_hat0 size differs from r");
}

}  // namespace armctl::control

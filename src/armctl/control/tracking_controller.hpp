#pragma once
/// @file
/// What every controller here shares: it tracks a desired trajectory on an arm whose structure
/// (regressor, gravity) it knows. Holds the model, the trajectory and their sizes, and checks
/// that the arm, trajectory, torque limits and gains agree on them.
#include <initializer_list>
#include <memory>

#include "armctl/control/controller.hpp"
#include "armctl/model/manipulator.hpp"
#include "armctl/trajectory/trajectory.hpp"

namespace armctl::control {

/// Base of the four controllers: the model, the desired trajectory and the sizes n (dof) and r
/// (parameters) they agree on. Not used directly; derive from it to add a law that tracks qd.
class TrackingController : public Controller {
 public:
  int dof() const override { return n_; }
  std::unique_ptr<model::ManipulatorData> make_model_data() const override {
    return model_->make_data();
  }
  /// The trajectory qd the law tracks.
  const trajectory::Trajectory* desired_trajectory() const override { return desired_.get(); }

 protected:
  /// @param who      names the controller in the errors below
  /// @param model    the controller's model of the arm; sets n and r
  /// @param desired  the trajectory qd to track
  /// @param tau_max  N m, per-joint torque bound of the saturation (16)
  /// @throws std::invalid_argument when desired's dof or tau_max's size is not the model's dof
  TrackingController(const char* who, std::shared_ptr<const model::Manipulator> model,
                     std::shared_ptr<const trajectory::Trajectory> desired, Vec tau_max);
  /// @throws std::invalid_argument (naming `who`) unless every size is n, the model's dof
  void require_per_joint(std::initializer_list<Eigen::Index> sizes) const;
  /// @throws std::invalid_argument (naming `who`) unless every size is r, the model's
  ///         num_params()
  void require_per_parameter(std::initializer_list<Eigen::Index> sizes) const;

  std::shared_ptr<const model::Manipulator> model_;        ///< the controller's model
  std::shared_ptr<const trajectory::Trajectory> desired_;  ///< qd
  int n_;                                                  ///< dof of model, trajectory, gains
  int r_;                                                  ///< parameters of the model (theta)

 private:
  const char* who_;
};

}  // namespace armctl::control

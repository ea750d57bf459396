#pragma once
/// @file
/// MuJoCo 2.2 as the plant: any model MuJoCo loads (MJCF, or URDF through its URDF reader).
/// The mjModel is what the plant is (loaded once, integrator set to RK4 at the plant's timestep,
/// then never changed; with a payload, a second mjModel with the payload merged into its link);
/// an mjData per run is what it holds. Torque enters as qfrc_applied (motor torque plus the
/// disturbance, held over each substep); the unmodelled friction enters as passive force through
/// mjcb_passive, evaluated at every RK4 stage's qvel (the law of ArmctlPlant); the controller reads
/// qpos only; PlantData::qdot is MuJoCo's qvel.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "armctl/model/payload.hpp"
#include "armctl/simulation/plant.hpp"

struct mjModel_;

namespace armctl::simulation {

/// MuJoCo (mj_step with RK4) as the plant: an independent engine for the same arm.
/// Thread safety: as Plant (each run has its own mjData in its PlantData).
class MujocoPlant final : public Plant {
 public:
  /// Loads `file`, checks that its joints are one-dof joints named `joint_names` in this order,
  /// and sets RK4 at `timestep`, `substeps` steps per control period. Throws InputError with
  /// `where` (the scenario file and key) on a missing file, a model that does not compile, or a
  /// joint mismatch. `payload` (com and inertia in the frame of the body of joint `link`, which
  /// for a URDF is the URDF link's frame) is merged into that body from the first substep
  /// starting at or after `t_attach` on. Friction in `effects` is added to the model file's own
  /// (joint damping, frictionloss). With `robot` (the controller's model of the arm),
  /// final_theta() is this plant's own bodies, payload merged, in the robot's theta.
  MujocoPlant(const std::string& file, const std::vector<std::string>& joint_names, double timestep,
              int substeps, PlantEffects effects, const std::string& where,
              std::optional<model::Payload> payload = std::nullopt, double t_attach = 0.0,
              const model::Manipulator* robot = nullptr);
  ~MujocoPlant() override;
  std::string engine() const override { return "mujoco"; }
  int dof() const override { return static_cast<int>(names_.size()); }  ///< Joints n.
  std::vector<std::string> joint_names() const override { return names_; }
  /// A PlantData with its own mjData (allocates).
  std::unique_ptr<PlantData> make_data() const override;
  void reset(double t0, const Vec& q, const Vec& qdot, PlantData& d) const override;
  std::string step(double t, double h, const Vec& tau, PlantData& d) const override;
  int substeps() const override { return substeps_; }
  /// The mjModel's bodies at the end of the run (with the payload, when there is one): each
  /// joint's body (mass, body_ipos, inertia from body_iquat and body_inertia, in the body frame)
  /// given to robot->with_link_bodies(). This assumes the body frames are the robot's link frames:
  /// true for a URDF through MuJoCo's importer (body = URDF link) and for
  /// models/two_link_planar.xml. nullopt without a robot or when its type takes no bodies.
  std::optional<ParamVec> final_theta() const override { return theta_; }

 private:
  struct ModelDeleter {
    void operator()(mjModel_* m) const;
  };
  void check_joints(const std::string& file, const std::string& where);
  std::unique_ptr<mjModel_, ModelDeleter> model_, loaded_;
  double t_attach_ = 0.0;
  std::vector<std::string> names_;
  std::vector<int> qpos_adr_, dof_adr_;
  int substeps_;
  std::optional<ParamVec> theta_;
};

}  // namespace armctl::simulation

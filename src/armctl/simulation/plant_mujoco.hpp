#pragma once
/// @file
/// MuJoCo 2.2 as the plant: any model MuJoCo loads (MJCF, or URDF through its URDF reader).
/// The mjModel is what the plant is (loaded once, integrator set to RK4 at the plant's timestep,
/// then never changed); an mjData per run is what it holds. Torque enters as qfrc_applied (motor
/// torque plus the disturbance, held over each substep); the controller reads qpos only.
#include <memory>
#include <string>
#include <vector>

#include "armctl/simulation/plant.hpp"

struct mjModel_;

namespace armctl::simulation {

class MujocoPlant final : public Plant {
 public:
  /// Loads `file`, checks that its joints are one-dof joints named `joint_names` in this order,
  /// and sets RK4 at `timestep`, `substeps` steps per control period. Throws InputError with
  /// `where` (the scenario file and key) on a missing file, a model that does not compile, or a
  /// joint mismatch; the effects may not contain friction (the model file holds the plant's own
  /// damping and frictionloss).
  MujocoPlant(const std::string& file, const std::vector<std::string>& joint_names, double timestep,
              int substeps, PlantEffects effects, const std::string& where);
  ~MujocoPlant() override;
  std::string engine() const override { return "mujoco"; }
  int dof() const override { return static_cast<int>(names_.size()); }
  std::vector<std::string> joint_names() const override { return names_; }
  std::unique_ptr<PlantData> make_data() const override;
  void reset(double t0, const Vec& q, const Vec& qdot, PlantData& d) const override;
  std::string step(double t, double h, const Vec& tau, PlantData& d) const override;
  int substeps() const override { return substeps_; }

 private:
  struct ModelDeleter {
    void operator()(mjModel_* m) const;
  };
  std::unique_ptr<mjModel_, ModelDeleter> model_;
  std::vector<std::string> names_;
  std::vector<int> qpos_adr_, dof_adr_;
  int substeps_;
};

}  // namespace armctl::simulation

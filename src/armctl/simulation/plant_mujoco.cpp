#include "armctl/simulation/plant_mujoco.hpp"

#include <mujoco/mujoco.h>

#include <filesystem>
#include <mutex>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "armctl/error.hpp"

namespace armctl::simulation {
namespace {

// MuJoCo reports warnings through one global hook; by default it prints them and appends them to
// MUJOCO_LOG.TXT in the working directory. Ours keeps the last one per thread, and the run turns
// it into its message, so nothing is written behind the user's back.
thread_local std::string last_warning;
void keep_warning(const char* msg) { last_warning = msg; }
void install_warning_hook() {
  static std::once_flag once;
  std::call_once(once, [] { mju_user_warning = keep_warning; });
}

struct MujocoData final : PlantData {
  mjData* d = nullptr;
  const mjModel* m = nullptr;
  Vec dist;
  int warnings_seen = 0;
  ~MujocoData() override { mj_deleteData(d); }
};

int warning_count(const mjData* d) {
  int total = 0;
  for (int i = 0; i < mjNWARNING; ++i) total += d->warning[i].number;
  return total;
}

}  // namespace

void MujocoPlant::ModelDeleter::operator()(mjModel_* m) const { mj_deleteModel(m); }

MujocoPlant::MujocoPlant(const std::string& file, const std::vector<std::string>& joint_names,
                         double timestep, int substeps, PlantEffects effects, const std::string& where)
    : Plant(std::move(effects)), names_(joint_names), substeps_(substeps) {
  install_warning_hook();
  if (!std::filesystem::is_regular_file(file))
    throw InputError(where, fmt::format("model file '{}' not found", file));
  if (!effects_.friction.empty())
    throw InputError(where, "engine mujoco: friction is the model file's own (joint damping, "
                            "frictionloss); remove plant.friction");
  char error[1000] = "";
  model_.reset(mj_loadXML(file.c_str(), nullptr, error, sizeof(error)));
  if (!model_)
    throw InputError(where, fmt::format("MuJoCo cannot load '{}': {}", file, error));
  mjModel* m = model_.get();
  const int n = dof();
  if (m->njnt != n || m->nv != n)
    throw InputError(where, fmt::format("'{}' has {} joints ({} dof); the robot has {} joints ({})",
                                        file, m->njnt, m->nv, n, fmt::join(names_, ", ")));
  for (int i = 0; i < n; ++i) {
    const char* name = mj_id2name(m, mjOBJ_JOINT, i);
    const std::string got = name ? name : "";
    if (m->jnt_type[i] != mjJNT_HINGE && m->jnt_type[i] != mjJNT_SLIDE)
      throw InputError(where, fmt::format("'{}': joint {} ('{}') is not a hinge or slide joint",
                                          file, i + 1, got));
    if (got != names_[i])
      throw InputError(where, fmt::format("'{}': joint {} is named '{}', the robot's joint {} is "
                                          "'{}' (joints must match by name and order)",
                                          file, i + 1, got, i + 1, names_[i]));
    qpos_adr_.push_back(m->jnt_qposadr[i]);
    dof_adr_.push_back(m->jnt_dofadr[i]);
  }
  m->opt.timestep = timestep;
  m->opt.integrator = mjINT_RK4;
}

MujocoPlant::~MujocoPlant() = default;

std::unique_ptr<PlantData> MujocoPlant::make_data() const {
  auto d = std::make_unique<MujocoData>();
  d->m = model_.get();
  d->d = mj_makeData(d->m);
  d->q = d->qdot = d->tau_ext = d->dist = Vec::Zero(dof());
  return d;
}

void MujocoPlant::reset(double t0, const Vec& q, const Vec& qdot, PlantData& base) const {
  auto& d = static_cast<MujocoData&>(base);  // our own make_data()'s type
  mj_resetData(d.m, d.d);
  for (int i = 0; i < dof(); ++i) {
    d.d->qpos[qpos_adr_[i]] = q(i);
    d.d->qvel[dof_adr_[i]] = qdot(i);
  }
  d.d->time = t0;
  mj_forward(d.m, d.d);
  d.warnings_seen = warning_count(d.d);
  d.q = q;
  d.qdot = qdot;
  effects_.disturbance.evaluate(t0, d.tau_ext);
}

std::string MujocoPlant::step(double t, double h, const Vec& tau, PlantData& base) const {
  auto& d = static_cast<MujocoData&>(base);
  const int n = dof();
  const double dt = h / substeps_;
  for (int j = 0; j < substeps_; ++j) {
    effects_.disturbance.evaluate(t + j * dt, d.dist);
    for (int i = 0; i < n; ++i) d.d->qfrc_applied[dof_adr_[i]] = tau(i) + d.dist(i);
    mj_step(d.m, d.d);
    d.rhs_evals += 4;  // RK4: four evaluations of the dynamics per step
    if (warning_count(d.d) != d.warnings_seen)
      return "MuJoCo: " + (last_warning.empty() ? std::string("warning") : last_warning);
  }
  for (int i = 0; i < n; ++i) {
    d.q(i) = d.d->qpos[qpos_adr_[i]];
    d.qdot(i) = d.d->qvel[dof_adr_[i]];
  }
  effects_.disturbance.evaluate(t + h, d.tau_ext);
  return {};
}

}  // namespace armctl::simulation

#include "armctl/simulation/plant_mujoco.hpp"

#include <mujoco/mujoco.h>

#include <filesystem>
#include <mutex>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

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
  const mjModel* m = nullptr;       // the nominal model
  const mjModel* loaded = nullptr;  // with the payload merged (null: no payload)
  Vec dist, qvel, friction;         // friction: scratch of the passive callback
  int warnings_seen = 0;
  ~MujocoData() override { mj_deleteData(d); }
};

// Unmodelled friction enters through MuJoCo's one global passive-force hook, which mj_step calls
// at every RK4 stage with that stage's qvel. The hook reads what the plant stepping on this thread
// put here (null outside MujocoPlant::step, so other MuJoCo users see no friction).
struct FrictionContext {
  const Friction* friction = nullptr;
  const std::vector<int>* dof_adr = nullptr;
  MujocoData* data = nullptr;
  double t = 0.0;  // the substep's start, as ArmctlPlant evaluates it
};
thread_local FrictionContext friction_context;
void add_friction(const mjModel*, mjData* d) {
  const FrictionContext& c = friction_context;
  if (!c.friction || c.data->d != d) return;
  const auto& adr = *c.dof_adr;
  const int n = static_cast<int>(adr.size());
  for (int i = 0; i < n; ++i) c.data->qvel(i) = d->qvel[adr[i]];
  c.data->friction.setZero();
  c.friction->evaluate(c.t, c.data->qvel, c.data->friction);
  for (int i = 0; i < n; ++i) d->qfrc_passive[adr[i]] += c.data->friction(i);
}
void install_passive_hook() {
  static std::once_flag once;
  std::call_once(once, [] { mjcb_passive = add_friction; });
}

// Merges a rigid payload (mass, com and inertia about its com in the body frame) into body b's
// mass, com (body_ipos) and principal inertia (body_inertia, body_iquat), then lets MuJoCo
// recompute the constants that depend on them (body_subtreemass and the rest: mj_setConst, on a
// scratch mjData since it overwrites the state).
void merge_payload(mjModel* m, int b, const model::Payload& p) {
  const double m0 = m->body_mass[b], mass = m0 + p.mass;
  const Eigen::Vector3d c0(m->body_ipos + 3 * b), c = (m0 * c0 + p.mass * p.com) / mass;
  const mjtNum* q = m->body_iquat + 4 * b;
  const Eigen::Matrix3d R0 = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
  const Eigen::Vector3d d0(m->body_inertia + 3 * b);
  auto shift = [](double mk, const Eigen::Vector3d& r) {  // parallel axis: m (|r|^2 1 - r r^T)
    return Eigen::Matrix3d(mk *
                           (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose()));
  };
  const Eigen::Matrix3d I = R0 * d0.asDiagonal() * R0.transpose() + shift(m0, c0 - c) + p.inertia +
                            shift(p.mass, p.com - c);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
  Eigen::Matrix3d R = eig.eigenvectors();
  if (R.determinant() < 0) R.col(2) = -R.col(2);  // a rotation, not a reflection
  const Eigen::Quaterniond qn(R);
  m->body_mass[b] = mass;
  for (int k = 0; k < 3; ++k)
    m->body_ipos[3 * b + k] = c(k), m->body_inertia[3 * b + k] = eig.eigenvalues()(k);
  m->body_iquat[4 * b] = qn.w(), m->body_iquat[4 * b + 1] = qn.x();
  m->body_iquat[4 * b + 2] = qn.y(), m->body_iquat[4 * b + 3] = qn.z();
  mjData* scratch = mj_makeData(m);
  mj_setConst(m, scratch);
  mj_deleteData(scratch);
}

// The rigid body of each joint's body of `m`, in the body frame: mass, centre of mass
// (body_ipos) and inertia about it (R diag(body_inertia) R^T, R from body_iquat).
std::vector<model::Payload> joint_bodies(const mjModel* m) {
  std::vector<model::Payload> out;
  for (int j = 0; j < m->njnt; ++j) {
    const int b = m->jnt_bodyid[j];
    const mjtNum* q = m->body_iquat + 4 * b;
    const Eigen::Matrix3d R = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
    model::Payload body;
    body.mass = m->body_mass[b];
    body.com = Eigen::Vector3d(m->body_ipos + 3 * b);
    body.inertia = R * Eigen::Vector3d(m->body_inertia + 3 * b).asDiagonal() * R.transpose();
    body.link = j;
    out.push_back(body);
  }
  return out;
}

// The bodies of `m` in the robot's theta; nullopt when the robot's type takes no bodies or they do
// not fit it (a body off a planar link's axis): the parameter error is then not reported.
std::optional<ParamVec> theta_of(const model::Manipulator& robot, const mjModel* m) {
  try {
    if (const auto arm = robot.with_link_bodies(joint_bodies(m))) return arm->theta();
  } catch (const InputError&) {}
  return std::nullopt;
}

int warning_count(const mjData* d) {
  int total = 0;
  for (int i = 0; i < mjNWARNING; ++i) total += d->warning[i].number;
  return total;
}

}  // namespace

void MujocoPlant::ModelDeleter::operator()(mjModel_* m) const { mj_deleteModel(m); }

MujocoPlant::MujocoPlant(const std::string& file, const std::vector<std::string>& joint_names,
                         double timestep, int substeps, PlantEffects effects,
                         const std::string& where, std::optional<model::Payload> payload,
                         double t_attach, const model::Manipulator* robot)
    : Plant(std::move(effects)), t_attach_(t_attach), names_(joint_names), substeps_(substeps) {
  install_warning_hook();
  install_passive_hook();
  if (!std::filesystem::is_regular_file(file))
    throw InputError(where, fmt::format("model file '{}' not found", file));
  char error[1000] = "";
  model_.reset(mj_loadXML(file.c_str(), nullptr, error, sizeof(error)));
  if (!model_) throw InputError(where, fmt::format("MuJoCo cannot load '{}': {}", file, error));
  check_joints(file, where);
  model_->opt.timestep = timestep;
  model_->opt.integrator = mjINT_RK4;
  if (payload) {
    const int link = payload->link < 0 ? dof() - 1 : payload->link;
    loaded_.reset(mj_copyModel(nullptr, model_.get()));
    merge_payload(loaded_.get(), loaded_->jnt_bodyid[link], *payload);
  }
  if (robot) theta_ = theta_of(*robot, loaded_ ? loaded_.get() : model_.get());
}

void MujocoPlant::check_joints(const std::string& file, const std::string& where) {
  const mjModel* m = model_.get();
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
}

MujocoPlant::~MujocoPlant() = default;

std::unique_ptr<PlantData> MujocoPlant::make_data() const {
  auto d = std::make_unique<MujocoData>();
  d->m = model_.get();
  d->loaded = loaded_.get();
  d->d = mj_makeData(d->m);
  d->q = d->qdot = d->tau_ext = d->dist = d->qvel = d->friction = Vec::Zero(dof());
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
  effects_.friction.evaluate(t0, d.qdot, d.tau_ext);
}

std::string MujocoPlant::step(double t, double h, const Vec& tau, PlantData& base) const {
  auto& d = static_cast<MujocoData&>(base);
  const int n = dof();
  const double dt = h / substeps_;
  const bool friction = !effects_.friction.empty();
  for (int j = 0; j < substeps_; ++j) {
    const double ts = t + j * dt;
    effects_.disturbance.evaluate(ts, d.dist);
    for (int i = 0; i < n; ++i) d.d->qfrc_applied[dof_adr_[i]] = tau(i) + d.dist(i);
    if (friction) friction_context = {&effects_.friction, &dof_adr_, &d, ts};
    mj_step(d.loaded && ts >= t_attach_ ? d.loaded : d.m, d.d);
    friction_context = {};
    d.rhs_evals += 4;  // RK4: four evaluations of the dynamics per step
    if (warning_count(d.d) != d.warnings_seen)
      return "MuJoCo: " + (last_warning.empty() ? std::string("warning") : last_warning);
  }
  for (int i = 0; i < n; ++i) {
    d.q(i) = d.d->qpos[qpos_adr_[i]];
    d.qdot(i) = d.d->qvel[dof_adr_[i]];  // MuJoCo's own joint velocity (the log's qdot)
  }
  effects_.disturbance.evaluate(t + h, d.tau_ext);
  effects_.friction.evaluate(t + h, d.qdot, d.tau_ext);
  return {};
}

}  // namespace armctl::simulation

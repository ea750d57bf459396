#include "armctl/model/urdf_loader.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <urdf_parser/urdf_parser.h>
#include <Eigen/Geometry>

#include "armctl/error.hpp"
#include "armctl/model/physical_validity.hpp"

namespace armctl::model {
namespace {

struct Pose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Pose operator*(const Pose& b) const { return {R * b.R, p + R * b.p}; }
};

Pose pose_of(const urdf::Pose& u) {
  Pose t;
  t.R =
      Eigen::Quaterniond(u.rotation.w, u.rotation.x, u.rotation.y, u.rotation.z).toRotationMatrix();
  t.p = Eigen::Vector3d(u.position.x, u.position.y, u.position.z);
  return t;
}

// pi of link `l` expressed in a frame where the link frame sits at `T` (zero if no inertial).
Vector10d inertial_of(const urdf::Link& l, const Pose& T) {
  if (!l.inertial) return Vector10d::Zero();
  const urdf::Inertial& in = *l.inertial;
  const Pose Ti = T * pose_of(in.origin);
  Eigen::Matrix3d Ic;
  Ic << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  return inertial_parameters(in.mass, Ti.p, Ti.R * Ic * Ti.R.transpose());
}

class ChainBuilder {
 public:
  ChainBuilder(const urdf::ModelInterface& m, std::string label, const UrdfOptions& o)
      : m_(m), label_(std::move(label)), o_(o) {}

  ChainDescription build() {
    const std::string base = o_.base.empty() ? m_.getRoot()->name : o_.base;
    const auto base_link = link(base, "robot.base");
    const std::string tip = o_.tip.empty() ? single_leaf(*base_link) : o_.tip;
    link(tip, "robot.tip");
    const auto path = path_between(base, tip);
    c_.source = label_;
    c_.base_link = base;
    c_.tip_link = tip;
    c_.gravity = o_.gravity;
    c_.extra.coulomb_eps = o_.coulomb_eps;
    Pose T;  // the current link frame in the frame of the last moving link (or the base)
    Vector10d* body = nullptr;
    for (const urdf::Joint* j : path) {
      const Pose X = T * pose_of(j->parent_to_joint_origin_transform);
      const auto child = link(j->child_link_name, "");
      if (j->type == urdf::Joint::FIXED) {
        T = X;
        if (body) *body += lump(*child, T, path);
        continue;
      }
      add_joint(*j, X);
      T = Pose{};
      c_.pi.push_back(lump(*child, T, path));
      body = &c_.pi.back();
    }
    check_links();
    if (o_.armature.size() > 0) set_armature(c_, o_.armature, "armature");
    return c_;
  }

 private:
  urdf::LinkConstSharedPtr link(const std::string& name, const std::string& key) const {
    const auto l = m_.getLink(name);
    if (!l)
      throw InputError(label_ + (key.empty() ? "" : ": " + key), "no link named '" + name + "'");
    return l;
  }

  // The one leaf below `l`; a branching tree needs robot.tip.
  std::string single_leaf(const urdf::Link& l) const {
    if (l.child_links.empty()) return l.name;
    if (l.child_links.size() > 1) {
      std::string names;
      for (const auto& c : l.child_links) names += (names.empty() ? "" : ", ") + c->name;
      throw InputError(label_,
                       fmt::format("link '{}' branches into {}: the chain is not serial; give "
                                   "robot.tip (and robot.base) to choose one path",
                                   l.name, names));
    }
    return single_leaf(*l.child_links[0]);
  }

  std::vector<const urdf::Joint*> path_between(const std::string& base,
                                               const std::string& tip) const {
    std::vector<const urdf::Joint*> path;
    for (auto l = m_.getLink(tip); l->name != base;) {
      if (!l->parent_joint)
        throw InputError(label_ + ": robot.tip",
                         fmt::format("link '{}' is not below the base link '{}'", tip, base));
      path.insert(path.begin(), l->parent_joint.get());
      l = m_.getLink(l->parent_joint->parent_link_name);
    }
    return path;
  }

  // `l`'s inertia and that of every link fixed to it off the path (frames relative to T).
  Vector10d lump(const urdf::Link& l, const Pose& T, const std::vector<const urdf::Joint*>& path) {
    Vector10d pi = inertial_of(l, T);
    for (const auto& cj : l.child_joints) {
      if (std::find(path.begin(), path.end(), cj.get()) != path.end()) continue;
      const auto child = link(cj->child_link_name, "");
      if (cj->type != urdf::Joint::FIXED)
        throw InputError(label_,
                         fmt::format("link '{}' carries a moving joint '{}' off the chain to "
                                     "'{}': only serial chains are supported",
                                     l.name, cj->name, child->name));
      pi += lump(*child, T * pose_of(cj->parent_to_joint_origin_transform), path);
    }
    return pi;
  }

  void add_joint(const urdf::Joint& j, const Pose& X) {
    ChainJoint cj;
    cj.name = j.name;
    cj.link = j.child_link_name;
    const std::string where = fmt::format("{}: joint '{}'", label_, j.name);
    if (j.type == urdf::Joint::PRISMATIC)
      cj.kind = JointKind::prismatic;
    else if (j.type != urdf::Joint::REVOLUTE && j.type != urdf::Joint::CONTINUOUS)
      throw InputError(where,
                       "only revolute, continuous, prismatic and fixed joints are supported");
    cj.R0 = X.R;
    cj.p0 = X.p;
    const Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
    if (!(axis.norm() > 1e-12)) throw InputError(where, "the joint axis is zero");
    cj.axis = axis.normalized();
    if (j.limits) {
      if (j.type != urdf::Joint::CONTINUOUS) cj.lower = j.limits->lower, cj.upper = j.limits->upper;
      cj.effort = j.limits->effort;
      cj.velocity = j.limits->velocity;
      if (cj.limited() && !(cj.lower < cj.upper))
        throw InputError(
            where, fmt::format("lower limit {} is not below upper limit {}", cj.lower, cj.upper));
    }
    if (j.dynamics) {
      cj.damping = j.dynamics->damping;
      cj.friction = j.dynamics->friction;
      if (cj.damping < 0 || cj.friction < 0)
        throw InputError(where, "damping and friction must be non-negative");
    }
    c_.extra.viscous |= cj.damping > 0;
    c_.extra.coulomb |= cj.friction > 0;
    c_.joints.push_back(cj);
  }

  void check_links() const {
    for (int i = 0; i < c_.dof(); ++i) {
      const std::string& name = c_.joints[i].link;
      const auto l = m_.getLink(name);
      if (c_.pi[i](0) == 0 && !l->inertial)
        throw InputError(
            fmt::format("{}: link '{}'", label_, name),
            fmt::format("moved by joint '{}' but has no <inertial> (nor any link fixed to it)",
                        c_.joints[i].name));
      if (!o_.validity_gate) continue;
      if (auto why = physical_violation(c_.pi[i]))
        throw InputError(fmt::format("{}: link '{}'", label_, name),
                         "not a rigid body (links fixed to it included): " + *why);
    }
  }

  const urdf::ModelInterface& m_;
  std::string label_;
  UrdfOptions o_;
  ChainDescription c_;
};

}  // namespace

ChainDescription parse_urdf(const std::string& xml, const std::string& label,
                            const UrdfOptions& o) {
  if (xml.find('<') == std::string::npos) throw InputError(label, "not an XML document");
  const urdf::ModelInterfaceSharedPtr m = urdf::parseURDF(xml);
  if (!m) throw InputError(label, "not a valid URDF (the parser's reason is printed above)");
  return ChainBuilder(*m, label, o).build();
}

ChainDescription load_urdf(const std::string& path, const UrdfOptions& o) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open the URDF file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_urdf(text.str(), path, o);
}

}  // namespace armctl::model

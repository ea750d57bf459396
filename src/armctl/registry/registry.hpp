#pragma once
/// @file
/// The one registry of the types a scenario can name: robots, trajectories, controllers (and, in
/// tuning/constraints.hpp, the tuning constraints, through the same Registry template). Each entry
/// is a name, a one-line description, its keys (KeySpec: unit, default, meaning) and a factory
/// from a typed ParameterSet. The built-in types are registered in registry/builtin.cpp, one line
/// each; a library user or a test adds one with robots().add(...), controllers().add(...), ...
///
/// @code
///   registry::ControllerType t{"my_law", "what it is", {registry::list("k", registry::Size::per_joint,
///                              registry::Sign::positive, "N m", "gain")},
///                              [](const registry::ParameterSet& p, const registry::ControllerContext& c) {
///                                return std::make_shared<MyLaw>(c.model, c.desired, p.list("k"), c.tau_max); }};
///   registry::controllers().add(t);
/// @endcode
///
/// Thread safety: add entries before any scenario is read (at start-up); reading the tables and
/// building objects may then go on from any number of threads.
///
/// Factories throw InputError (naming the key) for values they reject.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "armctl/control/controller.hpp"
#include "armctl/model/manipulator.hpp"
#include "armctl/registry/parameters.hpp"
#include "armctl/trajectory/trajectory.hpp"

namespace armctl::registry {

/// One type: its name, description, keys and factory.
template <typename Factory>
struct Entry {
  std::string name;           ///< as a scenario names it, e.g. "cosine"
  std::string description;    ///< one line
  std::vector<KeySpec> keys;  ///< in reading order
  Factory build;              ///< makes the object from the checked keys
};

/// Name -> entry, in registration order. find() throws InputError (naming `where`) with a
/// did-you-mean for an unknown name.
template <typename E>
class Registry {
 public:
  /// `what` names the table in messages, e.g. "robot type".
  explicit Registry(std::string what) : what_(std::move(what)) {}
  void add(E entry);                            ///< replaces an entry of the same name
  const E* get(const std::string& name) const;  ///< The entry, or nullptr.
  /// The entry. @throws InputError naming `where`, with a did-you-mean, for an unknown name
  const E& find(const std::string& name, const std::string& where) const;
  std::vector<std::string> names() const;                     ///< In registration order.
  const std::vector<E>& entries() const { return entries_; }  ///< In registration order.

 private:
  std::string what_;  ///< "robot type", ...
  std::vector<E> entries_;
};

/// Makes a robot from its checked keys.
using RobotFactory = std::function<std::shared_ptr<const model::Manipulator>(const ParameterSet&)>;
/// Makes a trajectory of `dof` joints from its checked keys.
using TrajectoryFactory =
    std::function<std::shared_ptr<const trajectory::Trajectory>(const ParameterSet&, int dof)>;

/// What a controller is built on besides its own keys.
struct ControllerContext {
  std::shared_ptr<const model::Manipulator> model;        ///< the controller's model of the arm
  std::shared_ptr<const trajectory::Trajectory> desired;  ///< the desired trajectory
  Vec tau_max;                                            ///< N m, torque limit per joint
};
/// Makes a controller from its checked keys and the context.
using ControllerFactory = std::function<std::shared_ptr<const control::Controller>(
    const ParameterSet&, const ControllerContext&)>;

using RobotType = Entry<RobotFactory>;            ///< keys: sizes fixed (the type fixes the joints)
using TrajectoryType = Entry<TrajectoryFactory>;  ///< per_joint sizes: the robot's joints
using ControllerType = Entry<ControllerFactory>;  ///< per_joint / per_parameter: the robot's

Registry<RobotType>& robots();             ///< The robot types (built-in ones registered).
Registry<TrajectoryType>& trajectories();  ///< The trajectory types.
Registry<ControllerType>& controllers();   ///< The controller types.

/// Builds from a ParameterSet made in C++ (defaults filled in, checked against the keys).
/// @throws InputError for an unknown type or a key that is missing, mis-sized or out of range
std::shared_ptr<const model::Manipulator> build_robot(const std::string& type,
                                                      const ParameterSet& p);
/// The same for a trajectory of `dof` joints.
std::shared_ptr<const trajectory::Trajectory> build_trajectory(const std::string& type,
                                                               const ParameterSet& p, int dof);
/// The same for `arm`'s joints, checked as the scenario reader checks it.
/// @throws InputError also for a desired trajectory that leaves the arm's position limits
///         (Trajectory::check_position_limits), naming the key
std::shared_ptr<const trajectory::Trajectory> build_trajectory(const std::string& type,
                                                               const ParameterSet& p,
                                                               const model::Manipulator& arm);
/// The same for a controller on `ctx`.
std::shared_ptr<const control::Controller> build_controller(const std::string& type,
                                                            const ParameterSet& p,
                                                            const ControllerContext& ctx);

/// Every type and its keys as text (armctl --help, docs).
std::string describe_types();
/// One type's keys, one line each: name, size, unit, default, meaning (armctl describe).
std::string describe_keys(const std::vector<KeySpec>& keys);

}  // namespace armctl::registry

#include "armctl/registry/registry_impl.hpp"

#pragma once
// An n-link rigid arm, eq. (1):  M(q) q'' + Vm(q,q') q' + G(q) + Fd q' = tau,
// linear in its parameters (Property 2):  ... = Y(q,q',q'') theta.
#include <string>
#include <vector>

#include "armctl/types.hpp"

namespace armctl::model {

class Manipulator {
 public:
  virtual ~Manipulator() = default;

  virtual std::string type() const = 0;
  virtual int dof() const = 0;
  virtual int num_params() const = 0;
  virtual std::vector<std::string> param_names() const = 0;

  virtual Mat M(const Vec& q) const = 0;                       // inertia, Property 1
  virtual Mat Vm(const Vec& q, const Vec& qdot) const = 0;     // centripetal-Coriolis, Property 3
  virtual Vec G(const Vec& q) const = 0;                       // gravity
  virtual const Vec& Fd() const = 0;                           // diagonal of viscous friction
  virtual const ParamVec& theta() const = 0;                   // true parameters
  // Y(q,q',q'') theta = M q'' + Vm q' + G + Fd q'                (Property 2)
  virtual Regressor Y(const Vec& q, const Vec& qdot, const Vec& qddot) const = 0;
  // d/dt Y(q(t),q'(t),q''(t)) given q'''; the update law (13) needs Yd'.
  virtual Regressor Y_dot(const Vec& q, const Vec& qdot, const Vec& qddot,
                          const Vec& qdddot) const = 0;

  // Both at once (the controller needs both each step); arms may share the trigonometry.
  virtual void Y_and_Y_dot(const Vec& q, const Vec& qdot, const Vec& qddot, const Vec& qdddot,
                           Regressor& Y_out, Regressor& Y_dot_out) const;

  // q'' = M^-1 (tau - Vm q' - G - Fd q'); arms may override with a closed form.
  virtual Vec forward_dynamics(const Vec& q, const Vec& qdot, const Vec& tau) const;
  // tau = M q'' + Vm q' + G + Fd q'
  Vec inverse_dynamics(const Vec& q, const Vec& qdot, const Vec& qddot) const;
  // Kinetic energy 1/2 q'^T M q' and potential energy (up to a constant) for energy checks.
  double kinetic_energy(const Vec& q, const Vec& qdot) const;
  virtual double potential_energy(const Vec& q) const = 0;

  // sup over q of |G_i(q)| per joint, the precondition of (16). The default samples a grid on
  // the torus (a lower estimate of the supremum); arms with a closed form override it.
  virtual Vec gravity_bound() const;
};

}  // namespace armctl::model

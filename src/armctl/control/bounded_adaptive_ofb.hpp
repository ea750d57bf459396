#pragma once
/// @file
/// The paper's controller: bounded-torque adaptive output-feedback tracking (Aboud, Sections 3-4).
///
///   e        = qd - q
///   tau      = Yd theta_hat + Kv tanh(vartheta) + Kp tanh(sigma e)                       (10)
///   x'       = -A tanh(vartheta),  x(0) = -B e(0)        (11, sign corrected: docs/paper-notes.md)
///   vartheta = x + B e                                                                   (12)
///   theta_hat = theta_hat(0) + Gamma [ Yd^T e + z ],  z(0) = -Yd(0)^T e(0)               (13)
///   z'       = -Yd'^T e + xi Yd^T ( tanh(sigma e) - tanh(vartheta) )     closed_loop (15, 28)
///   z'       = -Yd'^T e + xi Yd^T   tanh(sigma e)                        printed (13)
/// with Yd = Y(qd, qd', qd''). Integrating (13) by parts keeps it free of velocity:
/// d/dt theta_hat = Gamma [ Yd^T e' + xi Yd^T (...) ].  Internal state s = [x; z].
#include <memory>

#include "armctl/control/projection.hpp"
#include "armctl/control/tracking_controller.hpp"
#include "armctl/model/manipulator.hpp"
#include "armctl/trajectory/trajectory.hpp"

namespace armctl::control {

/// Which z' of the update law (13) the controller integrates.
enum class UpdateLaw {
  closed_loop,  ///< with the tanh(vartheta) term the closed-loop analysis uses ((15), (28))
  printed       ///< the law as printed in (13), without it
};

/// The gains of (10)-(13); the per-joint vectors hold the diagonals.
struct BoundedAdaptiveOFBGains {
  Vec Kp;               ///< N m, position term Kp tanh(sigma e) of (10), > 0
  Vec Kv;               ///< N m, filter term Kv tanh(vartheta) of (10), > 0
  Vec A;                ///< 1/s, filter pole x' = -A tanh(vartheta) (11), > 0
  Vec B;                ///< 1/rad, filter input vartheta = x + B e (12), > 0
  ParamVec Gamma;       ///< diagonal of the adaptation gain, one entry per parameter
  double sigma = 6620;  ///< 1/rad, slope of the position term tanh(sigma e) (10)
  double xi = 0.04;     ///< rad/s, update-law coupling (13), xi_min < xi < xi_max (19)
  UpdateLaw update_law = UpdateLaw::closed_loop;  ///< which z' of (13) is integrated
  ParamVec theta_hat0;                            ///< theta_hat(0)
  ParameterBox projection;  ///< none unless the scenario gives a box (docs/controllers.md)
};

/// The paper's controller (10)-(13) on a model arm: a const law, its state [x; z] held by the
/// caller (Controller::update or the simulator). Logged signals: theta_hat (13), vartheta (12).
/// Thread safety: const; one object may serve any number of runs at once.
class BoundedAdaptiveOFB final : public TrackingController {
 public:
  /// @param model    the controller's model of the arm (its regressor Y and gravity)
  /// @param desired  the trajectory qd to track, of the model's dof
  /// @param gains    the gains of (10)-(13)
  /// @param tau_max  N m, per-joint torque bound of the saturation (16)
  /// @throws std::invalid_argument when the trajectory's dof, tau_max or a per-joint gain has
  ///         not the model's dof entries, or a per-parameter vector (Gamma, theta_hat0) not its
  ///         num_params() entries. Gain values are taken as given (a scenario's are checked for
  ///         sign when it is read, registry/).
  BoundedAdaptiveOFB(std::shared_ptr<const model::Manipulator> model,
                     std::shared_ptr<const trajectory::Trajectory> desired,
                     BoundedAdaptiveOFBGains gains, Vec tau_max);

  std::string type() const override { return "bounded_adaptive_ofb"; }
  int state_size() const override { return n_ + r_; }
  std::vector<Channel> channels() const override;
  /// vartheta (12): linearised, vartheta' = -A vartheta + B e', so (A/B) vartheta = A/(s+A) e'.
  std::optional<VelocitySurrogate> velocity_surrogate() const override;

  void initial_state(double t0, const Vec& q0, StateVec& s) const override;
  using Controller::law;  // the convenience forms without a workspace
  using Controller::signals;
  void law(double t, const Vec& q, const Vec& qdot, const StateVec& s, model::ManipulatorData& md,
           Vec& tau_cmd, StateVec& s_dot) const override;
  void signals(double t, const Vec& q, const StateVec& s, model::ManipulatorData& md,
               SignalVec& out) const override;
  void law_and_signals(double t, const Vec& q, const Vec& qdot, const StateVec& s,
                       model::ManipulatorData& md, Vec& tau_cmd, StateVec& s_dot,
                       SignalVec& out) const override;

  /// (18) gain part, and (17)-(19) with Section 5's constants
  /// (bounded_adaptive_ofb_admissibility.cpp).
  std::vector<Condition> gain_conditions(const Vec& tau_max) const override;
  bool admissibility(const AdmissibilityContext& ctx, AdmissibilityResult& out) const override;

  /// The gains it was built with.
  const BoundedAdaptiveOFBGains& gains() const { return gains_; }

 protected:
  /// On the fixed-size path (law_fixed_2x5), the whole sample in one pass: the forward step of
  /// the state, the law on fixed arrays, the saturation (16), and qd(t), qd'(t) left in d; the
  /// same bits as Controller::sample(). Otherwise Controller::sample().
  void sample(double t, const Vec& q, const Vec* qdot, ControllerData& d,
              SignalVec* signals) const override;

 private:
  template <int N, int R>
  void law_sized(double t, const Vec& q, const StateVec& s, model::ManipulatorData& md,
                 Vec& tau_cmd, StateVec& s_dot, SignalVec* out) const;
  // Two joints, 5 parameters, and an arm and trajectory with fixed-array evaluators
  // (Manipulator::two_link_regressor, Trajectory::cosine_form; the paper's arm and trajectory),
  // both inline: no virtual call, no dynamic sizes, the same bits as law_sized<2, 5>.
  // `desired` receives qd(t) and its first three derivatives, the state the law used.
  void law_fixed_2x5(double t, const Vec& q, const StateVec& s, Vec& tau_cmd, StateVec& s_dot,
                     SignalVec* out, double (&desired)[4][2]) const;
  // (10)-(15) from e's desired position qd and the regressors Yd, Yd' (read as Y(i, j)). Boxed:
  // the projection box is consulted (clamp, rate); false only when none is set (the same bits).
  template <int N, int R, bool Boxed, class Y>
  void law_core(const double* qd, const Y& Yd, const Y& Yd_dot, const Vec& q, const StateVec& s,
                Vec& tau_cmd, StateVec& s_dot, SignalVec* out) const;
  // The logged signals at (q, s) from the desired position qd at their time and the regressor
  // Yd = Y(qd, qd', qd'') there (what signals() computes after evaluating both).
  void signals_at(const Vec& qd, const Regressor& Yd, const Vec& q, const StateVec& s,
                  SignalVec& out) const;

  BoundedAdaptiveOFBGains gains_;
  const model::TwoLinkRegressor* regressor_2x5_ = nullptr;  // model_'s, when it has one
  const trajectory::CosineForm* cosine_ = nullptr;          // desired_'s, when it has one
  bool fixed_2x5_ = false;                                  // law_fixed_2x5 applies
};

}  // namespace armctl::control

#include "armctl/model/two_link_planar.hpp"

#include <cmath>

#include <fmt/format.h>

#include "armctl/error.hpp"

namespace armctl::model {

TwoLinkPlanar::TwoLinkPlanar(const TwoLinkParams& p) : p_(p), regressor_{p.g} {
  theta_.resize(num_params());
  theta_(0) = p.m2 * p.lc2 * p.lc2 + p.I2;                       // theta1
  theta_(1) = p.m2 * p.lc2 * p.l1;                               // theta2
  theta_(2) = p.m1 * p.lc1 * p.lc1 + p.m2 * p.l1 * p.l1 + p.I1;  // theta3
  theta_(3) = p.m1 * p.lc1 + p.m2 * p.l1;                        // theta4
  theta_(4) = p.m2 * p.lc2;                                      // theta5
  if (p.friction_in_regressor) {
    theta_(5) = p.fd1;
    theta_(6) = p.fd2;
  }
  Fd_.resize(2);
  Fd_ << p.fd1, p.fd2;
  dynamics_ = {{theta_(0), theta_(1), theta_(2), theta_(3), theta_(4)}, p.g, {p.fd1, p.fd2}};
}

std::vector<std::string> TwoLinkPlanar::param_names() const {
  std::vector<std::string> names = {"m2 lc2^2 + I2", "m2 lc2 l1", "m1 lc1^2 + m2 l1^2 + I1",
                                    "m1 lc1 + m2 l1", "m2 lc2"};
  if (p_.friction_in_regressor) {
    names.emplace_back("fd1");
    names.emplace_back("fd2");
  }
  return names;
}

// eq. (26) in theta form, with the misprints of docs/model.md corrected.
void TwoLinkPlanar::M(const Vec& q, ManipulatorData&, Mat& Mq) const {
  const double c2 = std::cos(q(1));
  Mq.resize(2, 2);
  Mq(0, 0) = theta_(0) + theta_(2) + 2.0 * theta_(1) * c2;  // m_aa
  Mq(0, 1) = theta_(0) + theta_(1) * c2;                    // m_au
  Mq(1, 0) = Mq(0, 1);                                      // m_ua
  Mq(1, 1) = theta_(0);                                     // m_uu
}

void TwoLinkPlanar::Vm(const Vec& q, const Vec& qdot, ManipulatorData&, Mat& V) const {
  const double h = -theta_(1) * std::sin(q(1));
  V.resize(2, 2);
  V(0, 0) = h * qdot(1);
  V(0, 1) = h * (qdot(0) + qdot(1));
  V(1, 0) = -h * qdot(0);
  V(1, 1) = 0.0;
}

void TwoLinkPlanar::G(const Vec& q, ManipulatorData&, Vec& g) const {
  const double c1 = std::cos(q(0));
  const double c12 = std::cos(q(0) + q(1));
  g.resize(2);
  g(0) = theta_(3) * p_.g * c1 + theta_(4) * p_.g * c12;  // G_a
  g(1) = theta_(4) * p_.g * c12;                          // G_u
}

Vec TwoLinkPlanar::compute_gravity_bound() const {
  Vec b(2);
  b << p_.g * (theta_(3) + theta_(4)), p_.g * theta_(4);
  return b;
}

double TwoLinkPlanar::potential_energy(const Vec& q) const {
  // Heights of the centres of mass above the base, angles from the horizontal.
  return p_.g * (theta_(3) * std::sin(q(0)) + theta_(4) * std::sin(q(0) + q(1)));
}

void TwoLinkPlanar::Y(const Vec& q, const Vec& qdot, const Vec& qddot, ManipulatorData&,
                      Regressor& y) const {
  y.setZero(2, num_params());
  regressor_.fill_Y(Trig(q), qdot, qddot, y);
  if (p_.friction_in_regressor) y(0, 5) = qdot(0), y(1, 6) = qdot(1);
}

void TwoLinkPlanar::Y_dot(const Vec& q, const Vec& qdot, const Vec& qddot, const Vec& qdddot,
                          ManipulatorData&, Regressor& y) const {
  y.setZero(2, num_params());
  regressor_.fill_Y_dot(Trig(q), qdot, qddot, qdddot, y);
  if (p_.friction_in_regressor) y(0, 5) = qddot(0), y(1, 6) = qddot(1);
}

void TwoLinkPlanar::Y_sl(const Vec& q, const Vec& qdot, const Vec& qr_dot, const Vec& qr_ddot,
                         ManipulatorData&, Regressor& y) const {
  const Trig tr(q);
  const double s2 = tr.s2, c2 = tr.c2;
  y.setZero(2, num_params());
  // Vm(q,qdot) qr_dot = theta2 sin(q2) [ -(qdot2 qr_dot1 + (qdot1 + qdot2) qr_dot2),  qdot1 qr_dot1 ]
  y(0, 0) = qr_ddot(0) + qr_ddot(1);
  y(0, 1) = (2.0 * qr_ddot(0) + qr_ddot(1)) * c2 -
            (qdot(1) * qr_dot(0) + (qdot(0) + qdot(1)) * qr_dot(1)) * s2;
  y(0, 2) = qr_ddot(0);
  y(0, 3) = p_.g * tr.c1;
  y(0, 4) = p_.g * tr.c12;
  y(1, 0) = qr_ddot(0) + qr_ddot(1);
  y(1, 1) = qr_ddot(0) * c2 + qdot(0) * qr_dot(0) * s2;
  y(1, 4) = p_.g * tr.c12;
  if (p_.friction_in_regressor) {
    y(0, 5) = qr_dot(0);
    y(1, 6) = qr_dot(1);
  }
}

void TwoLinkPlanar::Y_and_Y_dot(const Vec& q, const Vec& qdot, const Vec& qddot, const Vec& qdddot,
                                ManipulatorData&, Regressor& Y_out, Regressor& Y_dot_out) const {
  const Trig tr(q);
  Y_out.setZero(2, num_params());
  Y_dot_out.setZero(2, num_params());
  regressor_.fill_Y(tr, qdot, qddot, Y_out);
  regressor_.fill_Y_dot(tr, qdot, qddot, qdddot, Y_dot_out);
  if (p_.friction_in_regressor) {
    Y_out(0, 5) = qdot(0), Y_out(1, 6) = qdot(1);
    Y_dot_out(0, 5) = qddot(0), Y_dot_out(1, 6) = qddot(1);
  }
}

void TwoLinkPlanar::forward_dynamics(const Vec& q, const Vec& qdot, const Vec& tau,
                                     ManipulatorData& d, Vec& qddot) const {
  qddot.resize(2);
  forward_dynamics_arrays(q.data(), qdot.data(), tau.data(), d, qddot.data());
}

void TwoLinkPlanar::forward_dynamics_arrays(const double* q, const double* qdot, const double* tau,
                                            ManipulatorData&, double* qddot) const {
  dynamics_.qddot(q, qdot, tau, qddot);
}

}  // namespace armctl::model

namespace armctl::model {

std::vector<Manipulator::PhysicalParameter> TwoLinkPlanar::physical_parameters() const {
  // Robust tuning perturbs the mass distribution by default: masses, centres of mass, inertias.
  return {{"m1", p_.m1, "kg", true},
          {"m2", p_.m2, "kg", true},
          {"l1", p_.l1, "m"},
          {"l2", p_.l2, "m"},
          {"lc1", p_.lc1, "m", true},
          {"lc2", p_.lc2, "m", true},
          {"I1", p_.I1, "kg m^2", true},
          {"I2", p_.I2, "kg m^2", true},
          {"g", p_.g, "m/s^2"},
          {"fd1", p_.fd1, "N m s/rad"},
          {"fd2", p_.fd2, "N m s/rad"}};
}

std::shared_ptr<const Manipulator> TwoLinkPlanar::with_physical_parameters(
    const std::vector<double>& v) const {
  const auto names = physical_parameters();
  if (v.size() != names.size())
    throw InputError("", fmt::format("two_link_planar: {} physical parameters expected, got {}",
                                     names.size(), v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) {
    const bool positive = i < 2 || i == 6 || i == 7;  // masses and inertias
    if (!std::isfinite(v[i]) || v[i] < 0 || (positive && v[i] == 0))
      throw InputError("", fmt::format("two_link_planar: {} = {} is not {}", names[i].name, v[i],
                                       positive ? "positive" : "non-negative"));
  }
  TwoLinkParams p = p_;
  p.m1 = v[0], p.m2 = v[1], p.l1 = v[2], p.l2 = v[3], p.lc1 = v[4], p.lc2 = v[5];
  p.I1 = v[6], p.I2 = v[7], p.g = v[8], p.fd1 = v[9], p.fd2 = v[10];
  return std::make_shared<TwoLinkPlanar>(p);
}

}  // namespace armctl::model

namespace armctl::model {

namespace {

// A rigid body of mass mp at distance c along the link merged into (m, lc, I): the combined mass,
// centre of mass and in-plane moment about it (parallel-axis theorem).
void merge(double& m, double& lc, double& I, double mp, double c, double Ip) {
  const double m_new = m + mp;
  const double lc_new = lc + mp * (c - lc) / m_new;
  I = I + m * (lc - lc_new) * (lc - lc_new) + Ip + mp * (c - lc_new) * (c - lc_new);
  m = m_new;
  lc = lc_new;
}

}  // namespace

std::shared_ptr<const Manipulator> TwoLinkPlanar::with_payload(const Payload& pl) const {
  const int link = pl.link < 0 ? 1 : pl.link;
  if (link > 1)
    throw InputError("", fmt::format("two_link_planar: payload link {} does not exist (0 or 1, "
                                     "-1 = the last)",
                                     pl.link));
  if (!std::isfinite(pl.mass) || pl.mass < 0)
    throw InputError("", fmt::format("two_link_planar: payload mass {} kg is not a non-negative "
                                     "number",
                                     pl.mass));
  if (!pl.com.allFinite() || !pl.inertia.allFinite())
    throw InputError("", "two_link_planar: payload com and inertia must be finite");
  if (pl.com.y() != 0.0 || pl.com.z() != 0.0)
    throw InputError("", fmt::format("two_link_planar: payload com = ({:g}, {:g}, {:g}) m is off "
                                     "the link's axis; this planar model keeps every centre of "
                                     "mass on its link's x axis (com y and z must be 0)",
                                     pl.com.x(), pl.com.y(), pl.com.z()));
  const double Ip = pl.inertia(1, 1);
  if (Ip < 0)
    throw InputError("", fmt::format("two_link_planar: payload in-plane inertia (y y) = {:g} "
                                     "kg m^2 is negative",
                                     Ip));
  TwoLinkParams p = p_;
  if (link == 0)
    merge(p.m1, p.lc1, p.I1, pl.mass, pl.com.x(), Ip);
  else
    merge(p.m2, p.lc2, p.I2, pl.mass, pl.com.x(), Ip);
  return std::make_shared<TwoLinkPlanar>(p);
}

std::shared_ptr<const Manipulator> TwoLinkPlanar::with_link_bodies(
    const std::vector<Payload>& b) const {
  if (b.size() != 2)
    throw InputError("", fmt::format("two_link_planar: 2 link bodies expected, got {}", b.size()));
  for (std::size_t k = 0; k < 2; ++k)
    if (std::abs(b[k].com.y()) > 1e-12 || std::abs(b[k].com.z()) > 1e-12 || !(b[k].mass > 0))
      throw InputError("", fmt::format("two_link_planar: link {} body (mass {:g} kg, com ({:g}, "
                                       "{:g}, {:g}) m) is not a positive mass on the link's x axis",
                                       k + 1, b[k].mass, b[k].com.x(), b[k].com.y(), b[k].com.z()));
  TwoLinkParams p = p_;
  p.m1 = b[0].mass, p.lc1 = b[0].com.x(), p.I1 = b[0].inertia(1, 1);
  p.m2 = b[1].mass, p.lc2 = b[1].com.x(), p.I2 = b[1].inertia(1, 1);
  return std::make_shared<TwoLinkPlanar>(p);
}

}  // namespace armctl::model

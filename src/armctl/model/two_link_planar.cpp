#include "armctl/model/two_link_planar.hpp"

#include <cmath>

namespace armctl::model {

TwoLinkPlanar::TwoLinkPlanar(const TwoLinkParams& p) : p_(p) {
  theta_.resize(num_params());
  theta_(0) = p.m2 * p.lc2 * p.lc2 + p.I2;                           // theta1
  theta_(1) = p.m2 * p.lc2 * p.l1;                                   // theta2
  theta_(2) = p.m1 * p.lc1 * p.lc1 + p.m2 * p.l1 * p.l1 + p.I1;      // theta3
  theta_(3) = p.m1 * p.lc1 + p.m2 * p.l1;                            // theta4
  theta_(4) = p.m2 * p.lc2;                                          // theta5
  if (p.friction_in_regressor) {
    theta_(5) = p.fd1;
    theta_(6) = p.fd2;
  }
  Fd_.resize(2);
  Fd_ << p.fd1, p.fd2;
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

// eq. (26) in theta form, with the misprints of NOTES.md corrected.
Mat TwoLinkPlanar::M(const Vec& q) const {
  const double c2 = std::cos(q(1));
  Mat Mq(2, 2);
  Mq(0, 0) = theta_(0) + theta_(2) + 2.0 * theta_(1) * c2;  // m_aa
  Mq(0, 1) = theta_(0) + theta_(1) * c2;                     // m_au
  Mq(1, 0) = Mq(0, 1);                                       // m_ua
  Mq(1, 1) = theta_(0);                                      // m_uu
  return Mq;
}

Mat TwoLinkPlanar::Vm(const Vec& q, const Vec& qdot) const {
  const double h = -theta_(1) * std::sin(q(1));
  Mat V(2, 2);
  V(0, 0) = h * qdot(1);
  V(0, 1) = h * (qdot(0) + qdot(1));
  V(1, 0) = -h * qdot(0);
  V(1, 1) = 0.0;
  return V;
}

Vec TwoLinkPlanar::G(const Vec& q) const {
  const double c1 = std::cos(q(0));
  const double c12 = std::cos(q(0) + q(1));
  Vec g(2);
  g(0) = theta_(3) * p_.g * c1 + theta_(4) * p_.g * c12;  // G_a
  g(1) = theta_(4) * p_.g * c12;                           // G_u
  return g;
}

Vec TwoLinkPlanar::gravity_bound() const {
  Vec b(2);
  b << p_.g * (theta_(3) + theta_(4)), p_.g * theta_(4);
  return b;
}

double TwoLinkPlanar::potential_energy(const Vec& q) const {
  // Heights of the centres of mass above the base, angles from the horizontal.
  return p_.g * (theta_(3) * std::sin(q(0)) + theta_(4) * std::sin(q(0) + q(1)));
}

struct TwoLinkPlanar::Trig {
  double s1, c1, s2, c2, s12, c12;
  explicit Trig(const Vec& q)
      : s1(std::sin(q(0))), c1(std::cos(q(0))), s2(std::sin(q(1))), c2(std::cos(q(1))),
        s12(s1 * c2 + c1 * s2), c12(c1 * c2 - s1 * s2) {}
};

Regressor TwoLinkPlanar::Y(const Vec& q, const Vec& qd, const Vec& qdd) const {
  Regressor y;
  fill_Y(Trig(q), qd, qdd, y);
  return y;
}

Regressor TwoLinkPlanar::Y_dot(const Vec& q, const Vec& qd, const Vec& qdd,
                               const Vec& qddd) const {
  Regressor y;
  fill_Y_dot(Trig(q), qd, qdd, qddd, y);
  return y;
}

void TwoLinkPlanar::Y_and_Y_dot(const Vec& q, const Vec& qd, const Vec& qdd, const Vec& qddd,
                                Regressor& Y_out, Regressor& Y_dot_out) const {
  const Trig tr(q);
  fill_Y(tr, qd, qdd, Y_out);
  fill_Y_dot(tr, qd, qdd, qddd, Y_dot_out);
}

Vec TwoLinkPlanar::forward_dynamics(const Vec& q, const Vec& qd, const Vec& tau) const {
  const Trig tr(q);
  const double m11 = theta_(0) + theta_(2) + 2.0 * theta_(1) * tr.c2;
  const double m12 = theta_(0) + theta_(1) * tr.c2;
  const double m22 = theta_(0);
  const double h = -theta_(1) * tr.s2;
  // tau - Vm q' - G - Fd q'
  const double r1 = tau(0) - h * (qd(1) * qd(0) + (qd(0) + qd(1)) * qd(1)) -
                    p_.g * (theta_(3) * tr.c1 + theta_(4) * tr.c12) - Fd_(0) * qd(0);
  const double r2 = tau(1) + h * qd(0) * qd(0) - p_.g * theta_(4) * tr.c12 - Fd_(1) * qd(1);
  const double det = m11 * m22 - m12 * m12;
  Vec qdd(2);
  qdd << (m22 * r1 - m12 * r2) / det, (m11 * r2 - m12 * r1) / det;
  return qdd;
}

void TwoLinkPlanar::fill_Y(const Trig& tr, const Vec& qd, const Vec& qdd, Regressor& y) const {
  const double s2 = tr.s2, c2 = tr.c2, c1 = tr.c1, c12 = tr.c12;
  y.setZero(2, num_params());
  y(0, 0) = qdd(0) + qdd(1);                                                     // a11
  y(0, 1) = (2.0 * qdd(0) + qdd(1)) * c2 - (2.0 * qd(0) * qd(1) + qd(1) * qd(1)) * s2;  // a12
  y(0, 2) = qdd(0);                                                              // a13
  y(0, 3) = p_.g * c1;                                                           // a14
  y(0, 4) = p_.g * c12;                                                          // a15
  y(1, 0) = qdd(0) + qdd(1);                                                     // a21
  y(1, 1) = qdd(0) * c2 + qd(0) * qd(0) * s2;                                    // a22
  y(1, 4) = p_.g * c12;                                                          // a25
  if (p_.friction_in_regressor) {
    y(0, 5) = qd(0);
    y(1, 6) = qd(1);
  }
}

void TwoLinkPlanar::fill_Y_dot(const Trig& tr, const Vec& qd, const Vec& qdd, const Vec& qddd,
                               Regressor& y) const {
  const double s2 = tr.s2, c2 = tr.c2, s1 = tr.s1, s12 = tr.s12;
  const double w12 = qd(0) + qd(1);
  y.setZero(2, num_params());
  y(0, 0) = qddd(0) + qddd(1);
  y(0, 1) = (2.0 * qddd(0) + qddd(1)) * c2 - (2.0 * qdd(0) + qdd(1)) * s2 * qd(1) -
            (2.0 * qdd(0) * qd(1) + 2.0 * qd(0) * qdd(1) + 2.0 * qd(1) * qdd(1)) * s2 -
            (2.0 * qd(0) * qd(1) + qd(1) * qd(1)) * c2 * qd(1);
  y(0, 2) = qddd(0);
  y(0, 3) = -p_.g * s1 * qd(0);
  y(0, 4) = -p_.g * s12 * w12;
  y(1, 0) = qddd(0) + qddd(1);
  y(1, 1) = qddd(0) * c2 - qdd(0) * s2 * qd(1) + 2.0 * qd(0) * qdd(0) * s2 +
            qd(0) * qd(0) * c2 * qd(1);
  y(1, 4) = -p_.g * s12 * w12;
  if (p_.friction_in_regressor) {
    y(0, 5) = qdd(0);
    y(1, 6) = qdd(1);
  }
}

}  // namespace armctl::model

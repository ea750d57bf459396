// robot: {type: two_link_planar, m, l, lc, I, friction, g, friction_in_regressor} (docs/model.md)
#include "armctl/model/two_link_planar.hpp"
#include "armctl/registry/builtin.hpp"

namespace armctl::registry::types {

RobotType two_link_planar() {
  const model::TwoLinkParams d;
  const auto pair = [](const char* name, Sign sign, const char* unit, const char* meaning, double a,
                       double b) {
    return with_default(fixed_size(list(name, Size::fixed, sign, unit, meaning), 2), {a, b});
  };
  return {
      "two_link_planar",
      "the paper's 2-link arm in a vertical plane, angles from the horizontal (Section 6, (26))",
      {pair("m", Sign::positive, "kg", "link masses", d.m1, d.m2),
       pair("l", Sign::positive, "m", "link lengths", d.l1, d.l2),
       pair("lc", Sign::positive, "m", "joint to centre of mass", d.lc1, d.lc2),
       pair("I", Sign::non_negative, "kg m^2", "inertia about the centre of mass", d.I1, d.I2),
       pair("friction", Sign::non_negative, "N m s/rad", "viscous friction Fd", d.fd1, d.fd2),
       with_default(number("g", Sign::non_negative, "m/s^2", "gravity"), {d.g}),
       flag("friction_in_regressor", false, "append Fd as parameters theta6, theta7")},
      [](const ParameterSet& p) {
        model::TwoLinkParams a;
        const auto &m = p.list("m"), &l = p.list("l"), &lc = p.list("lc"), &I = p.list("I"),
                   &fd = p.list("friction");
        a.m1 = m(0), a.m2 = m(1), a.l1 = l(0), a.l2 = l(1), a.lc1 = lc(0), a.lc2 = lc(1);
        a.I1 = I(0), a.I2 = I(1), a.fd1 = fd(0), a.fd2 = fd(1);
        a.g = p.number("g");
        a.friction_in_regressor = p.flag("friction_in_regressor");
        return std::make_shared<model::TwoLinkPlanar>(a);
      }};
}

}  // namespace armctl::registry::types

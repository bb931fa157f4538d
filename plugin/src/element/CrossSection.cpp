#include "flexmech/element/CrossSection.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "Checks.h"

namespace flexmech {
namespace {

constexpr double kPi = 3.14159265358979323846;

void requirePoisson(double nu, const std::string& name) {
  if (!(nu > -1.0 && nu < 0.5))
    throw std::invalid_argument("section '" + name +
                                "': Poisson ratio for the shear factor must lie in "
                                "(-1, 0.5) (got " +
                                detail::formatValue(nu) + ")");
}

// Saint-Venant torsion constant of a b x h rectangle, b >= h (Timoshenko & Goodier):
// J = b h^3/3 [1 - (192/pi^5)(h/b) sum_{n odd} tanh(n pi b/(2h))/n^5].
double rectangleTorsionConstant(double b, double h) {
  if (b < h) std::swap(b, h);
  double sum = 0;
  for (int n = 1; n < 200; n += 2) sum += std::tanh(n * kPi * b / (2 * h)) / std::pow(n, 5);
  return b * h * h * h / 3 * (1 - 192 / std::pow(kPi, 5) * (h / b) * sum);
}

}  // namespace

CrossSection CrossSection::solidCircle(double radius, double nu, std::string name) {
  detail::requirePositive(radius, "radius [m]", "section '" + name + "'");
  requirePoisson(nu, name);
  CrossSection s;
  s.shape = SectionShape::SolidCircle;
  s.name = std::move(name);
  s.area = kPi * radius * radius;
  s.Iy = s.Iz = kPi * std::pow(radius, 4) / 4;
  s.polarMoment = s.torsionConstant = 2 * s.Iy;
  s.setShearFactor(6 * (1 + nu) / (7 + 6 * nu));
  s.outerRadius = radius;
  return s;
}

CrossSection CrossSection::hollowCircle(double ro, double ri, double nu, std::string name) {
  const std::string where = "section '" + name + "'";
  detail::requirePositive(ro, "outer radius [m]", where);
  detail::requirePositive(ri, "inner radius [m]", where);
  if (!(ri < ro))
    throw std::invalid_argument(where + ": inner radius (" + detail::formatValue(ri) +
                                ") must be smaller than the outer radius (" + detail::formatValue(ro) + ")");
  requirePoisson(nu, name);
  CrossSection s;
  s.shape = SectionShape::HollowCircle;
  s.name = std::move(name);
  s.area = kPi * (ro * ro - ri * ri);
  s.Iy = s.Iz = kPi * (std::pow(ro, 4) - std::pow(ri, 4)) / 4;
  s.polarMoment = s.torsionConstant = 2 * s.Iy;
  const double m = ri / ro, m2 = m * m;
  const double a = (1 + m2) * (1 + m2);
  s.setShearFactor(6 * (1 + nu) * a / ((7 + 6 * nu) * a + (20 + 12 * nu) * m2));
  s.outerRadius = ro;
  return s;
}

CrossSection CrossSection::rectangle(double b, double h, double nu, std::string name) {
  const std::string where = "section '" + name + "'";
  detail::requirePositive(b, "width [m]", where);
  detail::requirePositive(h, "height [m]", where);
  requirePoisson(nu, name);
  CrossSection s;
  s.shape = SectionShape::Rectangle;
  s.name = std::move(name);
  s.area = b * h;
  s.Iy = b * h * h * h / 12;  // bending about y: the height h is along z
  s.Iz = h * b * b * b / 12;
  s.polarMoment = s.Iy + s.Iz;
  s.torsionConstant = rectangleTorsionConstant(b, h);
  s.setShearFactor(10 * (1 + nu) / (12 + 11 * nu));
  return s;
}

CrossSection CrossSection::general(double area, double Iy, double Iz, double J, double k, std::string name) {
  CrossSection s;
  s.shape = SectionShape::General;
  s.name = std::move(name);
  s.area = area;
  s.Iy = Iy;
  s.Iz = Iz;
  s.polarMoment = Iy + Iz;
  s.torsionConstant = J;
  s.setShearFactor(k);
  s.validate();
  return s;
}

void CrossSection::validate() const {
  const std::string where = "section '" + name + "'";
  detail::requirePositive(area, "area [m^2]", where);
  detail::requirePositive(Iy, "Iy [m^4]", where);
  detail::requirePositive(Iz, "Iz [m^4]", where);
  detail::requirePositive(torsionConstant, "torsion constant J [m^4]", where);
  detail::requirePositiveOrInfinite(shearFactorY, "shear factor (y)", where);
  detail::requirePositiveOrInfinite(shearFactorZ, "shear factor (z)", where);
}

}  // namespace flexmech

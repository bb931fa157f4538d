#include "flexmech/machines/QuickReturnGeometry.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace flexmech {

const char* toString(RodAngleFormula f) { return f == RodAngleFormula::LawOfSines ? "law-of-sines" : "printed-eq28"; }

QuickReturnGeometry::QuickReturnGeometry(double lg, double lc, RodAngleFormula f) : lg_(lg), lc_(lc), formula_(f) {
  if (!(std::isfinite(lg) && std::isfinite(lc) && lg > 0 && lc > 0)) {
    std::ostringstream o;
    o << "QuickReturnGeometry: l_g and l_c must be positive and finite (got l_g = " << lg << " m, l_c = " << lc
      << " m)";
    throw std::invalid_argument(o.str());
  }
  if (!(lc < lg)) {
    std::ostringstream o;
    o << "QuickReturnGeometry: the crank length l_c = " << lc
      << " m must be shorter than the pivot distance l_g = " << lg
      << " m; with l_c >= l_g the pivot A lies on or inside the crank circle, the rod "
         "would have to turn full revolutions and the mechanism is no quick return";
    throw std::invalid_argument(o.str());
  }
}

QuickReturnKinematics QuickReturnGeometry::calc(double p0) const {
  const double s = std::sin(p0), c = std::cos(p0);
  QuickReturnKinematics k;
  const double x2 = lg_ * lg_ + lc_ * lc_ - 2 * lc_ * lg_ * s;
  const double x = std::sqrt(x2);
  k.station = x;
  k.dStation = -lc_ * lg_ * c / x;
  k.ddStation = (lc_ * lg_ * s * x + lc_ * lg_ * c * k.dStation) / x2;
  if (formula_ == RodAngleFormula::LawOfSines) {
    k.angle = std::atan2(lc_ * c, lg_ - lc_ * s);
    const double num = lc_ * lc_ - lc_ * lg_ * s;
    k.dAngle = num / x2;
    k.ddAngle = (-lc_ * lg_ * c * x2 + 2 * lc_ * lg_ * c * num) / (x2 * x2);
  } else {
    k.angle = std::asin(lc_ * c / lg_);
    const double ca = std::cos(k.angle), sa = std::sin(k.angle);
    k.dAngle = -lc_ * s / (lg_ * ca);
    k.ddAngle = (-lc_ * lg_ * c * ca - lc_ * lg_ * s * sa * k.dAngle) / (lg_ * lg_ * ca * ca);
  }
  return k;
}

double QuickReturnGeometry::calcTimeRatio() const {
  const double a = std::asin(lc_ / lg_);
  return (M_PI + 2 * a) / (M_PI - 2 * a);
}

double QuickReturnGeometry::calcExtremeCrankAngle(int which) const {
  const double a = std::asin(lc_ / lg_);
  return which == 0 ? a : M_PI - a;
}

}  // namespace flexmech

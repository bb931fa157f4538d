#pragma once
/** @file
Rigid-body kinematics of the quick-return mechanism (paper section 2.3, Fig. 1):
crank O-J of length l_c turning about O, rod pivoted at A with |OA| = l_g, the
joint J sliding on the rod. Pure C++, no Simbody.

Paper frame O-XYZ: X is the crank (shaft) axis, A = l_g k. The crank points
along j_s = cos(phi0) j + sin(phi0) k; the rod axis i_r = sin(phi) j - cos(phi) k
(Eq. (29)), so phi is the rod's angle from -Z towards +Y about +X.

    x_r1 = |AJ| = sqrt(l_g^2 + l_c^2 - 2 l_c l_g sin(phi0))          Eq. (27)
    LawOfSines:  phi = atan2(l_c cos(phi0), l_g - l_c sin(phi0)),
                 i.e. sin(phi) = l_c cos(phi0) / x_r1     (exact; the printed Eq. (28) below is not)
    PrintedEq28: phi = asin(l_c cos(phi0) / l_g)          (the paper's print; ~1 % off
                 at l_c = 0.01 l_g, up to ~10 % at 0.1 l_g; for comparison only)

Quick-return ratio. The rod's angle is extreme where dphi/dphi0 = 0, i.e. at
sin(phi0) = l_c / l_g; the crank turns through pi + 2 alpha on one stroke and
pi - 2 alpha on the other, alpha = asin(l_c / l_g), so at constant crank speed
the ratio of stroke times is (pi + 2 alpha) / (pi - 2 alpha). (The printed
Eq. (28) would give 1.)
*/

namespace flexmech {

enum class RodAngleFormula { LawOfSines, PrintedEq28 };
const char* toString(RodAngleFormula formula);

struct QuickReturnKinematics {
  double station = 0;    ///< x_r1 [m]
  double dStation = 0;   ///< d x_r1 / d phi0 [m/rad]
  double ddStation = 0;  ///< d^2 x_r1 / d phi0^2
  double angle = 0;      ///< phi [rad]
  double dAngle = 0;     ///< d phi / d phi0
  double ddAngle = 0;    ///< d^2 phi / d phi0^2
};

class QuickReturnGeometry {
 public:
  /// Throws std::invalid_argument unless 0 < l_c < l_g (finite): with l_c >= l_g the
  /// pivot A lies on or inside the crank circle and the mechanism is not a quick return.
  QuickReturnGeometry(double pivotDistance, double crankLength, RodAngleFormula formula = RodAngleFormula::LawOfSines);

  double getPivotDistance() const { return lg_; }
  double getCrankLength() const { return lc_; }
  RodAngleFormula getFormula() const { return formula_; }

  /// x_r1, phi and their derivatives with respect to the crank angle phi0.
  QuickReturnKinematics calc(double crankAngle) const;
  double calcJointStation(double crankAngle) const { return calc(crankAngle).station; }
  double calcRodAngle(double crankAngle) const { return calc(crankAngle).angle; }
  /// (pi + 2 alpha) / (pi - 2 alpha), alpha = asin(l_c / l_g) (exact geometry).
  double calcTimeRatio() const;
  /// Crank angles of the two rod-angle extremes: alpha and pi - alpha.
  double calcExtremeCrankAngle(int which) const;

 private:
  double lg_, lc_;
  RodAngleFormula formula_;
};

}  // namespace flexmech

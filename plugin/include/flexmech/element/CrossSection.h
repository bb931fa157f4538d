#pragma once
/** @file
Cross-section geometry of a straight beam: data only.

Section axes: y and z are the principal axes of the section, x the beam axis.
    area            A  [m^2]
    Iy, Iz          second moments of area about y and z [m^4]
                    (Iy governs bending in the x-z plane, i.e. Uz and Ry;
                     Iz governs bending in the x-y plane, Uy and Rz)
    Ip              polar moment of area Iy + Iz [m^4]; carries rotary and
                    polar (spin) inertia, rho*Ip per unit length
    J               torsion constant [m^4]; GJ is the torsional stiffness
                    (J = Ip for circular sections, smaller for a rectangle)
    shear factors   k_y, k_z: effective shear area k*A in each lateral direction

Default shear factors are Cowper's (1966) values, which depend on Poisson's ratio:
    solid circle     k = 6(1+nu)/(7+6nu)                  (0.886 at nu = 0.3)
    hollow circle    k = 6(1+nu)(1+m^2)^2 /
                         ((7+6nu)(1+m^2)^2 + (20+12nu) m^2),  m = r_i/r_o
    rectangle        k = 10(1+nu)/(12+11nu)                (0.850 at nu = 0.3)
The paper gives K' = 0.886 for the rod and no shear factor for the shaft: the
solid-circle default at nu = 0.3 matches 0.886. Every factor can be overridden.

Rectangle torsion constant: J = beta b h^3 with the series of Timoshenko &
Goodier (b >= h), summed to convergence.
*/
#include <string>

namespace flexmech {

enum class SectionShape { SolidCircle, HollowCircle, Rectangle, General };

struct CrossSection {
  SectionShape shape = SectionShape::General;
  double area = 0;
  double Iy = 0;
  double Iz = 0;
  double polarMoment = 0;      ///< Ip = Iy + Iz
  double torsionConstant = 0;  ///< J
  double shearFactorY = 0;     ///< k for shear in the x-y plane (Uy with Rz)
  double shearFactorZ = 0;     ///< k for shear in the x-z plane (Uz with Ry)
  double outerRadius = 0;      ///< circles: for drawing and gear checks
  std::string name;

  static CrossSection solidCircle(double radius, double poissonRatio = 0.3, std::string name = "section");
  static CrossSection hollowCircle(double outerRadius, double innerRadius, double poissonRatio = 0.3,
                                   std::string name = "section");
  /// Width b along y, height h along z.
  static CrossSection rectangle(double width, double height, double poissonRatio = 0.3, std::string name = "section");
  /// Any section from its properties (the paper's rod gives A and I only).
  static CrossSection general(double area, double Iy, double Iz, double torsionConstant, double shearFactor,
                              std::string name = "section");

  CrossSection& setShearFactor(double k) {
    shearFactorY = shearFactorZ = k;
    return *this;
  }

  /// Throws std::invalid_argument naming the section and value if a property is
  /// not positive (shear factors may be +infinity: shear-rigid).
  void validate() const;
};

}  // namespace flexmech

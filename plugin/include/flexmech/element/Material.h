#pragma once
/** @file
Linear elastic isotropic material: data only.

Units: Pa for E and G, kg/m^3 for density. G may be given directly (the paper
gives E and G separately) or through Poisson's ratio, G = E / (2 (1 + nu)).
*/
#include <string>

namespace flexmech {

struct Material {
  double youngsModulus = 0;  ///< E [Pa]
  double shearModulus = 0;   ///< G [Pa]
  double density = 0;        ///< rho [kg/m^3]
  std::string name;          ///< used in error messages

  /// E, G and rho given directly. Throws std::invalid_argument naming the
  /// material and the offending value if any is not positive and finite.
  static Material fromModuli(double E, double G, double rho, std::string name = "material");
  /// E, nu and rho; requires -1 < nu < 0.5.
  static Material fromPoisson(double E, double nu, double rho, std::string name = "material");

  /// Poisson's ratio implied by E and G: nu = E/(2G) - 1. The paper's printed
  /// shaft data (E = 20.7 GPa, G = 79.5 GPa) gives nu = -0.87, impossible for
  /// steel; E = 207 GPa gives nu = 0.30.
  double calcPoissonRatio() const { return youngsModulus / (2 * shearModulus) - 1; }

  /// Throws std::invalid_argument if a modulus or the density is not positive.
  void validate() const;
};

}  // namespace flexmech

#pragma once
/** @file
Rigid disk or gear attached at a shaft node (the paper's Eq. (3); its
print reads I_D [(Gamma B.)^2 + Gamma.^2] where the tilting kinetic energy is
I_D (B.^2 + Gamma.^2), used here).

    T = 1/2 m (v.^2 + w.^2) + 1/2 I_P (Omega + alpha.)^2 + 1/2 I_D (beta.^2 + gamma.^2)
        + I_P Omega (gamma beta. - beta gamma.)/2

Mass matrix (6x6, node dof order of Dofs.h): m on Ux, Uy, Uz (axial mass is
the disk's too), I_P on Rx, I_D on Ry and Rz. Gyroscopic per unit spin:
G(Ry,Rz) = +I_P, G(Rz,Ry) = -I_P. Units kg, kg m^2.
*/
#include "flexmech/element/Dofs.h"

namespace flexmech {

struct RigidDisk {
  double mass = 0;              ///< [kg]
  double polarInertia = 0;      ///< I_P about the shaft axis [kg m^2]
  double diametralInertia = 0;  ///< I_D about a diameter [kg m^2]

  Matrix6 calcMass() const;
  Matrix6 calcGyroscopic() const;
  /// Throws std::invalid_argument if a value is negative or not finite.
  void validate() const;
};

}  // namespace flexmech

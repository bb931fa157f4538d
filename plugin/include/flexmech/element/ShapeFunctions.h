#pragma once
/** @file
Static-unit-displacement shape functions of a two-node Timoshenko element,
the paper's Eqs. (8)-(9) with a misprint corrected: the printed fourth row
repeats N_Gamma2; the standard Timoshenko static function, used here, is
N_Gamma4 = (3a^2 - 2a + phi a)/(1 + phi).

With a = s/l in [0, 1] and phi = 12 EI / (k G A l^2), bending in the x-y plane:

    v(s)     = Nv1 v1 + Nv2 gamma1 + Nv3 v2 + Nv4 gamma2
    gamma(s) = NG1 v1 + NG2 gamma1 + NG3 v2 + NG4 gamma2

and in the x-z plane (the paper's Eq. (6), rows 2 and 3; the sign flips come
from Ry = -dUz/dx):

    w(s)     =  Nv1 w1 - Nv2 beta1 + Nv3 w2 - Nv4 beta2
    beta(s)  = -NG1 w1 + NG2 beta1 - NG3 w2 + NG4 beta2

    Nv1 = [2a^3 - 3a^2 + 1 + phi(1 - a)] / (1+phi)
    Nv2 = l [a^3 - 2a^2 + a + phi/2 (a - a^2)] / (1+phi)
    Nv3 = [-2a^3 + 3a^2 + phi a] / (1+phi)
    Nv4 = l [a^3 - a^2 + phi/2 (a^2 - a)] / (1+phi)
    NG1 = 6(a^2 - a) / (l (1+phi))
    NG2 = [3a^2 - 4a + 1 + phi(1 - a)] / (1+phi)
    NG3 = 6(a - a^2) / (l (1+phi))
    NG4 = [3a^2 - 2a + phi a] / (1+phi)

Axial and torsion use the linear functions Nu1 = 1 - a, Nu2 = a (Eq. (26)).
These functions solve the homogeneous static Timoshenko equations exactly, so
one element reproduces any end-loaded static deflection exactly.
*/
#include <array>

namespace flexmech {

struct BendingShape {
  std::array<double, 4> Nv{};   ///< displacement functions
  std::array<double, 4> dNv{};  ///< their derivatives d/ds [1/m]
  std::array<double, 4> NG{};   ///< rotation functions
  std::array<double, 4> dNG{};  ///< their derivatives d/ds
};

/// Values at a = s/l of the bending shape functions for an element of length
/// l [m] with shear parameter phi (0 for a shear-rigid element).
BendingShape calcBendingShape(double a, double length, double phi);

struct LinearShape {
  std::array<double, 2> N{};
  std::array<double, 2> dN{};
};
LinearShape calcLinearShape(double a, double length);

}  // namespace flexmech

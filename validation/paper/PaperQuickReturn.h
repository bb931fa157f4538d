#pragma once
/** @file
The paper's quick-return mechanism (section 2.2, data of its section 3): its rod
and its geometry as flexmech options. The library's QuickReturnOptions and
RodDescription carry no machine of their own; the tests, examples and studies
that reproduce the paper take the paper's numbers from here.

    rod      L = 1 m, square d = 0.05 m (A = d^2), I = 0.5208e-6 m^4 about
             either axis, E = 70 GPa, G = 80 GPa, rhoA = 7.15 kg/m (the density
             is rhoA / A), Timoshenko with shear factor K' = 0.886 (the paper's
             value), torsion constant 0.1406 d^4 of a square (the paper's rod
             carries no torsion: only a torsion-carrying rod uses it)
    pivot    l_g = 0.59997 m from the crank centre O to the rod's pivot A
    crank    l_c = 0.01 l_g (Fig. 10 also 0.1 l_g), m_c = 0.0429 kg
    speed    100 rad/s (the rotor's driving speed; the uncoupled crank's)
    joint    the rotational condition of Eq. (33) on; the rod angle from the
             exact triangle (law of sines), not the printed Eq. (28)
*/
#include "flexmech/machines/QuickReturnMechanism.h"

namespace flexmech::paper {

constexpr double kPivotDistance = 0.59997;  ///< l_g [m]
constexpr double kCrankRatio = 0.01;        ///< l_c / l_g
constexpr double kCrankMass = 0.0429;       ///< m_c [kg]
constexpr double kRodLength = 1.0;          ///< L [m]
constexpr double kSpeed = 100;              ///< [rad/s]

/// The rod's section and material as one element's properties.
BeamProperties rodProperties();
/// The paper's rod in numElements equal elements (name "rod").
RodDescription rodDescription(int numElements);
/// The paper's mechanism with its rod in rodElements equal elements.
QuickReturnOptions quickReturnOptions(int rodElements = 6);

}  // namespace flexmech::paper

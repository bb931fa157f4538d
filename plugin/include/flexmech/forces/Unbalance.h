#pragma once
/** @file
A static unbalance at a shaft node: a point mass m at eccentricity e from the
axis, at angle theta_0 from the node's y axis at zero spin, turning with the
node's spin phi. In the non-rotating shaft frame S its inertial force on the
node's lateral dofs is

    F_V = m e phi.^2 cos(phi + theta_0),   F_W = m e phi.^2 sin(phi + theta_0)   [N]

(the term in phi.., and the mass's own translational inertia, are left out: the
drives here hold the speed constant, and m is small against the node's mass).
Used for a modal shaft's crank (QuickReturnMechanism.h), whose inertia joins
the shaft as a disk and whose eccentric mass centre is this unbalance. Its
power is not part of the system's mechanical energy.
*/
#include "flexmech/SimbodyHeaders.h"
#include "flexmech/bodies/FlexibleShaft.h"

namespace flexmech {

class Unbalance : public SimTK::Force::Custom {
 public:
  Unbalance() = default;
  /// Throws std::invalid_argument for a node without (V, W, phi) or a
  /// negative or non-finite mass or eccentricity.
  Unbalance(SimTK::GeneralForceSubsystem& forces, const FlexibleShaft& shaft, int node, double mass,
            double eccentricity, double phase = 0);

 private:
  class Impl;
};

}  // namespace flexmech

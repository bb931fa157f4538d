#pragma once
/** @file
A linear bearing at a shaft node (the paper's Eq. (12)), as a Force::Custom.

The bearing frame H is fixed in a housing body (Ground, or any mobilized body:
a pedestal, a frame, another shaft's node) at X_HB; its x axis is the shaft
axis and its origin is the bearing's centre. With r = p_N - p_Bo the position
of the shaft node's origin N relative to the bearing centre, the deflection and
its rate measured in H are

    d  = [ (R_GH^T r)_y, (R_GH^T r)_z ]                               [m]
    d. = time derivative of d taken in H                              [m/s]
    F  = -K d - C d.          (K, C full 2x2: cross-coupling allowed)  [N]

F (in H's y-z plane) acts on the node body at N and -F on the housing at the
same point N, so the pair has no net moment and, for symmetric K, is the exact
gradient of U = 1/2 d^T K d (also when the housing moves).

Energy accounting: potential U = 1/2 d^T K_s d with K_s = (K + K^T)/2; the
power the bearing removes from the mechanical energy is

    P_d = d.^T C d. + d.^T K_a d,      K_a = (K - K^T)/2 (circulatory part),

so d/dt(T + U_total) = -sum P_d when no other non-conservative force acts.
P_d can be negative: cross-coupled stiffness can feed energy in.

On a modal shaft (no node body) N is the station moved by the node's (V, W)
along S_y, S_z, and F goes to the node as the generalized forces conjugate to V
and W (its component along S_x, nonzero only for a housing turned about an axis
normal to the shaft, goes to Ground through the shaft's axial support, as a node
body's locked axial mobility takes it); a housing needs such a shaft's frame S
fixed in Ground.

Assumptions: lateral only (no axial or tilt stiffness, as in the paper); small
displacements; for a bearing to Ground the node's shaft must be a child of
Ground, and then d = (V, W) exactly.
*/
#include <Eigen/Core>

#include "flexmech/SimbodyHeaders.h"
#include "flexmech/bodies/FlexibleShaft.h"
#include "flexmech/forces/EnergyAccount.h"
#include "flexmech/forces/LinearForce.h"

namespace flexmech {

class Bearing : public SimTK::Force::Custom, public EnergyAccount {
 public:
  Bearing() = default;
  /// Bearing to Ground at the node's undeformed position (H = the shaft frame
  /// S moved to the node's station). Throws std::invalid_argument if the
  /// shaft's parent is not Ground, or K, C are not finite.
  Bearing(SimTK::GeneralForceSubsystem& forces, const FlexibleShaft& shaft, int node, const Eigen::Matrix2d& stiffness,
          const Eigen::Matrix2d& damping);
  /// Bearing to a housing body with the bearing frame at X_HB in the housing.
  Bearing(SimTK::GeneralForceSubsystem& forces, const FlexibleShaft& shaft, int node,
          const SimTK::MobilizedBody& housing, const SimTK::Transform& X_HB, const Eigen::Matrix2d& stiffness,
          const Eigen::Matrix2d& damping);
  /// Isotropic bearing to Ground: K = k 1, C = c 1.
  static Bearing isotropic(SimTK::GeneralForceSubsystem& forces, const FlexibleShaft& shaft, int node, double k,
                           double c);

  const Eigen::Matrix2d& getStiffness() const;
  const Eigen::Matrix2d& getDamping() const;
  /// d and d. in H (see the file comment). Stage::Velocity for the rate.
  Eigen::Vector2d calcDeflection(const SimTK::State& state) const;
  Eigen::Vector2d calcDeflectionRate(const SimTK::State& state) const;
  /// U [J] and P_d [W] of the file comment (EnergyAccount.h); P_in = 0.
  double calcPotentialEnergy(const SimTK::State& state) const override;
  double calcDissipatedPower(const SimTK::State& state) const override;
  double calcInputPower(const SimTK::State&) const override { return 0; }
  /// K, C on the node's (V, W). Only for a bearing to Ground (throws otherwise).
  LinearForceMatrices calcLinearMatrices() const;

 private:
  class Impl;
  const Impl& getImpl() const;
};

}  // namespace flexmech

#pragma once
/** @file
Static deflection of a rotor under its steady loads (gravity, constant point
loads), and the bearing reactions it produces (`flexmech static`).

About the reference state of RotorModel at zero speed (every coordinate at its
default value, at rest) the linearized equations hold at rest with

    K x = f,     f = -S r(q0, 0),

where K is RotorModel::linearize's stiffness (FiniteDifference: every force of
the system, physical signs S), and r the residual of Simbody's equations with
zero accelerations and zero speeds (calcResidualForceIgnoringConstraints), so f
is the generalized applied force of every force element in the undeformed
configuration: gravity on each body's mass (Force::Gravity), constant forces
and torques, preloads. Assumptions, stated here where they are made:
  - small deflections: the loads are taken in the undeformed configuration
    (no follower effect, no geometric stiffness from the loads themselves);
  - at rest: the reference speed is zero, so no centrifugal or gyroscopic
    load (an unbalance at rest exerts no force);
  - user constraints (RotorModel's basis N): K_r = N^T K N, x = N K_r^+ N^T f.
Coordinates that nothing holds (a free rigid spin without a drive) are
allowed as long as the load does not act on them: the solution is the one
with no motion along the free directions (pseudo-inverse: singular values of
K below 1e-9 of the largest count as zero); a load that would move such a free direction throws
std::invalid_argument naming the coordinates it moves, never a silent
infinite or NaN answer.

The returned state is the reference with q0 + S x (realized to Dynamics), in
which every Simbody force (bearings: Bearing::calcDeflection) can be read; the
linearization error of the equilibrium is measured there (residualNorm: |f_total
(q0 + S x)| / |f|, 0 for a linear model up to rounding and differencing).
*/
#include <string>
#include <vector>

#include "flexmech/analyses/RotorModel.h"

namespace flexmech {

struct StaticDeflection {
  LinearizedRotor linearization;  ///< at zero speed, FiniteDifference
  Eigen::VectorXd load;           ///< f on the linearization's coordinates [N, N m]
  Eigen::VectorXd deflection;     ///< x on the linearization's coordinates [m, rad]
  SimTK::State state;             ///< the deflected reference, realized to Stage::Dynamics
  double residualNorm = 0;        ///< |generalized force at the deflected state| / |f| (0 if f = 0)
};

/// Throws std::invalid_argument if the load moves a coordinate that nothing holds.
StaticDeflection calcStaticDeflection(const RotorModel& rotor);

/// Adds the static deflection x (physical signs, on `lin`'s coordinates) to the
/// matching q of `state`: state's q += S x. The state's stage falls to Position.
void addDeflectionToState(const LinearizedRotor& lin, const Eigen::VectorXd& x, const SimTK::MultibodySystem& system,
                          SimTK::State& state);

}  // namespace flexmech

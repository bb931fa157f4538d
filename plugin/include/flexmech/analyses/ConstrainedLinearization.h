#pragma once
/** @file
Linearization of a constrained Simbody model about one state, for modal
analysis of machines whose parts are held together by constraints (the sliding
joint of the quick-return mechanism, a prescribed-speed drive, locked
coordinates).

Equations. Simbody's equations of motion are M(q) udot + G(q)^T lambda = f(q, u, t)
- f_inertial(q, u). With the residual (SimbodyMatterSubsystem::calcResidualForce)

    r(q, u; udot*, lambda*) = M(q) udot* + G(q)^T lambda* + f_inertial(q, u) - f_applied(q, u, t),

small motions dq, du about the state (q0, u0), whose accelerations and
multipliers are udot0, lambda0, obey (qdot = u for every mobilizer)

    M dudot + C du + K dq + G^T dlambda = 0,   G dq = 0,
    K = dr/dq,  C = dr/du   at (udot*, lambda*) = (udot0, lambda0),

C holding the damping of the force elements and Simbody's own velocity terms
(gyroscopic couples of spinning bodies, Coriolis of moving frames), K the
elastic stiffness, the centrifugal softening, and, through udot0 and lambda0,
the stiffness of the operating loads (dM/dq udot0: inertia forces of the
accelerating operating point; d(G^T)/dq lambda0: the geometric stiffness of
the constraint forces). Both are central differences with all force subsystems
re-evaluated; with OperatingLoads off udot* = lambda* = 0 (exact when the state
is an unloaded equilibrium, e.g. at rest).

Constraint elimination: dq = N eta, du = N eta., with N an orthonormal basis
of the null space of G(q0) (rank-revealing LU, relative threshold 1e-10):

    Mr eta.. + Cr eta. + Kr eta = 0,   Mr = N^T M N, Cr = N^T C N, Kr = N^T K N.

Assumptions (frozen-time linearization):
 - the coefficients are those at the state's time: the slow variation of the
   operating point along its trajectory (a moving joint station, a turning
   crank) is frozen, and the velocity-level perturbation G du + Gdot dq = 0 is
   taken as G du = 0 (Gdot dq is of the order of the operating speeds of the
   constrained parts times dq);
 - every mobilizer has qdot = u (throws otherwise: quaternions);
 - constraints are holonomic or of the ConstantSpeed kind (rows of G on u), so
   the same N serves dq and du; a Motion that prescribes a mobilizer's speeds
   counts as such a constraint (a row e_j of G for each of its mobilities).
*/
#include <Eigen/Core>

#include "flexmech/SimbodyHeaders.h"
#include "flexmech/element/Dofs.h"  // instantiates the Eigen types before a user's using-directive

namespace flexmech {

struct ConstrainedLinearizationOptions {
  double qStep = 1e-7;               ///< central-difference step on q [m or rad]
  double relativeUStep = 1e-7;       ///< step on u relative to max(1, max |u0|)
  bool damping = true;               ///< compute C (nu more pairs of residuals)
  bool operatingLoads = true;        ///< differentiate at (udot0, lambda0), else at (0, 0)
  bool symmetrizeStiffness = false;  ///< K <- (K + K^T)/2 (for undamped analyses)
};

struct ConstrainedLinearization {
  Eigen::MatrixXd M, C, K;         ///< on all nu mobilities (C zero if not computed)
  Eigen::MatrixXd G, N;            ///< constraint Jacobian (m x nu), null-space basis (nu x nr)
  Eigen::MatrixXd Mr, Cr, Kr;      ///< projected, nr x nr (Mr symmetrized)
  Eigen::VectorXd udot0, lambda0;  ///< the operating point's accelerations and multipliers
};

/// Linearizes the system about `state` (any stage; it is copied and realized).
ConstrainedLinearization linearizeConstrained(const SimTK::MultibodySystem& system, const SimTK::State& state,
                                              const ConstrainedLinearizationOptions& options);

/// The undamped, unloaded form: M, K only (K symmetrized), no operating loads,
/// step on q; used for modes about a state at rest.
ConstrainedLinearization linearizeConstrained(const SimTK::MultibodySystem& system, const SimTK::State& state,
                                              double step = 1e-7);

}  // namespace flexmech

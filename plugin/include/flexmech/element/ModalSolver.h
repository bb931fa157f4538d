#pragma once
/** @file
Modal analysis of M q.. + (C + Omega G) q. + K q = 0.

Undamped, non-spinning: the symmetric-definite problem K phi = omega^2 M phi,
solved with Eigen's generalized self-adjoint solver; shapes are M-orthonormal.
Coordinates with no inertia at all (rotations of an Euler-Bernoulli beam under
row-sum lumping) are first condensed statically, which is exact for them.

General (damped, gyroscopic): the first-order state-space form with x = [q; q.],

    x. = A x,   A = [ 0          1             ]
                    [ -M^-1 K    -M^-1 (C + Omega G) ]

solved with Eigen's real nonsymmetric eigensolver after projection on the
undamped modes (q = Phi eta, Phi^T M Phi = 1) and scaling by the undamped
frequencies W, z = [W eta; eta.]: A_z = [0 W; -Phi^T K Phi W^-1, -Phi^T C Phi]
is nearly skew-symmetric and keeps its accuracy across decades of frequency.
The projection is exact when M is positive definite; massless coordinates are
condensed statically as above (exact when C does not act on them).
Each complex-conjugate pair
lambda = -zeta omega_n +/- i omega_d gives one mode: damped frequency omega_d =
|Im lambda|, natural frequency omega_n = |lambda|, damping ratio zeta =
-Re(lambda)/|lambda|. Overdamped (real) roots are reported with omega_d = 0.

Whirl: for a mode of eigenvalue with Im > 0, each node's orbit is
(v, w) = Re([V, W] e^{i omega t}); the sum over nodes of Im(conj(V) W) is
negative when the orbit turns from +y towards +z, i.e. in the same sense as a
spin Omega > 0 about +x: forward whirl. The label is Forward or Backward when
that sum exceeds 1e-6 of the lateral amplitude sum and the lateral pairs hold
more than 1e-6 of the mode's kinetic energy (diagonal mass weighting),
otherwise None (torsional, axial or straight-line motion).
*/
#include <Eigen/Core>
#include <complex>
#include <vector>

#include "flexmech/element/BeamModel.h"

namespace flexmech {

struct UndampedModes {
  Eigen::VectorXd omega;   ///< natural frequencies [rad/s], ascending
  Eigen::MatrixXd shapes;  ///< columns, M-orthonormal
};

/// Throws std::runtime_error if the massive part of M is not positive definite,
/// a massless coordinate has no stiffness, or the solver fails.
UndampedModes calcUndampedModes(const MatrixXd& M, const MatrixXd& K);

enum class Whirl { Forward, Backward, None };
const char* toString(Whirl whirl);

struct ComplexMode {
  std::complex<double> eigenvalue;
  double dampedFrequency = 0;   ///< [rad/s]
  double naturalFrequency = 0;  ///< [rad/s]
  double dampingRatio = 0;
  Whirl whirl = Whirl::None;
  Eigen::VectorXcd shape;  ///< q part of the eigenvector, largest entry 1
};

/// Lateral coordinate pairs used to classify whirl: the (Uy, Uz) indices of each
/// node that carries both, or, when no node does, the (Ry, Rz) tilt pairs (a
/// forward-whirling tilt turns from +y towards +z too). Build it from
/// SystemMatrices with lateralPairs().
using LateralPairs = std::vector<std::pair<int, int>>;
LateralPairs lateralPairs(const SystemMatrices& system);

/// Whirl of a mode shape (rule above): shape on any coordinates, pairs of
/// (V, W) indices into it, massDiagonal the weights of the energy test.
Whirl classifyWhirl(const Eigen::VectorXcd& shape, const LateralPairs& pairs, const Eigen::VectorXd& massDiagonal);

/// Modes sorted by damped frequency, one per conjugate pair (real roots last,
/// by magnitude). Throws std::runtime_error as calcUndampedModes does.
std::vector<ComplexMode> calcStateSpaceModes(const MatrixXd& M, const MatrixXd& C, const MatrixXd& K,
                                             const LateralPairs& pairs = {});

/// Convenience: C + spin G from an assembled system.
std::vector<ComplexMode> calcSpinningModes(const SystemMatrices& system, double spin);

}  // namespace flexmech

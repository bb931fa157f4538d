// flexmech_analytic -- independent analytic reference solutions for uniform beams.
//
// This library exists to CHECK the finite-element code in plugin/. It deliberately
// shares no code with it and uses only Eigen. Everything here is either a closed form
// or an "exact" continuum solution (no spatial discretisation error): the only errors
// are floating-point rounding and the root-finding tolerance (~1e-13 relative).
//
// ---------------------------------------------------------------------------------
// Governing equations (planar bending, uniform section, harmonic motion e^{i omega t})
// ---------------------------------------------------------------------------------
//   x in [0, L] along the beam axis, w(x) lateral displacement, psi(x) rotation of the
//   cross-section (positive in the same sense as the slope w'), so that the shear
//   strain is gamma = w' - psi.
//
//   Section forces (internal forces acting on the face whose outward normal is +x):
//     bending moment  M = EI  psi'
//     shear force     Q = kGA (w' - psi)
//   Equilibrium of a slice with d'Alembert inertia at frequency omega:
//     M' + Q + rhoI omega^2 psi = 0     <=>  EI psi'' + kGA (w' - psi) + rhoI omega^2 psi = 0
//     Q'     + rhoA omega^2 w   = 0     <=>  kGA (w'' - psi')          + rhoA omega^2 w   = 0
//   As a first-order system for the state y = (w, psi, M, Q):
//     w'   = psi + Q / kGA
//     psi' = M / EI
//     M'   = -Q - rhoI omega^2 psi
//     Q'   = -rhoA omega^2 w
//   Limits: kGA = +inf (1/kGA = 0) removes shear deformation (Rayleigh or
//   Euler-Bernoulli), rhoI = 0 removes rotary inertia (shear beam or Euler-Bernoulli).
//   Both limits are exact in this formulation -- nothing is divided by 1/kGA or rhoI.
//
//   Virtual work: the strain energy 1/2 Int(EI psi'^2 + kGA (w'-psi)^2) dx has the
//   boundary term [Q dw + M dpsi]_0^L, so the generalised end forces conjugate to
//   (w0, psi0, wL, psiL) are (-Q(0), -M(0), Q(L), M(L)). A load P acting in +w at a
//   free tip therefore means Q(L) = P.
//
// Boundary conditions:
//   Pinned : w = 0, M = 0
//   Clamped: w = 0, psi = 0
//   Free   : M = 0, Q = 0         (with shear this is Q = kGA(w' - psi) = 0, NOT w' = 0)
//   Interior simple support at 0 < x_s < L: w(x_s) = 0; psi and M continuous; Q jumps
//   by the (unknown) support reaction.
//
// ---------------------------------------------------------------------------------
// Method of calcExactBendingFrequencies (why it is robust)
// ---------------------------------------------------------------------------------
//   Rather than scanning a frequency determinant for sign changes (which can miss two
//   close roots, and which has poles that look like roots), we COUNT eigenvalues:
//   the Wittrick-Williams algorithm. For a trial omega, the number of natural
//   frequencies strictly below omega is
//        J(omega) = J0(omega) + s{K(omega)},
//   where K(omega) is the assembled EXACT dynamic stiffness matrix of the structure
//   (constrained DOFs removed), s{.} is its number of negative eigenvalues (= number of
//   negative pivots of a symmetric Gaussian elimination, Sylvester's law of inertia),
//   and J0 is the number of natural frequencies below omega of the individual members
//   with both their ends clamped.
//
//   We force J0 = 0 by splitting every segment (between ends and interior supports)
//   into n equal sub-members, each short compared to every wavelength present at
//   omega. A Rayleigh-quotient/Poincare bound proves that a clamped-clamped member of
//   length h has its first frequency above
//        omega_cc^2 >= min( kGA pi^2 / (2 rhoA h^2),  EI / (2 rhoA (h/pi)^4 + rhoI (h/pi)^2) ),
//   and the sub-division (beta h, omega h / c_shear, omega h sqrt(rhoI/EI) all <= 1)
//   keeps omega well below that bound. Short members also make the member field
//   transfer matrix -- the exponential of the constant-coefficient system above,
//   evaluated in locally balanced, non-dimensional variables -- accurate to rounding,
//   in every regime (below/above the second-spectrum cutoff omega_c = sqrt(kGA/rhoI),
//   shear-rigid, no rotary inertia) without case distinctions.
//
//   J(omega) is exact (integer), monotone and mesh-independent, so bisection on it
//   isolates every eigenvalue including close or repeated ones (a double eigenvalue
//   shows up as J jumping by 2 and is returned twice), and there are no poles to be
//   mistaken for roots. Rigid-body zero modes (free-free: 2, pinned-free or free-free
//   with one support: 1) are counted analytically from the constraints and skipped.
//
//   Floating point: the negative-pivot count of an unpivoted elimination is reliable
//   while the elimination does not amplify entries. Amplification happens when omega
//   is near a frequency of a substructure (the beam on one side of a node, clamped
//   there), and if that coincides with a frequency of the whole beam the count gets
//   noisy (seen: bands of ~1e-9 relative). Such coincidences are common -- exact
//   (pinned-free and pinned-clamped share tan = tanh), exponentially close
//   (free-free vs free-clamped) or near-exact for high modes on uniform meshes. The
//   solver monitors growth and pivot margins and, when needed, repeats the count with
//   another elimination order (from the left, from both ends, from the right) and
//   sub-division (n, n+1, n+2, n+3). Result: roots to ~1e-14 relative (bisection
//   stops at a bracket of 1e-14).
// ---------------------------------------------------------------------------------
#pragma once

#include <Eigen/Core>
#include <limits>
#include <vector>

namespace flexmech {
namespace analytic {

/// Uniform beam properties, SI units.
struct UniformBeam {
  double length;  ///< L [m]
  double EI;      ///< bending rigidity [N m^2]
  double kGA;     ///< shear rigidity [N]; std::numeric_limits<double>::infinity() = no shear deformation
  double rhoA;    ///< mass per length [kg/m]
  double rhoI;    ///< rotary inertia per length [kg m]; 0 = no rotary inertia
};

enum class EndCondition { Pinned, Clamped, Free };

/// Beam with end conditions and optional interior simple supports.
struct SupportedBeam {
  UniformBeam beam;
  EndCondition left;   ///< at x = 0
  EndCondition right;  ///< at x = L
  /// Interior stations 0 < x < L with zero lateral displacement (rotation free, the
  /// shear force jumps by the reaction). Any order; must be distinct.
  std::vector<double> simpleSupports;
};

/// Exact natural frequencies [rad/s] of the planar bending problem (Timoshenko in
/// general; Rayleigh, shear beam or Euler-Bernoulli in the limits kGA = inf and/or
/// rhoI = 0): the lowest `count`, ascending, rigid-body zero modes excluded. Both
/// spectra of the Timoshenko beam are included (e.g. pinned-pinned has the pure
/// shear-rotation mode w = 0, psi = const at exactly omega_c = sqrt(kGA/rhoI)).
/// Repeated eigenvalues are returned repeatedly. Relative accuracy ~1e-14.
/// Throws std::invalid_argument for non-physical input.
std::vector<double> calcExactBendingFrequencies(const SupportedBeam& problem, int count);

/// Number of natural frequencies strictly below `omega` [rad/s], rigid-body zero modes
/// included (they count as below any omega > 0). This is the Wittrick-Williams count
/// J(omega) used by calcExactBendingFrequencies; exposed for diagnostics/tests.
int countBendingFrequenciesBelow(const SupportedBeam& problem, double omega);

/// Second, fully independent method, Euler-Bernoulli only: closed-form transcendental
/// frequency equations in lambda = beta L, solved by bisection on a bracket known
/// analytically for each root, then omega = lambda^2 sqrt(EI / (rhoA L^4)).
///   pinned-pinned      sin(lambda) = 0                         lambda = n pi
///   clamped-clamped    cos(lambda) cosh(lambda) = 1            root n in [n pi, (n+1) pi]
///   free-free          cos(lambda) cosh(lambda) = 1            (same, lambda = 0 rigid excluded)
///   clamped-free       cos(lambda) cosh(lambda) = -1           root n in [(n-1) pi, n pi]
///   pinned-clamped     tan(lambda) = tanh(lambda)              root n in [n pi, (n+1/2) pi]
///   pinned-free        tan(lambda) = tanh(lambda)              (same, lambda = 0 rigid excluded)
/// Each equation is divided by cosh(lambda) before solving so it stays O(1).
/// Only length, EI and rhoA are used; kGA and rhoI are IGNORED (treated as inf and 0).
std::vector<double> calcEulerBernoulliFrequencies(EndCondition left, EndCondition right, const UniformBeam& beam,
                                                  int count);

/// Backward and forward whirl frequencies [rad/s], both positive.
struct WhirlPair {
  double backward;  ///< whirl counter-rotating to the spin; falls as |spin| grows
  double forward;   ///< whirl co-rotating with the spin; rises as |spin| grows
};

/// Spinning, simply supported Rayleigh shaft (rotary and gyroscopic inertia, no shear),
/// axisymmetric section, mode n (k = n pi / L). rhoId = diametral rotary inertia per
/// length [kg m], rhoIp = polar inertia per length [kg m] (= 2 rhoId for a circular
/// section), spin [rad/s]. Solves exactly
///   (rhoA + rhoId k^2) w^2 -/+ rhoIp Spin k^2 w - EI k^4 = 0.
/// Derivation in ExactBeam.cpp. Only |spin| matters (forward is defined relative to it).
WhirlPair calcRayleighShaftWhirl(double length, double EI, double rhoA, double rhoId, double rhoIp, double spin, int n);

/// Static tip deflection [m] of a Timoshenko cantilever (clamped at x = 0) under a
/// transverse tip load P [N]: P L^3 / (3 EI) + P L / kGA (kGA = inf -> Euler-Bernoulli).
double calcCantileverTipDeflection(double P, double length, double EI, double kGA);

/// Exact field transfer matrix of a uniform segment of length x at frequency omega:
/// y(x) = T y(0) with state y = (w, psi, M, Q) in SI units and the sign conventions
/// above (T = exp(A x) of the first-order system). Computed as a product of short,
/// balanced sub-segment exponentials. Note the entries grow like exp(beta x): for
/// x much longer than a wavelength T is physically ill-conditioned -- the eigenvalue
/// solver does not use long-segment transfer matrices for that reason.
Eigen::Matrix4d calcFieldTransferMatrix(const UniformBeam& beam, double omega, double x);

}  // namespace analytic
}  // namespace flexmech

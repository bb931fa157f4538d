#pragma once
/** @file
Frequency response functions of the linearized rotor (`flexmech
response --force`).

About the steady spin Omega (RotorModel.h) the linearized equations
M x.. + C(Omega) x. + K x = f(t), C holding the gyroscopic terms, answer a
harmonic force f = Re(e_j e^{i w t}) of unit amplitude on coordinate j (a force
[N] on a displacement, a moment [N m] on a rotation, physical signs) with
x = Re(X e^{i w t}),

    (K - w^2 M + i w C) X = e_j,       H_ij(w) = X_i,

the receptance from input j to output i [m/N, rad/N, m/(N m), rad/(N m)].
With user constraints (a non-empty basis N, x = N eta) the reduced system
N^T Z N eta = N^T e_j is solved and H_ij = (N eta)_i. |H| is the amplitude per
unit force and arg H the phase of the output relative to the force (negative:
the output lags).

For a non-spinning rotor with symmetric K, C and M (bearings without
cross-coupling) H is symmetric, H_ij = H_ji (Maxwell-Betti reciprocity); the
gyroscopic matrix (skew) and cross-coupled bearings break that. The
excitation frequency w is independent of the spin speed Omega: the spin only
sets C(Omega) (and nothing else: the reference is the unloaded steady spin).
*/
#include <complex>
#include <vector>

#include "flexmech/analyses/RotorModel.h"

namespace flexmech {

struct FrequencyResponsePoint {
  double frequency = 0;    ///< w [rad/s]
  std::complex<double> H;  ///< receptance from the input to the output coordinate
};

/// input, output: indices into lin.coordinates. Throws std::invalid_argument for
/// an index out of range, a non-finite frequency, or a singular dynamic
/// stiffness (w = 0 on a rotor that nothing holds, an undamped resonance hit
/// exactly): the message names the frequency.
std::vector<FrequencyResponsePoint> calcFrequencyResponse(const LinearizedRotor& lin, int input, int output,
                                                          const std::vector<double>& frequencies);

}  // namespace flexmech

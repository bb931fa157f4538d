#pragma once
/** @file
Steady-state unbalance response from the linearized rotor (RotorModel.h).

At each reference speed Omega the rotor is linearized about steady spin,
M x.. + C(Omega) x. + K x = f(t), with C holding the gyroscopic terms. An
unbalance m e at angle theta_0 on a node of shaft s (Unbalance.h) turning at
Omega_s = ratio_s Omega loads that node's V and W with

    F_V + i F_W = m e Omega_s^2 e^{i (Omega_s t + theta_0)},

that is f = Re(F e^{i Omega_s t}) with F_V = m e Omega_s^2 e^{i theta_0},
F_W = -i F_V; the response is x = Re(X e^{i Omega_s t}) with

    (K - Omega_s^2 M + i Omega_s C) X = F.

A station's V(t) = |X_V| cos(Omega_s t + arg X_V): amplitude |X_V| and phase
arg X_V, measured from the unbalance reference (the node's spin angle). All
unbalances must turn at one frequency (on shafts of one |ratio|). Node shafts
only: a modal shaft's V and W are combinations of carriers (refused). The
linearization is the ForceElements one, which leaves the unbalance forces out
of the matrices (they are the excitation).
*/
#include <complex>
#include <vector>

#include "flexmech/analyses/RotorModel.h"

namespace flexmech {

struct UnbalanceLoad {
  int shaft = 0;  ///< index in the rotor model's shafts
  int node = 0;
  double massEccentricity = 0;  ///< m e [kg m]
  double phase = 0;             ///< theta_0 [rad], from the node's y axis towards z
};

struct UnbalanceResponsePoint {
  double speed = 0;           ///< reference speed Omega [rad/s]
  double frequency = 0;       ///< excitation Omega_s [rad/s]
  std::complex<double> V, W;  ///< complex amplitudes at the station [m]
};

/// Throws std::invalid_argument for no loads, loads on shafts of different
/// |speed ratio|, a modal shaft or a station that does not carry V and W.
std::vector<UnbalanceResponsePoint> calcUnbalanceResponse(const RotorModel& rotor,
                                                          const std::vector<UnbalanceLoad>& loads,
                                                          const std::vector<double>& speeds, int shaft, int node);

}  // namespace flexmech

#pragma once
/** @file
Campbell diagram and critical speeds from modes computed at a list of speeds.
Pure Eigen: the modes come from any function of the speed (e.g.
RotorModel::calcModes), so this file does not depend on Simbody.

The diagram holds, for each speed Omega_j (increasing) and mode k (sorted by
damped frequency at each speed, k < numModes), the damped frequency
omega_d,k(Omega_j) [rad/s], the damping ratio and the whirl label.

Critical speeds for an excitation of order m (1 for unbalance, the tooth
number for tooth passing, ...): the speeds where omega_d,k(Omega) = m |Omega|,
found as sign changes of omega_d,k - m |Omega| between neighbouring speeds and
refined by linear interpolation (so the grid must resolve the curves). Sorted
curves are continuous even where modes cross, so every intersection of the set
of curves with the line is found once.
*/
#include <functional>
#include <string>
#include <vector>

#include "flexmech/element/ModalSolver.h"

namespace flexmech {

struct CampbellDiagram {
  std::vector<double> speeds;             ///< [rad/s]
  Eigen::MatrixXd frequencies;            ///< speeds x modes, damped [rad/s]
  Eigen::MatrixXd dampingRatios;          ///< speeds x modes
  std::vector<std::vector<Whirl>> whirl;  ///< [speed][mode]
  int getNumModes() const { return static_cast<int>(frequencies.cols()); }
};

/// Throws std::invalid_argument if speeds are not increasing or numModes < 1,
/// std::runtime_error if some speed has fewer than numModes oscillating modes.
CampbellDiagram calcCampbellDiagram(const std::function<std::vector<ComplexMode>(double)>& modesAt,
                                    const std::vector<double>& speeds, int numModes);

struct CriticalSpeed {
  double order = 1;           ///< m
  int mode = 0;               ///< sorted mode index
  double speed = 0;           ///< [rad/s]
  double frequency = 0;       ///< m |speed| [rad/s]
  Whirl whirl = Whirl::None;  ///< label at the nearer grid speed
};

std::vector<CriticalSpeed> findCriticalSpeeds(const CampbellDiagram& diagram, const std::vector<double>& orders);

/// CSV: speed, then f_k [rad/s], zeta_k, whirl_k for each mode.
void writeCampbellCsv(const CampbellDiagram& diagram, const std::string& path);

}  // namespace flexmech

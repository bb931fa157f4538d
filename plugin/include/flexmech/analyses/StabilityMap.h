#pragma once
/** @file
Logarithmic decrement and the stability map over speed. Pure Eigen,
like Campbell.h.

A mode of eigenvalue lambda = -zeta omega_n + i omega_d decays by the factor
exp(-zeta omega_n T_d) over one damped period T_d = 2 pi / omega_d, so its
logarithmic decrement is

    delta = ln(x_k / x_{k+1}) = 2 pi zeta / sqrt(1 - zeta^2) = -2 pi Re(lambda) / |Im(lambda)|,

positive for a decaying mode, negative for a growing (unstable) one; the API 684
convention that ROSS also reports. Only oscillating modes (|zeta| < 1) have one:
for |zeta| >= 1 calcLogDecrement returns +inf (overdamped, decaying) or -inf
(growing without oscillation), never NaN.

Stability map: delta of every mode of a Campbell diagram (sorted by damped
frequency at each speed, as there) against speed. Onset speeds of instability:
where a mode's delta changes sign from positive to negative between
neighbouring speeds, refined by linear interpolation (the grid must resolve
the curves, as for critical speeds). An undamped mode (a torsional mode with no
damper) has delta = 0 up to the eigensolver's rounding, about 1e-14 either way:
|delta| <= kNeutralLogDecrement counts as neutral, neither stable nor
unstable, so rounding never makes a threshold.
*/
#include <vector>

#include "flexmech/analyses/Campbell.h"

namespace flexmech {

/// |delta| at most this is an undamped (neutral) mode, not a sign.
constexpr double kNeutralLogDecrement = 1e-9;

/// delta from the damping ratio (see the file comment).
double calcLogDecrement(double dampingRatio);

/// speeds x modes, the diagram's delta.
Eigen::MatrixXd calcLogDecrements(const CampbellDiagram& diagram);

struct StabilityThreshold {
  int mode = 0;       ///< sorted mode index
  double speed = 0;   ///< [rad/s] where delta crosses zero
  bool onset = true;  ///< true: stable below, unstable above; false: the reverse
};

/// Every sign change of delta along the speed grid, in order of mode then speed:
/// between successive speeds where |delta| > kNeutralLogDecrement (neutral
/// points in between are stepped over) with opposite signs and the same whirl
/// label (sorted by frequency, forward and backward modes swap places; such a
/// swap changes the sorted mode, not its stability).
std::vector<StabilityThreshold> findStabilityThresholds(const CampbellDiagram& diagram);

}  // namespace flexmech

#include "flexmech/analyses/StabilityMap.h"

#include <cmath>
#include <limits>

namespace flexmech {

double calcLogDecrement(double zeta) {
  if (zeta >= 1) return std::numeric_limits<double>::infinity();
  if (zeta <= -1) return -std::numeric_limits<double>::infinity();
  return 2 * M_PI * zeta / std::sqrt(1 - zeta * zeta);
}

Eigen::MatrixXd calcLogDecrements(const CampbellDiagram& diagram) {
  return diagram.dampingRatios.unaryExpr([](double zeta) { return calcLogDecrement(zeta); });
}

std::vector<StabilityThreshold> findStabilityThresholds(const CampbellDiagram& diagram) {
  const Eigen::MatrixXd delta = calcLogDecrements(diagram);
  std::vector<StabilityThreshold> out;
  const double t = kNeutralLogDecrement;
  for (int k = 0; k < diagram.getNumModes(); ++k) {
    // The last grid speed where delta had a sign (beyond the neutral band): a
    // change of sign is found across neutral points in between too.
    long last = -1;
    for (size_t j = 0; j < diagram.speeds.size(); ++j) {
      const double b = delta(j, k);
      if (!std::isfinite(b) || std::abs(b) <= t) continue;
      // Sorted by frequency, mode k may be another mode at the next speed (forward
      // and backward whirl swap places): a change of whirl is no threshold.
      const bool sameMode = last >= 0 && diagram.whirl[last][k] == diagram.whirl[j][k];
      if (sameMode && (delta(last, k) > 0) != (b > 0)) {
        // Linear interpolation of delta between the two speeds.
        const double a = delta(last, k), s0 = diagram.speeds[last], s1 = diagram.speeds[j];
        out.push_back({k, s0 + (s1 - s0) * a / (a - b), a > 0});
      }
      last = static_cast<long>(j);
    }
  }
  return out;
}

}  // namespace flexmech

#include "flexmech/analyses/UnbalanceResponse.h"

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>
#include <string>

namespace flexmech {

std::vector<UnbalanceResponsePoint> calcUnbalanceResponse(const RotorModel& rotor,
                                                          const std::vector<UnbalanceLoad>& loads,
                                                          const std::vector<double>& speeds, int shaft, int node) {
  if (loads.empty()) throw std::invalid_argument("unbalance response: the scene has no [[unbalances]]");
  const double ratio = std::abs(rotor.getSpeedRatio(loads.front().shaft));
  for (const UnbalanceLoad& l : loads)
    if (std::abs(std::abs(rotor.getSpeedRatio(l.shaft)) - ratio) > 1e-12 * ratio)
      throw std::invalid_argument(
          "unbalance response: unbalances on shafts turning at different speeds excite "
          "different frequencies; one frequency only");
  using cd = std::complex<double>;
  const cd i(0, 1);
  std::vector<UnbalanceResponsePoint> out;
  for (const double speed : speeds) {
    const LinearizedRotor lin = rotor.linearize(speed, LinearizationMethod::ForceElements);
    const int n = static_cast<int>(lin.M.rows());
    Eigen::VectorXcd F = Eigen::VectorXcd::Zero(n);
    double w = 0;
    for (const UnbalanceLoad& l : loads) {
      w = speed * rotor.getSpeedRatio(l.shaft);
      const int v = lin.indexOf(l.shaft, l.node, Uy), ww = lin.indexOf(l.shaft, l.node, Uz);
      if (v < 0 || ww < 0)
        throw std::invalid_argument("unbalance response: node " + std::to_string(l.node) + " of shaft '" +
                                    rotor.getShaft(l.shaft).getName() +
                                    "' has no V and W coordinates (a modal shaft, or no lateral coordinates)");
      const cd Fv = l.massEccentricity * w * w * std::exp(i * l.phase);
      F(v) += Fv;
      F(ww) += -i * Fv;
    }
    const int v = lin.indexOf(shaft, node, Uy), ww = lin.indexOf(shaft, node, Uz);
    if (v < 0 || ww < 0) throw std::invalid_argument("unbalance response: the station has no V and W coordinates");
    const Eigen::MatrixXcd Z = lin.K.cast<cd>() - (w * w) * lin.M.cast<cd>() + (i * w) * lin.C.cast<cd>();
    const Eigen::VectorXcd X = Z.partialPivLu().solve(F);
    out.push_back({speed, w, X(v), X(ww)});
  }
  return out;
}

}  // namespace flexmech

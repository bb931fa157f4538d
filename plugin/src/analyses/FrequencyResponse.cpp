#include "flexmech/analyses/FrequencyResponse.h"

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>
#include <string>

namespace flexmech {

std::vector<FrequencyResponsePoint> calcFrequencyResponse(const LinearizedRotor& lin, int input, int output,
                                                          const std::vector<double>& frequencies) {
  const int n = static_cast<int>(lin.coordinates.size());
  if (input < 0 || input >= n || output < 0 || output >= n)
    throw std::invalid_argument("frequency response: input " + std::to_string(input) + " or output " +
                                std::to_string(output) + " is not one of the " + std::to_string(n) + " coordinates");
  using cd = std::complex<double>;
  const cd i(0, 1);
  const bool reduced = lin.basis.size() > 0;
  const Eigen::MatrixXcd N =
      reduced ? Eigen::MatrixXcd(lin.basis.cast<cd>()) : Eigen::MatrixXcd(Eigen::MatrixXcd::Identity(n, n));
  const Eigen::MatrixXcd M = N.adjoint() * lin.M.cast<cd>() * N, C = N.adjoint() * lin.C.cast<cd>() * N,
                         K = N.adjoint() * lin.K.cast<cd>() * N;
  const Eigen::VectorXcd e = N.adjoint() * Eigen::VectorXcd::Unit(n, input);
  std::vector<FrequencyResponsePoint> out;
  out.reserve(frequencies.size());
  for (const double w : frequencies) {
    if (!std::isfinite(w)) throw std::invalid_argument("frequency response: frequencies must be finite");
    const Eigen::MatrixXcd Z = K - (w * w) * M + (i * w) * C;
    // Full pivoting to see a singular Z (an unsupported rigid motion at w = 0, an
    // undamped resonance hit exactly) instead of returning inf or NaN.
    Eigen::FullPivLU<Eigen::MatrixXcd> lu(Z);
    lu.setThreshold(1e-13);
    if (lu.rank() < Z.rows())
      throw std::invalid_argument(
          "frequency response: the dynamic stiffness K - w^2 M + i w C is singular at w = " + std::to_string(w) +
          " rad/s (a rigid motion nothing holds, or an undamped natural frequency)");
    const Eigen::VectorXcd X = N * lu.solve(e);
    out.push_back({w, X(output)});
  }
  return out;
}

}  // namespace flexmech

#include "flexmech/analyses/Campbell.h"

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>

namespace flexmech {

CampbellDiagram calcCampbellDiagram(const std::function<std::vector<ComplexMode>(double)>& modesAt,
                                    const std::vector<double>& speeds, int numModes) {
  if (numModes < 1)
    throw std::invalid_argument("calcCampbellDiagram: numModes must be at least 1 (got " + std::to_string(numModes) +
                                ")");
  if (speeds.empty()) throw std::invalid_argument("calcCampbellDiagram: no speeds given");
  for (size_t j = 1; j < speeds.size(); ++j)
    if (!(speeds[j] > speeds[j - 1]))
      throw std::invalid_argument("calcCampbellDiagram: speeds must increase (speed " + std::to_string(j) + " = " +
                                  std::to_string(speeds[j]) + " rad/s after " + std::to_string(speeds[j - 1]) + ")");
  CampbellDiagram d;
  d.speeds = speeds;
  const int ns = static_cast<int>(speeds.size());
  d.frequencies.resize(ns, numModes);
  d.dampingRatios.resize(ns, numModes);
  d.whirl.assign(ns, std::vector<Whirl>(numModes, Whirl::None));
  for (int j = 0; j < ns; ++j) {
    const std::vector<ComplexMode> modes = modesAt(speeds[j]);
    int k = 0;
    for (const ComplexMode& m : modes) {
      if (k == numModes) break;
      if (!(m.dampedFrequency > 0)) continue;  // real roots and rigid modes
      d.frequencies(j, k) = m.dampedFrequency;
      d.dampingRatios(j, k) = m.dampingRatio;
      d.whirl[j][k] = m.whirl;
      ++k;
    }
    if (k < numModes)
      throw std::runtime_error("calcCampbellDiagram: only " + std::to_string(k) + " oscillating modes at " +
                               std::to_string(speeds[j]) + " rad/s (asked for " + std::to_string(numModes) + ")");
  }
  return d;
}

std::vector<CriticalSpeed> findCriticalSpeeds(const CampbellDiagram& d, const std::vector<double>& orders) {
  std::vector<CriticalSpeed> out;
  for (double m : orders) {
    if (!(m > 0) || !std::isfinite(m))
      throw std::invalid_argument("findCriticalSpeeds: orders must be positive (got " + std::to_string(m) + ")");
    for (int k = 0; k < d.getNumModes(); ++k)
      for (size_t j = 1; j < d.speeds.size(); ++j) {
        const double a = d.frequencies(j - 1, k) - m * std::abs(d.speeds[j - 1]);
        const double b = d.frequencies(j, k) - m * std::abs(d.speeds[j]);
        if (a == 0 || (a > 0) != (b > 0)) {
          const double t = a == b ? 0.0 : a / (a - b);
          CriticalSpeed c;
          c.order = m;
          c.mode = k;
          c.speed = d.speeds[j - 1] + t * (d.speeds[j] - d.speeds[j - 1]);
          c.frequency = m * std::abs(c.speed);
          c.whirl = d.whirl[t < 0.5 ? j - 1 : j][k];
          out.push_back(c);
        }
      }
  }
  return out;
}

void writeCampbellCsv(const CampbellDiagram& d, const std::string& path) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("writeCampbellCsv: cannot open '" + path + "'");
  f.precision(10);
  f << "speed_rad_s";
  for (int k = 0; k < d.getNumModes(); ++k) f << ",omega_d" << k + 1 << "_rad_s,zeta" << k + 1 << ",whirl" << k + 1;
  f << "\n";
  for (size_t j = 0; j < d.speeds.size(); ++j) {
    f << d.speeds[j];
    for (int k = 0; k < d.getNumModes(); ++k)
      f << "," << d.frequencies(j, k) << "," << d.dampingRatios(j, k) << "," << toString(d.whirl[j][k]);
    f << "\n";
  }
}

}  // namespace flexmech

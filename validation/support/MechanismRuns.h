#pragma once
// Tip-deflection histories of a quick-return scene for a given number of rod
// elements, shared by the convergence study (validation/mechanism_convergence.cpp)
// and its reduced CI test (tests/test_CoupledConvergence.cpp).
//
// A run is the scene file with three overrides: mechanism.rod.elements = n,
// run.duration and run.output_interval; everything else (integrator, accuracy,
// constraint tolerance, initial state on the rigid kinematics) is the scene's.
// Convergence is measured on the time history: max over the common output times
// of |v_n(t) - v_ref(t)|, with v the tip deflection in the paper's rod frame
// (Eq. (29), QuickReturnMechanism.h).
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "flexmech/run/SimulationRunner.h"
#include "flexmech/scene/SceneModel.h"

namespace flexmech::validation {

struct TipHistory {
  int elements = 0;
  std::vector<double> time, v, vPin;  ///< [s], tip v in the paper frame and the pin frame [m]
  double cpuSeconds = 0;
  IntegratorStatistics statistics;
  double calcPeak() const {
    double p = 0;
    for (double x : v) p = std::max(p, std::abs(x));
    return p;
  }
};

/// Runs the scene with `elements` rod elements for `duration` seconds; throws
/// std::runtime_error if the run fails.
inline TipHistory runTipHistory(const std::string& sceneFile, int elements, double duration, double outputInterval) {
  scene::SceneDocument doc = scene::SceneDocument::load(sceneFile);
  doc.applyOverride("mechanism.rod.elements=" + std::to_string(elements));
  std::ostringstream d, dt;
  d.precision(17);
  dt.precision(17);
  d << duration;
  dt << outputInterval;
  doc.applyOverride("run.duration=" + d.str());
  doc.applyOverride("run.output_interval=" + dt.str());
  const scene::SceneModel model(doc);
  const QuickReturnMechanism* m = &model.getMechanism();
  const std::vector<Probe> probes{
      {"v_m", [m](const SimTK::State& s) { return m->calcTipDeflection(s).v; }},
      {"v_pin_m", [m](const SimTK::State& s) { return m->calcTipDeflectionInPinFrame(s).v; }}};
  RunSettings settings = model.getRunSettings();
  settings.showProgress = false;
  std::ostringstream csv;
  const RunResult r = runSimulation(model.getSystem(), model.getInitialState(), probes, settings, csv);
  if (!r.completed)
    throw std::runtime_error(sceneFile + " with " + std::to_string(elements) + " elements: " + r.failure);
  TipHistory h;
  h.elements = elements;
  h.cpuSeconds = r.cpuSeconds;
  h.statistics = r.statistics;
  std::istringstream in(csv.str());
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    std::string t, v, vp;
    std::getline(cells, t, ',');
    std::getline(cells, v, ',');
    std::getline(cells, vp, ',');
    h.time.push_back(std::stod(t));
    h.v.push_back(std::stod(v));
    h.vPin.push_back(std::stod(vp));
  }
  return h;
}

/// max_k |a.v(t_k) - b.v(t_k)| over the common output times (same scene settings).
inline double calcMaxDifference(const TipHistory& a, const TipHistory& b) {
  if (a.time.size() != b.time.size()) throw std::invalid_argument("calcMaxDifference: histories of different lengths");
  double d = 0;
  for (size_t k = 0; k < a.v.size(); ++k) d = std::max(d, std::abs(a.v[k] - b.v[k]));
  return d;
}

}  // namespace flexmech::validation

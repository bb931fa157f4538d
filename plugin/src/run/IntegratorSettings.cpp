#include "flexmech/run/IntegratorSettings.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "flexmech/SimbodyHeaders.h"

namespace flexmech {

const std::vector<std::string>& IntegratorSettings::getTypeNames() {
  static const std::vector<std::string> names{
      "rk-merson", "rk-feldberg",      "rk3", "rk2", "cpodes", "verlet", "semi-explicit-euler2", "explicit-euler",
      "rk4-fixed", "generalized-alpha"};
  return names;
}

void IntegratorSettings::validate() const {
  const auto& names = getTypeNames();
  if (std::find(names.begin(), names.end(), type) == names.end()) {
    std::string allowed;
    for (const auto& n : names) allowed += (allowed.empty() ? "" : ", ") + n;
    throw std::invalid_argument("integrator: unknown type '" + type + "' (allowed: " + allowed + ")");
  }
  auto bad = [](const std::string& what, double v, const std::string& rule) {
    std::ostringstream out;
    out << "integrator: " << what << " must be " << rule << " (got " << v << ")";
    throw std::invalid_argument(out.str());
  };
  if (!(accuracy > 0 && accuracy < 1)) bad("accuracy", accuracy, "in (0, 1)");
  if (!(constraintTolerance > 0 && constraintTolerance < 1))
    bad("constraint_tolerance", constraintTolerance, "in (0, 1)");
  if (!(fixedStep >= 0) || !std::isfinite(fixedStep)) bad("fixed_step", fixedStep, "zero (variable) or positive");
  if (!(maxStep >= 0) || !std::isfinite(maxStep)) bad("max_step", maxStep, "zero (none) or positive");
  if (orderLimit < 0 || orderLimit > 5) bad("order_limit", orderLimit, "0 (default) or 1 to 5");
  if (orderLimit != 0 && type != "cpodes") bad("order_limit", orderLimit, "0 unless the type is cpodes");
  if (type == "rk4-fixed" && fixedStep <= 0) bad("fixed_step", fixedStep, "positive for rk4-fixed");
  if (type == "generalized-alpha" && fixedStep <= 0) bad("fixed_step", fixedStep, "positive for generalized-alpha");
  if (!(rhoInf >= 0 && rhoInf <= 1)) bad("rho_inf", rhoInf, "in [0, 1] (the spectral radius at infinite step)");
  if (newtonIterationLimit < 1) bad("newton_iteration_limit", newtonIterationLimit, "at least 1");
  if (jacobianRefreshSteps < 1) bad("jacobian_refresh_steps", jacobianRefreshSteps, "at least 1");
}

std::unique_ptr<SimTK::Integrator> makeIntegrator(const SimTK::System& system, const IntegratorSettings& s) {
  s.validate();
  std::unique_ptr<SimTK::Integrator> integ;
  if (s.type == "rk-merson")
    integ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
  else if (s.type == "rk-feldberg")
    integ = std::make_unique<SimTK::RungeKuttaFeldbergIntegrator>(system);
  else if (s.type == "rk3")
    integ = std::make_unique<SimTK::RungeKutta3Integrator>(system);
  else if (s.type == "rk2")
    integ = std::make_unique<SimTK::RungeKutta2Integrator>(system);
  else if (s.type == "verlet")
    integ = std::make_unique<SimTK::VerletIntegrator>(system);
  else if (s.type == "semi-explicit-euler2")
    integ = std::make_unique<SimTK::SemiExplicitEuler2Integrator>(system);
  else if (s.type == "explicit-euler")
    integ = std::make_unique<SimTK::ExplicitEulerIntegrator>(system);
  else if (s.type == "cpodes") {
    auto cp = std::make_unique<SimTK::CPodesIntegrator>(system, SimTK::CPodes::BDF, SimTK::CPodes::Newton);
    if (s.orderLimit > 0) cp->setOrderLimit(s.orderLimit);
    integ = std::move(cp);
  } else {
    throw std::invalid_argument("integrator: '" + s.type + "' is stepped by the runner itself, not by Simbody");
  }
  integ->setAccuracy(s.accuracy);
  integ->setConstraintTolerance(s.constraintTolerance);
  if (s.fixedStep > 0) integ->setFixedStepSize(s.fixedStep);
  if (s.maxStep > 0) integ->setMaximumStepSize(s.maxStep);
  return integ;
}

}  // namespace flexmech

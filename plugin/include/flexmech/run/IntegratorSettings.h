#pragma once
/** @file
Which Simbody integrator a run uses, and with what settings.

    type                  Simbody class                        notes
    rk-merson             RungeKuttaMersonIntegrator           4th order, 5 stages, error control
    rk-feldberg           RungeKuttaFeldbergIntegrator         4(5) order
    rk3                   RungeKutta3Integrator                3rd order
    rk2                   RungeKutta2Integrator                2nd order
    cpodes                CPodesIntegrator (BDF, Newton)       implicit; orderLimit 1..5
    verlet                VerletIntegrator                     2nd order, for mechanical systems
    semi-explicit-euler2  SemiExplicitEuler2Integrator         2nd order error estimate
    explicit-euler        ExplicitEulerIntegrator              1st order
    rk4-fixed             (flexmech) classical fixed-step RK4  the paper's method: fixedStep
                                                               required, constraints projected
                                                               after every step
    generalized-alpha     (flexmech) GeneralizedAlphaStepper   implicit, 2nd order, A-stable,
                                                               high-frequency damping set by
                                                               rhoInf; fixedStep required,
                                                               constraints projected after
                                                               every step

accuracy is Simbody's relative local error tolerance; constraintTolerance the
relative tolerance of constraint projection. fixedStep > 0 fixes the step
(Integrator::setFixedStepSize); maxStep > 0 bounds it.

For generalized-alpha (GeneralizedAlphaStepper.h), accuracy is instead the
tolerance of its Newton solve (the largest correction of a state relative to that
state's own scale; the step's truncation error is set by fixedStep alone), and
rhoInf in [0, 1] the spectral radius at h*omega -> infinity: 1 keeps every mode
undamped (trapezoidal rule), 0 removes the highest modes in one step (the most
dissipative, still second order). newtonIterationLimit bounds its Newton solve per
step (a solve that does not converge within it is a failure of the run), and
jacobianRefreshSteps how many steps its Jacobian may be kept at most (it is also
refreshed whenever Newton slows down or fails, so a long interval only saves
refreshes where the kept one still works).
*/
#include <memory>
#include <string>
#include <vector>

namespace SimTK {
class Integrator;
class System;
}  // namespace SimTK

namespace flexmech {

struct IntegratorSettings {
  std::string type = "rk-merson";
  double accuracy = 1e-6;
  double constraintTolerance = 1e-8;
  double fixedStep = 0;  ///< [s]; 0 = variable step
  double maxStep = 0;    ///< [s]; 0 = no bound
  int orderLimit = 0;    ///< cpodes only; 0 = the integrator's default (5)
  /// generalized-alpha only: spectral radius at infinite step (scene key rho_inf). 0.9
  /// by default: damps modes far above 1/h (the rod's shear and rotary-inertia modes,
  /// resolved by no practical step) by 10 % per step while a mode at h*omega = 0.1
  /// loses about 1e-5 of its amplitude per step.
  double rhoInf = 0.9;
  /// generalized-alpha only: Newton iterations per step before the step's solve is
  /// retried with a fresh Jacobian and, failing again, the run fails (C++ only).
  int newtonIterationLimit = 10;
  /// generalized-alpha only: the Jacobian is refreshed at least every this many steps
  /// (scene key jacobian_refresh_steps; GeneralizedAlphaStepper.h). A refresh costs
  /// one realization per column group; a stale Jacobian only slows Newton, it does
  /// not change what Newton converges to.
  int jacobianRefreshSteps = 50;

  static const std::vector<std::string>& getTypeNames();
  /// Throws std::invalid_argument naming the setting, the value and what is allowed.
  void validate() const;
  bool isHandRolledRk4() const { return type == "rk4-fixed"; }
  bool isGeneralizedAlpha() const { return type == "generalized-alpha"; }
  /// Stepped by SimulationRunner itself, not by a Simbody integrator.
  bool isSteppedByRunner() const { return isHandRolledRk4() || isGeneralizedAlpha(); }
};

/// A configured Simbody integrator (not for rk4-fixed or generalized-alpha, which
/// SimulationRunner steps itself).
std::unique_ptr<SimTK::Integrator> makeIntegrator(const SimTK::System& system, const IntegratorSettings& settings);

}  // namespace flexmech

#pragma once
// The uncoupled quick-return mechanism on its own Simbody system, started on the
// rigid kinematics, and a sampled integration of any system; shared by the
// mechanism's tests (test_QuickReturnMechanism, test_SlidingJoint,
// test_MechanismReactions).
#include <functional>
#include <memory>

#include "flexmech/machines/QuickReturnMechanism.h"

namespace flexmech::validation {

/// Integrates from `initial` with RK-Merson (constraint tolerance 1e-9) and calls
/// `report` at `samples` equal intervals up to tEnd, with the state realized to
/// Stage::Acceleration. Returns the final state.
inline SimTK::State integrateWithSamples(const SimTK::MultibodySystem& system, const SimTK::State& initial,
                                         double accuracy, double tEnd, int samples,
                                         const std::function<void(const SimTK::State&)>& report) {
  SimTK::RungeKuttaMersonIntegrator integ(system);
  integ.setAccuracy(accuracy);
  integ.setConstraintTolerance(1e-9);
  SimTK::TimeStepper ts(system, integ);
  ts.initialize(initial);
  for (int k = 1; k <= samples; ++k) {
    ts.stepTo(tEnd * k / samples);
    system.realize(integ.getState(), SimTK::Stage::Acceleration);
    report(integ.getState());
  }
  return integ.getState();
}

/// The mechanism with a driven crank (QuickReturnOptions), `state` initialized on
/// the rigid kinematics and realized to `stage`.
struct UncoupledMechanismRig {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  std::unique_ptr<QuickReturnMechanism> mech;
  SimTK::State state;
  explicit UncoupledMechanismRig(const QuickReturnOptions& o, SimTK::Stage stage = SimTK::Stage::Acceleration) {
    mech = std::make_unique<QuickReturnMechanism>(matter, forces, o);
    state = system.realizeTopology();
    mech->initialize(state);
    system.realize(state, stage);
  }
  /// integrateWithSamples from `state`, which then holds the final state.
  void run(double tEnd, int samples, double accuracy, const std::function<void(const SimTK::State&)>& report) {
    state = integrateWithSamples(system, state, accuracy, tEnd, samples, report);
  }
};

}  // namespace flexmech::validation

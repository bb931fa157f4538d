#pragma once
/** @file
Integrates a power into an energy as a continuous state variable, so that the
integrator advances it with the same error control as the motion:

    E_meter(t) = Int_0^t P(state(tau)) dtau           [J], P in [W]

P is any function of the state that is valid at Stage::Dynamics (e.g. the sum
of the bearings' and the mesh's calcDissipatedPower, minus their excitation
power). Implemented as a Force::Custom that applies no force, owns one
z variable of the force subsystem (allocated at realizeTopology, initial value
0) and sets its derivative at realizeAcceleration.

Use: energy balance checks, E(0) - E(t) = E_meter(t) for the dissipated power.
*/
#include <functional>

#include "flexmech/SimbodyHeaders.h"

namespace flexmech {

class PowerMeter : public SimTK::Force::Custom {
 public:
  PowerMeter() = default;
  /// Throws std::invalid_argument if power is empty.
  PowerMeter(SimTK::GeneralForceSubsystem& forces, std::function<double(const SimTK::State&)> power);
  /// The integrated energy [J] (any stage after Model).
  double getEnergy(const SimTK::State& state) const;
  void setEnergy(SimTK::State& state, double value) const;

 private:
  class Impl;
  const Impl& getImpl() const;
};

}  // namespace flexmech

#pragma once
/** @file
What a shaft drives: a load torque or a rotary damper on one node's spin phi.
With phi. the node's spin rate [rad/s] (NodeLink: on a modal shaft it
includes the torsional modes there), the generalized torque on the spin is

    ConstantTorque   tau = -T_L                      [N m]  (T_L > 0 resists a positive spin;
                                                             it does not reverse with the spin:
                                                             a weight on a winch, not friction)
    Damper           tau = -c phi.                   [N m], c >= 0 [N m s/rad], to ground
                     (a viscous brake, a fan linearized about zero speed)

As an EnergyAccount (EnergyAccount.h): no potential; a damper dissipates
P_d = c phi.^2 [W]; a load torque takes power out of the system as a negative
input, P_in = -T_L phi. [W] (its work leaves to whatever the load is, it is not
dissipated in the model). calcAbsorbedPower gives either as the power the load
takes [W] (the scene's "loads" work probe).

On a scene body's joint (bodyTorque, bodyDamper: one mobility of a pin or a
slider, sign +1) phi. is that coordinate's rate and tau the generalized force on
it (on a slider a force [N] and c in [N s/m]).

In modal analysis (RotorModel) the force is linearized by differencing
(addDifferencedForce): a damper adds c on the spin's damping, a constant torque
adds nothing.
*/
#include <string>

#include "flexmech/SimbodyHeaders.h"
#include "flexmech/bodies/FlexibleShaft.h"
#include "flexmech/forces/EnergyAccount.h"

namespace flexmech {

class RotaryLoad : public EnergyAccount {
 public:
  enum class Kind { ConstantTorque, Damper };
  RotaryLoad() = default;
  /// Throws std::invalid_argument if the node carries no spin or the torque is not finite.
  static RotaryLoad constantTorque(SimTK::GeneralForceSubsystem& forces, const FlexibleShaft& shaft, int node,
                                   double loadTorque);
  /// Throws std::invalid_argument if the node carries no spin or c is negative or not finite.
  static RotaryLoad damper(SimTK::GeneralForceSubsystem& forces, const FlexibleShaft& shaft, int node, double damping);

  /// The same on mobility `mobility` of a body's mobilizer; throws
  /// std::invalid_argument as above or if the body has no such mobility (`what`
  /// names the body in the message).
  static RotaryLoad constantTorque(SimTK::GeneralForceSubsystem& forces, const SimTK::MobilizedBody& body, int mobility,
                                   double loadTorque, const std::string& what);
  static RotaryLoad damper(SimTK::GeneralForceSubsystem& forces, const SimTK::MobilizedBody& body, int mobility,
                           double damping, const std::string& what);

  Kind getKind() const { return kind_; }
  /// T_L [N m] or c [N m s/rad].
  double getValue() const { return value_; }
  const SimTK::Force& getForce() const { return force_; }
  /// The generalized torque on the spin [N m] (Stage::Velocity).
  double calcTorque(const SimTK::State& state) const;
  /// Power the load takes from the system [W]: T_L phi. or c phi.^2.
  double calcAbsorbedPower(const SimTK::State& state) const;

  double calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  double calcDissipatedPower(const SimTK::State& state) const override;
  double calcInputPower(const SimTK::State& state) const override;

 private:
  Kind kind_ = Kind::ConstantTorque;
  double value_ = 0;
  NodeLink node_;
  SimTK::Force force_;
};

}  // namespace flexmech

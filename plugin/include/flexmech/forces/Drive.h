#pragma once
/** @file
What holds a shaft's speed (the paper does not say).

    PrescribedSpeed  phi. = Omega at one node (the paper's scenes use station 1,
                     i.e. node 0 of the driving shaft, by default). On a node
                     shaft it is realised as a Constraint::ConstantSpeed on that
                     node's spin mobility only: a Simbody Motion would prescribe
                     all of the node's mobilities at once (Simbody's Motion has
                     no per-coordinate lock) and so would also freeze its
                     lateral V, W, B, Gamma, which the paper leaves free at
                     station 1 (bearing there). On a modal shaft the spin is the
                     one mobility of the reference Pin (FlexibleShaft.h), so a
                     Motion::Steady prescribes exactly it: the same equations,
                     one constraint equation fewer for Simbody's constrained
                     dynamics to solve (each costs a pass over the tree per
                     evaluation; measured in bench_step, SceneModalEval). The
                     constraint's torque (or the Motion's tau) is the motor
                     torque; its power is the motor power.
    ConstantTorque   a constant generalized force T on the spin (Force::
                     MobilityConstantForce); power T phi..
    SpeedProfile     phi. = Omega(t) at one node, Omega a PiecewiseLinear table
                     of (t, speed) (SpeedProfile.h): a run-up or a coast-down
                     through critical speeds. A Constraint::Custom with one
                     nonholonomic equation on the spin mobility only (the same
                     reason as PrescribedSpeed): velocity error u - Omega(t),
                     its time derivative udot - dOmega/dt (exact, so Simbody
                     need not project). Its torque is the constraint torque.
    TorqueSpeed      a motor torque T(phi.) from a PiecewiseLinear torque-speed
                     curve (held beyond its ends) on the spin, a Force::Custom;
                     power T(phi.) phi.. Linearized (RotorModel) by
                     differencing: its slope -dT/dOmega is a damping on the
                     spin (negative damping where T rises with speed).
    Free             nothing: the drive train keeps a rigid torsional mode.

On a scene body's joint (a pin's angle or a slider's position: the body's
mobility `mobility`, its sign +1) the same four kinds act on that one
coordinate: "torque" is then the generalized force on it (a force [N] on a
slider) and "speed" its rate ([m/s] on a slider). A prescribed speed there is a
Constraint::ConstantSpeed (or the profile's Constraint::Custom) on the mobility,
as on a node shaft: the body's other mobilities, if any, stay free.

In modal analysis the prescribed spin's coordinate (PrescribedSpeed and
SpeedProfile alike: the reference is a steady spin) is not free: its
perturbation is zero, so its row and column are removed (RotorModel.h).

Units: rad/s, N m, W.
*/
#include <string>
#include <vector>

#include "flexmech/SimbodyHeaders.h"
#include "flexmech/bodies/FlexibleShaft.h"
#include "flexmech/forces/EnergyAccount.h"
#include "flexmech/forces/LinearForce.h"
#include "flexmech/forces/SpeedProfile.h"

namespace flexmech {

class Drive : public EnergyAccount {
 public:
  enum class Kind { PrescribedSpeed, ConstantTorque, SpeedProfile, TorqueSpeed, Free };

  /// Free spin (no drive).
  Drive() = default;
  /// The constraint joins the node body's matter subsystem (`matter`, named
  /// for symmetry with constantTorque's force subsystem). Throws
  /// std::invalid_argument if the node carries no spin or speed is not finite.
  static Drive prescribedSpeed(SimTK::SimbodyMatterSubsystem& matter, const FlexibleShaft& shaft, int node,
                               double speed);
  static Drive constantTorque(SimTK::GeneralForceSubsystem& forces, const FlexibleShaft& shaft, int node,
                              double torque);
  /// phi. = profile(t) (t the State's time) at the node. Throws
  /// std::invalid_argument if the node carries no spin.
  static Drive speedProfile(SimTK::SimbodyMatterSubsystem& matter, const FlexibleShaft& shaft, int node,
                            const PiecewiseLinear& profile);
  /// T = curve(phi.) on the node's spin [N m].
  static Drive torqueSpeed(SimTK::GeneralForceSubsystem& forces, const FlexibleShaft& shaft, int node,
                           const PiecewiseLinear& curve);

  /// The same drives on mobility `mobility` of a body's mobilizer (a rigid body's
  /// pin or slider). Throw std::invalid_argument if the body has no such mobility
  /// or a value is not finite; `what` names the body in the message.
  static Drive prescribedSpeed(SimTK::SimbodyMatterSubsystem& matter, const SimTK::MobilizedBody& body, int mobility,
                               double speed, const std::string& what);
  static Drive speedProfile(SimTK::SimbodyMatterSubsystem& matter, const SimTK::MobilizedBody& body, int mobility,
                            const PiecewiseLinear& profile, const std::string& what);
  static Drive constantTorque(SimTK::GeneralForceSubsystem& forces, const SimTK::MobilizedBody& body, int mobility,
                              double torque, const std::string& what);
  static Drive torqueSpeed(SimTK::GeneralForceSubsystem& forces, const SimTK::MobilizedBody& body, int mobility,
                           const PiecewiseLinear& curve, const std::string& what);

  Kind getKind() const { return kind_; }
  /// Default speed (prescribed) [rad/s] or torque (constant torque) [N m]; for
  /// SpeedProfile the speed at t = 0, for TorqueSpeed the torque at rest.
  double getValue() const { return value_; }
  /// The profile Omega(t) (SpeedProfile) or the curve T(Omega) (TorqueSpeed).
  const PiecewiseLinear& getTable() const { return table_; }
  /// PrescribedSpeed or SpeedProfile.
  bool prescribesSpeed() const { return kind_ == Kind::PrescribedSpeed || kind_ == Kind::SpeedProfile; }
  /// The Simbody force of a ConstantTorque or TorqueSpeed drive (for RotorModel's
  /// ForceElements method); an empty handle otherwise.
  const SimTK::Force& getForce() const { return force_; }
  /// Changes the prescribed speed in a state (PrescribedSpeed only; throws otherwise).
  void setSpeed(SimTK::State& state, double speed) const;
  /// Drive torque on the spin [N m]: the constraint torque (needs
  /// Stage::Acceleration), the constant torque or T(phi.) (Stage::Velocity); 0
  /// when free.
  double calcTorque(const SimTK::State& state) const;
  /// Power delivered to the rotor [W] = torque * spin rate.
  double calcPower(const SimTK::State& state) const;
  /// As an EnergyAccount (EnergyAccount.h): no potential, no dissipation, and the
  /// input power is calcPower (Stage::Acceleration for a prescribed speed).
  double calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  double calcDissipatedPower(const SimTK::State&) const override { return 0; }
  double calcInputPower(const SimTK::State& state) const override { return calcPower(state); }
  /// Coordinates the drive removes from the free ones (the prescribed spin).
  std::vector<MobilityRef> getPrescribedMobilities() const;
  /// The driven node's spin coordinate (a TorqueSpeed drive on a modal shaft's node
  /// whose spin is a combination of modal coordinates: an empty MobilityRef).
  const MobilityRef& getSpinMobility() const { return spin_; }

 private:
  Kind kind_ = Kind::Free;
  double value_ = 0;
  MobilityRef spin_;
  NodeLink node_;
  SimTK::Constraint::ConstantSpeed constraint_;  ///< PrescribedSpeed on node shafts
  SimTK::Motion::Steady motion_;                 ///< PrescribedSpeed on modal shafts: the reference Pin's spin
  SimTK::Constraint profileConstraint_;          ///< SpeedProfile
  SimTK::Force force_;                           ///< ConstantTorque, TorqueSpeed
  PiecewiseLinear table_;
};

}  // namespace flexmech

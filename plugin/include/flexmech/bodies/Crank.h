#pragma once
/** @file
The rigid crank O-J of the quick-return mechanism (paper section 2.2.1).

Crank frame C: origin at the crank centre O, z along the crank (rotation) axis,
x along the crank; the pin J sits at (l_c, 0, 0). Inertia (not given by the
paper, an assumption): a slender bar of mass m_c and length l_c from O to J, i.e.
mass centre (l_c/2, 0, 0), inertia about O: I_xx = 0 (about its own axis),
I_yy = I_zz = m_c l_c^2 / 3 (m_c l_c^2 / 12 about its centre).

Two ways to mount it:
  welded  to any MobilizedBody (the rotor's station-11 node body in the coupled
          case) at X_PC;
  driven  on a Pin to a parent (Ground, uncoupled case: every deflection at O held
          zero) about C_z, at constant speed by a Constraint::ConstantSpeed on the
          pin (its torque is the drive torque, its power the drive power).
  on a modal station  no body of its own (a modal shaft has no node body): the
          sliding joint moves the pin with the station (SlidingJoint.h) and the
          crank's inertia joins the shaft (QuickReturnMechanism.h).
*/
#include "flexmech/SimbodyHeaders.h"

namespace flexmech {

class Crank {
 public:
  Crank() = default;
  static Crank welded(SimTK::SimbodyMatterSubsystem& matter, const SimTK::MobilizedBody& parent,
                      const SimTK::Transform& X_PC, double length, double mass);
  static Crank driven(SimTK::SimbodyMatterSubsystem& matter, const SimTK::MobilizedBody& parent,
                      const SimTK::Transform& X_PC, double length, double mass, double speed);
  static Crank onModalStation(double length, double mass);
  /// Slender bar about O in C (see the file comment).
  static SimTK::MassProperties calcMassProperties(double length, double mass);

  bool isDriven() const { return driven_; }
  bool hasBody() const { return !body_.isEmptyHandle(); }
  const SimTK::MobilizedBody& getBody() const { return body_; }
  double getLength() const { return length_; }
  double getMass() const { return mass_; }
  double getSpeed() const { return speed_; }
  SimTK::Vec3 getPinStation() const { return SimTK::Vec3(length_, 0, 0); }
  SimTK::Vec3 getAxis() const { return SimTK::Vec3(0, 0, 1); }

  /// Driven crank only (throw otherwise): pin angle and rate, set them.
  double getAngle(const SimTK::State& state) const;
  void setAngle(SimTK::State& state, double angle) const;
  void setSpeed(SimTK::State& state, double speed) const;
  /// Drive torque about C_z [N m] (Stage::Acceleration) and power [W]; 0 if welded.
  double calcDriveTorque(const SimTK::State& state) const;
  double calcDrivePower(const SimTK::State& state) const;

 private:
  bool driven_ = false;
  double length_ = 0, mass_ = 0, speed_ = 0;
  SimTK::MobilizedBody body_;
  SimTK::Constraint::ConstantSpeed drive_;
};

}  // namespace flexmech

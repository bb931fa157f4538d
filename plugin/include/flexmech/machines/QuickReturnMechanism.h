#pragma once
/** @file
The quick-return mechanism of the paper (sections 2.2-2.3) assembled from
Crank, FlexibleRod and SlidingJoint, with the probes the paper reports.

Placement. The paper's fixed frame O-XYZ (X the crank/shaft axis, the mechanism
in the Y-Z plane) sits in Ground at X_GO. The crank turns about X; crank angle
phi0 is measured from +Y towards +Z. The rod's pivot A is at l_g k, its Pin
turns about X, and the rod frame F (FlexibleRod.h) at pin angle theta has
x = sin(theta) j - cos(theta) k, y = cos(theta) j + sin(theta) k, z = i:
theta is the paper's phi of Eq. (29).

Uncoupled scene (Fig. 7): crank on a Pin to Ground at O, driven at constant
speed, every deflection at O zero. Coupled scene: the crank is welded to a
given body (the rotor's station-11 node) and nothing is driven here.

Probes
------
 - Tip deflections at B in the paper's rod frame R_p (Eq. (29) from the crank
   angle phi0 by the chosen formula, crank centre at its undisplaced position O):
   with delta = theta - phi(phi0) the rigid angle between F and R_p,
       u = cos(delta)(L + u_N) - sin(delta) v_N - L,
       v = sin(delta)(L + u_N) + cos(delta) v_N,      w = w_N,
       gamma = gamma_N + delta,  beta = beta_N   (small-angle, as the paper's).
   phi0 is read from the crank's orientation (atan2 of its x axis in O-XYZ).
   calcTipDeflectionInPinFrame uses instead the frame through A and the actual
   (displaced) pin J (the paper does not say which frame it uses: both are
   reported in the coupled case; in the uncoupled case with the exact geometry the
   two coincide).
 - Joint station s along the rod and its rate; constraint residuals.
 - Reaction forces: joint on the rod, pin A on the rod (Ground frame).
 - Energy: kinetic of the mechanism's bodies, rod strain energy, drive work
   (integrated drive power, uncoupled), dissipation (integrated damping power).
*/
#include <limits>
#include <memory>

#include "flexmech/SimbodyHeaders.h"
#include "flexmech/element/ModalSolver.h"
#include "flexmech/analyses/ConstrainedLinearization.h"
#include "flexmech/bodies/Crank.h"
#include "flexmech/bodies/FlexibleRod.h"
#include "flexmech/machines/QuickReturnGeometry.h"
#include "flexmech/constraints/SlidingJoint.h"
#include "flexmech/forces/PowerMeter.h"

namespace flexmech {

/// The machine's data and the model's choices. There is no default machine: the
/// geometry (pivotDistance, crankLength), the crank's mass and the rod describe a
/// particular mechanism, so they start unset (NaN, no rod stations) and validate()
/// (called by every constructor) refuses options that leave one of them out,
/// naming it. The model's choices have neutral defaults: the exact triangle for
/// the rod angle, the rotational condition on, a crank at rest and at angle 0.
struct QuickReturnOptions {
  static constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();
  double pivotDistance = kUnset;                          ///< l_g [m], required
  double crankLength = kUnset;                            ///< l_c [m], required, below l_g
  double crankMass = kUnset;                              ///< m_c [kg], required
  RodDescription rod;                                     ///< required: stations from A to beyond l_g + l_c
  RodAngleFormula formula = RodAngleFormula::LawOfSines;  ///< for the paper frame and the start
  bool rotationalCondition = true;                        ///< Eq. (33): the rod's slope follows the crank's tilt
  double smoothing = 0.25;                                ///< SlidingJoint.h
  double crankSpeed = 0;                                  ///< [rad/s]: driven speed (uncoupled), start rate
  double initialCrankAngle = 0;                           ///< [rad] (uncoupled start)

  /// Throws std::invalid_argument naming the first field that is unset or out of
  /// range (and the rod's own problems, RodDescription::validate).
  void validate() const;
};

struct TipDeflection {
  double u = 0, v = 0, w = 0, beta = 0, gamma = 0;
};

struct MechanismEnergy {
  double kinetic = 0;     ///< crank and rod bodies [J]
  double elastic = 0;     ///< rod strain energy [J]
  double driveWork = 0;   ///< integrated drive power (uncoupled) [J]
  double dissipated = 0;  ///< integrated rod damping power [J]
};

class QuickReturnMechanism {
 public:
  /// Uncoupled: crank on a Pin to Ground, driven at options.crankSpeed.
  QuickReturnMechanism(SimTK::SimbodyMatterSubsystem& matter, SimTK::GeneralForceSubsystem& forces,
                       const QuickReturnOptions& options, const SimTK::Transform& X_GO = SimTK::Transform());
  /// Coupled to a modal shaft's node (no body there): the pin moves with the
  /// station, C at R_BC in the node frame (FlexibleShaft.h, modal). The crank's
  /// inertia is the caller's to put on the shaft (SceneModel adds it as a disk
  /// and an unbalance).
  QuickReturnMechanism(SimTK::SimbodyMatterSubsystem& matter, SimTK::GeneralForceSubsystem& forces,
                       const FlexibleShaft& shaft, int node, const SimTK::Rotation& R_BC,
                       const QuickReturnOptions& options, const SimTK::Transform& X_GO);
  /// Coupled: crank welded to crankParent with its frame C (z = rotation axis = X,
  /// x along the crank) at X_BC; the rod's pivot in Ground from X_GO.
  QuickReturnMechanism(SimTK::SimbodyMatterSubsystem& matter, SimTK::GeneralForceSubsystem& forces,
                       const SimTK::MobilizedBody& crankParent, const SimTK::Transform& X_BC,
                       const QuickReturnOptions& options, const SimTK::Transform& X_GO = SimTK::Transform());

  const QuickReturnOptions& getOptions() const { return options_; }
  const QuickReturnGeometry& getGeometry() const { return geometry_; }
  const Crank& getCrank() const { return crank_; }
  const FlexibleRod& getRod() const { return *rod_; }
  const SlidingJoint& getJoint() const { return joint_; }

  /// Start from the undeformed rod on the rigid kinematics: crank at
  /// options.initialCrankAngle (driven crank), rod angle phi(phi0) and rate
  /// phi'(phi0) * crankSpeed; rod nodes at rest relative to F.
  void initialize(SimTK::State& state) const;

  /// Crank angle phi0 from the crank's orientation (Stage::Position), in (-pi, pi].
  double calcCrankAngle(const SimTK::State& state) const;
  TipDeflection calcTipDeflection(const SimTK::State& state) const;
  TipDeflection calcTipDeflectionInPinFrame(const SimTK::State& state) const;
  SlidingJointState calcJointState(const SimTK::State& state) const { return joint_.calcState(state); }
  /// Largest |position error| of the joint (Stage::Position).
  double calcResidual(const SimTK::State& state) const;
  SimTK::Vec3 calcJointForceOnRod(const SimTK::State& state) const { return joint_.calcForceOnRod(state); }
  /// Force of the pin A on the rod, in Ground (Stage::Acceleration).
  SimTK::Vec3 calcPivotForceOnRod(const SimTK::State& state) const;
  /// Needs Stage::Velocity (drive work and dissipation are state variables).
  MechanismEnergy calcEnergy(const SimTK::State& state) const;

 private:
  void build(SimTK::SimbodyMatterSubsystem& matter, SimTK::GeneralForceSubsystem& forces,
             const FlexibleShaft* shaft = nullptr, int node = -1, const SimTK::Rotation& R_BC = SimTK::Rotation());
  TipDeflection tipInFrameRotatedBy(const SimTK::State& state, double delta) const;
  QuickReturnOptions options_;
  QuickReturnGeometry geometry_;
  SimTK::Transform X_GO_;
  Crank crank_;
  std::shared_ptr<FlexibleRod> rod_;
  SlidingJoint joint_;
  PowerMeter driveMeter_, dampingMeter_;
};

}  // namespace flexmech

// RotorModel as a linearizer of a machine built with flexmech parts and the user's own
// Simbody parts: a motor on a Pin joint coupled by a damped Simbody bushing to a
// flexible shaft on bearings with a disk.
//  - With the motor declared as a rotating body, the modes equal an independent
//    finite-difference linearization (linearizeConstrained, ConstrainedLinearization.h)
//    at the true operating point (motor and shaft spinning together), damping included;
//    left at rest, the coupling's damping is linearized about a slip of Omega and the
//    modes differ by far more than the agreement.
//  - A user constraint (the motor held at its speed) goes through the constrained
//    reduction and keeps the coordinate map and the whirl labels.
//  - With the ForceElements method a Simbody force on shaft coordinates that the model
//    was not told about is refused naming it; differenced on request it gives the
//    FiniteDifference modes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "flexmech/analyses/ConstrainedLinearization.h"
#include "flexmech/analyses/RotorModel.h"
#include "flexmech/bodies/FlexibleShaft.h"
#include "flexmech/element/ModalSolver.h"
#include "flexmech/forces/Bearing.h"

namespace {

using flexmech::ComplexMode;
using flexmech::FlexibleShaft;
using flexmech::LinearizationMethod;
using flexmech::RotorModel;
using flexmech::ShaftDescription;

constexpr double kSpeed = 300;  // [rad/s]

ShaftDescription shaftWithDisk() {
  const flexmech::BeamProperties steel =
      flexmech::BeamProperties::from(flexmech::Material::fromModuli(210e9, 80e9, 7850, "steel"),
                                     flexmech::CrossSection::solidCircle(0.02), flexmech::BeamTheory::Timoshenko);
  ShaftDescription d = ShaftDescription::uniform(0.8, 8, steel, "rotor");
  flexmech::ShaftDisk disk;
  disk.node = 4;
  disk.disk.mass = 10;
  disk.disk.polarInertia = 0.05;
  disk.disk.diametralInertia = 0.025;
  d.disks.push_back(disk);
  return d;
}

// The machine: S = Ground's frame (shaft along +x from the origin); the motor's rotor
// turns on a Pin whose axis (the Pin's z) is Ground's x, at node 0; a LinearBushing
// couples its frame M (x along the shaft) to node 0's body frame, both at the origin.
struct MotorMachine {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter;
  SimTK::GeneralForceSubsystem forces;
  FlexibleShaft shaft;
  SimTK::MobilizedBody::Pin motor;
  SimTK::Force::LinearBushing coupling;
  explicit MotorMachine(bool gravity = false)
      : matter(system),
        forces(system),
        shaft(matter, forces, shaftWithDisk()),
        motor(matter.Ground(), SimTK::Transform(SimTK::Rotation(SimTK::Pi / 2, SimTK::YAxis), SimTK::Vec3(0)),
              SimTK::Body::Rigid(SimTK::MassProperties(5.0, SimTK::Vec3(0), SimTK::Inertia(0.01, 0.01, 0.02))),
              SimTK::Transform()),
        coupling(forces, motor, SimTK::Transform(SimTK::Rotation(-SimTK::Pi / 2, SimTK::YAxis), SimTK::Vec3(0)),
                 shaft.updNodeBody(0), SimTK::Transform(),
                 SimTK::Vec6(1e4, 1e3, 1e3, 1e6, 1e6, 1e6),  // torsion (x), tilts [N m/rad]; x, y, z [N/m]
                 SimTK::Vec6(5, 2, 2, 300, 300, 300)) {      // [N m s/rad], [N s/m]
    flexmech::Bearing::isotropic(forces, shaft, 1, 5e6, 200);
    flexmech::Bearing::isotropic(forces, shaft, 8, 5e6, 200);
    if (gravity) SimTK::Force::Gravity(forces, matter, -SimTK::YAxis, 9.81);
  }
};

std::vector<ComplexMode> oscillating(const std::vector<ComplexMode>& modes, double above = 2 * SimTK::Pi) {
  std::vector<ComplexMode> out;
  for (const ComplexMode& m : modes)
    if (m.dampedFrequency > above) out.push_back(m);
  return out;
}

// The finite-difference linearization written independently of RotorModel: every
// mobility of the system, central differences of Simbody's residual in
// linearizeConstrained, about a state built here (shaft nodes and motor at kSpeed).
std::vector<ComplexMode> referenceModes(MotorMachine& m, bool motorHeld) {
  SimTK::State s = m.system.getDefaultState();
  m.shaft.setSpinRate(s, kSpeed);
  m.motor.setOneU(s, SimTK::MobilizerUIndex(0), kSpeed);
  m.system.realize(s, SimTK::Stage::Velocity);
  EXPECT_NEAR(m.coupling.getQDot(s)[0], 0, 1e-12) << "motor and shaft turn together";
  flexmech::ConstrainedLinearizationOptions options;
  options.operatingLoads = false;  // the unloaded reference RotorModel linearizes about
  options.qStep = 1e-6;            // ten times RotorModel's steps: the agreement is not the same arithmetic
  options.relativeUStep = 1e-6;
  const flexmech::ConstrainedLinearization lin = flexmech::linearizeConstrained(m.system, s, options);
  EXPECT_EQ(lin.N.cols(), lin.M.rows() - (motorHeld ? 1 : 0));
  return flexmech::calcStateSpaceModes(lin.Mr, lin.Cr, lin.Kr);
}

void expectSameModes(const std::vector<ComplexMode>& a, const std::vector<ComplexMode>& b, int count,
                     const char* what) {
  ASSERT_GE(static_cast<int>(a.size()), count);
  ASSERT_GE(static_cast<int>(b.size()), count);
  for (int k = 0; k < count; ++k) {
    EXPECT_NEAR(a[k].dampedFrequency, b[k].dampedFrequency, 1e-6 * b[k].dampedFrequency) << what << " mode " << k;
    EXPECT_NEAR(a[k].dampingRatio, b[k].dampingRatio, 1e-6 * std::abs(b[k].dampingRatio) + 1e-9)
        << what << " mode " << k;
  }
}

double largestRelativeDifference(const std::vector<ComplexMode>& a, const std::vector<ComplexMode>& b, int count) {
  double worst = 0;
  for (int k = 0; k < count; ++k) {
    worst = std::max(worst, std::abs(a[k].dampedFrequency / b[k].dampedFrequency - 1));
    worst = std::max(worst, std::abs(a[k].dampingRatio / b[k].dampingRatio - 1));
  }
  return worst;
}

}  // namespace

TEST(RotorModel, MotorOnACouplingSpinsAtTheOperatingPointAndModesEqualFiniteDifferences) {
  MotorMachine m;
  RotorModel model(m.system);
  model.addShaft(m.shaft);
  model.addRotatingBody(m.motor);
  const SimTK::State s = model.calcSteadySpinState(kSpeed);
  EXPECT_EQ(m.motor.getOneU(s, SimTK::MobilizerUIndex(0)), kSpeed);

  const flexmech::LinearizedRotor lin = model.linearize(kSpeed);
  const int motorIndex = lin.indexOfMobility(m.motor.getMobilizedBodyIndex(), 0);
  ASSERT_GE(motorIndex, 0);
  EXPECT_EQ(lin.coordinates[motorIndex].shaft, -1);
  EXPECT_EQ(lin.basis.size(), 0) << "no user constraint: no reduction";
  const std::vector<ComplexMode> modes = oscillating(flexmech::calcRotorModes(lin));
  const std::vector<ComplexMode> reference = oscillating(referenceModes(m, false));
  const int count = 10;
  expectSameModes(modes, reference, count, "motor spinning");
  std::printf("RotorModel against finite differences, motor spinning: largest relative difference %.3e\n",
              largestRelativeDifference(modes, reference, count));
  int forward = 0, backward = 0;
  for (int k = 0; k < count; ++k) {
    forward += modes[k].whirl == flexmech::Whirl::Forward;
    backward += modes[k].whirl == flexmech::Whirl::Backward;
  }
  EXPECT_GT(forward, 0);
  EXPECT_GT(backward, 0);

  // The motor left at rest: the coupling slips at Omega in the reference.
  RotorModel atRest(m.system);
  atRest.addShaft(m.shaft);
  const std::vector<ComplexMode> wrong = oscillating(atRest.calcModes(kSpeed));
  const double difference = largestRelativeDifference(wrong, reference, count);
  for (int k = 0; k < 4; ++k)
    std::printf("mode %d: %.6f Hz zeta %.6e (finite differences %.6f Hz zeta %.6e; motor at rest %.6f Hz zeta %.6e)\n",
                k + 1, modes[k].dampedFrequency / (2 * SimTK::Pi), modes[k].dampingRatio,
                reference[k].dampedFrequency / (2 * SimTK::Pi), reference[k].dampingRatio,
                wrong[k].dampedFrequency / (2 * SimTK::Pi), wrong[k].dampingRatio);
  std::printf("largest relative difference with the motor at rest: %.3e\n", difference);
  EXPECT_GT(difference, 1e-4) << "the test must see the wrong reference";
}

// The motor held at its speed by a constraint of the user's (not a flexmech Drive):
// reduced through the null space of its Jacobian, modes equal the constrained
// finite-difference linearization; the shapes come back on the listed coordinates,
// with zero motion of the held motor, and whirl labels.
TEST(RotorModel, UserConstraintGoesThroughTheConstrainedReductionKeepingTheCoordinateMap) {
  MotorMachine m(true);
  SimTK::Constraint::ConstantSpeed(m.motor, SimTK::MobilizerUIndex(0), kSpeed);
  RotorModel model(m.system);
  model.addShaft(m.shaft);
  model.addRotatingBody(m.motor);
  const flexmech::LinearizedRotor lin = model.linearize(kSpeed);
  const int n = static_cast<int>(lin.coordinates.size());
  ASSERT_EQ(lin.basis.rows(), n);
  EXPECT_EQ(lin.basis.cols(), n - 1);
  EXPECT_LT((lin.basis.transpose() * lin.basis - Eigen::MatrixXd::Identity(n - 1, n - 1)).norm(), 1e-12);
  const int motorIndex = lin.indexOfMobility(m.motor.getMobilizedBodyIndex(), 0);
  ASSERT_GE(motorIndex, 0);
  const std::vector<ComplexMode> modes = oscillating(flexmech::calcRotorModes(lin));
  const std::vector<ComplexMode> reference = oscillating(referenceModes(m, true));
  const int count = 10;
  expectSameModes(modes, reference, count, "motor held");
  std::printf("RotorModel against finite differences, motor held: largest relative difference %.3e\n",
              largestRelativeDifference(modes, reference, count));
  int labelled = 0;
  for (int k = 0; k < count; ++k) {
    ASSERT_EQ(modes[k].shape.size(), n);
    EXPECT_LT(std::abs(modes[k].shape(motorIndex)), 1e-9) << "mode " << k << ": the held motor moves";
    labelled += modes[k].whirl != flexmech::Whirl::None;
  }
  EXPECT_GT(labelled, count / 2);
}

// ForceElements knows only the matrices it was given: an unregistered damper from
// Ground to the disk node (a Simbody LinearBushing) is refused naming it; gravity on
// the node bodies, which has no stiffness there, passes. Differenced on request, the
// modes equal the FiniteDifference ones, and the damper's damping is in them.
TEST(RotorModel, ForceElementsRefusesAForgottenForceAndDifferencesItOnRequest) {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  FlexibleShaft shaft(matter, forces, shaftWithDisk());
  const flexmech::Bearing left = flexmech::Bearing::isotropic(forces, shaft, 0, 5e6, 200);
  const flexmech::Bearing right = flexmech::Bearing::isotropic(forces, shaft, 8, 5e6, 200);
  SimTK::Force::Gravity(forces, matter, -SimTK::YAxis, 9.81);
  const SimTK::Force::LinearBushing damper(forces, matter.Ground(), SimTK::Transform(SimTK::Vec3(0.4, 0, 0)),
                                           shaft.updNodeBody(4), SimTK::Transform(), SimTK::Vec6(0),
                                           SimTK::Vec6(0, 0, 0, 0, 800, 800));
  RotorModel model(system);
  model.addShaft(shaft);
  model.addBearing(left);
  model.addBearing(right);
  try {
    model.linearize(kSpeed, LinearizationMethod::ForceElements);
    FAIL() << "a forgotten force was ignored";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    std::printf("refused: %s\n", what.c_str());
    EXPECT_NE(what.find("Force::LinearBushing"), std::string::npos) << what;
    EXPECT_NE(what.find("force " + std::to_string(int(damper.getForceIndex()))), std::string::npos) << what;
    EXPECT_EQ(what.find("Force::Gravity"), std::string::npos) << what;
  }
  model.addDifferencedForce(damper);
  const std::vector<ComplexMode> elements = oscillating(model.calcModes(kSpeed, LinearizationMethod::ForceElements));
  const std::vector<ComplexMode> differences = oscillating(model.calcModes(kSpeed));
  expectSameModes(elements, differences, 8, "ForceElements + differenced damper");
  std::printf("ForceElements + differenced damper against FiniteDifference: largest relative difference %.3e\n",
              largestRelativeDifference(elements, differences, 8));

  RotorModel withoutDamper(system);  // what ignoring it would have given
  withoutDamper.addShaft(shaft);
  withoutDamper.addBearing(left);
  withoutDamper.addBearing(right);
  withoutDamper.addExcitation(damper);
  const std::vector<ComplexMode> ignored =
      oscillating(withoutDamper.calcModes(kSpeed, LinearizationMethod::ForceElements));
  std::printf("first mode damping ratio: %.6e with the damper, %.6e ignoring it\n", differences[0].dampingRatio,
              ignored[0].dampingRatio);
  EXPECT_GT(differences[0].dampingRatio, 1.2 * ignored[0].dampingRatio);
}

// The gear mesh force against the paper's Eq. (10) written out here, its
// transmission error, and the energy accounting of the geared rotor in time
// simulation: conservation (undamped, no transmission error, free spin) over
// 100 revolutions, and the balance E(0) - E(t) = Int (P_dissipated -
// P_excitation - P_motor) dt when damped, excited and driven.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "flexmech/forces/GearMesh.h"
#include "paper/PaperGearedRotor.h"
#include "flexmech/forces/PowerMeter.h"
#include "flexmech/analyses/RotorModel.h"

namespace {

using flexmech::GearedRotorParameters;
using flexmech::PaperGearedRotor;

flexmech::GearMeshParameters meshWithError() {
  flexmech::GearMeshParameters m = GearedRotorParameters::defaultMesh();
  m.transmissionError = {{1, 9e-5, 0.3}, {2, 2e-5, -1.1}};
  return m;
}

}  // namespace

// Generalized forces of the mesh alone equal
//   F = -h [k_h (h^T q + e_t) + c_h (h^T q. + de_t/dt)],  h = [s, c, r1, -s, -c, r2]
// with the line of action written from the geometry (pressure angle from the
// normal to the centre line), for an unequal pair (20 and 40 teeth).
TEST(GearMesh, ForceMatchesEquation10WithTransmissionError) {
  GearedRotorParameters p;
  p.mesh = meshWithError();
  p.mesh.teeth1 = 20;
  p.mesh.teeth2 = 40;
  p.mesh.baseRadius1 = 0.03;
  p.mesh.baseRadius2 = 0.06;
  p.mesh.pressureAngle = 20 * M_PI / 180;
  p.mesh.centreLineAngle = 10 * M_PI / 180;
  p.drive = flexmech::Drive::Kind::Free;
  PaperGearedRotor rotor(p);
  SimTK::State s = rotor.calcNominalState();
  const auto& g1 = rotor.getDrivingShaft();
  const auto& g2 = rotor.getDrivenShaft();
  const double q[6] = {1e-5, -2e-5, 3e-4, 4e-6, 7e-6, -1e-4};
  const double qd[6] = {1e-3, 2e-3, 100 + 0.01, -3e-3, 1e-3, -50 - 0.02};
  const int dofs[3] = {flexmech::Uy, flexmech::Uz, flexmech::Rx};
  for (int i = 0; i < 3; ++i) {
    g1.setNodeDisplacement(s, 2, dofs[i], q[i]);
    g2.setNodeDisplacement(s, 2, dofs[i], q[3 + i]);
    g1.setNodeVelocity(s, 2, dofs[i], qd[i]);
    g2.setNodeVelocity(s, 2, dofs[i], qd[3 + i]);
  }
  s.setTime(0.0123);
  rotor.getSystem().realize(s, SimTK::Stage::Dynamics);

  const double th = p.mesh.centreLineAngle, pa = p.mesh.pressureAngle;
  const double ny = std::sin(pa) * std::cos(th) - std::cos(pa) * std::sin(th);
  const double nz = std::sin(pa) * std::sin(th) + std::cos(pa) * std::cos(th);
  const double h[6] = {ny, nz, 0.03, -ny, -nz, 0.06};
  const double wt = 20 * 100.0;  // tooth passing: N1 |Omega1|
  const double t = s.getTime();
  const double e = 9e-5 * std::sin(wt * t + 0.3) + 2e-5 * std::sin(2 * wt * t - 1.1);
  const double ed = 9e-5 * wt * std::cos(wt * t + 0.3) + 2e-5 * 2 * wt * std::cos(2 * wt * t - 1.1);
  double hq = 0, hqd = 0;
  for (int i = 0; i < 6; ++i) {
    hq += h[i] * q[i];
    hqd += h[i] * qd[i];
  }
  const double f = 1e8 * (hq + e) + 191.8 * (hqd + ed);

  const flexmech::GearMesh& mesh = rotor.getGearMesh();
  EXPECT_NEAR(mesh.calcDeflection(s), hq + e, 1e-15);
  EXPECT_NEAR(mesh.calcMeshForce(s), f, 1e-9 * std::abs(f));
  SimTK::Vector_<SimTK::SpatialVec> bodyForces(rotor.getSystem().getMatterSubsystem().getNumBodies(),
                                               SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0)));
  SimTK::Vector_<SimTK::Vec3> particleForces;
  SimTK::Vector mobilityForces(s.getNU(), 0.0);
  mesh.calcForceContribution(s, bodyForces, particleForces, mobilityForces);
  for (int i = 0; i < 6; ++i) {
    const auto& shaft = i < 3 ? g1 : g2;
    const flexmech::MobilityRef m = shaft.getMobility(2, dofs[i % 3]);
    const int u = int(shaft.getNodeBody(2).getFirstUIndex(s)) + m.mobility;
    EXPECT_NEAR(m.sign * mobilityForces[u], -h[i] * f, 1e-9 * std::abs(f)) << "coordinate " << i;
  }
  EXPECT_NEAR(mesh.calcPotentialEnergy(s), 0.5 * 1e8 * (hq + e) * (hq + e), 1e-12);
  EXPECT_NEAR(mesh.calcDissipatedPower(s), 191.8 * (hqd + ed) * (hqd + ed), 1e-9);
  EXPECT_NEAR(mesh.calcExcitationPower(s), ed * f, 1e-9 * std::abs(ed * f));
  EXPECT_DOUBLE_EQ(p.mesh.calcSpeedRatio(), -0.5);
}

TEST(GearMesh, BadParametersThrowNamingTheValue) {
  flexmech::GearMeshParameters m = GearedRotorParameters::defaultMesh();
  m.baseRadius2 = 0.05;  // 28:28 teeth need equal base radii
  try {
    m.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("N1/N2 = 1"), std::string::npos) << e.what();
  }
  m = GearedRotorParameters::defaultMesh();
  m.pressureAngle = 2.0;
  EXPECT_THROW(m.validate(), std::invalid_argument);
  m = GearedRotorParameters::defaultMesh();
  m.meshStiffness = -1;
  try {
    m.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("-1"), std::string::npos) << e.what();
  }
}

namespace {

// A smooth initial deflection: the real parts of the three lowest oscillating
// mode shapes of the linearization, scaled to `amplitude` (m or rad). Exciting only
// low modes keeps the explicit integrator's step near its stability limit
// instead of resolving the highest element modes (simbody-pitfalls.md).
void perturb(PaperGearedRotor& rotor, SimTK::State& s, double amplitude = 1e-5) {
  const flexmech::RotorModel& model = rotor.getRotorModel();
  const auto lin = model.linearize(rotor.getParameters().speed, flexmech::LinearizationMethod::ForceElements);
  const auto modes = flexmech::calcStateSpaceModes(lin.M, lin.C, lin.K, lin.whirlPairs);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(lin.M.rows());
  int used = 0;
  for (const auto& m : modes) {
    if (m.dampedFrequency < 100 || used == 3) continue;
    x += m.shape.real() / m.shape.real().cwiseAbs().maxCoeff();
    ++used;
  }
  x *= amplitude / x.cwiseAbs().maxCoeff();
  for (size_t i = 0; i < lin.coordinates.size(); ++i) {
    const auto& c = lin.coordinates[i];
    const flexmech::FlexibleShaft& shaft = c.shaft == 0 ? rotor.getDrivingShaft() : rotor.getDrivenShaft();
    shaft.setNodeDisplacement(s, c.node, c.dof, shaft.getNodeDisplacement(s, c.node, c.dof) + x(i));
  }
}

}  // namespace

// Undamped, no transmission error, free spin: total energy (kinetic + element,
// bearing and mesh potential) stays constant to the integrator's tolerance
// over 100 revolutions of the driving shaft.
TEST(GearMesh, EnergyIsConservedOverHundredRevolutions) {
  GearedRotorParameters p;
  // 100 revolutions at 10000 rad/s take 0.063 s: a short run (a free-spin
  // conservation check holds at any speed).
  p.speed = 10000;
  p.bearingDamping.setZero();
  p.mesh.meshDamping = 0;
  p.drive = flexmech::Drive::Kind::Free;
  PaperGearedRotor rotor(p);
  SimTK::State s = rotor.calcNominalState();
  perturb(rotor, s, 3e-4);
  rotor.getSystem().realize(s, SimTK::Stage::Velocity);
  const double E0 = rotor.calcTotalEnergy(s);
  const double spin = rotor.getSystem().getMatterSubsystem().calcKineticEnergy(rotor.calcNominalState());
  const double vibration = E0 - spin;
  ASSERT_GT(vibration, 1e-3);

  SimTK::RungeKuttaMersonIntegrator integ(rotor.getSystem());
  integ.setAccuracy(1e-5);
  SimTK::TimeStepper ts(rotor.getSystem(), integ);
  ts.initialize(s);
  const double T = 100 * 2 * M_PI / p.speed;
  double worst = 0;
  for (int k = 1; k <= 20; ++k) {
    ts.stepTo(T * k / 20);
    const SimTK::State& st = integ.getState();
    worst = std::max(worst, std::abs(rotor.calcTotalEnergy(st) - E0));
  }
  std::printf("energy drift over 100 revolutions: %.3e J (vibration energy %.3e J, total %.3e J), %d steps\n", worst,
              vibration, E0, integ.getNumStepsTaken());
  // Measured: 3.7e-8 J against 1.7e-2 J of vibration energy (2.2e5 J in all).
  EXPECT_LT(worst, 1e-4 * vibration);
}

// Damped bearings and mesh, transmission error, prescribed speed at station 1:
// E(0) - E(t) + Int (P_motor + P_excitation) dt = Int P_dissipated dt, each
// power integrated by a PowerMeter alongside the motion.
TEST(GearMesh, EnergyLostEqualsIntegratedDissipatedPower) {
  GearedRotorParameters p;
  p.mesh = meshWithError();
  p.drive = flexmech::Drive::Kind::PrescribedSpeed;
  PaperGearedRotor rotor(p);
  const flexmech::Drive drive = rotor.getDrive();
  const flexmech::GearMesh mesh = rotor.getGearMesh();
  flexmech::PowerMeter dissipated(rotor.updForces(),
                                  [&rotor](const SimTK::State& st) { return rotor.calcDissipatedPower(st); });
  flexmech::PowerMeter supplied(rotor.updForces(), [drive, mesh](const SimTK::State& st) {
    return drive.calcPower(st) + mesh.calcExcitationPower(st);
  });
  SimTK::State s = rotor.calcNominalState();
  perturb(rotor, s);
  rotor.getSystem().realize(s, SimTK::Stage::Velocity);
  const double E0 = rotor.calcTotalEnergy(s);

  SimTK::RungeKuttaMersonIntegrator integ(rotor.getSystem());
  integ.setAccuracy(1e-8);
  integ.setConstraintTolerance(1e-10);
  SimTK::TimeStepper ts(rotor.getSystem(), integ);
  ts.initialize(s);
  ts.stepTo(0.01);
  const SimTK::State& st = integ.getState();
  const double lost = E0 - rotor.calcTotalEnergy(st);
  const double balance = dissipated.getEnergy(st) - supplied.getEnergy(st);
  std::printf("energy lost %.6e J, dissipated %.6e J, supplied %.6e J, %d steps\n", lost, dissipated.getEnergy(st),
              supplied.getEnergy(st), integ.getNumStepsTaken());
  EXPECT_GT(dissipated.getEnergy(st), 0);
  EXPECT_NEAR(lost, balance, 1e-5 * dissipated.getEnergy(st));
}

// Constant drive torque on station 1, undamped, no transmission error: the
// energy gained equals the drive's integrated power T phi.
TEST(GearMesh, ConstantTorqueDriveEnergyEqualsItsWork) {
  GearedRotorParameters p;
  p.bearingDamping.setZero();
  p.mesh.meshDamping = 0;
  p.drive = flexmech::Drive::Kind::ConstantTorque;
  p.driveTorque = 5.0;
  PaperGearedRotor rotor(p);
  const flexmech::Drive drive = rotor.getDrive();
  flexmech::PowerMeter work(rotor.updForces(), [drive](const SimTK::State& st) { return drive.calcPower(st); });
  SimTK::State s = rotor.calcNominalState();
  perturb(rotor, s, 1e-5);
  rotor.getSystem().realize(s, SimTK::Stage::Velocity);
  const double E0 = rotor.calcTotalEnergy(s);
  SimTK::RungeKuttaMersonIntegrator integ(rotor.getSystem());
  integ.setAccuracy(1e-8);
  SimTK::TimeStepper ts(rotor.getSystem(), integ);
  ts.initialize(s);
  ts.stepTo(0.005);
  const SimTK::State& st = integ.getState();
  const double gained = rotor.calcTotalEnergy(st) - E0;
  EXPECT_GT(work.getEnergy(st), 0.5 * 5.0 * 100 * 0.005);  // about T Omega t
  EXPECT_NEAR(gained, work.getEnergy(st), 1e-6 * work.getEnergy(st));
  EXPECT_DOUBLE_EQ(drive.calcTorque(st), 5.0);
}

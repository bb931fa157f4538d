// One energy and power interface for every force element (EnergyAccount.h): the
// balance of a machine as one loop over its parts equals the geared rotor's own
// bookkeeping term by term, and integrated alongside the motion it closes the
// energy balance E(t) - E(0) = Int sum (P_in - P_d) dt; Simbody's own forces join
// through SimbodyForceAccount (a damped LinearBushing's balance closes too).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "flexmech/forces/EnergyAccount.h"
#include "flexmech/forces/PowerMeter.h"
#include "paper/PaperGearedRotor.h"

namespace {

using flexmech::EnergyAccount;
using flexmech::EnergyBalance;
using flexmech::GearedRotorParameters;
using flexmech::PaperGearedRotor;

// Damped bearings and mesh, a two-harmonic transmission error and a prescribed
// speed: every kind of term (U, P_d, P_in from the motor and from the mesh) is nonzero.
GearedRotorParameters drivenExcitedDamped() {
  GearedRotorParameters p;
  p.mesh = GearedRotorParameters::defaultMesh();
  p.mesh.transmissionError = {{1, 9e-5, 0.3}, {2, 2e-5, -1.1}};
  p.drive = flexmech::Drive::Kind::PrescribedSpeed;
  return p;
}

// Lateral and torsional deflections and rates on every node of both shafts.
void deflect(const PaperGearedRotor& rotor, SimTK::State& s) {
  int k = 0;
  for (const flexmech::FlexibleShaft* shaft : {&rotor.getDrivingShaft(), &rotor.getDrivenShaft()})
    for (int node = 0; node < shaft->getNumNodes(); ++node, ++k) {
      const double a = 1e-5 * std::sin(1.3 * k + 0.2), b = 1e-5 * std::cos(0.7 * k);
      shaft->setNodeDisplacement(s, node, flexmech::Uy, a);
      shaft->setNodeDisplacement(s, node, flexmech::Uz, b);
      shaft->setNodeVelocity(s, node, flexmech::Uy, 3e-3 * std::cos(k + 0.5));
      shaft->setNodeVelocity(s, node, flexmech::Uz, -2e-3 * std::sin(0.4 * k));
    }
}

EnergyBalance partsOf(const PaperGearedRotor& rotor) {
  EnergyBalance balance;
  balance.add(rotor.getDrivingShaft().getElasticForce());
  balance.add(rotor.getDrivenShaft().getElasticForce());
  for (const flexmech::Bearing& b : rotor.getBearings()) balance.add(b);
  balance.add(rotor.getGearMesh());
  balance.add(rotor.getDrive());
  return balance;
}

}  // namespace

// The sums over the parts against PaperGearedRotor's hand-written energy and
// dissipated power and the test_GearMesh supplied power (drive + mesh excitation).
TEST(EnergyAccount, OneLoopOverThePartsEqualsTheRotorsOwnBalance) {
  PaperGearedRotor rotor(drivenExcitedDamped());
  const EnergyBalance balance = partsOf(rotor);
  ASSERT_EQ(balance.getNumAccounts(), 2 + static_cast<int>(rotor.getBearings().size()) + 2);
  SimTK::State s = rotor.calcNominalState();
  deflect(rotor, s);
  s.setTime(0.0123);
  rotor.getSystem().realize(s, SimTK::Stage::Acceleration);

  // The user's loop, written out over plain pointers to the interface.
  std::vector<const EnergyAccount*> parts;
  for (const auto& a : balance.getAccounts()) parts.push_back(a.get());
  double U = 0, Pd = 0, Pin = 0;
  for (const EnergyAccount* part : parts) {
    U += part->calcPotentialEnergy(s);
    Pd += part->calcDissipatedPower(s);
    Pin += part->calcInputPower(s);
  }
  const double T = rotor.getSystem().getMatterSubsystem().calcKineticEnergy(s);
  const double E = rotor.calcTotalEnergy(s);
  const double supplied = rotor.getDrive().calcPower(s) + rotor.getGearMesh().calcExcitationPower(s);
  std::printf("E %.9e J (U %.6e J), P_d %.6e W, P_in %.6e W\n", E, U, Pd, Pin);
  ASSERT_GT(U, 0);
  ASSERT_GT(Pd, 0);
  ASSERT_NE(Pin, 0);
  EXPECT_NEAR(T + U, E, 1e-12 * E);
  EXPECT_NEAR(Pd, rotor.calcDissipatedPower(s), 1e-12 * std::abs(Pd));
  EXPECT_NEAR(Pin, supplied, 1e-12 * std::abs(supplied));
  EXPECT_NEAR(balance.calcMechanicalEnergy(rotor.getSystem().getMatterSubsystem(), s), E, 1e-12 * E);
  EXPECT_NEAR(balance.calcNetPower(s), Pin - Pd, 1e-12 * (std::abs(Pin) + Pd));
}

// The balance integrated by one PowerMeter on the parts' net power: the energy
// change equals it to the integrator's accuracy (same bound and run as
// GearMesh.EnergyLostEqualsIntegratedDissipatedPower, which uses two meters).
TEST(EnergyAccount, IntegratedNetPowerOfThePartsClosesTheEnergyBalance) {
  PaperGearedRotor rotor(drivenExcitedDamped());
  const EnergyBalance balance = partsOf(rotor);
  flexmech::PowerMeter net(rotor.updForces(), [balance](const SimTK::State& st) { return balance.calcNetPower(st); });
  flexmech::PowerMeter dissipated(rotor.updForces(),
                                  [balance](const SimTK::State& st) { return balance.calcDissipatedPower(st); });
  SimTK::State s = rotor.calcNominalState();
  deflect(rotor, s);
  rotor.getSystem().realize(s, SimTK::Stage::Velocity);
  const SimTK::SimbodyMatterSubsystem& matter = rotor.getSystem().getMatterSubsystem();
  const double E0 = balance.calcMechanicalEnergy(matter, s);

  SimTK::RungeKuttaMersonIntegrator integ(rotor.getSystem());
  integ.setAccuracy(1e-8);
  integ.setConstraintTolerance(1e-10);
  SimTK::TimeStepper ts(rotor.getSystem(), integ);
  ts.initialize(s);
  ts.stepTo(0.01);
  const SimTK::State& st = integ.getState();
  const double change = balance.calcMechanicalEnergy(matter, st) - E0;
  std::printf("energy change %.6e J, integrated net power %.6e J, dissipated %.6e J, error %.3e J\n", change,
              net.getEnergy(st), dissipated.getEnergy(st), change - net.getEnergy(st));
  ASSERT_GT(dissipated.getEnergy(st), 0);
  EXPECT_NEAR(change, net.getEnergy(st), 1e-5 * dissipated.getEnergy(st));
}

// A Simbody force as an account: a body on a damped LinearBushing to Ground,
// released from a deflection; T + U_bushing falls by Simbody's own integrated
// dissipated power, and the wrapper's P_d is the bushing's getPowerDissipation.
TEST(EnergyAccount, LinearBushingAccountClosesItsBalance) {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  SimTK::MobilizedBody::Free body(
      matter.Ground(), SimTK::Transform(),
      SimTK::Body::Rigid(SimTK::MassProperties(2.0, SimTK::Vec3(0), SimTK::Inertia(0.1, 0.2, 0.3))),
      SimTK::Transform());
  SimTK::Force::LinearBushing bushing(forces, matter.Ground(), SimTK::Transform(), body, SimTK::Transform(),
                                      SimTK::Vec6(100, 200, 300, 1e4, 2e4, 3e4), SimTK::Vec6(0.5, 0.4, 0.3, 2, 3, 4));
  EnergyBalance balance;
  balance.add(flexmech::SimbodyForceAccount::linearBushing(bushing));
  flexmech::PowerMeter dissipated(forces,
                                  [balance](const SimTK::State& st) { return balance.calcDissipatedPower(st); });
  SimTK::State s = system.realizeTopology();
  body.setQToFitTransform(s, SimTK::Transform(SimTK::Rotation(SimTK::BodyRotationSequence, 0.1, SimTK::XAxis, -0.05,
                                                              SimTK::YAxis, 0.08, SimTK::ZAxis),
                                              SimTK::Vec3(0.01, -0.02, 0.015)));
  body.setUToFitAngularVelocity(s, SimTK::Vec3(1, -2, 0.5));
  system.realize(s, SimTK::Stage::Velocity);
  EXPECT_NEAR(balance.calcPotentialEnergy(s), system.calcPotentialEnergy(s), 1e-14);
  EXPECT_NEAR(balance.calcDissipatedPower(s), bushing.getPowerDissipation(s), 1e-14);
  const double E0 = balance.calcMechanicalEnergy(matter, s);

  SimTK::RungeKuttaMersonIntegrator integ(system);
  integ.setAccuracy(1e-9);
  SimTK::TimeStepper ts(system, integ);
  ts.initialize(s);
  ts.stepTo(1.0);
  const SimTK::State& st = integ.getState();
  const double lost = E0 - balance.calcMechanicalEnergy(matter, st);
  std::printf("bushing: lost %.9e J, integrated P_d %.9e J, Simbody's dissipated energy %.9e J\n", lost,
              dissipated.getEnergy(st), bushing.getDissipatedEnergy(st));
  ASSERT_GT(lost, 0.1 * E0);  // a real loss, not a rounding
  EXPECT_NEAR(lost, dissipated.getEnergy(st), 1e-6 * lost);
  EXPECT_NEAR(dissipated.getEnergy(st), bushing.getDissipatedEnergy(st), 1e-6 * lost);
}

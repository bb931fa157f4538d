// A three-shaft, two-stage gearbox from flexmech parts: input shaft 1, intermediate
// shaft 2, output shaft 3, each a flexible Timoshenko shaft on two damped bearings;
// gear pair A (shaft 1 node 2 with shaft 2 node 1) and pair B (shaft 2 node 3 with
// shaft 3 node 2), with transmission error; a constant torque drives shaft 1 at node 0
// and a viscous load (a Simbody MobilityLinearDamper) brakes shaft 3's spin at node 4.
//
// 1. Time run with Simbody's TimeStepper (RK-Merson) from the steady spin at the
//    operating speed; the energy balance E(t) - E(0) = Int sum (P_in - P_d) dt from
//    one PowerMeter on the parts' EnergyBalance (EnergyAccount.h), asserted within a
//    stated bound.
// 2. Modes at the operating speed with RotorModel, two ways that must agree:
//    FiniteDifference (whole system) and ForceElements (the elements' own matrices,
//    the load differenced on request: addDifferencedForce).
//
//   three_shaft_gearbox [DURATION_S]        exit status 0 when both checks hold
//
// Layout (Ground frame G, every shaft frame parallel to G, shafts along +x): shaft 2
// is r1A + r2A above shaft 1 (centre line along +y, theta_c = 0), shaft 3 is
// r1B + r2B beyond shaft 2 along +y. Speeds: Omega2 = -(N1A/N2A) Omega1, Omega3 =
// -(N1B/N2B) Omega2 (external pairs counter-rotate; GearMesh.h). Assumptions: those of
// GearMesh.h (constant mesh stiffness, contact never lost) and Bearing.h; bearings
// to Ground; no gravity (its sag would only add a static offset).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "flexmech/analyses/RotorModel.h"
#include "flexmech/bodies/FlexibleShaft.h"
#include "flexmech/forces/Bearing.h"
#include "flexmech/forces/Drive.h"
#include "flexmech/forces/EnergyAccount.h"
#include "flexmech/forces/GearMesh.h"
#include "flexmech/forces/PowerMeter.h"

namespace {

flexmech::GearMeshParameters gearPair(double r1, double r2, int n1, int n2, double speed1) {
  flexmech::GearMeshParameters m;
  m.meshStiffness = 2e8;  // [N/m]
  m.meshDamping = 300;    // [N s/m]
  m.pressureAngle = 20 * SimTK::Pi / 180;
  m.centreLineAngle = 0;  // gear 2 along +y from gear 1
  m.baseRadius1 = r1;
  m.baseRadius2 = r2;
  m.teeth1 = n1;
  m.teeth2 = n2;
  m.nominalSpeed1 = speed1;
  m.transmissionError = {{1, 5e-6, 0.0}, {2, 1e-6, 0.7}};  // [m]
  return m;
}

flexmech::ShaftDescription shaft(const char* name, int elements, double length, double radius,
                                 const std::vector<std::pair<int, flexmech::RigidDisk>>& gears) {
  const flexmech::BeamProperties steel =
      flexmech::BeamProperties::from(flexmech::Material::fromModuli(210e9, 80e9, 7850, "steel"),
                                     flexmech::CrossSection::solidCircle(radius), flexmech::BeamTheory::Timoshenko);
  flexmech::ShaftDescription d = flexmech::ShaftDescription::uniform(length, elements, steel, name);
  for (const auto& [node, disk] : gears) d.disks.push_back({node, disk});
  return d;
}

flexmech::RigidDisk gear(double mass, double radius) {  // a solid disk [kg, m]
  flexmech::RigidDisk g;
  g.mass = mass;
  g.polarInertia = 0.5 * mass * radius * radius;
  g.diametralInertia = 0.25 * mass * radius * radius;
  return g;
}

}  // namespace

int main(int argc, char** argv) {
  const double duration = argc > 1 ? std::atof(argv[1]) : 0.05;  // [s]
  const double speed = 150;                                      // input speed Omega1 [rad/s]
  // Stage A 20:50 teeth, stage B 18:45 (base radii in the same ratio).
  const double r1A = 0.02, r2A = 0.05, r1B = 0.018, r2B = 0.045;
  const flexmech::GearMeshParameters pairA = gearPair(r1A, r2A, 20, 50, speed);
  const double ratioA = pairA.calcSpeedRatio();  // Omega2 / Omega1
  const flexmech::GearMeshParameters pairB = gearPair(r1B, r2B, 18, 45, ratioA * speed);
  const double ratioB = pairB.calcSpeedRatio();  // Omega3 / Omega2

  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  flexmech::FlexibleShaft s1(matter, forces, shaft("input", 4, 0.3, 0.015, {{2, gear(0.8, r1A)}}));
  flexmech::FlexibleShaft s2(matter, forces,
                             shaft("intermediate", 4, 0.3, 0.018, {{1, gear(3.0, r2A)}, {3, gear(0.7, r1B)}}),
                             SimTK::Transform(SimTK::Vec3(0, r1A + r2A, 0)));
  flexmech::FlexibleShaft s3(matter, forces, shaft("output", 4, 0.3, 0.022, {{2, gear(3.5, r2B)}}),
                             SimTK::Transform(SimTK::Vec3(0, r1A + r2A + r1B + r2B, 0)));
  std::vector<flexmech::Bearing> bearings;
  for (const flexmech::FlexibleShaft* s : {&s1, &s2, &s3})
    for (int node : {0, 4}) bearings.push_back(flexmech::Bearing::isotropic(forces, *s, node, 2e7, 400));
  const flexmech::GearMesh meshA(forces, s1, 2, s2, 1, pairA);
  const flexmech::GearMesh meshB(forces, s2, 3, s3, 2, pairB);
  // Load [N m s/rad]: at the operating speeds it takes c Omega3^2 = 144 W, about the
  // drive's T Omega1 = 150 W, so the run stays near the operating point.
  const double loadDamping = 0.25;
  const flexmech::Drive drive = flexmech::Drive::constantTorque(forces, s1, 0, 1.0);
  const flexmech::MobilityRef outputSpin = s3.getMobility(4, flexmech::Rx);
  const SimTK::Force::MobilityLinearDamper load(forces, matter.getMobilizedBody(outputSpin.body),
                                                SimTK::MobilizerUIndex(outputSpin.mobility), loadDamping);

  // The energy balance: every force of the system is one account.
  flexmech::EnergyBalance balance;
  for (const flexmech::FlexibleShaft* s : {&s1, &s2, &s3}) balance.add(s->getElasticForce());
  for (const flexmech::Bearing& b : bearings) balance.add(b);
  balance.add(meshA);
  balance.add(meshB);
  balance.add(drive);
  // The load's dissipated power c u^2 (u its spin rate).
  const SimTK::MobilizedBody outputNode = matter.getMobilizedBody(outputSpin.body);
  balance.add(flexmech::SimbodyForceAccount(load, [outputNode, outputSpin, loadDamping](const SimTK::State& st) {
    const double u = outputNode.getOneU(st, SimTK::MobilizerUIndex(outputSpin.mobility));
    return loadDamping * u * u;
  }));
  const flexmech::PowerMeter net(forces, [balance](const SimTK::State& st) { return balance.calcNetPower(st); });
  const flexmech::PowerMeter dissipated(forces,
                                        [balance](const SimTK::State& st) { return balance.calcDissipatedPower(st); });

  // Modes, and the reference state of the run.
  flexmech::RotorModel model(system);
  model.addShaft(s1, 1.0);
  model.addShaft(s2, ratioA);
  model.addShaft(s3, ratioA * ratioB);
  for (const flexmech::Bearing& b : bearings) model.addBearing(b);
  model.addGearMesh(meshA);
  model.addGearMesh(meshB);
  model.setDrive(drive);
  model.addDifferencedForce(load);
  const std::vector<flexmech::ComplexMode> fd = model.calcModes(speed);
  const std::vector<flexmech::ComplexMode> fe = model.calcModes(speed, flexmech::LinearizationMethod::ForceElements);
  std::printf("modes at %.0f rad/s input (%.2f, %.2f rad/s intermediate and output):\n", speed, ratioA * speed,
              ratioA * ratioB * speed);
  double worstMode = 0;
  int printed = 0;
  for (size_t k = 0, j = 0; k < fd.size() && j < fe.size() && printed < 10; ++k, ++j) {
    if (fd[k].dampedFrequency <= 0) continue;
    worstMode = std::max(worstMode, std::abs(fe[j].dampedFrequency / fd[k].dampedFrequency - 1));
    std::printf("  %2d  %10.3f Hz  zeta %.4e  %-8s (ForceElements %10.3f Hz  zeta %.4e)\n", ++printed,
                fd[k].dampedFrequency / (2 * SimTK::Pi), fd[k].dampingRatio, flexmech::toString(fd[k].whirl),
                fe[j].dampedFrequency / (2 * SimTK::Pi), fe[j].dampingRatio);
  }
  // Bound: central differences with steps 1e-7 agree with the exact element matrices
  // to about 1e-7 relative (measured 1e-11 here); 1e-5 leaves room and still
  // catches a missing term.
  const bool modesAgree = printed > 0 && worstMode < 1e-5;
  std::printf("modes %s: largest relative difference %.3e (bound 1e-5)\n", modesAgree ? "agree" : "DISAGREE",
              worstMode);

  SimTK::State s = model.calcSteadySpinState(speed);
  const double E0 = balance.calcMechanicalEnergy(matter, s);
  SimTK::RungeKuttaMersonIntegrator integrator(system);
  integrator.setAccuracy(1e-8);
  SimTK::TimeStepper stepper(system, integrator);
  stepper.initialize(s);
  double worst = 0, scale = 0;
  for (int k = 1; k <= 10; ++k) {
    stepper.stepTo(duration * k / 10);
    const SimTK::State& st = integrator.getState();
    worst = std::max(worst, std::abs(balance.calcMechanicalEnergy(matter, st) - E0 - net.getEnergy(st)));
    scale = std::max(scale, std::abs(net.getEnergy(st)) + dissipated.getEnergy(st));
  }
  const SimTK::State& end = integrator.getState();
  std::printf("time run: %.3f s, %d steps; output speed %.3f rad/s, mesh A force %.3f N, mesh B force %.3f N\n",
              end.getTime(), integrator.getNumStepsTaken(), s3.getNodeVelocity(end, 4, flexmech::Rx),
              meshA.calcMeshForce(end), meshB.calcMeshForce(end));
  std::printf("energy: E0 %.6e J, net input %.6e J, dissipated %.6e J, balance error %.3e J\n", E0, net.getEnergy(end),
              dissipated.getEnergy(end), worst);
  // Bound: 1e-8 of the energy that flowed (|input - dissipation| + dissipation), set
  // by the integrator's accuracy 1e-8; measured 8.9e-10 of it (6.7e-9 J of 7.5 J
  // over 0.05 s).
  const double bound = 1e-8 * scale;
  const bool balanced = scale > 0 && worst <= bound;
  std::printf("energy balance %s: error %.3e J, bound %.3e J\n", balanced ? "holds" : "FAILS", worst, bound);
  return balanced && modesAgree ? 0 : 1;
}

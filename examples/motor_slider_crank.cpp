// A machine of one's own from flexmech parts and plain Simbody ones, gravity on:
//
//   motor (rigid rotor on a Pin)  --LinearBushing coupling--  flexible shaft on two
//   bearings with a disk  --end node--  slider-crank (crank welded to the end node,
//   connecting rod on a Pin, slider on a Slider, loop closed by a Ball constraint)
//
// 1. Time run with Simbody's TimeStepper (RK-Merson), the motor driven by a constant
//    torque; the energy balance E(t) - E(0) = Int sum (P_in - P_d) dt from one
//    PowerMeter on the parts' EnergyBalance (EnergyAccount.h), asserted within a
//    stated bound.
// 2. Modes at the operating speed with RotorModel: the motor and the connecting rod
//    turn at their operating speeds (addRotatingBody), the Ball constraint goes
//    through the constrained reduction, the coupling and gravity are differenced.
//
//   motor_slider_crank [DURATION_S]        exit status 0 when the balance holds
//
// Geometry (Ground frame G, shaft along +x from the origin, gravity -y): the shaft's
// nodes at x = 0 ... 0.8 m; the motor's Pin axis is G's x through node 0; the crank
// points along +y from node 8 (radius r), the rod along +y from the crank pin
// (length l), the slider moves along G's y through the shaft axis, at x = 0.8 m. At
// q = 0 the loop is closed (top dead centre), so the default state is assembled.
// Assumptions: rigid crank, rod and slider; frictionless ideal joints (the Ball and
// the Slider do no work), the motor's stator rigid in Ground.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "flexmech/analyses/RotorModel.h"
#include "flexmech/bodies/FlexibleShaft.h"
#include "flexmech/forces/Bearing.h"
#include "flexmech/forces/EnergyAccount.h"
#include "flexmech/forces/PowerMeter.h"

int main(int argc, char** argv) {
  const double duration = argc > 1 ? std::atof(argv[1]) : 0.1;  // [s]
  const double speed = 100;                                     // operating speed Omega [rad/s]
  const double torque = 2.0;                                    // motor torque [N m]
  const double r = 0.05, l = 0.2;                               // crank radius, rod length [m]

  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  const SimTK::Force::Gravity gravity(forces, matter, -SimTK::YAxis, 9.81);

  // The flexible shaft: 0.8 m, 8 Timoshenko elements, 40 mm steel, a disk at node 4.
  const flexmech::BeamProperties steel =
      flexmech::BeamProperties::from(flexmech::Material::fromModuli(210e9, 80e9, 7850, "steel"),
                                     flexmech::CrossSection::solidCircle(0.02), flexmech::BeamTheory::Timoshenko);
  flexmech::ShaftDescription description = flexmech::ShaftDescription::uniform(0.8, 8, steel, "shaft");
  flexmech::ShaftDisk disk;
  disk.node = 4;
  disk.disk.mass = 10;
  disk.disk.polarInertia = 0.05;
  disk.disk.diametralInertia = 0.025;
  description.disks.push_back(disk);
  flexmech::FlexibleShaft shaft(matter, forces, description);
  const flexmech::Bearing left = flexmech::Bearing::isotropic(forces, shaft, 1, 5e6, 200);
  const flexmech::Bearing right = flexmech::Bearing::isotropic(forces, shaft, 8, 5e6, 200);

  // The motor: a rigid rotor on a Pin whose z axis is G's x; its frame M (x along the
  // shaft) coincides with node 0's frame at zero angles, so the coupling's X-Y-Z angles
  // put the spin on the first axis (no singularity).
  SimTK::MobilizedBody::Pin motor(
      matter.Ground(), SimTK::Transform(SimTK::Rotation(SimTK::Pi / 2, SimTK::YAxis), SimTK::Vec3(0)),
      SimTK::Body::Rigid(SimTK::MassProperties(5.0, SimTK::Vec3(0), SimTK::Inertia(0.01, 0.01, 0.02))),
      SimTK::Transform());
  const SimTK::Force::LinearBushing coupling(
      forces, motor, SimTK::Transform(SimTK::Rotation(-SimTK::Pi / 2, SimTK::YAxis), SimTK::Vec3(0)),
      shaft.updNodeBody(0), SimTK::Transform(),
      SimTK::Vec6(1e4, 1e3, 1e3, 1e6, 1e6, 1e6),  // torsion (x), tilts [N m/rad]; x, y, z [N/m]
      SimTK::Vec6(5, 2, 2, 300, 300, 300));       // [N m s/rad], [N s/m]
  const SimTK::Force::MobilityConstantForce drive(forces, motor, SimTK::MobilizerUIndex(0), torque);

  // The slider-crank on the end node.
  SimTK::MobilizedBody::Weld crank(
      shaft.updNodeBody(8), SimTK::Transform(),
      // inertias about the body origin (Simbody's MassProperties convention)
      SimTK::Body::Rigid(SimTK::MassProperties(0.4, SimTK::Vec3(0, r / 2, 0), SimTK::Inertia(4e-4, 2e-5, 4e-4))),
      SimTK::Transform());
  SimTK::MobilizedBody::Pin rod(  // Pin axis (z of the joint frames) along the shaft
      crank, SimTK::Transform(SimTK::Rotation(SimTK::Pi / 2, SimTK::YAxis), SimTK::Vec3(0, r, 0)),
      SimTK::Body::Rigid(
          SimTK::MassProperties(0.5, SimTK::Vec3(0, l / 2, 0), SimTK::Inertia(0.5 * l * l / 3, 1e-6, 0.5 * l * l / 3))),
      SimTK::Transform(SimTK::Rotation(SimTK::Pi / 2, SimTK::YAxis), SimTK::Vec3(0)));
  SimTK::MobilizedBody::Slider slider(  // Slider axis (x of the joint frames) along G's y
      matter.Ground(), SimTK::Transform(SimTK::Rotation(SimTK::Pi / 2, SimTK::ZAxis), SimTK::Vec3(0.8, r + l, 0)),
      SimTK::Body::Rigid(SimTK::MassProperties(1.0, SimTK::Vec3(0), SimTK::Inertia(1e-4))), SimTK::Transform());
  SimTK::Constraint::Ball(rod, SimTK::Vec3(0, l, 0), slider, SimTK::Vec3(0));

  // The energy balance: every force of the system is one account.
  flexmech::EnergyBalance balance;
  balance.add(shaft.getElasticForce());
  balance.add(left);
  balance.add(right);
  balance.add(flexmech::SimbodyForceAccount::linearBushing(coupling));
  balance.add(flexmech::SimbodyForceAccount(gravity));
  balance.add(flexmech::SimbodyForceAccount(drive, {}, [motor, torque](const SimTK::State& s) {
    return torque * motor.getOneU(s, SimTK::MobilizerUIndex(0));
  }));
  const flexmech::PowerMeter net(forces, [balance](const SimTK::State& s) { return balance.calcNetPower(s); });
  const flexmech::PowerMeter dissipated(forces,
                                        [balance](const SimTK::State& s) { return balance.calcDissipatedPower(s); });

  // Initial state: motor and shaft at Omega, undeformed; the rod's rate that keeps the
  // slider on its line at top dead centre (absolute -r Omega / l), then projected.
  SimTK::State s = system.realizeTopology();
  shaft.setSpinRate(s, speed);
  motor.setOneU(s, SimTK::MobilizerUIndex(0), speed);
  const double rodRate = -r * speed / l - speed;  // relative to the crank
  rod.setOneU(s, SimTK::MobilizerUIndex(0), rodRate);
  system.realize(s, SimTK::Stage::Velocity);
  system.project(s, 1e-12);
  system.realize(s, SimTK::Stage::Velocity);
  const double E0 = balance.calcMechanicalEnergy(matter, s);

  SimTK::RungeKuttaMersonIntegrator integrator(system);
  integrator.setAccuracy(1e-8);
  integrator.setConstraintTolerance(1e-10);
  SimTK::TimeStepper stepper(system, integrator);
  stepper.initialize(s);
  double worst = 0, scale = 0;
  for (int k = 1; k <= 10; ++k) {
    stepper.stepTo(duration * k / 10);
    const SimTK::State& st = integrator.getState();
    const double change = balance.calcMechanicalEnergy(matter, st) - E0;
    worst = std::max(worst, std::abs(change - net.getEnergy(st)));
    scale = std::max(scale, std::abs(net.getEnergy(st)) + dissipated.getEnergy(st));
  }
  const SimTK::State& end = integrator.getState();
  std::printf("time run: %.3f s, %d steps; motor %.3f rad/s, slider y %.6f m, disk deflection %.3e m\n", end.getTime(),
              integrator.getNumStepsTaken(), motor.getOneU(end, SimTK::MobilizerUIndex(0)),
              slider.getOneQ(end, SimTK::MobilizerQIndex(0)), shaft.getNodeDisplacement(end, 4, flexmech::Uy));
  std::printf("energy: E0 %.6e J, motor work - dissipated %.6e J, dissipated %.6e J, balance error %.3e J\n", E0,
              net.getEnergy(end), dissipated.getEnergy(end), worst);
  // Bound: 1e-8 of the energy that flowed (|motor work - dissipation| + dissipation),
  // set by the integrator's accuracy 1e-8 and the constraint tolerance 1e-10;
  // measured 1.1e-11 of it (2.1e-10 J of 20 J over 0.1 s).
  const double bound = 1e-8 * scale;
  const bool balanced = worst <= bound && scale > 0;
  std::printf("energy balance %s: error %.3e J, bound %.3e J\n", balanced ? "holds" : "FAILS", worst, bound);

  // Modes at the operating speed (frozen at top dead centre; RotorModel.h).
  flexmech::RotorModel model(system);
  model.addShaft(shaft);
  model.addRotatingBody(motor);
  model.addRotatingBody(rod, 0, rodRate / speed);
  const flexmech::LinearizedRotor lin = model.linearize(speed);
  const std::vector<flexmech::ComplexMode> modes = flexmech::calcRotorModes(lin);
  std::printf("modes at %.0f rad/s (%d coordinates, %d after the loop constraint):\n", speed,
              static_cast<int>(lin.coordinates.size()), static_cast<int>(lin.basis.cols()));
  int printed = 0;
  bool sane = true;
  for (const flexmech::ComplexMode& m : modes) {
    if (m.dampedFrequency <= 0) continue;
    sane = sane && std::isfinite(m.dampedFrequency) && std::isfinite(m.dampingRatio);
    if (printed++ < 8)
      std::printf("  %2d  %10.3f Hz  zeta %.4e  %s\n", printed, m.dampedFrequency / (2 * SimTK::Pi), m.dampingRatio,
                  flexmech::toString(m.whirl));
  }
  if (!sane) std::printf("a mode is not finite\n");
  return balanced && sane && printed > 0 ? 0 : 1;
}

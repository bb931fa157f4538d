// Timing harness (not a test): what each way of giving a shaft node its
// coordinates costs in Simbody. A 10-element steel shaft (r = 18.5 mm,
// 0.254 m, two bearings) is built with every node of one kind; for each we time
//   rhs    one realize(Acceleration) after a change of q (the integrator's unit
//          of work) [microseconds],
//   sim    0.005 s of free vibration with RK-Merson at accuracy 1e-6 [ms, steps].
// Usage: bench_node_mobilizers [repetitions]
//
// Measured (Debian Simbody 3.7, 2-core machine, 1000 repetitions, 13 Dec 2026):
//   Full6 (Bushing, axial kept)          nu = 66  rhs  65 us  sim 3043 ms (7401 steps, 411 us/step)
//   LateralTorsion FunctionBased         nu = 55  rhs  88 us  sim 4829 ms (7537 steps, 641 us/step)
//   LateralTorsion Bushing + ConstantCoordinate nu = 66  rhs 210 us  sim 13168 ms (7406 steps, 1778 us/step)
//   LateralOnly FunctionBased            nu = 44  rhs  72 us  sim 3837 ms (7495 steps, 512 us/step)
//   TorsionOnly Pin                      nu = 11  rhs  17 us  sim  212 ms (1816 steps, 117 us/step)
//   Pinned Gimbal                        nu = 33  rhs  25 us  sim  267 ms (1625 steps, 164 us/step)
// For scale: 11 bare Bushing bodies with no forces cost 38 us per
// realize(Acceleration); Debian's Simbody is built without NDEBUG and spends
// ~12 % of the time in dynamic_cast inside its cache access (perf).
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "flexmech/forces/Bearing.h"
#include "flexmech/bodies/FlexibleShaft.h"

namespace {

struct Option {
  const char* name;
  flexmech::NodeCoordinates coordinates;
  flexmech::LateralTorsionMobilizer mobilizer;
};

void run(const Option& o, int reps) {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  const auto props = flexmech::BeamProperties::from(flexmech::Material::fromModuli(207e9, 79.5e9, 7800),
                                                    flexmech::CrossSection::solidCircle(0.0185, 0.3));
  flexmech::ShaftDescription d = flexmech::ShaftDescription::uniform(0.254, 10, props);
  d.coordinates = o.coordinates;
  d.lateralTorsionMobilizer = o.mobilizer;
  flexmech::FlexibleShaft shaft(matter, forces, d);
  const bool lateral = shaft.carries(0, flexmech::Uy);
  if (lateral) {
    flexmech::Bearing::isotropic(forces, shaft, 0, 1e6, 0);
    flexmech::Bearing::isotropic(forces, shaft, 10, 1e6, 0);
  }
  system.realizeTopology();
  SimTK::State s = system.getDefaultState();
  if (shaft.carries(5, flexmech::Rx)) shaft.setSpinRate(s, 100);
  if (lateral)
    shaft.setNodeDisplacement(s, 5, flexmech::Uy, 1e-5);
  else
    shaft.setNodeDisplacement(s, 5, flexmech::Rx, 1e-5);

  auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < reps; ++i) {
    s.updQ()[0] += 1e-12;  // invalidates Position and everything after it
    system.realize(s, SimTK::Stage::Acceleration);
  }
  const double rhs = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / reps;

  SimTK::RungeKuttaMersonIntegrator integ(system);
  integ.setAccuracy(1e-6);
  SimTK::TimeStepper ts(system, integ);
  ts.initialize(s);
  t0 = std::chrono::steady_clock::now();
  ts.stepTo(0.005);
  const double sim = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%-34s nu = %2d   rhs %8.2f us   sim %8.1f ms (%d steps, %.2f us/step)\n", o.name, s.getNU(), rhs, sim,
              integ.getNumStepsTaken(), 1000 * sim / integ.getNumStepsTaken());
}

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::atoi(argv[1]) : 2000;
  const Option options[] = {
      {"Full6 (Bushing, axial kept)", flexmech::NodeCoordinates::Full6,
       flexmech::LateralTorsionMobilizer::FunctionBased},
      {"LateralTorsion Custom (default)", flexmech::NodeCoordinates::LateralTorsion,
       flexmech::LateralTorsionMobilizer::Custom},
      {"LateralTorsion FunctionBased", flexmech::NodeCoordinates::LateralTorsion,
       flexmech::LateralTorsionMobilizer::FunctionBased},
      {"LateralTorsion Bushing + ConstantCoordinate", flexmech::NodeCoordinates::LateralTorsion,
       flexmech::LateralTorsionMobilizer::BushingWithLockedAxial},
      {"LateralOnly Custom", flexmech::NodeCoordinates::LateralOnly, flexmech::LateralTorsionMobilizer::FunctionBased},
      {"TorsionOnly Pin", flexmech::NodeCoordinates::TorsionOnly, flexmech::LateralTorsionMobilizer::FunctionBased},
      {"Pinned Gimbal", flexmech::NodeCoordinates::Pinned, flexmech::LateralTorsionMobilizer::FunctionBased},
  };
  for (const Option& o : options) run(o, reps);
}

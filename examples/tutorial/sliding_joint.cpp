// Tutorial chapter 3: the flexible rod on the sliding joint, stepped with Simbody's
// own TimeStepper, with the joint's station and its position, velocity and
// acceleration constraint errors written at every output time
// (examples/tutorial/03_rod_on_sliding_joint.md).
//
//   tutorial_sliding_joint SCENE OUTDIR [--set path=value ...]
//
// Writes OUTDIR/joint.csv: time, crank angle phi0, the rigid kinematics x_r1(phi0)
// and phi(phi0) of QuickReturnGeometry, the joint's material station s and its
// rate, the joint's position errors e1 e2 e3, the largest position, velocity and
// acceleration constraint error of the whole system, and the rod tip's v and gamma
// in the rod frame of the paper's Eq. (29).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "flexmech/SimbodyHeaders.h"
#include "flexmech/run/IntegratorSettings.h"
#include "flexmech/scene/SceneModel.h"

namespace fm = flexmech;

namespace {

double maxAbs(const SimTK::Vector& v) {
  double m = 0;
  for (int i = 0; i < v.size(); ++i) m = std::max(m, std::abs(v[i]));
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3 || (argc - 3) % 2 != 0) {
    std::cerr << "usage: tutorial_sliding_joint SCENE OUTDIR [--set path=value ...]\n";
    return 2;
  }
  try {
    // [tutorial:build]
    fm::scene::SceneDocument document = fm::scene::SceneDocument::load(argv[1]);
    for (int i = 3; i + 1 < argc; i += 2) {
      if (std::string(argv[i]) != "--set") throw std::invalid_argument("expected --set, got " + std::string(argv[i]));
      document.applyOverride(argv[i + 1]);
    }
    const fm::scene::SceneModel scene(document);
    if (!scene.hasMechanism()) throw std::invalid_argument(std::string(argv[1]) + ": the scene has no mechanism");
    const SimTK::MultibodySystem& system = scene.getSystem();
    const fm::QuickReturnMechanism& mechanism = scene.getMechanism();
    const fm::RunSettings& run = scene.getRunSettings();
    // [/tutorial:build]

    const std::filesystem::path out = argv[2];
    std::filesystem::create_directories(out);
    std::ofstream csv(out / "joint.csv");
    csv.precision(12);
    csv << "time_s,crank_angle_rad,x_r1_m,rod_angle_rad,station_m,station_rate_m_s,e1_m,e2_m,e3_rad,"
           "max_position_error,max_velocity_error,max_acceleration_error,tip_v_m,tip_gamma_rad\n";

    // [tutorial:step]
    std::unique_ptr<SimTK::Integrator> integrator = fm::makeIntegrator(system, run.integrator);
    SimTK::TimeStepper stepper(system, *integrator);
    stepper.initialize(scene.getInitialState());
    const int rows = static_cast<int>(std::lround(run.duration / run.outputInterval));
    for (int k = 0; k <= rows; ++k) {
      if (k > 0) stepper.stepTo(k * run.outputInterval);
      const SimTK::State& state = integrator->getState();
      system.realize(state, SimTK::Stage::Acceleration);
      const double phi0 = mechanism.calcCrankAngle(state);
      const fm::QuickReturnKinematics rigid = mechanism.getGeometry().calc(phi0);
      const fm::SlidingJointState joint = mechanism.calcJointState(state);
      const fm::TipDeflection tip = mechanism.calcTipDeflection(state);
      csv << state.getTime() << ',' << phi0 << ',' << rigid.station << ',' << rigid.angle << ',' << joint.station << ','
          << joint.stationRate << ',' << joint.errors[0] << ',' << joint.errors[1] << ',' << joint.errors[2] << ','
          << maxAbs(state.getQErr()) << ',' << maxAbs(state.getUErr()) << ',' << maxAbs(state.getUDotErr()) << ','
          << tip.v << ',' << tip.gamma << '\n';
    }
    // [/tutorial:step]
    std::printf("%d rows to %s; %d steps, %d projections, %d error-test failures\n", rows + 1,
                (out / "joint.csv").c_str(), integrator->getNumStepsTaken(), integrator->getNumProjections(),
                integrator->getNumErrorTestFailures());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "tutorial_sliding_joint: " << e.what() << "\n";
    return 2;
  }
}

// A Release consumer of the installed flexmech::flexmech and flexmech::scene that
// includes Simbody's headers only through flexmech's. It keeps NDEBUG (the package
// forces no -UNDEBUG on it), and yet State's inline functions agree with Debian's
// libSimTKcommon (built without NDEBUG): with a mismatched layout realizeTopology
// crashes. Then a scene file is read and built (toml11 through flexmech's config).
#include <cmath>
#include <cstdio>

#include "flexmech/scene/SceneModel.h"
#include "flexmech/forces/Bearing.h"
#include "flexmech/bodies/FlexibleShaft.h"

#if defined(FLEXMECH_CONSUMER_RELEASE) && !defined(NDEBUG)
#error "a Release build of the consumer lost NDEBUG through flexmech's headers or targets"
#endif

int main(int argc, char** argv) {
  using namespace flexmech;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  SimTK::Force::Gravity gravity(forces, matter, -SimTK::YAxis, 9.81);
  const BeamProperties p = BeamProperties::from(Material::fromModuli(210e9, 80e9, 7850, "steel"),
                                                CrossSection::solidCircle(0.02), BeamTheory::Timoshenko);
  FlexibleShaft shaft(matter, forces, ShaftDescription::uniform(0.5, 4, p));
  Bearing::isotropic(forces, shaft, 0, 1e7, 100);
  Bearing::isotropic(forces, shaft, 4, 1e7, 100);
  SimTK::State s = system.realizeTopology();
  system.realize(s, SimTK::Stage::Acceleration);
  // State's inline functions, compiled here: updQ/updU invalidate the dependents of q
  // and u through CacheEntryInfo, whose layout NDEBUG changes. Parsing Simbody's
  // headers with NDEBUG (include SimTKsimbody.h before flexmech's here) segfaults
  // in this loop.
  const SimTK::MobilizedBodyIndex mid = shaft.getNodeBody(2).getMobilizedBodyIndex();
  for (int k = 0; k < 3; ++k) {
    s.updQ()[0] += 1e-7;
    s.updU()[0] += 1e-4;
    system.realize(s, SimTK::Stage::Acceleration);
    if (!s.isCacheValueRealized(matter.getMySubsystemIndex(), SimTK::CacheEntryIndex(1))) return 1;
  }
  if (!std::isfinite(matter.getMobilizedBody(mid).getBodyOriginAcceleration(s).norm())) return 1;
  s.updQ() = 0;
  s.updU() = 0;
  SimTK::RungeKuttaMersonIntegrator integrator(system);
  integrator.setAccuracy(1e-6);
  SimTK::TimeStepper stepper(system, integrator);
  stepper.initialize(s);
  stepper.stepTo(0.01);
  const double sag = shaft.getNodeDisplacement(integrator.getState(), 2, Uy);
  std::printf("machine: mid-span deflection after 10 ms under gravity %.3e m\n", sag);
  if (!(sag < 0 && sag > -1e-3)) return 1;

  if (argc > 1) {
    scene::SceneModel model(scene::SceneDocument::load(argv[1]));
    SimTK::State s0 = model.getInitialState();
    model.getSystem().realize(s0, SimTK::Stage::Acceleration);
    std::printf("scene %s: %d shafts, %d probes\n", model.getName().c_str(), model.getNumShafts(),
                static_cast<int>(model.getProbes().size()));
    if (model.getNumShafts() < 1) return 1;
  }
  return 0;
}

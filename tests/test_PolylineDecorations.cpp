// PolylineDecorations: the visualizer's picture magnifies exactly the FE bodies'
// deflections (drawn - undeformed = F (actual - undeformed), with the undeformed
// pose computed independently from a state with every q = 0) and leaves rigid
// links where they are.
#include <gtest/gtest.h>

#include "flexmech/bodies/FlexibleRod.h"
#include "flexmech/run/PolylineDecorations.h"
#include "paper/PaperQuickReturn.h"

namespace fm = flexmech;

TEST(PolylineDecorations, MagnifiesDeflectionsOfNodeBodiesOnly) {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  // The rod hangs from a turned frame, so parent and Ground frames differ.
  const SimTK::Transform X_GA(SimTK::Rotation(0.7, SimTK::ZAxis) * SimTK::Rotation(0.3, SimTK::XAxis),
                              SimTK::Vec3(0.2, -0.1, 0.4));
  fm::FlexibleRod rod(matter, forces, fm::paper::rodDescription(4), matter.Ground(), X_GA, fm::RodRoot::Weld);
  SimTK::MobilizedBody::Pin link(matter.Ground(), SimTK::Transform(SimTK::Vec3(1, 0, 0)),
                                 SimTK::Body::Rigid(SimTK::MassProperties(1, SimTK::Vec3(0), SimTK::Inertia(1))),
                                 SimTK::Transform());
  SimTK::State undeformed = system.realizeTopology();
  system.realize(undeformed, SimTK::Stage::Position);
  SimTK::State state = undeformed;
  SimTK::Random::Uniform random(-1e-3, 1e-3);
  random.setSeed(7);
  for (int i = 0; i < state.getNQ(); ++i) state.updQ()[i] = random.getValue();
  link.setAngle(state, 1.2);
  system.realize(state, SimTK::Stage::Position);

  const double F = 250;
  fm::BodyPolyline line{"rod", {}, true};
  for (int n = 0; n < rod.getNumNodes(); ++n) line.points.emplace_back(rod.getNodeBody(n), SimTK::Vec3(0));
  const SimTK::Vec3 p_LP(0.3, 0, 0);
  fm::PolylineDecorations decorations({line, fm::BodyPolyline{"link", {{link, p_LP}}, false}}, F);

  double largestDeflection = 0;
  for (int n = 1; n < rod.getNumNodes(); ++n) {
    const SimTK::MobilizedBody& B = rod.getNodeBody(n);
    const SimTK::Vec3 p0 = B.getBodyOriginLocation(undeformed);
    const SimTK::Vec3 p = B.getBodyOriginLocation(state);
    const SimTK::Vec3 drawn = decorations.calcDrawnPoint(state, B, SimTK::Vec3(0), true);
    largestDeflection = std::max(largestDeflection, (p - p0).norm());
    EXPECT_LT((drawn - p0 - F * (p - p0)).norm(), 1e-12 * F) << "node " << n;
  }
  EXPECT_GT(largestDeflection, 1e-4);  // the check above is not vacuous
  const SimTK::Vec3 rigid = decorations.calcDrawnPoint(state, link, p_LP, false);
  EXPECT_LT((rigid - link.findStationLocationInGround(state, p_LP)).norm(), 1e-15);

  SimTK::Array_<SimTK::DecorativeGeometry> geometry;
  decorations.generateDecorations(state, geometry);
  // A sphere per point and a segment between neighbours.
  EXPECT_EQ(static_cast<int>(geometry.size()), 2 * rod.getNumNodes() - 1 + 1);
  EXPECT_THROW(fm::PolylineDecorations({}, 0.0), std::invalid_argument);
}

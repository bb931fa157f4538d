// PolylineDecorations: the visualizer's picture magnifies exactly the FE bodies'
// deflections (drawn - undeformed = F (actual - undeformed), with the undeformed
// pose computed independently from a state with every q = 0) and leaves rigid
// links where they are.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "flexmech/bodies/FlexibleRod.h"
#include "flexmech/run/PolylineDecorations.h"
#include "paper/PaperQuickReturn.h"
#include "flexmech/run/SimulationRunner.h"
#include "flexmech/run/VtkSeriesWriter.h"
#include "flexmech/scene/SceneModel.h"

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

// Issue 17: pictures magnify the elastic deflection only. In the paper's coupled
// scene the node rod rocks on its pin; magnifying that rigid motion
// (as the first-frame displacement did in the GIF: p0 + F (p - p0)) drew the 1 m
// rod 2.75 m long at F = 200. With the rigid reference (BodyPolyline::reference:
// the rod frame on its root body) each drawn point lies within F |e_k| of its
// point on the straight reference rod of length L (e_k: its elastic deflection),
// so the drawn end-to-end length is within F (|e_0| + |e_N|) of L; the same
// deflection is the VTK frames' "elastic" array, which flexmech_plot.py animate
// magnifies.

TEST(PolylineDecorations, CoupledSceneRodDrawnAtItsLengthWithOnlyTheElasticDeflectionMagnified) {
  const fm::scene::SceneModel scene(fm::scene::SceneDocument::load(
      (std::filesystem::path(FLEXMECH_EXAMPLE_SCENES_DIR) / "paper_coupled.toml").string()));
  fm::RunSettings settings = scene.getRunSettings();
  settings.duration = 0.02;  // the crank turns about 2 rad, the rod rocks
  settings.showProgress = false;
  SimTK::State first, last;
  bool haveFirst = false;
  std::ostringstream csv;
  const fm::RunResult r =
      fm::runSimulation(scene.getSystem(), scene.getInitialState(), {}, settings, csv, [&](const SimTK::State& s) {
        if (!haveFirst) first = s, haveFirst = true;
        last = s;
      });
  ASSERT_TRUE(r.completed) << r.failure;
  // A copied State's cache entries with prerequisites are out of date
  // (SceneModel.cpp): realize the copies' positions again.
  for (SimTK::State* s : {&first, &last}) {
    s->invalidateAllCacheAtOrAbove(SimTK::Stage::Position);
    scene.getSystem().realize(*s, SimTK::Stage::Position);
  }
  const auto lines = scene.getPolylines();
  const fm::BodyPolyline* rod = nullptr;
  for (const auto& l : lines)
    if (l.name == "rod") rod = &l;
  ASSERT_NE(rod, nullptr);
  ASSERT_TRUE(rod->reference);
  const double F = 200, L = scene.getMechanism().getRod().getDescription().getLength();
  const fm::PolylineDecorations decorations(lines, F);
  const std::size_t N = rod->points.size() - 1;
  std::vector<SimTK::Vec3> drawn, old;
  double largest = 0;
  for (std::size_t k = 0; k <= N; ++k) {
    drawn.push_back(decorations.calcDrawnPoint(last, *rod, k));
    const SimTK::Vec3 p = rod->calcPointInGround(last, k), p0 = rod->calcPointInGround(first, k);
    old.push_back(p0 + F * (p - p0));
    largest = std::max(largest, rod->calcElasticInGround(last, k).norm());
  }
  const double e0 = rod->calcElasticInGround(last, 0).norm(), eN = rod->calcElasticInGround(last, N).norm();
  const double length = (drawn[N] - drawn[0]).norm(), oldLength = (old[N] - old[0]).norm();
  const double bound = F * (e0 + eN);
  std::cout << "  rod at t = " << last.getTime() << " s, x" << F << ": drawn " << length << " m (bound " << L << " +- "
            << bound << " m), first-frame displacement magnified " << oldLength << " m; largest elastic " << largest
            << " m (x" << F << ": " << F * largest << " m)\n";
  EXPECT_LE(std::abs(length - L), bound + 1e-12);
  EXPECT_GT(F * largest, 1e-3);                 // the deflection is visible at this magnification
  EXPECT_GT(std::abs(oldLength - L), 0.1 * L);  // and the old picture was wrong
  // The reference rod is the straight rod frame: length L, and the drawn points
  // are the reference plus F times the deflection.
  EXPECT_NEAR((rod->reference(last, N) - rod->reference(last, 0)).norm(), L, 1e-12);
  for (std::size_t k = 0; k <= N; ++k)
    EXPECT_LT((drawn[k] - rod->reference(last, k) - F * rod->calcElasticInGround(last, k)).norm(), 1e-12);

  // The VTK frame's "elastic" array holds the same deflection, point by point.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "flexmech_elastic_vtk";
  std::filesystem::remove_all(dir);
  fm::VtkSeriesWriter writer(dir.string());
  for (const auto& l : lines) writer.addPolyline(l);
  writer.writeFrame(first);
  writer.writeFrame(last);
  std::ifstream in(dir / "frame_00001.vtp");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t at = text.find("Name=\"elastic\"");
  ASSERT_NE(at, std::string::npos);
  std::istringstream values(text.substr(text.find('>', at) + 1));
  std::size_t offset = 0;
  for (const auto& l : lines) {
    if (&l == rod) break;
    offset += l.points.size();
  }
  std::vector<double> all;
  for (double v; values >> v;) all.push_back(v);
  ASSERT_GE(all.size(), 3 * (offset + N + 1));
  for (std::size_t k = 0; k <= N; ++k) {
    const SimTK::Vec3 e = rod->calcElasticInGround(last, k);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(all[3 * (offset + k) + c], e[c], 1e-10 + 1e-9 * e.norm());
  }
  std::filesystem::remove_all(dir);
}

// Reduced refinement study (issue 6): the Simbody model and the reference formulation
// converge to each other as the rod mesh is refined. Uncoupled paper scene, 0.02 s,
// differences over 0.005 .. 0.02 s (validation/compare/ModelComparison.h). The full
// study: validation/compare/reference_comparison.py, report in
// validation/reports/reference_comparison/.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <utility>

#include "ModelComparison.h"

using flexmech::scene::SceneDocument;

namespace {

// Runs once per (mesh, mass) and keeps the result for the other test.
const flexmech_compare::ComparisonResult& compare(int elements, flexmech_reference::RodMass mass) {
  static std::map<std::pair<int, flexmech_reference::RodMass>, flexmech_compare::ComparisonResult> done;
  const auto key = std::make_pair(elements, mass);
  if (done.count(key)) return done.at(key);
  SceneDocument doc = SceneDocument::load(std::string(FLEXMECH_EXAMPLE_SCENES_DIR) + "/paper_uncoupled.toml");
  doc.applyOverride("mechanism.rod.elements=" + std::to_string(elements));
  doc.applyOverride("run.duration=0.02");
  doc.applyOverride("integrator.accuracy=1e-7");
  flexmech_compare::ComparisonOptions options;
  options.windowStart = 0.005;
  options.windowEnd = 0.02;
  options.reference.rodMass = mass;
  const auto& r = done[key] = flexmech_compare::compareModels(doc, options, {});
  EXPECT_TRUE(r.simbody.completed) << r.simbody.failure;
  return r;
}

}  // namespace

TEST(ReferenceComparison, DifferenceShrinksAsTheRodMeshIsRefined) {
  // The paper's formulation (consistent mass, rdot_i kept) against the Simbody rod
  // (rigid-half-element node bodies). Measured max / peak of tip v: 37.5, 8.7, 3.3 %;
  // tip gamma: 39.5, 12.3, 5.5 % at 2, 4, 8 elements.
  const int meshes[] = {2, 4, 8};
  double v[3], g[3], vRms[3];
  for (int i = 0; i < 3; ++i) {
    const auto& r = compare(meshes[i], flexmech_reference::RodMass::Consistent);
    v[i] = r.get("tip_v_m").relMax;
    vRms[i] = r.get("tip_v_m").relRms;
    g[i] = r.get("tip_gamma_rad").relMax;
    std::printf("%d elements: tip v max %.3g %%, RMS %.3g %%; tip gamma max %.3g %%\n", meshes[i], 100 * v[i],
                100 * vRms[i], 100 * g[i]);
  }
  for (int i = 1; i < 3; ++i) {
    EXPECT_LT(v[i], 0.6 * v[i - 1]) << meshes[i] << " elements";
    EXPECT_LT(vRms[i], 0.6 * vRms[i - 1]) << meshes[i] << " elements";
    EXPECT_LT(g[i], 0.6 * g[i - 1]) << meshes[i] << " elements";
  }
  EXPECT_LT(v[2], 0.05);
  EXPECT_LT(g[2], 0.08);
}

TEST(ReferenceComparison, MassRepresentationIsTheMainDifferenceAtEightElements) {
  // With the reference's rod kinetic energy from the same rigid half elements as the
  // Simbody node bodies, the remaining difference (moving against material mesh, rdot_i,
  // linearized against exact kinematics) is several times smaller. Measured tip v
  // max / peak: 3.3 % consistent, 0.85 % rigid halves.
  const auto& consistent = compare(8, flexmech_reference::RodMass::Consistent);
  const auto& rigidHalf = compare(8, flexmech_reference::RodMass::RigidHalfElements);
  EXPECT_LT(rigidHalf.get("tip_v_m").relMax, 0.5 * consistent.get("tip_v_m").relMax);
  EXPECT_LT(rigidHalf.get("tip_gamma_rad").relMax, 0.5 * consistent.get("tip_gamma_rad").relMax);
  EXPECT_LT(rigidHalf.get("tip_v_m").relMax, 0.015);
}

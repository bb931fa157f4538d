// Material and CrossSection: closed-form section properties, Cowper's shear
// factors, and the messages for bad data.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "flexmech/element/BeamProperties.h"
#include "flexmech/element/CrossSection.h"
#include "flexmech/element/Material.h"

using namespace flexmech;

namespace {
constexpr double kPi = 3.14159265358979323846;

// Expect an std::invalid_argument whose message contains `fragment`.
template <class F>
void expectInvalid(F&& f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning '" << fragment << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(Material, PoissonRatioFromModuli) {
  const Material steel = Material::fromModuli(207e9, 79.5e9, 7800, "shaft");
  EXPECT_NEAR(steel.calcPoissonRatio(), 207.0 / 159.0 - 1, 1e-15);
  // The paper's printed shaft modulus implies an impossible Poisson ratio (NOTES.md item 4).
  const Material printed = Material::fromModuli(20.7e9, 79.5e9, 7800, "printed");
  EXPECT_LT(printed.calcPoissonRatio(), -0.8);
  const Material fromNu = Material::fromPoisson(200e9, 0.25, 7800);
  EXPECT_DOUBLE_EQ(fromNu.shearModulus, 80e9);
}

TEST(Material, RejectsNonPhysicalValues) {
  expectInvalid([] { Material::fromModuli(-1, 80e9, 7800, "rod"); }, "material 'rod': Young's modulus");
  expectInvalid([] { Material::fromModuli(70e9, 0, 7800, "rod"); }, "shear modulus");
  expectInvalid([] { Material::fromModuli(70e9, 80e9, std::nan(""), "rod"); }, "density");
  expectInvalid([] { Material::fromPoisson(70e9, 0.5, 2700, "al"); }, "Poisson ratio");
}

TEST(CrossSection, SolidCircle) {
  const double r = 0.0185;
  const CrossSection s = CrossSection::solidCircle(r, 0.3);
  EXPECT_DOUBLE_EQ(s.area, kPi * r * r);
  EXPECT_DOUBLE_EQ(s.Iy, kPi * std::pow(r, 4) / 4);
  EXPECT_DOUBLE_EQ(s.torsionConstant, kPi * std::pow(r, 4) / 2);
  // Cowper: 6(1+nu)/(7+6nu); the paper's K' = 0.886 is this value at nu = 0.3.
  EXPECT_NEAR(s.shearFactorY, 0.886, 5e-4);
}

TEST(CrossSection, HollowCircleTendsToSolidAndThinWall) {
  const CrossSection almostSolid = CrossSection::hollowCircle(0.02, 1e-8, 0.3);
  const CrossSection solid = CrossSection::solidCircle(0.02, 0.3);
  EXPECT_NEAR(almostSolid.shearFactorY, solid.shearFactorY, 1e-9);
  EXPECT_NEAR(almostSolid.Iz, solid.Iz, 1e-12 * solid.Iz);
  // Thin-walled tube: Cowper's limit 2(1+nu)/(4+3nu).
  const CrossSection thin = CrossSection::hollowCircle(0.02, 0.02 * (1 - 1e-6), 0.3);
  EXPECT_NEAR(thin.shearFactorY, 2 * 1.3 / (4 + 0.9), 1e-6);
}

TEST(CrossSection, RectangleTorsionConstantAndShearFactor) {
  // Square: J = 0.140577 a^4 (Timoshenko & Goodier, Table 3).
  const CrossSection sq = CrossSection::rectangle(0.05, 0.05, 0.3);
  EXPECT_NEAR(sq.torsionConstant / std::pow(0.05, 4), 0.1406, 1e-4);
  EXPECT_NEAR(sq.Iy, std::pow(0.05, 4) / 12, 1e-18);
  EXPECT_NEAR(sq.shearFactorY, 10 * 1.3 / (12 + 3.3), 1e-15);
  // Very flat strip: J -> b h^3 / 3 (1 - 0.630 h/b).
  const CrossSection strip = CrossSection::rectangle(1.0, 0.01, 0.3);
  EXPECT_NEAR(strip.torsionConstant, 1.0 * 1e-6 / 3 * (1 - 0.630 * 0.01), 1e-10);
  // Width is along y: Iz = h b^3/12 is the larger one for a wide section.
  const CrossSection wide = CrossSection::rectangle(0.04, 0.01, 0.3);
  EXPECT_GT(wide.Iz, wide.Iy);
}

TEST(CrossSection, RejectsNonPhysicalValues) {
  expectInvalid([] { CrossSection::solidCircle(-0.01, 0.3, "shaft"); }, "section 'shaft': radius");
  expectInvalid([] { CrossSection::hollowCircle(0.01, 0.02, 0.3, "tube"); }, "inner radius");
  expectInvalid([] { CrossSection::rectangle(0.05, 0, 0.3, "bar"); }, "height");
  expectInvalid([] { CrossSection::general(0.0025, 0.5208e-6, 0.5208e-6, 1e-6, 0, "rod"); }, "shear factor");
}

TEST(BeamProperties, TheoryLimits) {
  const Material m = Material::fromModuli(70e9, 80e9, 2860);
  const CrossSection s = CrossSection::general(0.0025, 0.5208e-6, 0.5208e-6, 0.88e-6, 0.886);
  const BeamProperties t = BeamProperties::from(m, s, BeamTheory::Timoshenko);
  EXPECT_DOUBLE_EQ(t.kGAy, 0.886 * 80e9 * 0.0025);
  EXPECT_NEAR(t.rhoA, 7.15, 1e-12);
  EXPECT_NEAR(t.calcPhiXY(0.1), 12 * 70e9 * 0.5208e-6 / (0.886 * 80e9 * 0.0025 * 0.01), 1e-12);
  const BeamProperties r = BeamProperties::from(m, s, BeamTheory::Rayleigh);
  EXPECT_TRUE(std::isinf(r.kGAy));
  EXPECT_EQ(r.calcPhiXY(0.1), 0.0);
  EXPECT_GT(r.rhoIz, 0.0);
  const BeamProperties e = BeamProperties::from(m, s, BeamTheory::EulerBernoulli);
  EXPECT_EQ(e.rhoIz, 0.0);
  EXPECT_EQ(e.rhoIp, 0.0);
  EXPECT_GT(e.torsionalInertia, 0.0);  // torsion keeps its inertia
}

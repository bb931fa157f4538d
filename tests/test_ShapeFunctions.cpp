// Shape functions of Eq. (8): nodal values, rigid-body content, and that each
// one solves the homogeneous static Timoshenko equations EI gamma'' + kGA (v' - gamma) = 0
// with constant shear strain, which is what makes a single element exact in statics.
#include <gtest/gtest.h>

#include "flexmech/element/ShapeFunctions.h"

using namespace flexmech;

namespace {
const double kLength = 0.3;
const double kPhis[] = {0.0, 0.05, 0.7, 4.0};
}  // namespace

TEST(ShapeFunctions, NodalValuesAreUnitDisplacements) {
  for (double phi : kPhis) {
    const BendingShape s0 = calcBendingShape(0, kLength, phi);
    const BendingShape s1 = calcBendingShape(1, kLength, phi);
    // v: dof order (v1, gamma1, v2, gamma2); gamma likewise.
    EXPECT_NEAR(s0.Nv[0], 1, 1e-15);
    EXPECT_NEAR(s0.Nv[1], 0, 1e-15);
    EXPECT_NEAR(s0.Nv[2], 0, 1e-15);
    EXPECT_NEAR(s0.Nv[3], 0, 1e-15);
    EXPECT_NEAR(s1.Nv[2], 1, 1e-15);
    EXPECT_NEAR(s1.Nv[0], 0, 1e-15);
    EXPECT_NEAR(s0.NG[1], 1, 1e-15);
    EXPECT_NEAR(s0.NG[0], 0, 1e-15);
    EXPECT_NEAR(s1.NG[3], 1, 1e-15);
    EXPECT_NEAR(s1.NG[2], 0, 1e-15);
    EXPECT_NEAR(s1.NG[1], 0, 1e-15);
  }
}

TEST(ShapeFunctions, RigidTranslationAndRotation) {
  for (double phi : kPhis)
    for (double a : {0.0, 0.21, 0.5, 0.93}) {
      const BendingShape s = calcBendingShape(a, kLength, phi);
      // Unit translation: v = 1, gamma = 0 everywhere.
      EXPECT_NEAR(s.Nv[0] + s.Nv[2], 1, 1e-14);
      EXPECT_NEAR(s.NG[0] + s.NG[2], 0, 1e-14);
      // Unit rotation about node 1: v = s, gamma = 1 (v1 = 0, gamma1 = 1, v2 = l, gamma2 = 1).
      EXPECT_NEAR(s.Nv[1] + kLength * s.Nv[2] + s.Nv[3], a * kLength, 1e-14);
      EXPECT_NEAR(s.NG[1] + kLength * s.NG[2] + s.NG[3], 1, 1e-14);
    }
}

TEST(ShapeFunctions, DerivativesMatchFiniteDifferences) {
  const double h = 1e-6;
  for (double phi : kPhis)
    for (double a : {0.1, 0.5, 0.8}) {
      const BendingShape s = calcBendingShape(a, kLength, phi);
      const BendingShape p = calcBendingShape(a + h, kLength, phi);
      const BendingShape m = calcBendingShape(a - h, kLength, phi);
      for (int k = 0; k < 4; ++k) {
        EXPECT_NEAR(s.dNv[k], (p.Nv[k] - m.Nv[k]) / (2 * h * kLength), 1e-7);
        EXPECT_NEAR(s.dNG[k], (p.NG[k] - m.NG[k]) / (2 * h * kLength), 1e-6);
      }
    }
}

TEST(ShapeFunctions, SolveTheStaticTimoshenkoEquations) {
  // Stationary U = 1/2 Int EI gamma'^2 + kGA (v' - gamma)^2 under variations of gamma:
  // EI gamma'' + kGA (v' - gamma) = 0, i.e. gamma'' = -12/(phi l^2) (v' - gamma) with
  // phi = 12 EI/(kGA l^2); variations of v make the shear strain v' - gamma constant.
  for (double phi : {0.05, 0.7, 4.0})
    for (int k = 0; k < 4; ++k) {
      const double h = 1e-4;
      const BendingShape s = calcBendingShape(0.37, kLength, phi);
      const BendingShape p = calcBendingShape(0.37 + h, kLength, phi);
      const double gammaSecond = (p.dNG[k] - s.dNG[k]) / (h * kLength);  // dNG is linear: exact
      EXPECT_NEAR(gammaSecond, -12 / (phi * kLength * kLength) * (s.dNv[k] - s.NG[k]),
                  1e-6 * (1 + std::abs(gammaSecond)));
      const BendingShape q = calcBendingShape(0.9, kLength, phi);
      EXPECT_NEAR(s.dNv[k] - s.NG[k], q.dNv[k] - q.NG[k], 1e-12);
    }
}

TEST(ShapeFunctions, EulerBernoulliLimitRotationIsSlope) {
  for (double a : {0.0, 0.3, 0.77, 1.0}) {
    const BendingShape s = calcBendingShape(a, kLength, 0.0);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(s.NG[k], s.dNv[k], 1e-14);
  }
}

TEST(ShapeFunctions, LinearAxialAndTorsion) {
  const LinearShape s = calcLinearShape(0.25, 2.0);
  EXPECT_DOUBLE_EQ(s.N[0], 0.75);
  EXPECT_DOUBLE_EQ(s.N[1], 0.25);
  EXPECT_DOUBLE_EQ(s.dN[0], -0.5);
  EXPECT_DOUBLE_EQ(s.dN[1], 0.5);
}

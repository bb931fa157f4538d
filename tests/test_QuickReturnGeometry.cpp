// Rigid kinematics of the quick-return mechanism: law of sines against the triangle
// built from coordinates, derivatives, the printed Eq. (28), the time ratio, rejection
// of l_c >= l_g.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "flexmech/machines/QuickReturnGeometry.h"

using flexmech::QuickReturnGeometry;
using flexmech::RodAngleFormula;

namespace {
constexpr double kLg = 0.59997;
}

TEST(QuickReturnGeometry, LawOfSinesMatchesTriangleFromCoordinates) {
  for (double f : {0.01, 0.1, 0.5}) {
    const QuickReturnGeometry g(kLg, f * kLg);
    for (double p0 = -3.1; p0 < 3.2; p0 += 0.1) {
      // J = l_c (cos, sin) in (Y, Z); A = (0, l_g); rod axis i_r = (sin phi, -cos phi).
      const double JY = f * kLg * std::cos(p0), JZ = f * kLg * std::sin(p0);
      const double dY = JY, dZ = JZ - kLg, r = std::hypot(dY, dZ);
      EXPECT_NEAR(g.calcJointStation(p0), r, 1e-15);
      const double phi = g.calcRodAngle(p0);
      EXPECT_NEAR(std::sin(phi), dY / r, 1e-14);
      EXPECT_NEAR(-std::cos(phi), dZ / r, 1e-14);
    }
  }
}

TEST(QuickReturnGeometry, DerivativesMatchFiniteDifferences) {
  for (auto formula : {RodAngleFormula::LawOfSines, RodAngleFormula::PrintedEq28}) {
    const QuickReturnGeometry g(kLg, 0.1 * kLg, formula);
    const double h = 1e-5;
    for (double p0 = -3; p0 < 3; p0 += 0.37) {
      const auto k = g.calc(p0), kp = g.calc(p0 + h), km = g.calc(p0 - h);
      EXPECT_NEAR(k.dStation, (kp.station - km.station) / (2 * h), 1e-9);
      EXPECT_NEAR(k.ddStation, (kp.dStation - km.dStation) / (2 * h), 1e-8);
      EXPECT_NEAR(k.dAngle, (kp.angle - km.angle) / (2 * h), 1e-9);
      EXPECT_NEAR(k.ddAngle, (kp.dAngle - km.dAngle) / (2 * h), 1e-8);
    }
  }
}

TEST(QuickReturnGeometry, PrintedEq28DiffersAsNotesSay) {
  // NOTES.md item 6: about 1 % at l_c = 0.01 l_g, up to about 10 % at 0.1 l_g.
  for (auto [f, lo, hi] : {std::tuple{0.01, 0.005, 0.02}, std::tuple{0.1, 0.07, 0.15}}) {
    const QuickReturnGeometry exact(kLg, f * kLg), printed(kLg, f * kLg, RodAngleFormula::PrintedEq28);
    double worst = 0;
    for (double p0 = -3.14; p0 < 3.14; p0 += 0.01)
      if (std::abs(exact.calcRodAngle(p0)) > 0.5 * f)  // away from the zero crossings
        worst = std::max(worst, std::abs(printed.calcRodAngle(p0) / exact.calcRodAngle(p0) - 1));
    EXPECT_GT(worst, lo) << f;
    EXPECT_LT(worst, hi) << f;
  }
}

TEST(QuickReturnGeometry, TimeRatioFromRodAngleExtremes) {
  const QuickReturnGeometry g(kLg, 0.1 * kLg);
  // Scan a revolution for the extremes of phi.
  const int n = 200000;
  double pMax = 0, pMin = 0, vMax = -1e9, vMin = 1e9;
  for (int i = 0; i < n; ++i) {
    const double p0 = -M_PI / 2 + 2 * M_PI * i / n, a = g.calcRodAngle(p0);
    if (a > vMax) vMax = a, pMax = p0;
    if (a < vMin) vMin = a, pMin = p0;
  }
  double forward = std::fmod(pMin - pMax + 4 * M_PI, 2 * M_PI);  // from max to min
  const double ratio = std::max(forward, 2 * M_PI - forward) / std::min(forward, 2 * M_PI - forward);
  EXPECT_NEAR(ratio, g.calcTimeRatio(), 1e-4);
  EXPECT_NEAR(g.calcTimeRatio(), (M_PI + 2 * std::asin(0.1)) / (M_PI - 2 * std::asin(0.1)), 1e-14);
  EXPECT_NEAR(std::sin(g.calcExtremeCrankAngle(0)), 0.1, 1e-14);
}

TEST(QuickReturnGeometry, RejectsCrankNotShorterThanPivotDistance) {
  for (double lc : {kLg, 1.2 * kLg}) {
    try {
      QuickReturnGeometry g(kLg, lc);
      FAIL() << "accepted l_c = " << lc;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("must be shorter than the pivot distance"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(QuickReturnGeometry(kLg, 0.0), std::invalid_argument);
  EXPECT_THROW(QuickReturnGeometry(-1, 0.1), std::invalid_argument);
}

// PiecewiseLinear (SpeedProfile.h): interpolation, held ends, right-sided slopes
// and the refusals, against values computed by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "flexmech/forces/SpeedProfile.h"

namespace {

using flexmech::PiecewiseLinear;

TEST(SpeedProfile, InterpolatesLinearlyAndHoldsTheEnds) {
  // A run-up 60 -> 400 rad/s over 0.34 s after 0.1 s at 60, then a coast-down to 100 by 1 s.
  const PiecewiseLinear p({0.1, 0.44, 1.0}, {60, 400, 100}, "profile");
  EXPECT_EQ(p.getNumRows(), 3);
  EXPECT_DOUBLE_EQ(p.calcValue(-1), 60);
  EXPECT_DOUBLE_EQ(p.calcValue(0.1), 60);
  EXPECT_NEAR(p.calcValue(0.27), 60 + 340 * 0.17 / 0.34, 1e-12);
  EXPECT_DOUBLE_EQ(p.calcValue(0.44), 400);
  EXPECT_NEAR(p.calcValue(0.72), 400 - 300 * 0.28 / 0.56, 1e-12);
  EXPECT_DOUBLE_EQ(p.calcValue(2), 100);
  // Slopes: 0 outside, each segment's own inside, the right-hand one at a row.
  EXPECT_EQ(p.calcSlope(0.05), 0);
  EXPECT_NEAR(p.calcSlope(0.1), 1000, 1e-9);
  EXPECT_NEAR(p.calcSlope(0.3), 1000, 1e-9);
  EXPECT_NEAR(p.calcSlope(0.44), -300 / 0.56, 1e-9);
  EXPECT_EQ(p.calcSlope(1.0), 0);
  EXPECT_EQ(p.calcSlope(5.0), 0);
  // The slope is the derivative of the value between rows.
  for (const double x : {0.2, 0.4, 0.6, 0.9}) {
    const double h = 1e-6;
    EXPECT_NEAR((p.calcValue(x + h) - p.calcValue(x - h)) / (2 * h), p.calcSlope(x), 1e-6) << x;
  }
}

TEST(SpeedProfile, RefusesTablesThatAreNotFunctionsOfIncreasingAbscissae) {
  auto message = [](const std::vector<double>& x, const std::vector<double>& y) {
    try {
      PiecewiseLinear(x, y, "speed profile");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message({0.0}, {1.0}).find("speed profile: needs at least two rows (got 1)"), std::string::npos);
  EXPECT_NE(message({0.0, 1.0}, {1.0}).find("2 abscissae but 1 values"), std::string::npos);
  EXPECT_NE(message({0.0, 1.0, 1.0}, {1, 2, 3}).find("must increase strictly (row 2"), std::string::npos);
  EXPECT_NE(message({1.0, 0.0}, {1, 2}).find("must increase strictly (row 1"), std::string::npos);
  EXPECT_NE(message({0.0, std::numeric_limits<double>::quiet_NaN()}, {1, 2}).find("row 1 is not finite"),
            std::string::npos);
}

}  // namespace

// Logarithmic decrement and the stability map (StabilityMap.h): a damped
// Jeffcott rotor's log decrement against 2 pi zeta / sqrt(1 - zeta^2) with zeta
// from the one-dof closed form; cross-coupled stiffness at the disk makes the
// forward mode unstable at the closed-form threshold q* = c_d w_n; the map's
// sign changes on a diagram whose crossing is known.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>

#include "flexmech/analyses/StabilityMap.h"
#include "flexmech/scene/SceneModel.h"

using namespace flexmech;
using namespace flexmech::scene;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kE = 207e9, kG = 79.5e9, kRho = 7800, kKappa = 0.886;
const double L = 0.5, r = 0.01, mDisk = 20, kb = 1e8;

// The Jeffcott rotor (test_FrequencyResponse.cpp) with undamped bearings, lateral
// coordinates, not spinning, and at the disk a damper c_d with cross-coupled
// stiffness q: F_y = -q w, F_z = +q v (kyz = q, kzy = -q), a seal or fluid-film
// force that pushes the disk along its forward whirl.
std::string jeffcott(double cdamp, double q) {
  std::ostringstream s;
  s.precision(17);
  s << "[materials.steel]\nE = " << kE << "\nG = " << kG << "\ndensity = " << kRho << "\n"
    << "[sections.round]\nshape = \"solid-circle\"\nradius = " << r << "\nshear_factor = " << kKappa << "\n"
    << "[[shafts]]\nname = \"rotor\"\nstations = [0.0, 0.0625, 0.125, 0.1875, 0.25, 0.3125, 0.375, 0.4375, 0.5]\n"
    << "material = \"steel\"\nsection = \"round\"\ncoordinates = \"lateral\"\n"
    << "[[disks]]\nshaft = \"rotor\"\nstation = 0.25\nmass = " << mDisk
    << "\npolar_inertia = 0.1\ndiametral_inertia = 0.05\n"
    << "[[bearings]]\nshaft = \"rotor\"\nstation = 0.0\nk = " << kb << "\nc = 0.0\n"
    << "[[bearings]]\nshaft = \"rotor\"\nstation = 0.5\nk = " << kb << "\nc = 0.0\n"
    << "[[bearings]]\nshaft = \"rotor\"\nstation = 0.25\nkyy = 0.0\nkzz = 0.0\nkyz = " << q << "\nkzy = " << -q
    << "\nc = " << cdamp << "\n"
    << "[integrator]\ntype = \"rk-merson\"\naccuracy = 1e-6\n[run]\nduration = 0.01\noutput_interval = 1e-3\n"
    << "[[probes]]\nkind = \"energy\"\n";
  return s.str();
}

// One-dof reference (test_SceneModel.cpp's Jeffcott tests): k the mid-span
// stiffness of the simply supported Timoshenko shaft in series with the two
// bearings, M = m_disk + 17/35 m_shaft.
double stiffness() {
  const double A = kPi * r * r, I = kPi * std::pow(r, 4) / 4;
  return 1 / (L * L * L / (48 * kE * I) + L / (4 * kKappa * kG * A) + 1 / (2 * kb));
}
double mass() { return mDisk + 17.0 / 35.0 * kRho * kPi * r * r * L; }

// The lowest forward and backward whirling modes.
std::pair<ComplexMode, ComplexMode> firstWhirlModes(const SceneModel& scene) {
  ComplexMode forward, backward;
  bool f = false, b = false;
  for (const ComplexMode& m : scene.getRotor().calcModes(0.0)) {
    if (!f && m.whirl == Whirl::Forward) forward = m, f = true;
    if (!b && m.whirl == Whirl::Backward) backward = m, b = true;
  }
  EXPECT_TRUE(f && b) << "no forward or no backward mode";
  return {forward, backward};
}
}  // namespace

TEST(StabilityMap, LogDecrementOfADampedJeffcottRotorMatchesTheClosedForm) {
  // zeta = c_d / (2 sqrt(k M)) = 0.19 for c_d = 1400 N s/m; delta = 2 pi zeta / sqrt(1 - zeta^2).
  for (const double cdamp : {200.0, 1400.0}) {
    const SceneModel scene(SceneDocument::parse(jeffcott(cdamp, 0), "jeffcott.toml"), ScenePurpose::Analysis);
    const double zeta = cdamp / (2 * std::sqrt(stiffness() * mass()));
    const double reference = 2 * kPi * zeta / std::sqrt(1 - zeta * zeta);
    const ComplexMode first = scene.getRotor().calcModes(0.0).front();
    const double delta = calcLogDecrement(first.dampingRatio);
    // The same from the eigenvalue: -2 pi Re(lambda) / |Im(lambda)|.
    const double fromEigenvalue = -2 * kPi * first.eigenvalue.real() / std::abs(first.eigenvalue.imag());
    std::cout << "  c_d " << cdamp << ": log decrement " << delta << ", closed form " << reference << " ("
              << (delta / reference - 1) * 100 << " %)\n";
    EXPECT_NEAR(delta / reference, 1, 2e-3);  // the Rayleigh mass, as in the Jeffcott response tests
    EXPECT_NEAR(fromEigenvalue / delta, 1, 1e-9);
  }
  EXPECT_EQ(calcLogDecrement(0), 0);
  EXPECT_EQ(calcLogDecrement(1), std::numeric_limits<double>::infinity());
  EXPECT_EQ(calcLogDecrement(-1.5), -std::numeric_limits<double>::infinity());
  EXPECT_LT(calcLogDecrement(-0.01), 0);
}

TEST(StabilityMap, CrossCoupledStiffnessDestabilizesTheForwardModeAtTheClosedFormThreshold) {
  // In complex notation z = v + i w the disk obeys M z.. + c_d z. + k z = i q z;
  // on the stability boundary z = e^{i w t}: k = M w^2 and c_d w = q, so the
  // forward mode (w > 0: from +y towards +z) becomes unstable at q* = c_d sqrt(k/M)
  // and the backward mode gains damping. The threshold from the FE model: the
  // zero of the forward mode's delta(q), linear interpolation between q* (1 -/+ 2 %).
  const double cdamp = 1400, qStar = cdamp * std::sqrt(stiffness() / mass());
  auto modesAt = [&](double q) {
    const SceneModel scene(SceneDocument::parse(jeffcott(cdamp, q), "cross.toml"), ScenePurpose::Analysis);
    return firstWhirlModes(scene);
  };
  const auto [fBelow, bBelow] = modesAt(0.9 * qStar);
  const auto [fAbove, bAbove] = modesAt(1.1 * qStar);
  EXPECT_GT(calcLogDecrement(fBelow.dampingRatio), 0);
  EXPECT_LT(calcLogDecrement(fAbove.dampingRatio), 0);
  EXPECT_GT(calcLogDecrement(bAbove.dampingRatio), calcLogDecrement(bBelow.dampingRatio));
  const double q0 = 0.98 * qStar, q1 = 1.02 * qStar;
  const double d0 = calcLogDecrement(modesAt(q0).first.dampingRatio);
  const double d1 = calcLogDecrement(modesAt(q1).first.dampingRatio);
  const double threshold = q0 + (q1 - q0) * d0 / (d0 - d1);
  std::cout << "  cross-coupling threshold " << threshold << " N/m, closed form " << qStar << " N/m ("
            << (threshold / qStar - 1) * 100 << " %)\n";
  EXPECT_NEAR(threshold / qStar, 1, 2e-3);
}

TEST(StabilityMap, ThresholdsAreTheZerosOfTheLogDecrementAlongSpeed) {
  // A diagram with zeta_1 = 0.05 - 1e-4 Omega (zero at 500 rad/s) and zeta_2
  // = -0.02 + 4e-5 Omega (zero at 500 too, the other way): delta is odd in zeta, so
  // its zeros are zeta's, found between grid speeds by linear interpolation; zeta
  // linear in speed makes delta nearly linear, and the grid brackets 500 closely.
  CampbellDiagram d;
  for (double w = 0; w <= 1000 + 1e-9; w += 10) d.speeds.push_back(w);
  const int n = static_cast<int>(d.speeds.size());
  d.frequencies = Eigen::MatrixXd::Constant(n, 2, 100.0);
  d.dampingRatios.resize(n, 2);
  d.whirl.assign(n, {Whirl::Forward, Whirl::Backward});
  for (int j = 0; j < n; ++j) {
    d.dampingRatios(j, 0) = 0.05 - 1e-4 * d.speeds[j];
    d.dampingRatios(j, 1) = -0.02 + 4e-5 * (d.speeds[j] + 5);  // zero at 495
  }
  // A third, undamped mode: delta = +-1e-14 (rounding) alternating along the grid
  // is neutral and makes no threshold.
  d.frequencies.conservativeResize(n, 3);
  d.dampingRatios.conservativeResize(n, 3);
  for (int j = 0; j < n; ++j) {
    d.frequencies(j, 2) = 300;
    d.dampingRatios(j, 2) = (j % 2 ? 1e-15 : -1e-15);
    d.whirl[j].push_back(Whirl::None);
  }
  // A fourth and fifth: a forward mode of delta -0.3 and a backward one of +2.7
  // that swap places in the frequency order between 0 and 10 rad/s (the sorted
  // delta jumps sign): no threshold, since the whirl changes with it.
  d.frequencies.conservativeResize(n, 5);
  d.dampingRatios.conservativeResize(n, 5);
  for (int j = 0; j < n; ++j) {
    const bool swapped = j > 0;
    d.frequencies(j, 3) = 400, d.frequencies(j, 4) = 401;
    d.dampingRatios(j, 3) = swapped ? 0.4 : -0.05;
    d.dampingRatios(j, 4) = swapped ? -0.05 : 0.4;
    d.whirl[j].push_back(swapped ? Whirl::Backward : Whirl::Forward);
    d.whirl[j].push_back(swapped ? Whirl::Forward : Whirl::Backward);
  }
  const auto t = findStabilityThresholds(d);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].mode, 0);
  EXPECT_TRUE(t[0].onset);
  EXPECT_NEAR(t[0].speed, 500, 1e-6);  // zero at a grid speed: stepped over, 490..510 symmetric
  EXPECT_EQ(t[1].mode, 1);
  EXPECT_FALSE(t[1].onset);
  EXPECT_NEAR(t[1].speed, 495, 1e-3);  // between 490 and 500: delta's curvature, O(zeta^3)
  const Eigen::MatrixXd delta = calcLogDecrements(d);
  EXPECT_NEAR(delta(0, 0), 2 * kPi * 0.05 / std::sqrt(1 - 0.0025), 1e-12);
}

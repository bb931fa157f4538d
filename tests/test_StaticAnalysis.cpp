// Static deflection and bearing reactions (StaticAnalysis.h, `flexmech static`):
// a shaft on two bearings under a point load against the beam's closed form and
// the statics of a simply supported beam; under gravity the reactions carry the
// weight and balance its moment; a time run started from the static deflection
// is at rest in equilibrium; a load nothing holds is refused by name.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <sstream>

#include "flexmech/scene/SceneModel.h"

using namespace flexmech;
using namespace flexmech::scene;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kE = 207e9, kG = 79.5e9, kRho = 7800, kKappa = 0.886;

// A uniform steel shaft (radius r) of N equal elements over [0, L] on two
// isotropic bearings k_b at its ends, with `extra` appended (loads, gravity, disks).
std::string shaftScene(double L, double r, int N, double kb, const std::string& coordinates, const std::string& extra) {
  std::ostringstream s;
  s.precision(17);
  s << "[materials.steel]\nE = " << kE << "\nG = " << kG << "\ndensity = " << kRho << "\n"
    << "[sections.round]\nshape = \"solid-circle\"\nradius = " << r << "\nshear_factor = " << kKappa << "\n"
    << "[[shafts]]\nname = \"rotor\"\nstations = [";
  for (int n = 0; n <= N; ++n) s << (n ? ", " : "") << L * n / N;
  s << "]\nmaterial = \"steel\"\nsection = \"round\"\ncoordinates = \"" << coordinates << "\"\n";
  for (const double x : {0.0, L})
    s << "[[bearings]]\nshaft = \"rotor\"\nstation = " << x << "\nk = " << kb << "\nc = 0.0\n";
  s << extra << "[integrator]\ntype = \"rk-merson\"\naccuracy = 1e-6\n[run]\nduration = 0.01\noutput_interval = 1e-3\n"
    << "[[probes]]\nkind = \"energy\"\n";
  return s.str();
}

Eigen::Vector2d reaction(const SceneModel& scene, const StaticDeflection& d, int bearing) {
  const Bearing& b = scene.getBearings().at(bearing);
  return -b.getStiffness() * b.calcDeflection(d.state);
}
}  // namespace

TEST(StaticAnalysis, PointLoadOnTwoBearingsMatchesTheStaticsAndTheBeamClosedForm) {
  // L = 1 m, r = 20 mm, 20 Timoshenko elements, k_b = 1e9 N/m; a load
  // P = (0, -1000, 400) N at a = 0.3 m (b = 0.7 m). Statics of a simply supported
  // beam (two lateral supports, no moment stiffness): R1 = -P b / L, R2 = -P a / L
  // on the shaft, whatever the stiffnesses. Deflection at the load:
  //   P a^2 b^2 / (3 E I L) + P a b / (kappa G A L)       (bending + Timoshenko shear)
  //   + (d1 b + d2 a) / L,  d_i = R_i / (-k_b)            (the bearings' own deflection)
  const double L = 1, r = 0.02, kb = 1e9, a = 0.3, b = L - a;
  const int N = 20;
  const Eigen::Vector2d P(-1000, 400);
  std::ostringstream load;
  load << "[[static_loads]]\nshaft = \"rotor\"\nstation = " << a << "\nforce = [0.0, " << P(0) << ", " << P(1) << "]\n";
  const SceneModel scene(SceneDocument::parse(shaftScene(L, r, N, kb, "lateral", load.str()), "point.toml"),
                         ScenePurpose::Analysis);
  ASSERT_EQ(scene.getStaticLoads().size(), 1u);
  const StaticDeflection d = calcStaticDeflection(scene.getRotor());
  const Eigen::Vector2d R1 = reaction(scene, d, 0), R2 = reaction(scene, d, 1);
  const Eigen::Vector2d R1ref = -P * b / L, R2ref = -P * a / L;
  std::cout << "  reactions R1 (" << R1.transpose() << ") N, R2 (" << R2.transpose() << ") N; statics R1 ("
            << R1ref.transpose() << "), R2 (" << R2ref.transpose() << ")\n";
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(R1(k), R1ref(k), 1e-6 * P.norm());
    EXPECT_NEAR(R2(k), R2ref(k), 1e-6 * P.norm());
  }
  // Force and moment balance (about x = 0) of the shaft as a whole.
  EXPECT_NEAR((R1 + R2 + P).norm(), 0, 1e-6 * P.norm());
  EXPECT_NEAR((R2 * L + P * a).norm(), 0, 1e-6 * P.norm() * L);

  const double A = kPi * r * r, I = kPi * std::pow(r, 4) / 4;
  const int node = static_cast<int>(std::lround(a / L * N));
  const LinearizedRotor& lin = d.linearization;
  for (int k = 0; k < 2; ++k) {
    const double bearings = (R1(k) / -kb * b + R2(k) / -kb * a) / L;
    const double reference = P(k) * a * a * b * b / (3 * kE * I * L) + P(k) * a * b / (kKappa * kG * A * L) + bearings;
    const int i = lin.indexOf(0, node, k == 0 ? Uy : Uz);
    ASSERT_GE(i, 0);
    const double x = d.deflection(i);
    std::cout << "  deflection at the load along " << (k == 0 ? "y" : "z") << ": " << x << " m, closed form "
              << reference << " m (" << (x / reference - 1) * 100 << " %)\n";
    EXPECT_NEAR(x / reference, 1, 1e-3);
    // The state handed back is that deflection.
    EXPECT_NEAR(scene.getShaft(0).getNodeDisplacement(d.state, node, k == 0 ? Uy : Uz), x, 1e-12);
  }
  EXPECT_LT(d.residualNorm, 1e-6);
}

TEST(StaticAnalysis, GravityReactionsCarryTheWeightAndBalanceItsMoment) {
  // The same shaft with a 5 kg disk at 0.3 m under g = -9.81 along y. Every body's
  // weight acts at its mass centre (node bodies: rigid half elements, centroid
  // kept), so the reactions are those of the shaft's weight at L/2 and the disk's
  // at 0.3 m: R1 + R2 = W, R2 L = (m_s L/2 + m_d a) g.
  const double L = 1, r = 0.02, kb = 1e9, a = 0.3, g = 9.81, md = 5;
  const int N = 20;
  std::ostringstream extra;
  extra << "[[disks]]\nshaft = \"rotor\"\nstation = " << a << "\nmass = " << md
        << "\npolar_inertia = 0.01\ndiametral_inertia = 0.005\n[gravity]\ng = [0.0, " << -g << ", 0.0]\n";
  const SceneModel scene(SceneDocument::parse(shaftScene(L, r, N, kb, "lateral", extra.str()), "gravity.toml"),
                         ScenePurpose::Analysis);
  const StaticDeflection d = calcStaticDeflection(scene.getRotor());
  const double ms = kRho * kPi * r * r * L, W = (ms + md) * g;
  const Eigen::Vector2d R1 = reaction(scene, d, 0), R2 = reaction(scene, d, 1);
  const double R2ref = (ms * L / 2 + md * a) * g / L;
  std::cout << "  gravity: R1 " << R1(0) << " N, R2 " << R2(0) << " N; weight " << W << " N, R2 from moments " << R2ref
            << " N\n";
  EXPECT_NEAR(R1(0) + R2(0), W, 1e-6 * W);
  EXPECT_NEAR(R2(0), R2ref, 1e-6 * W);
  EXPECT_NEAR(R1(1), 0, 1e-9 * W);
  EXPECT_NEAR(R2(1), 0, 1e-9 * W);
}

TEST(StaticAnalysis, TimeRunStartingFromTheStaticDeflectionIsInEquilibrium) {
  // [run] initial_deflection = "static": the initial state is the static
  // deflection at rest, so every acceleration vanishes there up to terms of
  // second order in the deflection, while the undeformed start accelerates at
  // about g.
  const double L = 1, r = 0.02, kb = 1e9, g = 9.81;
  const std::string base = shaftScene(L, r, 20, kb, "lateral",
                                      "[[static_loads]]\nshaft = \"rotor\"\nstation = 0.5\nforce = [0.0, 0.0, 800.0]\n"
                                      "[gravity]\ng = [0.0, -9.81, 0.0]\n");
  double undeformed = 0;
  for (const bool fromStatic : {false, true}) {
    std::string text = base;
    if (fromStatic) text.replace(text.find("[run]\n"), 6, "[run]\ninitial_deflection = \"static\"\n");
    const SceneModel scene(SceneDocument::parse(text, "start.toml"));
    SimTK::State s = scene.getInitialState();
    scene.getSystem().realize(s, SimTK::Stage::Acceleration);
    const double worst = s.getUDot().normInf();
    const double sag = -scene.getShaft(0).getNodeDisplacement(s, 10, Uy);
    std::cout << "  " << (fromStatic ? "static" : "undeformed") << " start: largest |u.| " << worst << ", mid-span sag "
              << sag << " m\n";
    if (fromStatic) {
      // What is left is of second order in the deflection (rotations of about
      // 1e-4 rad here): the static solve is linear about the undeformed shaft.
      EXPECT_LT(worst, 1e-3 * undeformed);
      EXPECT_GT(sag, 0);
    } else {
      undeformed = worst;
      EXPECT_GT(worst, 0.5 * g);
      EXPECT_EQ(sag, 0);
    }
  }
}

TEST(StaticAnalysis, ALoadOnACoordinateNothingHoldsIsRefusedByName) {
  // paper5 coordinates without a drive: nothing holds the spin, and a moment
  // about x turns it without end. The lateral load alone is fine (the free spin
  // is unloaded and stays at zero).
  const std::string lateral = "[[static_loads]]\nshaft = \"rotor\"\nstation = 0.5\nforce = [0.0, -100.0, 0.0]\n";
  const SceneModel fine(SceneDocument::parse(shaftScene(1, 0.02, 8, 1e9, "paper5", lateral), "free.toml"),
                        ScenePurpose::Analysis);
  const StaticDeflection d = calcStaticDeflection(fine.getRotor());
  const int spin = d.linearization.indexOf(0, 4, Rx);
  ASSERT_GE(spin, 0);
  EXPECT_NEAR(d.deflection(spin), 0, 1e-12);
  EXPECT_GT(-d.deflection(d.linearization.indexOf(0, 4, Uy)), 0);

  const std::string torque = lateral + "[[static_loads]]\nshaft = \"rotor\"\nstation = 0.5\nmoment = [5.0, 0.0, 0.0]\n";
  const SceneModel free(SceneDocument::parse(shaftScene(1, 0.02, 8, 1e9, "paper5", torque), "free.toml"),
                        ScenePurpose::Analysis);
  try {
    calcStaticDeflection(free.getRotor());
    ADD_FAILURE() << "a torque on a free spin was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no bearing, drive or constraint holds"), std::string::npos) << what;
    EXPECT_NE(what.find(" rx"), std::string::npos) << what;
  }
}

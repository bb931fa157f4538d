// Shafts along any axis ([[shafts]] axis, calcShaftAxisRotation in SceneModel.h):
// the rotation's rule; a shaft turned to an oblique axis keeps the modes of the
// same shaft along x (the physics is frame-independent, so any part still tied to
// Ground x would show); a shaft along Ground z sags under gravity along -y by the
// simply supported beam's closed form; the bearing reactions of an oblique shaft
// carry the weight's component normal to the axis; a geared pair turned to another
// axis keeps its modes, and its partner is placed on the centre line in the
// rotated frame.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "flexmech/scene/SceneModel.h"

using namespace flexmech;
using namespace flexmech::scene;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kE = 207e9, kG = 79.5e9, kRho = 7800, kKappa = 0.886;
const std::filesystem::path kExamples = FLEXMECH_EXAMPLE_SCENES_DIR;

std::string vec(const SimTK::Vec3& v) {
  std::ostringstream s;
  s.precision(17);
  s << "[" << v[0] << ", " << v[1] << ", " << v[2] << "]";
  return s.str();
}

// A uniform steel shaft (radius r) of N equal elements over [0, L] with its axis
// and origin given (none: the key is left out), `extra` appended.
std::string shaftScene(double L, double r, int N, const std::string& coordinates, const std::string& axisLine,
                       const std::string& extra) {
  std::ostringstream s;
  s.precision(17);
  s << "[materials.steel]\nE = " << kE << "\nG = " << kG << "\ndensity = " << kRho << "\n"
    << "[sections.round]\nshape = \"solid-circle\"\nradius = " << r << "\nshear_factor = " << kKappa << "\n"
    << "[[shafts]]\nname = \"rotor\"\nstations = [";
  for (int n = 0; n <= N; ++n) s << (n ? ", " : "") << L * n / N;
  s << "]\nmaterial = \"steel\"\nsection = \"round\"\ncoordinates = \"" << coordinates << "\"\n"
    << axisLine << extra
    << "[integrator]\ntype = \"rk-merson\"\naccuracy = 1e-6\n[run]\nduration = 0.01\noutput_interval = 1e-3\n"
    << "[[probes]]\nkind = \"energy\"\n";
  return s.str();
}

void expectSameModes(const std::vector<ComplexMode>& a, const std::vector<ComplexMode>& b, size_t count,
                     const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  ASSERT_GE(a.size(), count) << what;
  for (size_t k = 0; k < count; ++k) {
    EXPECT_NEAR(a[k].dampedFrequency, b[k].dampedFrequency, 1e-6 * (1 + b[k].dampedFrequency))
        << what << ", mode " << k + 1;
    EXPECT_NEAR(a[k].dampingRatio, b[k].dampingRatio, 1e-6) << what << ", mode " << k + 1;
    EXPECT_EQ(a[k].whirl, b[k].whirl) << what << ", mode " << k + 1;
  }
}
}  // namespace

TEST(ShaftAxis, RotationTakesGroundXOntoTheAxisAndKeepsTheCommonNormal) {
  for (const SimTK::Vec3& axis : {SimTK::Vec3(1, 0, 0), SimTK::Vec3(0, 0, 3), SimTK::Vec3(0, -2, 0),
                                  SimTK::Vec3(1, 2, -0.5), SimTK::Vec3(-1, 1e-3, 0), SimTK::Vec3(-1, 0, 0)}) {
    const SimTK::Rotation R = calcShaftAxisRotation(axis);
    const SimTK::Vec3 a = axis / axis.norm();
    EXPECT_LT((R.x() - a).norm(), 1e-14) << axis;
    EXPECT_LT((R.asMat33() * ~R.asMat33() - SimTK::Mat33(1)).norm(), 1e-14) << axis;
    EXPECT_NEAR(SimTK::det(R.asMat33()), 1, 1e-14) << axis;  // right-handed
    // The normal to x and the axis keeps its direction (the minimal rotation).
    const SimTK::Vec3 n = SimTK::cross(SimTK::Vec3(1, 0, 0), a);
    if (n.norm() > 1e-6) EXPECT_LT((R * n - n).norm(), 1e-14 * (1 + n.norm())) << axis;
  }
  // The stated frames: along z, S_y = G_y and S_z = -G_x; along -x, a half turn about z.
  EXPECT_LT((calcShaftAxisRotation(SimTK::Vec3(0, 0, 1)).y() - SimTK::Vec3(0, 1, 0)).norm(), 1e-15);
  EXPECT_LT((calcShaftAxisRotation(SimTK::Vec3(0, 0, 1)).z() - SimTK::Vec3(-1, 0, 0)).norm(), 1e-15);
  EXPECT_LT((calcShaftAxisRotation(SimTK::Vec3(-1, 0, 0)).y() - SimTK::Vec3(0, -1, 0)).norm(), 1e-15);
  EXPECT_LT((calcShaftAxisRotation(SimTK::Vec3(-1, 0, 0)).z() - SimTK::Vec3(0, 0, 1)).norm(), 1e-15);
  EXPECT_THROW(calcShaftAxisRotation(SimTK::Vec3(0)), std::invalid_argument);
  EXPECT_THROW(calcShaftAxisRotation(SimTK::Vec3(1, SimTK::NaN, 0)), std::invalid_argument);
  EXPECT_THROW(calcShaftAxisRotation(SimTK::Vec3(SimTK::Infinity, 0, 0)), std::invalid_argument);
}

TEST(ShaftAxis, ObliqueShaftHasTheModesOfTheSameShaftAlongX) {
  // A spinning shaft (8 elements, 0.8 m, r = 20 mm) with a disk at mid-span on two
  // anisotropic damped bearings (kyy != kzz, so S_y and S_z are told apart),
  // driven at 300 rad/s: its modes (frequencies, damping, whirl) depend on the
  // shaft and its bearings only, not on where the shaft points.
  const std::string extra =
      "[[disks]]\nshaft = \"rotor\"\nstation = 0.4\nmass = 5.0\npolar_inertia = 0.02\ndiametral_inertia = 0.01\n"
      "[bearing]\nkyy = 1e7\nkzz = 2.5e7\nkyz = 1e6\ncyy = 300.0\nczz = 150.0\n"
      "[[bearings]]\nshaft = \"rotor\"\nstation = 0.0\n[[bearings]]\nshaft = \"rotor\"\nstation = 0.8\n"
      "[drive]\ntype = \"prescribed-speed\"\nshaft = \"rotor\"\nstation = 0.0\nspeed = 300.0\n";
  const SceneModel alongX(SceneDocument::parse(shaftScene(0.8, 0.02, 8, "lateral-torsion", "", extra), "x.toml"),
                          ScenePurpose::Analysis);
  const auto reference = alongX.getRotor().calcModes(300.0);
  std::cout << "  along x: modes 1-4 at " << reference[0].dampedFrequency << ", " << reference[1].dampedFrequency
            << ", " << reference[2].dampedFrequency << ", " << reference[3].dampedFrequency << " rad/s\n";
  for (const SimTK::Vec3& axis : {SimTK::Vec3(1, 2, -0.5), SimTK::Vec3(0, 0, 1), SimTK::Vec3(-1, 0, 0)}) {
    const std::string lines = "axis = " + vec(axis) + "\norigin = [0.1, -0.2, 0.3]\n";
    const SceneModel turned(
        SceneDocument::parse(shaftScene(0.8, 0.02, 8, "lateral-torsion", lines, extra), "axis.toml"),
        ScenePurpose::Analysis);
    EXPECT_LT((turned.getShaft(0).getX_PS().R().x() - axis / axis.norm()).norm(), 1e-14);
    expectSameModes(turned.getRotor().calcModes(300.0), reference, 12, "axis " + vec(axis));
  }
}

namespace {
// The simply supported shaft's static sag at mid-span under gravity g normal to
// its axis (the x-axis test GravitySagOfASimplySupportedShaftMatchesTheClosedForm):
//   5 w L^4/(384 E I) + w L^2/(8 kappa G A) + (w L/2)/k_b,  w = rho A g.
double closedFormSag(double L, double r, double kb, double g) {
  const double A = kPi * r * r, I = kPi * std::pow(r, 4) / 4, w = kRho * A * g;
  return 5 * w * std::pow(L, 4) / (384 * kE * I) + w * L * L / (8 * kKappa * kG * A) + w * L / 2 / kb;
}
Eigen::Vector2d reaction(const SceneModel& scene, const StaticDeflection& d, int bearing) {
  const Bearing& b = scene.getBearings().at(bearing);
  return -b.getStiffness() * b.calcDeflection(d.state);
}
}  // namespace

TEST(ShaftAxis, ShaftAlongGroundZSagsUnderGravityAlongMinusYByTheClosedForm) {
  // L = 1 m, r = 20 mm, 40 elements, stiff bearings (1e9 N/m) at the ends, axis
  // along Ground z (S_y = G_y), gravity -9.81 along y: the static sag along -V at
  // mid-span is the closed form to the lumping's O(1/N^2) (0.1 %, as along x).
  const double L = 1, r = 0.02, kb = 1e9, g = 9.81;
  const int N = 40;
  std::ostringstream extra;
  for (const double x : {0.0, L})
    extra << "[[bearings]]\nshaft = \"rotor\"\nstation = " << x << "\nk = " << kb << "\nc = 0.0\n";
  extra << "[gravity]\ng = [0.0, " << -g << ", 0.0]\n";
  const SceneModel scene(
      SceneDocument::parse(shaftScene(L, r, N, "lateral", "axis = [0.0, 0.0, 1.0]\n", extra.str()), "z.toml"),
      ScenePurpose::Analysis);
  const StaticDeflection d = calcStaticDeflection(scene.getRotor());
  const double delta = closedFormSag(L, r, kb, g);
  const double sag = -d.deflection(d.linearization.indexOf(0, N / 2, Uy));
  std::cout << "  shaft along z: sag " << sag << " m, closed form " << delta << " m (" << (sag / delta - 1) * 100
            << " %)\n";
  EXPECT_NEAR(sag / delta, 1, 1e-3);
  EXPECT_NEAR(d.deflection(d.linearization.indexOf(0, N / 2, Uz)), 0, 1e-9 * delta);  // in the plane of g
  // Where the node sits in Ground: below its station on the z axis.
  const SimTK::Vec3 p = scene.getShaft(0).getNodeBody(N / 2).getBodyOriginLocation(d.state);
  EXPECT_NEAR(p[2], L / 2, 1e-12);
  EXPECT_NEAR(p[1], -sag, 1e-12);
  EXPECT_NEAR(p[0], 0, 1e-12);
}

TEST(ShaftAxis, ReactionsOfAnObliqueShaftCarryTheWeightNormalToItsAxis) {
  // L = 1 m, r = 20 mm, 20 elements, a 5 kg disk at 0.3 m, axis (1, 1, 1)/sqrt 3,
  // gravity -9.81 along y. The bearings act in S's y-z plane: turned to Ground,
  // their reactions balance the weight's component normal to the axis, g_n =
  // g - (g . a) a (the axial part is held by the node mobilizers, which carry no
  // axial coordinate), and their moments about station 0 balance its moment:
  // R2 L = (m_s L/2 + m_d a) |g_n|.
  const double L = 1, r = 0.02, kb = 1e9, at = 0.3, md = 5, g = 9.81;
  std::ostringstream extra;
  for (const double x : {0.0, L})
    extra << "[[bearings]]\nshaft = \"rotor\"\nstation = " << x << "\nk = " << kb << "\nc = 0.0\n";
  extra << "[[disks]]\nshaft = \"rotor\"\nstation = " << at << "\nmass = " << md
        << "\npolar_inertia = 0.01\ndiametral_inertia = 0.005\n[gravity]\ng = [0.0, " << -g << ", 0.0]\n";
  const SceneModel scene(
      SceneDocument::parse(
          shaftScene(L, r, 20, "lateral-torsion", "axis = [1.0, 1.0, 1.0]\norigin = [0.5, 0.0, -1.0]\n", extra.str()),
          "oblique.toml"),
      ScenePurpose::Analysis);
  const StaticDeflection d = calcStaticDeflection(scene.getRotor());
  const SimTK::Rotation& R_GS = scene.getShaft(0).getX_PS().R();
  const SimTK::Vec3 a = SimTK::Vec3(1, 1, 1) / std::sqrt(3.0), gG(0, -g, 0);
  const SimTK::Vec3 gn = gG - (~gG * a) * a;
  const double ms = kRho * kPi * r * r * L, m = ms + md;
  SimTK::Vec3 total(0);
  for (int b = 0; b < 2; ++b) {
    const Eigen::Vector2d R = reaction(scene, d, b);
    total += R_GS * SimTK::Vec3(0, R(0), R(1));
  }
  std::cout << "  oblique shaft: reactions in ground " << total << " N, weight normal to the axis " << -m * gn
            << " N\n";
  EXPECT_LT((total + m * gn).norm(), 1e-6 * m * g);
  const Eigen::Vector2d R2 = reaction(scene, d, 1);
  EXPECT_NEAR(R2.norm(), (ms * L / 2 + md * at) * gn.norm() / L, 1e-6 * m * g);
}

TEST(ShaftAxis, GearedPairAlongARotatedAxisKeepsItsModesAndItsCentreLine) {
  // The paper's geared rotor with a pressure angle of 20 deg and a centre line at
  // 30 deg, both shafts along (0.3, -1, 2): the driven shaft is placed by the pair
  // at the centre distance (r1 + r2)/cos(phi_p), normal to the axis, at 30 deg
  // from S_y towards S_z, and the modes at 100 rad/s are those along x.
  std::ifstream in(kExamples / "paper_geared_rotor.toml");
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  auto replace = [](std::string& s, const std::string& from, const std::string& to) {
    size_t at = 0, n = 0;
    while ((at = s.find(from, at)) != std::string::npos) {
      s.replace(at, from.size(), to);
      at += to.size();
      ++n;
    }
    return n;
  };
  ASSERT_EQ(replace(text, "pressure_angle_deg = 0.0", "pressure_angle_deg = 20.0"), 1u);
  ASSERT_EQ(replace(text, "centre_line_angle_deg = 0.0", "centre_line_angle_deg = 30.0"), 1u);
  std::string turnedText = text;
  const SimTK::Vec3 axis(0.3, -1, 2);
  ASSERT_EQ(replace(turnedText, "coordinates = \"paper5\"", "coordinates = \"paper5\"\naxis = " + vec(axis)), 2u);
  const SceneModel alongX(SceneDocument::parse(text, "x.toml"), ScenePurpose::Analysis);
  const SceneModel turned(SceneDocument::parse(turnedText, "turned.toml"), ScenePurpose::Analysis);
  const double distance = 2 * 0.0445 / std::cos(20 * kPi / 180);
  const SimTK::Transform X_G1 = turned.getShaft(0).getX_PS(), X_G2 = turned.getShaft(1).getX_PS();
  const SimTK::Vec3 offset = X_G2.p() - X_G1.p();
  EXPECT_NEAR(offset.norm(), distance, 1e-12);
  EXPECT_NEAR(~offset * (axis / axis.norm()), 0, 1e-12);
  EXPECT_NEAR(~offset * X_G1.R().y(), distance * std::cos(30 * kPi / 180), 1e-12);
  EXPECT_NEAR(~offset * X_G1.R().z(), distance * std::sin(30 * kPi / 180), 1e-12);
  EXPECT_LT((X_G2.R().asMat33() - X_G1.R().asMat33()).norm(), 1e-15);
  expectSameModes(turned.getRotor().calcModes(100.0), alongX.getRotor().calcModes(100.0), 12, "geared pair");
  // The axis on the driving shaft only: the driven shaft (gear2's) takes it.
  std::string firstOnly = text;
  ASSERT_EQ(replace(firstOnly, "origin = [0.0, 0.0, 0.0]", "origin = [0.0, 0.0, 0.0]\naxis = " + vec(axis)), 1u);
  const SceneModel inherited(SceneDocument::parse(firstOnly, "first.toml"), ScenePurpose::Analysis);
  EXPECT_LT((inherited.getShaft(1).getX_PS().R().asMat33() - X_G2.R().asMat33()).norm(), 1e-15);
  EXPECT_LT((inherited.getShaft(1).getX_PS().p() - X_G2.p()).norm(), 1e-15);
}

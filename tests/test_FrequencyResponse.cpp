// Frequency response functions of the linearized rotor (FrequencyResponse.h,
// `flexmech response --force`): the receptance of a Jeffcott rotor at its disk
// against the one-dof closed form, Maxwell-Betti reciprocity of a non-spinning
// shaft, and its breaking by the gyroscopic terms of a spinning one.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <iostream>
#include <sstream>

#include "flexmech/analyses/FrequencyResponse.h"
#include "flexmech/scene/SceneModel.h"

using namespace flexmech;
using namespace flexmech::scene;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kE = 207e9, kG = 79.5e9, kRho = 7800, kKappa = 0.886;
using cd = std::complex<double>;

// The Jeffcott rotor of test_SceneModel.cpp (tests/scenes/jeffcott_unbalance.toml):
// L = 0.5 m, r = 10 mm, eight elements, a 20 kg disk at mid-span (node 4),
// bearings k_b, c_b at the ends, an external damper c_d at the disk.
std::string jeffcott(double kb, double cb, double cd) {
  std::ostringstream s;
  s.precision(17);
  s << "[materials.steel]\nE = " << kE << "\nG = " << kG << "\ndensity = " << kRho << "\n"
    << "[sections.round]\nshape = \"solid-circle\"\nradius = 0.01\nshear_factor = " << kKappa << "\n"
    << "[[shafts]]\nname = \"rotor\"\nstations = [0.0, 0.0625, 0.125, 0.1875, 0.25, 0.3125, 0.375, 0.4375, 0.5]\n"
    << "material = \"steel\"\nsection = \"round\"\ncoordinates = \"paper5\"\n"
    << "[[disks]]\nshaft = \"rotor\"\nstation = 0.25\nmass = 20.0\npolar_inertia = 0.1\ndiametral_inertia = 0.05\n"
    << "[[bearings]]\nshaft = \"rotor\"\nstation = 0.0\nk = " << kb << "\nc = " << cb << "\n"
    << "[[bearings]]\nshaft = \"rotor\"\nstation = 0.5\nk = " << kb << "\nc = " << cb << "\n"
    << "[[bearings]]\nshaft = \"rotor\"\nstation = 0.25\nk = 0.0\nc = " << cd << "\n"
    << "[drive]\ntype = \"prescribed-speed\"\nshaft = \"rotor\"\nstation = 0.0\nspeed = 100.0\n"
    << "[integrator]\ntype = \"rk-merson\"\naccuracy = 1e-6\n[run]\nduration = 0.01\noutput_interval = 1e-3\n"
    << "[[probes]]\nkind = \"energy\"\n";
  return s.str();
}
}  // namespace

TEST(FrequencyResponse, JeffcottReceptanceAtTheDiskMatchesTheOneDofClosedForm) {
  // Not spinning, a unit force along y at the disk. Reference (derived as in
  // test_SceneModel.cpp's Jeffcott tests, independently of the FE model):
  //   H(w) = 1 / (k(w) - M w^2 + i w c_d),
  //   1/k(w) = L^3/(48 E I) + L/(4 kappa G A) + 1/(2 (k_b + i w c_b)),
  //   M = m_disk + (17/35) m_shaft (Rayleigh),
  // the disk untilted in the symmetric mode; higher modes (> 10x) enter through
  // the static stiffness, which k(w) holds exactly for a load at the node. At
  // w = 0 H is the static flexibility 1/k(0), with no mass approximation.
  const double L = 0.5, r = 0.01, mDisk = 20, kb = 1e8, cb = 800, cdamp = 1400;
  const double A = kPi * r * r, I = kPi * std::pow(r, 4) / 4, M = mDisk + 17.0 / 35.0 * kRho * A * L;
  const double flexShaft = L * L * L / (48 * kE * I) + L / (4 * kKappa * kG * A);
  const SceneModel scene(SceneDocument::parse(jeffcott(kb, cb, cdamp), "jeffcott_frf.toml"), ScenePurpose::Analysis);
  const LinearizedRotor lin = scene.getRotor().linearize(0.0, LinearizationMethod::ForceElements);
  const int v = lin.indexOf(0, 4, Uy);
  ASSERT_GE(v, 0);
  std::vector<double> w;
  for (double x = 0; x <= 400 + 1e-9; x += 2) w.push_back(x);
  const auto h = calcFrequencyResponse(lin, v, v, w);
  ASSERT_EQ(h.size(), w.size());
  const cd i(0, 1);
  double worstAmp = 0, worstPhase = 0;
  for (const auto& p : h) {
    const cd k = 1.0 / (flexShaft + 1.0 / (2.0 * (kb + i * p.frequency * cb)));
    const cd ref = 1.0 / (k - M * p.frequency * p.frequency + i * p.frequency * cdamp);
    worstAmp = std::max(worstAmp, std::abs(std::abs(p.H) / std::abs(ref) - 1));
    worstPhase = std::max(worstPhase, std::abs(std::remainder(std::arg(p.H) - std::arg(ref), 2 * kPi)) * 180 / kPi);
    if (p.frequency == 0) {
      std::cout << "  static receptance " << p.H.real() << " m/N, 1/k " << flexShaft + 1 / (2 * kb) << " m/N\n";
      EXPECT_NEAR(p.H.real() * (1 / (flexShaft + 1 / (2 * kb))), 1, 1e-6);
      EXPECT_NEAR(p.H.imag(), 0, 1e-12 * std::abs(p.H));
    }
  }
  std::cout << "  receptance over 0..400 rad/s: worst amplitude " << worstAmp * 100 << " %, phase " << worstPhase
            << " deg against the closed form\n";
  // As the unbalance test's 0.2 % and 0.2 deg: Rayleigh mass and the mesh's rotary inertia.
  EXPECT_LT(worstAmp, 2e-3);
  EXPECT_LT(worstPhase, 0.2);
  // The same receptance on W (isotropic, not spinning), and no V-W coupling.
  const int ww = lin.indexOf(0, 4, Uz);
  const auto hw = calcFrequencyResponse(lin, ww, ww, {180.0});
  const auto hvw = calcFrequencyResponse(lin, v, ww, {180.0});
  EXPECT_NEAR(std::abs(hw[0].H - calcFrequencyResponse(lin, v, v, {180.0})[0].H), 0, 1e-9 * std::abs(hw[0].H));
  EXPECT_LT(std::abs(hvw[0].H), 1e-9 * std::abs(hw[0].H));
}

TEST(FrequencyResponse, ReciprocityHoldsAtRestAndTheGyroscopicTermsBreakIt) {
  // Maxwell-Betti: K, M, C symmetric at rest, so H_ij = H_ji for any pair, also
  // between a force and a tilt (a moment and a deflection). Spinning at Omega
  // the gyroscopic matrix G is skew: H_ij(Omega) = H_ji(-Omega), and for the pair
  // (V at node 2, W at node 6) H_ij != H_ji.
  const SceneModel scene(SceneDocument::parse(jeffcott(1e8, 800, 1400), "jeffcott_frf.toml"), ScenePurpose::Analysis);
  const std::vector<double> w{50.0, 173.0, 420.0, 1500.0};
  const LinearizedRotor rest = scene.getRotor().linearize(0.0, LinearizationMethod::ForceElements);
  const std::vector<std::pair<int, int>> pairs{{rest.indexOf(0, 2, Uy), rest.indexOf(0, 6, Uy)},
                                               {rest.indexOf(0, 2, Uy), rest.indexOf(0, 6, Rz)},
                                               {rest.indexOf(0, 1, Uz), rest.indexOf(0, 5, Ry)}};
  for (const auto& [a, b] : pairs) {
    ASSERT_GE(a, 0);
    ASSERT_GE(b, 0);
    const auto hab = calcFrequencyResponse(rest, a, b, w), hba = calcFrequencyResponse(rest, b, a, w);
    for (size_t k = 0; k < w.size(); ++k)
      EXPECT_LT(std::abs(hab[k].H - hba[k].H), 1e-9 * std::abs(hab[k].H)) << a << " " << b << " at " << w[k];
  }
  const double spin = 600;
  const LinearizedRotor plus = scene.getRotor().linearize(spin, LinearizationMethod::ForceElements);
  const LinearizedRotor minus = scene.getRotor().linearize(-spin, LinearizationMethod::ForceElements);
  const int a = plus.indexOf(0, 2, Uy), b = plus.indexOf(0, 6, Uz);
  const auto hab = calcFrequencyResponse(plus, a, b, w), hba = calcFrequencyResponse(plus, b, a, w);
  const auto hbaMinus = calcFrequencyResponse(minus, b, a, w);
  double asymmetry = 0;
  for (size_t k = 0; k < w.size(); ++k) {
    EXPECT_LT(std::abs(hab[k].H - hbaMinus[k].H), 1e-9 * std::abs(hab[k].H)) << "at " << w[k];
    asymmetry = std::max(asymmetry, std::abs(hab[k].H - hba[k].H) / std::abs(hab[k].H));
  }
  std::cout << "  spinning at " << spin << " rad/s: largest |H_VW - H_WV| / |H_VW| " << asymmetry << "\n";
  EXPECT_GT(asymmetry, 1e-2);
}

TEST(FrequencyResponse, BadArgumentsAreRefused) {
  const SceneModel scene(SceneDocument::parse(jeffcott(1e8, 800, 1400), "jeffcott_frf.toml"), ScenePurpose::Analysis);
  const LinearizedRotor lin = scene.getRotor().linearize(0.0, LinearizationMethod::ForceElements);
  EXPECT_THROW(calcFrequencyResponse(lin, -1, 0, {1.0}), std::invalid_argument);
  EXPECT_THROW(calcFrequencyResponse(lin, 0, static_cast<int>(lin.coordinates.size()), {1.0}), std::invalid_argument);
  EXPECT_THROW(calcFrequencyResponse(lin, 0, 0, {std::nan("")}), std::invalid_argument);
}

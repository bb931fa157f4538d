// Self-tests of the independent analytic beam library (validation/analytic).
// Every expectation is against a published value, a closed form coded here
// independently of the library, or an exact symmetry argument.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "flexmech_analytic/ExactBeam.h"

namespace {

using flexmech::analytic::calcCantileverTipDeflection;
using flexmech::analytic::calcEulerBernoulliFrequencies;
using flexmech::analytic::calcExactBendingFrequencies;
using flexmech::analytic::calcFieldTransferMatrix;
using flexmech::analytic::calcRayleighShaftWhirl;
using flexmech::analytic::countBendingFrequenciesBelow;
using flexmech::analytic::EndCondition;
using flexmech::analytic::SupportedBeam;
using flexmech::analytic::UniformBeam;
using flexmech::analytic::WhirlPair;

constexpr double kPi = 3.14159265358979323846;
const double kInf = std::numeric_limits<double>::infinity();
const EndCondition kAllEnds[3] = {EndCondition::Pinned, EndCondition::Clamped, EndCondition::Free};

// Euler-Bernoulli beam with L = EI = rhoA = 1, so omega = (beta L)^2.
UniformBeam unitEB() { return UniformBeam{1.0, 1.0, kInf, 1.0, 0.0}; }

double relErr(double a, double b) { return std::abs(a - b) / std::abs(b); }

// Solid circular steel shaft of radius r at slenderness L/r (E = 207 GPa,
// G = 79.5 GPa, rho = 7800, shear coefficient k = 0.886).
UniformBeam steelCircle(double length, double slenderness) {
  const double r = length / slenderness;
  const double A = kPi * r * r, I = kPi * r * r * r * r / 4.0;
  const double E = 207e9, G = 79.5e9, rho = 7800.0, k = 0.886;
  return UniformBeam{length, E * I, k * G * A, rho * A, rho * I};
}

// Pinned-pinned Timoshenko closed form, coded independently of the library:
// w = W sin(kx), psi = Psi cos(kx), k = n pi/L turns the two field equations into
//   [rhoA w^2 - kGA k^2      kGA k                   ] [W  ]   [0]
//   [kGA k                   rhoI w^2 - EI k^2 - kGA ] [Psi] = [0]
// whose determinant is the quadratic in w^2
//   rhoA rhoI w^4 - (rhoA (EI k^2 + kGA) + rhoI kGA k^2) w^2 + kGA EI k^4 = 0.
// Written with 1/kGA so that kGA = inf works; returns both positive roots w^2
// (second = +inf when rhoI = 0).
void pinnedPinnedTimoshenkoOmega2(const UniformBeam& b, int n, double& lower, double& upper) {
  const double k = n * kPi / b.length, k2 = k * k;
  const double s = 1.0 / b.kGA;  // divide the quadratic by kGA
  const double a = b.rhoA * b.rhoI * s;
  const double bb = b.rhoA * (b.EI * k2 * s + 1.0) + b.rhoI * k2;
  const double c = b.EI * k2 * k2;
  const double disc = std::sqrt(bb * bb - 4.0 * a * c);
  lower = 2.0 * c / (bb + disc);  // stable small root
  upper = (a > 0) ? (bb + disc) / (2.0 * a) : kInf;
}

// Lowest `count` pinned-pinned Timoshenko frequencies: both branches for every n,
// plus the n = 0 shear-rotation mode (w = 0, psi = const) at omega_c = sqrt(kGA/rhoI).
std::vector<double> pinnedPinnedTimoshenkoSpectrum(const UniformBeam& b, int count) {
  std::vector<double> all;
  for (int n = 1; n <= 4 * count + 10; ++n) {
    double lo, up;
    pinnedPinnedTimoshenkoOmega2(b, n, lo, up);
    all.push_back(std::sqrt(lo));
    if (std::isfinite(up)) all.push_back(std::sqrt(up));
  }
  if (b.rhoI > 0 && std::isfinite(b.kGA)) all.push_back(std::sqrt(b.kGA / b.rhoI));
  std::sort(all.begin(), all.end());
  all.resize(count);
  return all;
}

// Independent "global coefficient matrix" determinant for a Timoshenko cantilever
// (clamped at 0, free at L) below the cutoff, in the classical real form
//   w = A1 cosh(a x) + A2 sinh(a x) + A3 cos(b x) + A4 sin(b x),
//   psi = ga (A1 sinh + A2 cosh) + gb (A3 sin - A4 cos),
// with lambda^2 = a^2, -b^2 the roots of
//   EI kGA l^4 + (kGA rhoI + rhoA EI) w^2 l^2 + rhoA w^2 (rhoI w^2 - kGA) = 0
// and ga = (a^2 + rhoA w^2/kGA)/a, gb = (rhoA w^2/kGA - b^2)/b (from
// kGA (w'' - psi') + rhoA w^2 w = 0). Rows: w(0) = 0, psi(0) = 0, M(L) = 0, Q(L) = 0.
double cantileverTimoshenkoDet(const UniformBeam& bm, double w) {
  const double w2 = w * w, L = bm.length;
  const double P = (bm.kGA * bm.rhoI + bm.rhoA * bm.EI) * w2 / (bm.EI * bm.kGA);
  const double Qc = bm.rhoA * w2 * (bm.rhoI * w2 - bm.kGA) / (bm.EI * bm.kGA);
  const double root = std::sqrt(P * P - 4.0 * Qc);
  const double a = std::sqrt(0.5 * (root - P)), b = std::sqrt(0.5 * (root + P));
  const double m = bm.rhoA * w2 / bm.kGA;
  const double ga = (a * a + m) / a, gb = (m - b * b) / b;
  const double ch = std::cosh(a * L), sh = std::sinh(a * L), c = std::cos(b * L), s = std::sin(b * L);
  Eigen::Matrix4d D;
  D << 1, 0, 1, 0,                                                //
      0, ga, 0, -gb,                                              //
      ga * a * ch, ga * a * sh, gb * b * c, gb * b * s,           // M/EI = psi'
      (a - ga) * sh, (a - ga) * ch, -(b + gb) * s, (b + gb) * c;  // Q/kGA = w' - psi
  return D.determinant();
}

std::vector<double> sortedUnion(std::vector<double> a, const std::vector<double>& b, int count) {
  a.insert(a.end(), b.begin(), b.end());
  std::sort(a.begin(), a.end());
  a.resize(count);
  return a;
}

// ----------------------------------------------------------------------------------
// Euler-Bernoulli
// ----------------------------------------------------------------------------------

// Published beta L values (e.g. Blevins, Formulas for Natural Frequency and Mode Shape,
// Table 8-1) to the 7 digits they are usually quoted with.
TEST(ExactBeam, EulerBernoulliPublishedBetaL) {
  const UniformBeam b = unitEB();
  struct Case {
    EndCondition l, r;
    std::vector<double> betaL;
  };
  const std::vector<Case> cases = {
      {EndCondition::Clamped, EndCondition::Free, {1.875104, 4.694091, 7.854757}},
      {EndCondition::Free, EndCondition::Free, {4.730041, 7.853205}},
      {EndCondition::Clamped, EndCondition::Clamped, {4.730041, 7.853205}},
      {EndCondition::Pinned, EndCondition::Free, {3.926602, 7.068583}},
      {EndCondition::Pinned, EndCondition::Clamped, {3.926602, 7.068583}},
      {EndCondition::Pinned, EndCondition::Pinned, {kPi, 2 * kPi, 3 * kPi}},
  };
  for (const Case& c : cases) {
    const int n = static_cast<int>(c.betaL.size());
    const std::vector<double> closed = calcEulerBernoulliFrequencies(c.l, c.r, b, n);
    const std::vector<double> exact = calcExactBendingFrequencies(SupportedBeam{b, c.l, c.r, {}}, n);
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(std::sqrt(closed[i]), c.betaL[i], 6e-7) << "closed form, mode " << i + 1;
      EXPECT_NEAR(std::sqrt(exact[i]), c.betaL[i], 6e-7) << "exact solver, mode " << i + 1;
    }
  }
}

TEST(ExactBeam, EulerBernoulliPinnedPinnedIsNPi) {
  const UniformBeam b{2.5, 3.0e4, kInf, 7.0, 0.0};
  const std::vector<double> w =
      calcExactBendingFrequencies(SupportedBeam{b, EndCondition::Pinned, EndCondition::Pinned, {}}, 30);
  for (int n = 1; n <= 30; ++n) {
    const double k = n * kPi / b.length;
    EXPECT_LT(relErr(w[n - 1], k * k * std::sqrt(b.EI / b.rhoA)), 1e-12) << "n = " << n;
  }
}

// Both methods, all nine end-condition pairs, 25 modes (beta L up to ~80).
TEST(ExactBeam, EulerBernoulliBothMethodsAgree) {
  const UniformBeam b{1.7, 2.1e5, kInf, 3.3, 0.0};
  for (EndCondition l : kAllEnds)
    for (EndCondition r : kAllEnds) {
      const std::vector<double> closed = calcEulerBernoulliFrequencies(l, r, b, 25);
      const std::vector<double> exact = calcExactBendingFrequencies(SupportedBeam{b, l, r, {}}, 25);
      ASSERT_EQ(exact.size(), 25u);
      for (int i = 0; i < 25; ++i)
        EXPECT_LT(relErr(exact[i], closed[i]), 1e-9) << "ends " << int(l) << "-" << int(r) << " mode " << i + 1;
    }
}

// ----------------------------------------------------------------------------------
// Timoshenko / Rayleigh / shear beam, pinned-pinned closed form
// ----------------------------------------------------------------------------------

// Slenderness L/r = 10 steel shaft: strong shear and rotary-inertia effects; the 30
// lowest frequencies include the second spectrum (cutoff omega_c is about the 7th).
TEST(ExactBeam, TimoshenkoPinnedPinnedSlenderness10) {
  const UniformBeam b = steelCircle(1.0, 10.0);
  const int count = 30;
  const std::vector<double> ref = pinnedPinnedTimoshenkoSpectrum(b, count);
  const std::vector<double> w =
      calcExactBendingFrequencies(SupportedBeam{b, EndCondition::Pinned, EndCondition::Pinned, {}}, count);
  const double omegaC = std::sqrt(b.kGA / b.rhoI);
  EXPECT_LT(ref.front(), omegaC);
  EXPECT_GT(ref.back(), omegaC);  // the test really reaches above the cutoff
  for (int i = 0; i < count; ++i) EXPECT_LT(relErr(w[i], ref[i]), 1e-9) << "mode " << i + 1;
  // Shear + rotary inertia lower the fundamental by ~4.5 % at L/r = 10.
  const double eb = kPi * kPi * std::sqrt(b.EI / b.rhoA);
  EXPECT_LT(w[0], 0.96 * eb);
  EXPECT_GT(w[0], 0.94 * eb);
}

TEST(ExactBeam, TimoshenkoPinnedPinnedStockyAndSlender) {
  for (double slenderness : {3.0, 30.0, 300.0}) {
    const UniformBeam b = steelCircle(0.8, slenderness);
    const std::vector<double> ref = pinnedPinnedTimoshenkoSpectrum(b, 20);
    const std::vector<double> w =
        calcExactBendingFrequencies(SupportedBeam{b, EndCondition::Pinned, EndCondition::Pinned, {}}, 20);
    for (int i = 0; i < 20; ++i) EXPECT_LT(relErr(w[i], ref[i]), 1e-9) << "L/r " << slenderness << " mode " << i + 1;
  }
}

// The two one-sided limits: Rayleigh (kGA = inf, rhoI > 0) and shear beam (rhoI = 0).
TEST(ExactBeam, RayleighAndShearBeamPinnedPinned) {
  UniformBeam rayleigh = steelCircle(1.0, 10.0);
  rayleigh.kGA = kInf;
  UniformBeam shear = steelCircle(1.0, 10.0);
  shear.rhoI = 0.0;
  for (const UniformBeam& b : {rayleigh, shear}) {
    const std::vector<double> w =
        calcExactBendingFrequencies(SupportedBeam{b, EndCondition::Pinned, EndCondition::Pinned, {}}, 15);
    for (int n = 1; n <= 15; ++n) {
      double lo, up;
      pinnedPinnedTimoshenkoOmega2(b, n, lo, up);
      EXPECT_FALSE(std::isfinite(up));  // single branch in both limits
      EXPECT_LT(relErr(w[n - 1], std::sqrt(lo)), 1e-9) << "n = " << n;
    }
  }
}

// kGA -> inf and rhoI -> 0 together: the Timoshenko solution approaches Euler-Bernoulli
// with an error proportional to the small parameter eps = EI/(kGA L^2) = rhoI/(rhoA L^2).
TEST(ExactBeam, TimoshenkoConvergesToEulerBernoulli) {
  for (EndCondition l : kAllEnds)
    for (EndCondition r : kAllEnds) {
      const std::vector<double> eb = calcEulerBernoulliFrequencies(l, r, unitEB(), 4);
      double previous = kInf, previousEps = 0;
      for (double eps : {1e-4, 1e-6, 1e-8}) {
        const UniformBeam b{1.0, 1.0, 1.0 / eps, 1.0, eps};
        const std::vector<double> t = calcExactBendingFrequencies(SupportedBeam{b, l, r, {}}, 4);
        double worst = 0;
        for (int i = 0; i < 4; ++i) {
          EXPECT_LT(t[i], eb[i]) << "shear and rotary inertia lower every frequency";
          // first-order correction ~ eps (beta L)^2 = eps omega
          worst = std::max(worst, relErr(t[i], eb[i]) / (eps * eb[i]));
        }
        EXPECT_LT(worst, 2.0) << "eps = " << eps;
        if (previous < kInf) {  // linear in eps: the normalised error settles, up to O(eps omega)
          EXPECT_NEAR(worst, previous, 500 * previousEps * previous) << "eps = " << eps;
        }
        previous = worst;
        previousEps = eps;
      }
    }
}

// Cantilever with shear and rotary inertia against an independently coded real
// closed-form coefficient determinant: it must change sign across each solver root.
TEST(ExactBeam, TimoshenkoCantileverMatchesCoefficientDeterminant) {
  for (double slenderness : {5.0, 10.0, 40.0}) {
    const UniformBeam b = steelCircle(1.2, slenderness);
    const double omegaC = std::sqrt(b.kGA / b.rhoI);
    const std::vector<double> w =
        calcExactBendingFrequencies(SupportedBeam{b, EndCondition::Clamped, EndCondition::Free, {}}, 5);
    int checked = 0;
    for (double wk : w) {
      if (wk > 0.9 * omegaC) break;  // the real closed form holds below the cutoff
      const double below = cantileverTimoshenkoDet(b, wk * (1 - 1e-9));
      const double above = cantileverTimoshenkoDet(b, wk * (1 + 1e-9));
      EXPECT_LT(below * above, 0.0) << "L/r " << slenderness << " omega " << wk;
      ++checked;
    }
    EXPECT_GE(checked, 2);
  }
}

// ----------------------------------------------------------------------------------
// Interior supports, symmetry, rigid-body modes
// ----------------------------------------------------------------------------------

// Beam pinned at both ends with a support at L/2: antisymmetric modes have M = 0 at the
// support (pinned-pinned half span), symmetric modes psi = 0 (pinned-clamped half span).
TEST(ExactBeam, MidSupportSplitsIntoHalfSpansEulerBernoulli) {
  const UniformBeam b = unitEB();
  UniformBeam half = b;
  half.length = 0.5;
  const std::vector<double> w =
      calcExactBendingFrequencies(SupportedBeam{b, EndCondition::Pinned, EndCondition::Pinned, {0.5}}, 12);
  const std::vector<double> ref =
      sortedUnion(calcEulerBernoulliFrequencies(EndCondition::Pinned, EndCondition::Pinned, half, 12),
                  calcEulerBernoulliFrequencies(EndCondition::Pinned, EndCondition::Clamped, half, 12), 12);
  for (int i = 0; i < 12; ++i) EXPECT_LT(relErr(w[i], ref[i]), 1e-9) << "mode " << i + 1;
  // the two-span fundamental is the pinned-pinned half-span one: beta (L/2) = pi
  EXPECT_NEAR(std::sqrt(w[0]) * 0.5, kPi, 1e-9);
}

TEST(ExactBeam, MidSupportSplitsIntoHalfSpansTimoshenko) {
  const UniformBeam b = steelCircle(1.0, 12.0);
  UniformBeam half = b;
  half.length = 0.5;
  const int count = 16;
  const std::vector<double> w =
      calcExactBendingFrequencies(SupportedBeam{b, EndCondition::Pinned, EndCondition::Pinned, {0.5}}, count);
  const std::vector<double> ref = sortedUnion(
      pinnedPinnedTimoshenkoSpectrum(half, count),
      calcExactBendingFrequencies(SupportedBeam{half, EndCondition::Pinned, EndCondition::Clamped, {}}, count), count);
  for (int i = 0; i < count; ++i) EXPECT_LT(relErr(w[i], ref[i]), 1e-9) << "mode " << i + 1;
}

// Free-free beam on one support at L/2: one rigid mode (rotation about the support) is
// excluded; symmetric modes = clamped-free half span, antisymmetric = pinned-free half
// span (whose own rigid rotation is the excluded one).
TEST(ExactBeam, FreeFreeOnMidSupport) {
  const UniformBeam b = unitEB();
  UniformBeam half = b;
  half.length = 0.5;
  const SupportedBeam p{b, EndCondition::Free, EndCondition::Free, {0.5}};
  EXPECT_EQ(countBendingFrequenciesBelow(p, 1e-3), 1);
  const std::vector<double> w = calcExactBendingFrequencies(p, 10);
  const std::vector<double> ref =
      sortedUnion(calcEulerBernoulliFrequencies(EndCondition::Clamped, EndCondition::Free, half, 10),
                  calcEulerBernoulliFrequencies(EndCondition::Pinned, EndCondition::Free, half, 10), 10);
  for (int i = 0; i < 10; ++i) EXPECT_LT(relErr(w[i], ref[i]), 1e-9) << "mode " << i + 1;
}

TEST(ExactBeam, RigidBodyModesAreCountedAndExcluded) {
  const UniformBeam b = steelCircle(1.0, 20.0);
  const double tiny = 1e-6 * std::sqrt(b.EI / b.rhoA);
  auto rigid = [&](EndCondition l, EndCondition r, std::vector<double> s) {
    return countBendingFrequenciesBelow(SupportedBeam{b, l, r, s}, tiny);
  };
  EXPECT_EQ(rigid(EndCondition::Free, EndCondition::Free, {}), 2);
  EXPECT_EQ(rigid(EndCondition::Pinned, EndCondition::Free, {}), 1);
  EXPECT_EQ(rigid(EndCondition::Free, EndCondition::Free, {0.3}), 1);
  EXPECT_EQ(rigid(EndCondition::Free, EndCondition::Free, {0.3, 0.7}), 0);
  EXPECT_EQ(rigid(EndCondition::Clamped, EndCondition::Free, {}), 0);
  EXPECT_EQ(rigid(EndCondition::Pinned, EndCondition::Pinned, {}), 0);
  // Returned frequencies are elastic: free-free Timoshenko first mode is near
  // (4.73004)^2 sqrt(EI/(rhoA L^4)) and slightly below it.
  const std::vector<double> w =
      calcExactBendingFrequencies(SupportedBeam{b, EndCondition::Free, EndCondition::Free, {}}, 3);
  const double eb = 4.730041 * 4.730041 * std::sqrt(b.EI / b.rhoA);
  EXPECT_LT(w[0], eb);
  EXPECT_GT(w[0], 0.9 * eb);
}

TEST(ExactBeam, MirrorImageHasTheSameSpectrum) {
  const UniformBeam b = steelCircle(1.0, 15.0);
  const std::vector<double> a =
      calcExactBendingFrequencies(SupportedBeam{b, EndCondition::Pinned, EndCondition::Free, {0.3, 0.45}}, 12);
  const std::vector<double> m =
      calcExactBendingFrequencies(SupportedBeam{b, EndCondition::Free, EndCondition::Pinned, {0.55, 0.7}}, 12);
  for (int i = 0; i < 12; ++i) EXPECT_LT(relErr(a[i], m[i]), 1e-11) << "mode " << i + 1;
}

// Overhanging Timoshenko beam: pinned at 0, simple support at 0.59997 m, free at 1 m.
// Reference: a colleague's independent transfer-matrix calculation, quoted to 7 digits.
TEST(ExactBeam, OverhangingTimoshenkoBeamPublished) {
  const double EI = 70e9 * 0.5208e-6, kGA = 0.886 * 80e9 * 0.0025;
  const double rhoA = 7.15, rhoI = 7.15 / 0.0025 * 0.5208e-6;
  const SupportedBeam p{UniformBeam{1.0, EI, kGA, rhoA, rhoI}, EndCondition::Pinned, EndCondition::Free, {0.59997}};
  const std::vector<double> w = calcExactBendingFrequencies(p, 3);
  const double publishedHz[3] = {136.098, 414.871, 1142.828};
  for (int i = 0; i < 3; ++i) EXPECT_LT(relErr(w[i] / (2 * kPi), publishedHz[i]), 1e-5) << "mode " << i + 1;
}

// ----------------------------------------------------------------------------------
// Spinning Rayleigh shaft, statics, transfer matrix, input checks
// ----------------------------------------------------------------------------------

TEST(ExactBeam, WhirlAtZeroSpinIsRayleighPinnedPinned) {
  const UniformBeam s = steelCircle(1.0, 10.0);
  UniformBeam rayleigh = s;
  rayleigh.kGA = kInf;
  const std::vector<double> w =
      calcExactBendingFrequencies(SupportedBeam{rayleigh, EndCondition::Pinned, EndCondition::Pinned, {}}, 4);
  for (int n = 1; n <= 4; ++n) {
    const WhirlPair p = calcRayleighShaftWhirl(s.length, s.EI, s.rhoA, s.rhoI, 2 * s.rhoI, 0.0, n);
    EXPECT_LT(relErr(p.forward, w[n - 1]), 1e-12);
    EXPECT_LT(relErr(p.backward, w[n - 1]), 1e-12);
  }
}

TEST(ExactBeam, WhirlSplitsWithSpin) {
  const UniformBeam s = steelCircle(1.0, 10.0);
  const double rhoIp = 2 * s.rhoI;
  for (int n = 1; n <= 3; ++n) {
    const double k2 = std::pow(n * kPi / s.length, 2);
    const double a = s.rhoA + s.rhoI * k2, c = s.EI * k2 * k2;
    WhirlPair prev = calcRayleighShaftWhirl(s.length, s.EI, s.rhoA, s.rhoI, rhoIp, 0.0, n);
    for (double spin : {1e2, 1e3, 1e4, 1e5, 1e6}) {
      const WhirlPair p = calcRayleighShaftWhirl(s.length, s.EI, s.rhoA, s.rhoI, rhoIp, spin, n);
      EXPECT_GT(p.forward, prev.forward);
      EXPECT_LT(p.backward, prev.backward);
      // Vieta for a w^2 - b w - c = 0 with roots forward and -backward
      EXPECT_LT(relErr(p.forward - p.backward, rhoIp * spin * k2 / a), 1e-12);
      EXPECT_LT(relErr(p.forward * p.backward, c / a), 1e-12);
      // residuals of the two signed quadratics, relative to c
      EXPECT_LT(std::abs(a * p.forward * p.forward - rhoIp * spin * k2 * p.forward - c) / c, 1e-12);
      EXPECT_LT(std::abs(a * p.backward * p.backward + rhoIp * spin * k2 * p.backward - c) / c, 1e-12);
      // the sense of the spin does not matter
      const WhirlPair q = calcRayleighShaftWhirl(s.length, s.EI, s.rhoA, s.rhoI, rhoIp, -spin, n);
      EXPECT_EQ(q.forward, p.forward);
      EXPECT_EQ(q.backward, p.backward);
      prev = p;
    }
  }
}

TEST(ExactBeam, CantileverTipDeflection) {
  EXPECT_DOUBLE_EQ(calcCantileverTipDeflection(100.0, 2.0, 1e4, kInf), 100.0 * 8.0 / 3e4);
  EXPECT_DOUBLE_EQ(calcCantileverTipDeflection(100.0, 2.0, 1e4, 5e5), 100.0 * 8.0 / 3e4 + 100.0 * 2.0 / 5e5);
  // Independent path: static (omega = 0) field transfer matrix, clamped root
  // y(0) = (0, 0, M0, Q0), free loaded tip M(L) = 0, Q(L) = P (sign conventions of ExactBeam.h).
  for (double kGA : {kInf, 3e5, 2e3}) {
    const UniformBeam b{1.5, 2e4, kGA, 4.0, 0.3};
    const Eigen::Matrix4d T = calcFieldTransferMatrix(b, 0.0, b.length);
    const double P = 250.0;
    Eigen::Matrix2d S;
    S << T(2, 2), T(2, 3), T(3, 2), T(3, 3);
    const Eigen::Vector2d f0 = S.inverse() * Eigen::Vector2d(0.0, P);
    EXPECT_NEAR(f0(0), P * b.length, 1e-9 * P * b.length);  // root moment M(0) = P L
    EXPECT_NEAR(f0(1), P, 1e-9 * P);
    const double tip = T(0, 2) * f0(0) + T(0, 3) * f0(1);
    EXPECT_LT(relErr(tip, calcCantileverTipDeflection(P, b.length, b.EI, kGA)), 1e-12);
  }
}

// At a pinned-pinned closed-form frequency the transfer matrix must map the pinned state
// (0, psi0, 0, Q0) at x = 0 to one with w(L) = M(L) = 0: the 2x2 minor is singular.
TEST(ExactBeam, FieldTransferMatrixSingularAtPinnedPinnedFrequency) {
  const UniformBeam b = steelCircle(1.0, 8.0);
  for (int n = 1; n <= 4; ++n) {
    double lo, up;
    pinnedPinnedTimoshenkoOmega2(b, n, lo, up);
    for (double w2 : {lo, up}) {
      const Eigen::Matrix4d T = calcFieldTransferMatrix(b, std::sqrt(w2), b.length);
      // columns psi0 (1), Q0 (3); rows w (0), M (2); normalise by the column norms
      const double det = T(0, 1) * T(2, 3) - T(0, 3) * T(2, 1);
      const double scale = std::hypot(T(0, 1), T(2, 1)) * std::hypot(T(0, 3), T(2, 3));
      EXPECT_LT(std::abs(det) / scale, 1e-9) << "n = " << n << " omega^2 = " << w2;
    }
  }
}

TEST(ExactBeam, RejectsInvalidInput) {
  const UniformBeam b = unitEB();
  EXPECT_THROW(calcExactBendingFrequencies(SupportedBeam{b, EndCondition::Pinned, EndCondition::Pinned, {1.0}}, 3),
               std::invalid_argument);
  EXPECT_THROW(calcExactBendingFrequencies(SupportedBeam{b, EndCondition::Pinned, EndCondition::Pinned, {0.4, 0.4}}, 3),
               std::invalid_argument);
  EXPECT_THROW(calcExactBendingFrequencies(
                   SupportedBeam{UniformBeam{1, 1, 0, 1, 0}, EndCondition::Pinned, EndCondition::Pinned, {}}, 3),
               std::invalid_argument);
  EXPECT_THROW(calcExactBendingFrequencies(SupportedBeam{b, EndCondition::Pinned, EndCondition::Pinned, {}}, -1),
               std::invalid_argument);
  EXPECT_TRUE(calcExactBendingFrequencies(SupportedBeam{b, EndCondition::Pinned, EndCondition::Pinned, {}}, 0).empty());
}

}  // namespace

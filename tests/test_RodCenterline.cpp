// The moving-station centreline interpolation of the sliding joint: it reproduces the
// element layer's interpolation, its derivative coefficients are exact, and the
// smoothing makes the slope continuous across nodes.
#include <gtest/gtest.h>

#include <random>

#include "flexmech/element/TimoshenkoElement.h"
#include "flexmech/element/CrossSection.h"
#include "flexmech/element/Material.h"
#include "flexmech/bodies/RodCenterline.h"

using namespace flexmech;  // NOLINT: no Simbody names used directly here

namespace {
// The paper's rod (NOTES.md), built here without the Simbody headers.
struct Rod {
  std::vector<double> stations;
  std::vector<BeamProperties> elements;
  int getNumNodes() const { return static_cast<int>(stations.size()); }
};
Rod paperRod(int n) {
  const double A = 0.0025, I = 0.5208e-6;
  const BeamProperties p =
      BeamProperties::from(Material::fromModuli(70e9, 80e9, 7.15 / A),
                           CrossSection::general(A, I, I, 0.1406 * 0.05 * 0.05 * 0.05 * 0.05, 0.886));
  Rod r;
  for (int i = 0; i <= n; ++i) r.stations.push_back(double(i) / n);
  r.elements.assign(n, p);
  return r;
}

Eigen::MatrixXd randomNodes(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-1e-3, 1e-3);
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(n, 6);
  for (int i = 0; i < n; ++i)
    for (int dof : {Ux, Uy, Uz, Ry, Rz}) q(i, dof) = d(rng);
  return q;
}
}  // namespace

TEST(RodCenterline, MatchesElementInterpolationWithoutSmoothing) {
  const Rod rod = paperRod(4);
  const RodCenterline c(rod.stations, rod.elements, 0);
  const Eigen::MatrixXd q = randomNodes(rod.getNumNodes(), 1);
  for (double s = 0.013; s < 1; s += 0.031) {
    const CenterlineSample smp = c.sample(s);
    const int e = smp.element;
    const TimoshenkoElement el(rod.stations[e + 1] - rod.stations[e], rod.elements[e]);
    Eigen::Matrix<double, 12, 1> qe;
    qe << q.row(e).transpose(), q.row(e + 1).transpose();
    const SectionDisplacement d = el.interpolate((s - rod.stations[e]) / el.getLength(), qe);
    const double expected[4] = {d.u, d.v, d.w, d.beta};
    for (int f = 0; f < 4; ++f) EXPECT_NEAR(RodCenterline::value(smp.terms[f], q, 0), expected[f], 1e-15) << s;
  }
}

TEST(RodCenterline, DerivativeCoefficientsMatchFiniteDifferences) {
  const Rod rod = paperRod(4);
  for (double smoothing : {0.0, 0.25}) {
    const RodCenterline c(rod.stations, rod.elements, smoothing);
    const Eigen::MatrixXd q = randomNodes(rod.getNumNodes(), 2);
    const double h = 1e-6;
    // Includes points inside the smoothing windows around 0.25, 0.5, 0.75.
    for (double s = 0.011; s < 0.99; s += 0.0173) {
      for (int f = 0; f < 4; ++f) {
        const double d1 = RodCenterline::value(c.sample(s).terms[f], q, 1);
        const double d2 = RodCenterline::value(c.sample(s).terms[f], q, 2);
        const double fd1 = (RodCenterline::value(c.sample(s + h).terms[f], q, 0) -
                            RodCenterline::value(c.sample(s - h).terms[f], q, 0)) /
                           (2 * h);
        const double fd2 = (RodCenterline::value(c.sample(s + h).terms[f], q, 1) -
                            RodCenterline::value(c.sample(s - h).terms[f], q, 1)) /
                           (2 * h);
        EXPECT_NEAR(d1, fd1, 1e-8) << "smoothing " << smoothing << " s " << s << " field " << f;
        EXPECT_NEAR(d2, fd2, 1e-5 * (1 + std::abs(d2))) << "smoothing " << smoothing << " s " << s << " field " << f;
      }
    }
  }
}

TEST(RodCenterline, SmoothingMakesSlopeContinuousAtNodes) {
  const Rod rod = paperRod(4);
  const RodCenterline plain(rod.stations, rod.elements, 0), smooth(rod.stations, rod.elements, 0.25);
  const Eigen::MatrixXd q = randomNodes(rod.getNumNodes(), 3);
  const double e = 1e-9;
  for (int n = 1; n < rod.getNumNodes() - 1; ++n) {
    const double x = rod.stations[n];
    for (int f : {1, 2}) {  // v, w: the slope jumps by the shear-strain difference
      const double jumpPlain = RodCenterline::value(plain.sample(x + e).terms[f], q, 1) -
                               RodCenterline::value(plain.sample(x - e).terms[f], q, 1);
      const double jumpSmooth = RodCenterline::value(smooth.sample(x + e).terms[f], q, 1) -
                                RodCenterline::value(smooth.sample(x - e).terms[f], q, 1);
      EXPECT_GT(std::abs(jumpPlain), 1e-6);
      EXPECT_LT(std::abs(jumpSmooth), 1e-6 * std::abs(jumpPlain) + 1e-12);
      // The nodal value itself is unchanged by the smoothing.
      EXPECT_NEAR(RodCenterline::value(smooth.sample(x).terms[f], q, 0), q(n, f == 1 ? Uy : Uz), 1e-15);
    }
  }
  EXPECT_THROW(RodCenterline(rod.stations, rod.elements, 0.6), std::invalid_argument);
}

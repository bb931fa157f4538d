// The modal basis of the element layer against the full consistent-mass model it
// reduces: kept modes exact, static corrections exact for loads at the listed
// dofs, eigenvalues of the reduced model under gyroscopics and under a moving
// support, the published Friswell et al. Example 5.9.1 from a reduced model of
// the example's own 6-element mesh, and bad options refused.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>

#include "flexmech/element/BeamModel.h"
#include "flexmech/element/CrossSection.h"
#include "flexmech/element/Material.h"
#include "flexmech/element/ModalBasis.h"
#include "flexmech/element/ModalSolver.h"
#include "published/Friswell591Model.h"

using namespace flexmech;

namespace {
// The paper's rod (L = 1 m, rho A = 7.15 kg/m, E = 70 GPa, G = 80 GPa, K' = 0.886).
BeamProperties paperRod() {
  BeamProperties p;
  p.EA = 70e9 * 0.0025;
  p.GJ = 80e9 * 0.88e-6;
  p.EIy = p.EIz = 70e9 * 0.5208e-6;
  p.kGAy = p.kGAz = 0.886 * 80e9 * 0.0025;
  p.rhoA = 7.15;
  p.rhoIy = p.rhoIz = 2860 * 0.5208e-6;
  p.rhoIp = 2 * 2860 * 0.5208e-6;
  return p;
}
constexpr double kPivot = 0.59997;

BeamModel rodModel(int elements, std::vector<double> required = {kPivot}) {
  return BeamModel(BeamModel::calcMeshStations(1.0, elements, std::move(required)),
                   std::vector<BeamProperties>(elements, paperRod()));
}

// Lowest generalized eigenvalues of (K, M) as frequencies [rad/s].
Eigen::VectorXd frequencies(const MatrixXd& M, const MatrixXd& K) {
  Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> s(K, M);
  return s.eigenvalues().cwiseMax(0.0).cwiseSqrt();
}
}  // namespace

TEST(ModalBasis, KeptModesExactAndStaticCorrectionsExact) {
  // Out-of-plane rod, clamped at A (the paper's hinge holds w and beta), 40 elements.
  BeamModel rod = rodModel(40);
  const int pin = rod.findNode(kPivot);
  ASSERT_GE(pin, 0);
  rod.setCarriedDofs({Uz, Ry});
  rod.fix(0, {Uz, Ry});
  const SystemMatrices s = rod.assemble(MassRepresentation::Consistent);
  const Eigen::VectorXd full = frequencies(s.M, s.K);

  ModalBasisOptions plain;
  plain.numModes = 3;
  ModalBasisOptions corrected = plain;
  corrected.staticCorrections = {{pin, Uz}, {pin, Ry}};
  const ModalBasis a(s, plain), b(s, corrected);
  ASSERT_EQ(a.getNumCoordinates(), 3);
  ASSERT_EQ(b.getNumCoordinates(), 5);
  EXPECT_EQ(b.getNumStaticCorrections(), 2);
  // M_r = 1, K_r = diag(omega^2), kept modes exact.
  const MatrixXd& Phi = b.getShapes();
  EXPECT_LT((Phi.transpose() * s.M * Phi - MatrixXd::Identity(5, 5)).norm(), 1e-10);
  const MatrixXd Kr = Phi.transpose() * s.K * Phi;
  EXPECT_LT((Kr - b.calcReducedStiffness()).norm(), 1e-9 * Kr.norm());
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(b.getFrequencies()(k) / full(k), 1.0, 1e-10) << k;
  // Static correction shapes are Rayleigh-Ritz vectors: above the kept modes.
  EXPECT_GT(b.getFrequencies().tail(2).minCoeff(), full(2));

  // Unit force and unit moment at the pin station: exact everywhere with the
  // correction, visibly wrong without it.
  for (int dof : {Uz, Ry}) {
    Eigen::VectorXd f = Eigen::VectorXd::Zero(s.M.rows());
    f(s.indexOf(pin, dof)) = 1.0;
    const Eigen::VectorXd exact = s.K.ldlt().solve(f);
    const Eigen::VectorXd reduced = b.getShapes() * b.calcStaticResponse(f);
    const Eigen::VectorXd modesOnly = a.getShapes() * a.calcStaticResponse(f);
    EXPECT_LT((reduced - exact).norm(), 1e-9 * exact.norm()) << dofName(dof);
    EXPECT_GT((modesOnly - exact).norm(), 1e-3 * exact.norm()) << dofName(dof);
    // The displacement read through getRow at the pin equals the full model's.
    EXPECT_NEAR(b.getRow(pin, dof) * b.calcStaticResponse(f), exact(s.indexOf(pin, dof)),
                1e-9 * std::abs(exact(s.indexOf(pin, dof))));
  }
}

// Static shapes at three stations 6 mm apart (the paper's pin range l_g -+ l_c):
// by their M-Gram matrix they are nearly dependent and the default drops one of
// the six; judged in the energy norm (energyIndependence) all six are kept, the
// basis stays M-orthonormal and K-diagonal, the kept modes stay exact, and the
// static deflection under each of the six unit loads is exact everywhere.
TEST(ModalBasis, NearbyStaticShapesKeptByTheEnergyNorm) {
  const double l_c = 0.0059997;
  BeamModel rod = rodModel(40, {kPivot - l_c, kPivot, kPivot + l_c});
  rod.setCarriedDofs({Uz, Ry});
  rod.fix(0, {Uz, Ry});
  const SystemMatrices s = rod.assemble(MassRepresentation::Consistent);
  const Eigen::VectorXd full = frequencies(s.M, s.K);
  ModalBasisOptions o;
  o.numModes = 3;
  for (double x : {kPivot - l_c, kPivot, kPivot + l_c}) {
    ASSERT_GE(rod.findNode(x), 0);
    for (int dof : {Uz, Ry}) o.staticCorrections.push_back({rod.findNode(x), dof});
  }
  const ModalBasis byMass(s, o);
  EXPECT_LT(byMass.getNumStaticCorrections(), 6);
  o.energyIndependence = true;
  const ModalBasis b(s, o);
  ASSERT_EQ(b.getNumStaticCorrections(), 6);
  const MatrixXd& Phi = b.getShapes();
  EXPECT_LT((Phi.transpose() * s.M * Phi - MatrixXd::Identity(9, 9)).norm(), 1e-8);
  const MatrixXd Kr = Phi.transpose() * s.K * Phi;
  EXPECT_LT((Kr - b.calcReducedStiffness()).norm(), 1e-8 * Kr.norm());
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(b.getFrequencies()(k) / full(k), 1.0, 1e-10) << k;
  for (int i = 1; i < 6; ++i) EXPECT_GE(b.getFrequencies()(3 + i), b.getFrequencies()(2 + i));  // ascending
  for (const NodeDof& at : o.staticCorrections) {
    Eigen::VectorXd f = Eigen::VectorXd::Zero(s.M.rows());
    f(s.indexOf(at.node, at.dof)) = 1.0;
    const Eigen::VectorXd exact = s.K.ldlt().solve(f);
    EXPECT_LT((Phi * b.calcStaticResponse(f) - exact).norm(), 1e-8 * exact.norm())
        << "node " << at.node << " " << dofName(at.dof);
  }
}

namespace {
// The in-plane rod as the modal rod carries it: a rigid rotation about A plus
// `modes` modes of the span hinged at A and supported at the mean pin station
// l_g. The joint supports the rod at s = l_g + d: the lowest three eigenvalues
// of that Ritz model (support imposed through the interpolated shapes) over the
// full 40-element model's supported at s, minus one.
Eigen::Vector3d movingSupportErrors(double d, int modes) {
  const double s = kPivot + d;
  BeamModel hinged = rodModel(40, {kPivot, s});
  hinged.setCarriedDofs({Uy, Rz});
  hinged.fix(0, Uy);
  const int at = hinged.findNode(s), mean = hinged.findNode(kPivot);
  const SystemMatrices h = hinged.assemble(MassRepresentation::Consistent);
  BeamModel chord = hinged;  // the modal rod's basis model
  chord.fix(mean, Uy);
  const SystemMatrices c = chord.assemble(MassRepresentation::Consistent);
  ModalBasisOptions o;
  o.numModes = modes;
  const ModalBasis basis(c, o);
  // Ritz vectors on the hinged model's coordinates: the rigid rotation, then the modes.
  const Eigen::Index n = h.M.rows();
  MatrixXd R = MatrixXd::Zero(n, 1 + basis.getNumCoordinates());
  for (Eigen::Index i = 0; i < n; ++i) {
    const NodeDof& q = h.coordinates[i];
    R(i, 0) = q.dof == Uy ? hinged.getStation(q.node) : 1.0;
    const int j = c.indexOf(q.node, q.dof);
    if (j >= 0) R.row(i).tail(basis.getNumCoordinates()) = basis.getShapes().row(j);
  }
  // Impose v(s) = 0 through the null space of that row.
  Eigen::FullPivLU<MatrixXd> lu(MatrixXd(R.row(h.indexOf(at, Uy))));
  const MatrixXd Z = R * lu.kernel();
  const Eigen::VectorXd reduced = frequencies(Z.transpose() * h.M * Z, Z.transpose() * h.K * Z);
  BeamModel supported = hinged;
  supported.fix(at, Uy);
  const SystemMatrices f = supported.assemble(MassRepresentation::Consistent);
  const Eigen::VectorXd full = frequencies(f.M, f.K);
  return (reduced.head(3).array() / full.head(3).array() - 1).matrix();
}
}  // namespace

TEST(ModalBasis, MovingSupportEigenvaluesWithinTenthOfAPercent) {
  // The paper's crank (l_c = 0.01 l_g = 6 mm): the pin ranges over l_g +- 6 mm.
  for (double d : {-0.006, -0.003, 0.0, 0.003, 0.006}) {
    const Eigen::Vector3d e = movingSupportErrors(d, 4);
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(e(k), -1e-12) << "d " << d << " mode " << k + 1;  // Ritz values are upper bounds
      EXPECT_LT(e(k), 1e-3) << "d " << d << " mode " << k + 1;
    }
  }
  // The long crank (0.1 l_g, Fig. 10): the pin ranges over +-60 mm, where 4
  // modes leave up to 1.6 % (mode 2 at -60 mm; 0.07, 0.91, 0.58 % at +60 mm).
  // Adding modes converges.
  for (double d : {-0.06, 0.06}) {
    const Eigen::Vector3d four = movingSupportErrors(d, 4), eight = movingSupportErrors(d, 8);
    EXPECT_LT(four.maxCoeff(), 2e-2) << d;
    for (int k = 0; k < 3; ++k) EXPECT_LT(eight(k), four(k)) << "d " << d << " mode " << k + 1;
  }
}

TEST(ModalBasis, GyroscopicRotorEigenvaluesBelowCutoff) {
  // A steel shaft of the paper's section on two soft bearings with the paper's gear
  // at mid-span, 40 consistent elements. State-space eigenvalues of the reduced
  // model against the full model's below a third of the cut-off: modes kept up to
  // 1.5e4 rad/s (6 coordinates) for speeds up to 2000 rad/s (the paper's Campbell
  // range; worst 0.04 %), and up to 6e4 rad/s (10) at 5000 rad/s, where the spin
  // has changed the gear's tilt modes more (with 1.5e4 rad/s, 0.17 % and 0.28 %).
  const Material steel = Material::fromModuli(207e9, 79.5e9, 7800);
  const BeamProperties p = BeamProperties::from(steel, CrossSection::solidCircle(0.0185, steel.calcPoissonRatio()));
  BeamModel shaft = BeamModel::uniform(0.254, 40, p);
  shaft.setCarriedDofs({Uy, Uz, Ry, Rz});
  RigidDisk gear;
  gear.mass = 1.84;
  gear.polarInertia = 0.0018;
  gear.diametralInertia = 0.0009;
  shaft.addDisk(20, gear);
  for (int node : {0, 40}) shaft.addBearing(node, Eigen::Matrix2d::Identity() * 1e6, Eigen::Matrix2d::Identity() * 30);
  const SystemMatrices s = shaft.assemble(MassRepresentation::Consistent);
  for (auto [cutoff, spin] : {std::pair{1.5e4, 0.0}, {1.5e4, 500.0}, {1.5e4, 2000.0}, {6e4, 5000.0}}) {
    ModalBasisOptions o;
    o.cutoff = cutoff;
    const ModalBasis basis(s, o);
    const Eigen::Index n = basis.getNumCoordinates();
    const MatrixXd I = MatrixXd::Identity(n, n);
    const auto full = calcSpinningModes(s, spin);
    const auto reduced = calcStateSpaceModes(I, basis.getReducedDamping() + spin * basis.getReducedGyroscopic(),
                                             basis.calcReducedStiffness());
    int checked = 0;
    for (size_t k = 0; k < full.size() && full[k].dampedFrequency < o.cutoff / 3; ++k, ++checked) {
      EXPECT_NEAR(reduced[k].dampedFrequency / full[k].dampedFrequency, 1.0, 1e-3) << "spin " << spin << " mode " << k;
      EXPECT_NEAR(reduced[k].dampingRatio, full[k].dampingRatio, 1e-3) << "spin " << spin << " mode " << k;
    }
    EXPECT_GE(checked, 4) << spin;
  }
}

TEST(ModalBasis, PublishedBenchmarkFriswellExample591FromItsOwnMesh) {
  // Friswell et al. (2010) Example 5.9.1 on its own 6-element consistent mesh,
  // reduced to the modes below 2500 rad/s: the six published frequencies at
  // 4000 rev/min and the three double roots at rest within 0.1 %.
  using B = published::Friswell591;
  const SystemMatrices s = published::assembleFriswell591();
  ModalBasisOptions o;
  o.cutoff = 2500;
  const ModalBasis basis(s, o);
  EXPECT_LT(basis.getNumCoordinates(), static_cast<int>(s.M.rows()));
  const Eigen::Index n = basis.getNumCoordinates();
  const MatrixXd I = MatrixXd::Identity(n, n);
  const auto still = calcStateSpaceModes(I, MatrixXd::Zero(n, n), basis.calcReducedStiffness());
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(still[2 * k].dampedFrequency / B::at0rpm[k], 1.0, 1e-3) << "0 rpm mode " << k + 1;
    EXPECT_NEAR(still[2 * k + 1].dampedFrequency / B::at0rpm[k], 1.0, 1e-3) << "0 rpm mode " << k + 1;
  }
  const auto spinning =
      calcStateSpaceModes(I, B::speed4000rpm * basis.getReducedGyroscopic(), basis.calcReducedStiffness());
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(spinning[k].dampedFrequency / B::at4000rpm[k], 1.0, 1e-3) << "4000 rpm mode " << k + 1;
    std::printf("Friswell 5.9.1 reduced to %d coordinates, 4000 rpm mode %d: %.4f rad/s (published %.4f, %+.4f %%)\n",
                static_cast<int>(n), k + 1, spinning[k].dampedFrequency, B::at4000rpm[k],
                100 * (spinning[k].dampedFrequency / B::at4000rpm[k] - 1));
  }
}

TEST(ModalBasis, BadOptionsRefusedNamingTheOption) {
  BeamModel rod = rodModel(4);
  rod.setCarriedDofs({Uz, Ry});
  rod.fix(0, {Uz, Ry});
  const SystemMatrices s = rod.assemble(MassRepresentation::Consistent);
  auto message = [&](const ModalBasisOptions& o) {
    try {
      ModalBasis b(s, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  ModalBasisOptions o;
  o.numModes = 9;  // the 4-element cantilever has 8 coordinates
  EXPECT_NE(message(o).find("modes = 9"), std::string::npos) << message(o);
  o = {};
  o.cutoff = 1.0;  // below the first mode (about 215 rad/s)
  EXPECT_NE(message(o).find("cutoff"), std::string::npos) << message(o);
  o = {};
  EXPECT_NE(message(o).find("exactly one of modes"), std::string::npos) << message(o);
  o.numModes = 2;
  o.staticCorrections = {{0, Uz}};  // fixed at A
  EXPECT_NE(message(o).find("static correction"), std::string::npos) << message(o);
  o.staticCorrections = {{1, Uy}};  // not carried
  EXPECT_NE(message(o).find("does not carry"), std::string::npos) << message(o);
}

// Assembled beams against exact frequency equations computed inside the test by
// an independent method (flexmech_analytic: Wittrick-Williams on the exact
// Timoshenko dynamic stiffness, and the closed-form Euler-Bernoulli equations),
// plus assembly mechanics (elimination, disks, bearings, meshing).
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <string>

#include "flexmech/element/BeamModel.h"
#include "flexmech/element/ModalSolver.h"
#include "flexmech_analytic/ExactBeam.h"
#include "support/BeamCases.h"

using namespace flexmech;
namespace an = flexmech::analytic;

namespace {

using validation::SupportCase;
const double kRadius = 0.0185;
const std::vector<SupportCase>& kSupports = validation::standardSupportCases();

BeamProperties steel(BeamTheory theory) {
  const Material m = Material::fromModuli(207e9, 79.5e9, 7800);
  return BeamProperties::from(m, CrossSection::solidCircle(kRadius, m.calcPoissonRatio()), theory);
}

std::vector<double> exactFrequencies(double L, const BeamProperties& p, const SupportCase& s, int count) {
  return validation::calcExactPlanarFrequencies(L, p, s, count);
}
BeamModel planarModel(double L, const BeamProperties& p, const SupportCase& s, int n) {
  return validation::makePlanarModel(L, p, s, n);
}
std::vector<double> feFrequencies(const BeamModel& model, MassRepresentation rep, int count) {
  return validation::calcElasticFrequencies(model, rep, count);
}
std::vector<double> relativeErrors(const std::vector<double>& fe, const std::vector<double>& exact) {
  return validation::calcRelativeErrors(fe, exact);
}

}  // namespace

// Consistent mass is a conforming Rayleigh-Ritz discretization: its frequencies are
// upper bounds of the exact ones and decrease monotonically on nested meshes.
TEST(BeamModel, ConsistentMassGivesMonotoneUpperBounds) {
  for (double slender : {10.0, 30.0, 100.0})
    for (BeamTheory t : {BeamTheory::Timoshenko, BeamTheory::EulerBernoulli})
      for (const SupportCase& s : kSupports) {
        const double L = slender * kRadius;
        const BeamProperties p = steel(t);
        const std::vector<double> exact = exactFrequencies(L, p, s, 3);
        std::vector<double> previous(3, 1e300);
        for (int n : {4, 8, 16, 32}) {
          const std::vector<double> e =
              relativeErrors(feFrequencies(planarModel(L, p, s, n), MassRepresentation::Consistent, 3), exact);
          for (int k = 0; k < 3; ++k) {
            EXPECT_GT(e[k], -1e-9) << s.name << " L/r=" << slender << " n=" << n << " mode " << k + 1;
            EXPECT_LT(e[k], previous[k]) << s.name << " L/r=" << slender << " n=" << n << " mode " << k + 1;
            previous[k] = e[k];
          }
        }
      }
}

// The 0.1 % target with 16 elements holds wherever the element is in its
// fourth-order regime: Euler-Bernoulli at every slenderness, Timoshenko for slender beams
// and the paper's rod.
TEST(BeamModel, SixteenConsistentElementsWithinTargetInFourthOrderRegime) {
  for (const SupportCase& s : kSupports) {
    for (double slender : {10.0, 30.0, 100.0}) {
      const double L = slender * kRadius;
      const BeamProperties eb = steel(BeamTheory::EulerBernoulli);
      const auto e = relativeErrors(feFrequencies(planarModel(L, eb, s, 16), MassRepresentation::Consistent, 3),
                                    exactFrequencies(L, eb, s, 3));
      for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(e[k]), 1e-3) << s.name << " EB L/r=" << slender;
    }
    const double L = 100 * kRadius;
    const BeamProperties tim = steel(BeamTheory::Timoshenko);
    const auto e = relativeErrors(feFrequencies(planarModel(L, tim, s, 16), MassRepresentation::Consistent, 3),
                                  exactFrequencies(L, tim, s, 3));
    for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(e[k]), 1e-3) << s.name << " Timoshenko L/r=100";
  }
  // The paper's rod (L = 1 m, 50 mm square, L/r_g = 69).
  const BeamProperties rod = BeamProperties::from(Material::fromModuli(70e9, 80e9, 2860),
                                                  CrossSection::general(0.0025, 0.5208e-6, 0.5208e-6, 0.88e-6, 0.886));
  const auto e =
      relativeErrors(feFrequencies(planarModel(1.0, rod, kSupports[3], 16), MassRepresentation::Consistent, 3),
                     exactFrequencies(1.0, rod, kSupports[3], 3));
  for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(e[k]), 1e-3) << "paper rod mode " << k + 1;
}

// Observed convergence orders against the theory of the element. Euler-Bernoulli
// (cubic Hermite, consistent mass): 4. Timoshenko when elements are shorter than the
// shear length sqrt(12 EI/kGA) (phi >> 1): the static shape functions tend to linked
// linear interpolation and the order drops to 2. Any lumped mass: 2.
TEST(BeamModel, ObservedConvergenceOrders) {
  auto order = [](const BeamProperties& p, double L, const SupportCase& s, MassRepresentation rep, int k) {
    const auto exact = exactFrequencies(L, p, s, 3);
    const double e1 = relativeErrors(feFrequencies(planarModel(L, p, s, 16), rep, 3), exact)[k];
    const double e2 = relativeErrors(feFrequencies(planarModel(L, p, s, 32), rep, 3), exact)[k];
    return std::log2(std::abs(e1 / e2));
  };
  const SupportCase& cf = kSupports[1];
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(order(steel(BeamTheory::EulerBernoulli), 30 * kRadius, cf, MassRepresentation::Consistent, k), 4.0,
                0.3);
    EXPECT_NEAR(order(steel(BeamTheory::Timoshenko), 10 * kRadius, cf, MassRepresentation::Consistent, k), 2.0, 0.3);
    for (MassRepresentation rep :
         {MassRepresentation::RowSum, MassRepresentation::HRZ, MassRepresentation::RigidHalfElements})
      EXPECT_NEAR(order(steel(BeamTheory::EulerBernoulli), 30 * kRadius, cf, rep, k), 2.0, 0.3) << toString(rep);
  }
}

TEST(BeamModel, EulerBernoulliAgreesWithClosedFormEquations) {
  // A second, independent exact method: the transcendental equations of each end pair.
  const double L = 50 * kRadius;
  const BeamProperties p = steel(BeamTheory::EulerBernoulli);
  const an::UniformBeam ub{L, p.EIz, p.kGAy, p.rhoA, p.rhoIz};
  for (int s = 0; s < 3; ++s) {
    const auto closed = an::calcEulerBernoulliFrequencies(kSupports[s].left, kSupports[s].right, ub, 3);
    const auto fe = feFrequencies(planarModel(L, p, kSupports[s], 32), MassRepresentation::Consistent, 3);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(fe[k] / closed[k], 1.0, 2e-5) << kSupports[s].name;
  }
}

TEST(BeamModel, RayleighLimitIsShearRigid) {
  // Rayleigh theory must equal Timoshenko with an infinitely stiff shear, in the exact
  // solution and in the elements.
  const double L = 10 * kRadius;
  BeamProperties stiffShear = steel(BeamTheory::Timoshenko);
  stiffShear.kGAy = stiffShear.kGAz = 1e12 * stiffShear.kGAy;
  const auto ray =
      feFrequencies(planarModel(L, steel(BeamTheory::Rayleigh), kSupports[0], 8), MassRepresentation::Consistent, 3);
  const auto tim = feFrequencies(planarModel(L, stiffShear, kSupports[0], 8), MassRepresentation::Consistent, 3);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(ray[k] / tim[k], 1.0, 1e-9);
  const auto exactRay = exactFrequencies(L, steel(BeamTheory::Rayleigh), kSupports[0], 3);
  const auto feRay =
      feFrequencies(planarModel(L, steel(BeamTheory::Rayleigh), kSupports[0], 32), MassRepresentation::Consistent, 3);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(feRay[k] / exactRay[k], 1.0, 1e-4);
}

TEST(BeamModel, MultiElementCantileverIsStaticallyExact) {
  const double L = 0.4, P = 500;
  for (int n : {1, 3, 7}) {
    BeamModel model = BeamModel::uniform(L, n, steel(BeamTheory::Timoshenko));
    model.fix(0, kAllDofs);
    const SystemMatrices s = model.assemble(MassRepresentation::Consistent);
    Eigen::VectorXd f = Eigen::VectorXd::Zero(s.K.rows());
    f(s.indexOf(n, Uy)) = P;
    const Eigen::VectorXd u = s.K.fullPivLu().solve(f);
    const BeamProperties p = steel(BeamTheory::Timoshenko);
    const double exact = an::calcCantileverTipDeflection(P, L, p.EIz, p.kGAy);
    EXPECT_NEAR(u(s.indexOf(n, Uy)), exact, 1e-10 * exact) << n << " elements";
  }
}

TEST(BeamModel, SteppedCantileverIsStaticallyExact) {
  // Two sections (r = 18.5 mm on [0, a], 9.25 mm on [a, L]), arbitrary stations. Under a
  // tip load P the exact tip deflection is Int_0^L P (L - x)^2 / EI(x) dx + Int_0^L P / kGA(x) dx.
  const Material m = Material::fromModuli(207e9, 79.5e9, 7800);
  const BeamProperties thick = BeamProperties::from(m, CrossSection::solidCircle(0.0185, m.calcPoissonRatio()));
  const BeamProperties thin = BeamProperties::from(m, CrossSection::solidCircle(0.00925, m.calcPoissonRatio()));
  const double a = 0.13, L = 0.3, P = 200;
  BeamModel model({0.0, 0.05, a, 0.21, L}, {thick, thick, thin, thin});
  model.fix(0, kAllDofs);
  const SystemMatrices s = model.assemble(MassRepresentation::Consistent);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(s.K.rows());
  f(s.indexOf(4, Uy)) = P;
  const Eigen::VectorXd u = s.K.fullPivLu().solve(f);
  auto bendingPart = [&](double x0, double x1, double EI) {  // Int P (L-x)^2/EI dx
    return P * (std::pow(L - x0, 3) - std::pow(L - x1, 3)) / (3 * EI);
  };
  const double exact =
      bendingPart(0, a, thick.EIz) + bendingPart(a, L, thin.EIz) + P * a / thick.kGAy + P * (L - a) / thin.kGAy;
  EXPECT_NEAR(u(s.indexOf(4, Uy)), exact, 1e-10 * exact);
}

TEST(BeamModel, AssemblyEliminatesAndAddsParts) {
  BeamModel model = BeamModel::uniform(0.254, 4, steel(BeamTheory::Timoshenko));
  EXPECT_EQ(model.getNumNodes(), 5);
  EXPECT_EQ(model.findNode(0.127), 2);
  model.setCarriedDofs(kPaperShaftOrder);  // the paper's five: no axial
  model.fix(0, Uy);
  model.addDisk(2, RigidDisk{1.84, 0.0018, 0.0009});
  Eigen::Matrix2d K, C;
  K << 1e6, 2e5, -1e5, 1e6;
  C << 3000, 0, 0, 3000;
  model.addBearing(4, K, C);
  const SystemMatrices s = model.assemble(MassRepresentation::RigidHalfElements);
  EXPECT_EQ(s.M.rows(), 5 * 5 - 1);
  EXPECT_EQ(s.indexOf(0, Uy), -1);
  EXPECT_EQ(s.indexOf(3, Ux), -1);
  const SystemMatrices bare =
      BeamModel::uniform(0.254, 4, steel(BeamTheory::Timoshenko)).assembleFull(MassRepresentation::RigidHalfElements);
  EXPECT_NEAR(s.M(s.indexOf(2, Uy), s.indexOf(2, Uy)) - bare.M(2 * 6 + Uy, 2 * 6 + Uy), 1.84, 1e-12);
  EXPECT_NEAR(s.M(s.indexOf(2, Rx), s.indexOf(2, Rx)) - bare.M(2 * 6 + Rx, 2 * 6 + Rx), 0.0018, 1e-15);
  EXPECT_NEAR(s.G(s.indexOf(2, Ry), s.indexOf(2, Rz)) - bare.G(2 * 6 + Ry, 2 * 6 + Rz), 0.0018, 1e-15);
  // Cross-coupled bearing: K(v, w) = 2e5, K(w, v) = -1e5 (non-symmetric is allowed).
  EXPECT_NEAR(s.K(s.indexOf(4, Uy), s.indexOf(4, Uz)) - bare.K(4 * 6 + Uy, 4 * 6 + Uz), 2e5, 1e-6);
  EXPECT_NEAR(s.K(s.indexOf(4, Uz), s.indexOf(4, Uy)) - bare.K(4 * 6 + Uz, 4 * 6 + Uy), -1e5, 1e-6);
  EXPECT_DOUBLE_EQ(s.C(s.indexOf(4, Uz), s.indexOf(4, Uz)), 3000);
  // expandToNodes puts reduced values back on (node, dof) and zeros on eliminated dofs.
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(s.M.rows(), 1, s.M.rows());
  const MatrixXd full = s.expandToNodes(q, 5);
  EXPECT_EQ(full(0, Uy), 0.0);
  EXPECT_EQ(full(3, Rx), q(s.indexOf(3, Rx)));
}

TEST(BeamModel, MeshStationsPutNodesOnRequiredStations) {
  const auto x = BeamModel::calcMeshStations(1.0, 6, {0.59997});
  ASSERT_EQ(x.size(), 7u);
  EXPECT_DOUBLE_EQ(x[4], 0.59997);  // 4 elements to the support, 2 on the overhang
  EXPECT_DOUBLE_EQ(x.back(), 1.0);
  const auto y = BeamModel::calcMeshStations(1.0, 3, {0.01, 0.02});
  EXPECT_EQ(y.size(), 4u);
  EXPECT_THROW(BeamModel::calcMeshStations(1.0, 2, {0.3, 0.6}), std::invalid_argument);
  EXPECT_THROW(BeamModel::calcMeshStations(1.0, 4, {1.2}), std::invalid_argument);
}

TEST(BeamModel, RejectsBadInput) {
  const BeamProperties p = steel(BeamTheory::Timoshenko);
  try {
    BeamModel({0.0, 0.1, 0.1}, {p, p});
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("station 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(BeamModel({0.0, 0.1}, {p, p}), std::invalid_argument);
  EXPECT_THROW(BeamModel::uniform(1.0, 0, p), std::invalid_argument);
  EXPECT_THROW(BeamModel::uniform(-1.0, 4, p), std::invalid_argument);
  BeamModel model = BeamModel::uniform(1.0, 2, p);
  EXPECT_THROW(model.addDisk(3, RigidDisk{1, 1, 1}), std::out_of_range);
  EXPECT_THROW(model.addDisk(1, RigidDisk{-1, 1, 1}), std::invalid_argument);
  EXPECT_THROW(model.addSpring(1, Uy, -5.0), std::invalid_argument);
}

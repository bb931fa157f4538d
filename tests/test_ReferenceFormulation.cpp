// Tests of the hand-rolled reference formulation (validation/reference, issue 6).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <functional>
#include <cstdio>
#include <string>
#include <vector>

#include "flexmech/element/NodeMass.h"
#include "flexmech/element/ShapeFunctions.h"
#include "flexmech/element/TimoshenkoElement.h"
#include "flexmech_reference/Dual.h"
#include "flexmech_reference/ReferenceModel.h"
#include "flexmech_reference/RodTerms.h"

using namespace flexmech_reference;

namespace {

double maxAbs(const Matrix& A) { return A.cwiseAbs().maxCoeff(); }

std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

// Mass (10x10 nodal block) and stiffness of rod element e at crank angle phi0, from the
// reference's own Lagrangian terms (forward-mode duals).
void rodElementMatrices(const RodGeometry& geo, int e, double phi0, Matrix& M, Matrix& K) {
  const RodElementTerms part{geo, e};
  using D = Dual<double, 11>;
  std::array<D, 11> x, s;
  for (int k = 0; k < 11; ++k) {
    x[k] = D::constant(0.0);
    s[k] = D::variable(0.0, k);
  }
  x[10] = D::constant(phi0);
  std::array<D, RodElementTerms::kTerms> vel;
  D U;
  part(x.data(), s.data(), vel.data(), &U);
  M = Matrix::Zero(10, 10);
  for (int c = 0; c < RodElementTerms::kTerms; ++c)
    for (int i = 0; i < 10; ++i)
      for (int j = 0; j < 10; ++j) M(i, j) += part.weight(c) * vel[c].d[i] * vel[c].d[j];
  K = Matrix::Zero(10, 10);
  for (int j = 0; j < 10; ++j) {  // U is quadratic in the nodal values: K e_j = grad U(e_j)
    for (int k = 0; k < 11; ++k) {
      x[k] = D::variable(k == j ? 1.0 : 0.0, k);
      s[k] = D::constant(0.0);
    }
    x[10] = D::variable(phi0, 10);
    part(x.data(), s.data(), vel.data(), &U);
    for (int i = 0; i < 10; ++i) K(i, j) = U.d[i];
  }
}

ReferenceParameters undamped() {
  ReferenceParameters p;
  p.bearingC = 0;
  p.meshC = 0;
  p.transmissionError = 0;
  return p;
}

}  // namespace

TEST(ReferenceFormulation, ShapeFunctionsMatchElementLayer) {
  for (double l : {0.05, 0.15, 0.4})
    for (double phi : {0.0, 0.02, 0.7})
      for (double a : {0.0, 0.13, 0.5, 0.91, 1.0}) {
        const auto ref = calcBendingShapeT<double>(a, l, phi);
        const auto el = flexmech::calcBendingShape(a, l, phi);
        for (int k = 0; k < 4; ++k) {
          EXPECT_DOUBLE_EQ(ref.Nv[k], el.Nv[k]);
          EXPECT_DOUBLE_EQ(ref.dNv[k], el.dNv[k]);
          EXPECT_DOUBLE_EQ(ref.NG[k], el.NG[k]);
          EXPECT_DOUBLE_EQ(ref.dNG[k], el.dNG[k]);
        }
      }
}

// The reference's rod element matrices (from its Lagrangian) against the element layer's
// at the current element length, both regions, three crank angles; `mass` gives the
// element layer's mass matrix of the representation under test.
static void expectRodElementMatricesMatch(
    const ReferenceParameters& p, const std::function<flexmech::Matrix12(const flexmech::TimoshenkoElement&)>& mass) {
  const RodGeometry geo = rodGeometry(p);
  const auto props = rodProperties(p);
  for (double phi0 : {0.0, 1.1, 4.0})
    for (int e : {0, p.regionA - 1, p.regionA, p.rodElements() - 1}) {
      Matrix M, K;
      rodElementMatrices(geo, e, phi0, M, K);
      const auto kin = calcRodKinematics(geo, phi0);
      double l, dl, r, dr;
      calcRodElementFrame(geo, e, kin, l, dl, r, dr);
      const flexmech::TimoshenkoElement el(l, props);
      const Matrix Me = flexmech::selectElementDofs(mass(el), flexmech::kPaperRodOrder);
      const Matrix Ke = flexmech::selectElementDofs(el.calcStiffness(), flexmech::kPaperRodOrder);
      EXPECT_LT(maxAbs(M - Me), 1e-13 * maxAbs(Me)) << "element " << e << " phi0 " << phi0;
      EXPECT_LT(maxAbs(K - Ke), 1e-11 * maxAbs(Ke)) << "element " << e << " phi0 " << phi0;
      // The representations differ (so the comparison is not trivially passed).
      const Matrix Mc = flexmech::selectElementDofs(el.calcConsistentMass(), flexmech::kPaperRodOrder);
      if (p.rodMass != RodMass::Consistent) {
        EXPECT_GT(maxAbs(M - Mc), 1e-3 * maxAbs(Mc));
      }
    }
}

TEST(ReferenceFormulation, RodElementMatricesMatchElementLayer) {
  expectRodElementMatricesMatch(ReferenceParameters(),
                                [](const flexmech::TimoshenkoElement& el) { return el.calcConsistentMass(); });
}

TEST(ReferenceFormulation, RigidHalfElementRodMassMatchesElementLayer) {
  // The optional rigid-half-element kinetic energy (RodMass::RigidHalfElements, for
  // separating the mass representation in the comparison with the Simbody model) gives
  // the element layer's node-body inertia (NodeMass.h, the Simbody rod's default) at the
  // current element length; the stiffness stays the consistent one.
  ReferenceParameters p;
  p.rodMass = RodMass::RigidHalfElements;
  expectRodElementMatricesMatch(p, [](const flexmech::TimoshenkoElement& el) {
    return flexmech::calcElementMass(el, flexmech::MassRepresentation::RigidHalfElements);
  });
}

TEST(ReferenceFormulation, ShaftGyroscopicTermsMatchElementLayer) {
  // At Q = 0 with a single lateral rate on driving-shaft node 1, the shaft rows of N
  // are Omega G Qdot with G the element layer's gyroscopic matrix (Eq. (4)).
  const ReferenceParameters p;
  const ReferenceModel model(p);
  auto section = flexmech::CrossSection::solidCircle(p.shaftRadius, 0.3);
  section.setShearFactor(p.shaftShearFactor);
  const auto props =
      flexmech::BeamProperties::from(flexmech::Material::fromModuli(p.shaftE, p.shaftG, p.shaftDensity), section);
  Matrix G = Matrix::Zero(25, 25);
  for (int e = 0; e < 4; ++e) {
    const flexmech::TimoshenkoElement el(p.drivingStations[e + 1] - p.drivingStations[e], props);
    G.block(5 * e, 5 * e, 10, 10) += flexmech::selectElementDofs(el.calcGyroscopic(), flexmech::kPaperShaftOrder);
  }
  // The gear at station 3 (node 2) adds I_P on (B, Gamma).
  G(5 * 2 + 2, 5 * 2 + 3) += p.gearIp;
  G(5 * 2 + 3, 5 * 2 + 2) -= p.gearIp;
  for (int dof : {2, 3}) {
    const Vector Q = Vector::Zero(model.getNumCoordinates());
    Vector Qdot = Vector::Zero(model.getNumCoordinates());
    Qdot[model.shaftIndex(1, dof)] = 1.0;
    Matrix M;
    Vector N;
    model.calcMN(0.0, Q, Qdot, M, N);
    const Vector expected = p.speed * G.col(5 * 1 + dof);
    EXPECT_LT((N.head(25) - expected).cwiseAbs().maxCoeff(), 1e-12 * expected.cwiseAbs().maxCoeff());
    // and the shaft mass block is the element layer's consistent mass
    const flexmech::TimoshenkoElement el(p.drivingStations[1], props);
    const Matrix Me = flexmech::selectElementDofs(el.calcConsistentMass(), flexmech::kPaperShaftOrder);
    EXPECT_NEAR(M(model.shaftIndex(0, 0), model.shaftIndex(0, 0)), Me(0, 0), 1e-15);
  }
}

TEST(ReferenceFormulation, RigidKinematicsFollowLawOfSines) {
  ReferenceParameters p;
  for (double ratio : {0.01, 0.1}) {
    p.lc = ratio * p.lg;
    p.angleLaw = RodAngleLaw::ExactLawOfSines;
    const ReferenceModel exact(p);
    p.angleLaw = RodAngleLaw::PrintedEq28;
    const ReferenceModel printed(p);
    double maxRel = 0;
    for (int k = 0; k < 64; ++k) {
      const double phi0 = 2 * M_PI * k / 64;
      double xr1, phi, dx, dphi;
      exact.calcRigidKinematics(phi0, xr1, phi, &dx, &dphi);
      // Eq. (27) and the joint on the rod line: A + x_r1 i_r = crank pin (Y, Z).
      EXPECT_NEAR(xr1, std::sqrt(p.lg * p.lg + p.lc * p.lc - 2 * p.lc * p.lg * std::sin(phi0)), 1e-15);
      EXPECT_NEAR(xr1 * std::sin(phi), p.lc * std::cos(phi0), 1e-15);
      EXPECT_NEAR(p.lg - xr1 * std::cos(phi), p.lc * std::sin(phi0), 1e-15);
      // derivatives against central differences
      const double h = 1e-6;
      double xp, pp, xm, pm;
      exact.calcRigidKinematics(phi0 + h, xp, pp);
      exact.calcRigidKinematics(phi0 - h, xm, pm);
      EXPECT_NEAR(dx, (xp - xm) / (2 * h), 1e-9);
      EXPECT_NEAR(dphi, (pp - pm) / (2 * h), 1e-9);
      double xr1p, phip, dxp, dphip;
      printed.calcRigidKinematics(phi0, xr1p, phip, &dxp, &dphip);
      EXPECT_NEAR(phip, std::asin(p.lc * std::cos(phi0) / p.lg), 1e-15);
      printed.calcRigidKinematics(phi0 + h, xp, pp);
      printed.calcRigidKinematics(phi0 - h, xm, pm);
      EXPECT_NEAR(dphip, (pp - pm) / (2 * h), 1e-9);
      if (std::abs(std::cos(phi0)) > 0.1) maxRel = std::max(maxRel, std::abs(std::sin(phip) / std::sin(phi) - 1));
    }
    // NOTES.md item 6: about 1 % at lc = 0.01 lg, about 10 % at 0.1 lg.
    EXPECT_NEAR(maxRel, ratio, 0.15 * ratio);
  }
}

TEST(ReferenceFormulation, StiffRodFollowsRigidKinematics) {
  // Uncoupled scene: with a 100x stiffer rod the tip deflection relative to the rigid
  // rod frame of Eqs. (27)-(29) shrinks like the compliance, so the rod follows the
  // rigid law-of-sines kinematics; the joint node stays on the crank pin (Eqs. (31)-(33)).
  ReferenceParameters p;
  p.coupled = false;
  auto peakTip = [&](double factor, double step) {
    ReferenceParameters q = p;
    q.rodE *= factor;
    q.rodG *= factor;
    const ReferenceModel model(q);
    double peak = 0;
    simulate(model, 0.002, step, 5, [&](const Sample& s) {
      peak = std::max(peak, std::abs(s.Q[model.rodIndex(model.tipNode(), 1)]));
      EXPECT_EQ(s.Q[model.rodIndex(model.jointNode(), 1)], 0.0);
      double xr1, phi;
      model.calcRigidKinematics(s.crankAngle, xr1, phi);
      EXPECT_NEAR(s.jointPosition, xr1, 1e-15);
      EXPECT_NEAR(s.crankAngle, model.getCrankSpeed() * s.t, 1e-12);
    });
    return peak;
  };
  const double flexible = peakTip(1.0, 4e-6);
  const double stiff = peakTip(100.0, 1.5e-6);  // RK4 limit 2.1e-6 s for the stiff rod
  RecordProperty("stiff_over_flexible_tip_v", fmt(stiff / flexible));
  EXPECT_GT(flexible, 1e-5);
  EXPECT_LT(stiff, 0.04 * flexible);  // 0.018 measured; the compliance ratio is 0.01
}

TEST(ReferenceFormulation, EnergyBalanceUndamped) {
  // No bearing or mesh damping, no transmission error: the change of the Jacobi
  // energy H = s . dT/ds - T + U = T + U (s = Qdot + nominal spins) equals the work of the prescribed-speed drive at station 1
  // (reaction torque of alpha_1 = 0 times Omega), to RK4 accuracy.
  for (bool coupled : {true, false}) {
    ReferenceParameters p = undamped();
    p.coupled = coupled;
    const ReferenceModel model(p);
    double H0 = 0, maxResidual = 0, maxWork = 0, maxNc = 0;
    simulate(model, 0.002, 4e-6, 10, [&](const Sample& s) {
      if (s.t == 0) H0 = s.energy.jacobi;
      maxResidual = std::max(maxResidual, std::abs(s.energy.jacobi - H0 - s.driveWork));
      maxWork = std::max(maxWork, std::abs(s.driveWork));
      maxNc = std::max(maxNc, std::abs(s.ncWork));
    });
    EXPECT_GT(maxWork, 1e-4) << "coupled " << coupled;
    EXPECT_EQ(maxNc, 0.0);
    EXPECT_LT(maxResidual, 1e-6 * maxWork) << "coupled " << coupled;
    RecordProperty(coupled ? "coupled_relative_energy_error" : "uncoupled_relative_energy_error",
                   fmt(maxResidual / maxWork));
  }
}

TEST(ReferenceFormulation, EnergyBalanceWithDampingAndTransmissionError) {
  ReferenceParameters p;
  p.bearingK = 1e7;
  p.transmissionError = 9e-5;
  const ReferenceModel model(p);
  double H0 = 0, maxResidual = 0, maxNc = 0;
  simulate(model, 0.0015, 4e-6, 10, [&](const Sample& s) {
    if (s.t == 0) H0 = s.energy.jacobi;
    maxResidual = std::max(maxResidual, std::abs(s.energy.jacobi - H0 - s.driveWork - s.ncWork));
    maxNc = std::max(maxNc, std::abs(s.ncWork));
  });
  EXPECT_GT(maxNc, 1e-4);
  EXPECT_LT(maxResidual, 1e-5 * maxNc);
}

TEST(ReferenceFormulation, Rk4ConvergesWithOrderFour) {
  // Observed order from three step sizes (Richardson: log2 |X_h - X_h/2| / |X_h/2 - X_h/4|)
  // on the generalized coordinates q at the end of a short run.
  for (bool coupled : {false, true}) {
    ReferenceParameters p;
    p.coupled = coupled;
    const ReferenceModel model(p);
    // The coupled scene's stiffest mode (shaft shear/rotary inertia, about 3.9e5 rad/s)
    // is excited by the start at nominal speed: its asymptotic range needs h omega < ~0.5.
    const double T = coupled ? 0.0003 : 0.0006, h0 = coupled ? 1e-6 : 4e-6;
    const int n = model.getNumIndependent();
    const Vector a = simulateFinalState(model, T, h0).head(n);
    const Vector b = simulateFinalState(model, T, h0 / 2).head(n);
    const Vector c = simulateFinalState(model, T, h0 / 4).head(n);
    const double order = std::log2((a - b).norm() / (b - c).norm());
    RecordProperty(coupled ? "coupled_order" : "uncoupled_order", fmt(order));
    EXPECT_GT(order, 3.6) << "coupled " << coupled;
    EXPECT_LT(order, 4.5) << "coupled " << coupled;
  }
}

TEST(ReferenceFormulation, MassMatrixSymmetricPositiveDefiniteAlongTrajectory) {
  const ReferenceParameters p;
  const ReferenceModel model(p);
  int checked = 0;
  simulate(model, 0.001, 4e-6, 25, [&](const Sample& s) {
    Matrix M, Mhat;
    Vector N, Nhat;
    model.calcMN(s.t, s.Q, s.Qdot, M, N);
    EXPECT_LT(maxAbs(M - M.transpose()), 1e-13 * maxAbs(M));
    model.calcReduced(s.t, s.Q, s.Qdot, Mhat, Nhat);
    EXPECT_LT(maxAbs(Mhat - Mhat.transpose()), 1e-13 * maxAbs(Mhat));
    const Eigen::SelfAdjointEigenSolver<Matrix> es(0.5 * (Mhat + Mhat.transpose()));
    EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
    ++checked;
  });
  EXPECT_GE(checked, 10);
}

TEST(ReferenceFormulation, PartitioningMatchesAugmentedDae) {
  // Eqs. (43)-(48) give the same accelerations as solving the DAE (42) directly.
  const ReferenceParameters p;
  const ReferenceModel model(p);
  const int n = model.getNumIndependent();
  std::srand(7);
  const Vector q = 1e-4 * Vector::Random(n), qd = 1e-2 * Vector::Random(n);
  Vector Q, Qdot, Qdd;
  model.expand(0.0123, q, qd, Q, Qdot);
  model.calcAccelerations(0.0123, q, qd, &Qdd);
  const Vector Qdd2 = model.calcAccelerationsAugmented(0.0123, Q, Qdot);
  EXPECT_LT((Qdd - Qdd2).cwiseAbs().maxCoeff(), 1e-8 * Qdd.cwiseAbs().maxCoeff());
  // and the dependent coordinates satisfy Eqs. (31)-(33)
  double xr1, phi;
  const double phi0 = model.calcCrankAngle(0.0123, Q);
  model.calcRigidKinematics(phi0, xr1, phi);
  const int o = model.shaftIndex(10, 0);
  EXPECT_NEAR(Q[model.rodIndex(model.jointNode(), 1)], Q[o] * std::cos(phi) + Q[o + 1] * std::sin(phi), 1e-18);
  EXPECT_NEAR(Q[model.rodIndex(model.jointNode(), 2)], p.lc * (Q[o + 2] * std::sin(phi0) - Q[o + 3] * std::cos(phi0)),
              1e-18);
  EXPECT_NEAR(Q[model.rodIndex(model.jointNode(), 3)], Q[o + 2] * std::cos(phi) + Q[o + 3] * std::sin(phi), 1e-18);
}

TEST(ReferenceFormulation, MassAndNonlinearVectorFollowFromTheLagrangian) {
  // Independent check of the derivation (duals for the rod and crank, by hand for the
  // shaft spin term): with no damping and no transmission error, M = d2T/ds2 and
  // N = (d/dx dT/ds) s - dT/dx + dU/dx, all by finite differences of T and U alone
  // (T is quadratic in s, so the s-differences are exact for any step).
  for (bool coupled : {true, false}) {
    ReferenceParameters p = undamped();
    p.coupled = coupled;
    const ReferenceModel model(p);
    const int nQ = model.getNumCoordinates();
    std::srand(11);
    const Vector Q = 1e-4 * Vector::Random(nQ), Qdot = 1e-2 * Vector::Random(nQ);
    const double t = 0.0071;
    Matrix M;
    Vector N;
    model.calcMN(t, Q, Qdot, M, N);
    auto T = [&](const Vector& q, const Vector& qd) {
      double T_, U_;
      model.calcEnergies(t, q, qd, T_, U_);
      return T_;
    };
    auto U = [&](const Vector& q) {
      double T_, U_;
      model.calcEnergies(t, q, Qdot, T_, U_);
      return U_;
    };
    // s = Qdot + nominal spins: shifting Qdot shifts s.
    auto momentum = [&](const Vector& q, int k) {
      Vector a = Qdot, b = Qdot;
      a[k] += 1.0;
      b[k] -= 1.0;
      return (T(q, a) - T(q, b)) / 2.0;
    };
    Vector sdir = Qdot;  // x-direction of the motion: xdot = s
    for (int k = 0; k < 11; ++k)
      sdir[model.shaftIndex(k, 4)] +=
          coupled ? (k < 5 ? p.speed : model.getDrivenSpeed()) : (k < 5 ? p.speed : model.getCrankSpeed());
    const double eps = 1e-6;
    double maxErrM = 0, maxM = 0, maxErrN = 0, maxN = 0, maxInertial = 0;
    for (int i = 0; i < nQ; ++i) {
      if (!coupled && i < 55 && i != model.shaftIndex(10, 4)) continue;  // rotor inactive
      // M columns by exact second differences in s (a selection of columns: the crank
      // angle, the crank node, gear and shaft nodes, the rod's joint and tip nodes)
      const std::vector<int> columns{model.shaftIndex(10, 4),
                                     model.shaftIndex(10, 0),
                                     model.shaftIndex(10, 3),
                                     model.shaftIndex(2, 2),
                                     model.shaftIndex(7, 4),
                                     model.shaftIndex(0, 4),
                                     model.rodIndex(model.jointNode(), 1),
                                     model.rodIndex(model.jointNode(), 0),
                                     model.rodIndex(model.tipNode(), 1),
                                     model.rodIndex(model.tipNode(), 4),
                                     model.rodIndex(1, 2),
                                     model.rodIndex(0, 4)};
      for (int j : columns) {
        if (!coupled && j < 55 && j != model.shaftIndex(10, 4)) continue;
        Vector a = Qdot, b = Qdot, c = Qdot, d = Qdot;
        a[i] += 1;
        a[j] += 1;
        b[i] += 1;
        b[j] -= 1;
        c[i] -= 1;
        c[j] += 1;
        d[i] -= 1;
        d[j] -= 1;
        const double Mij = (T(Q, a) - T(Q, b) - T(Q, c) + T(Q, d)) / 4.0;
        maxErrM = std::max(maxErrM, std::abs(Mij - M(i, j)));
        maxM = std::max(maxM, std::abs(M(i, j)));
      }
      const double Dp = (momentum(Q + eps * sdir, i) - momentum(Q - eps * sdir, i)) / (2 * eps);
      const double h = 1e-7;
      Vector qa = Q, qb = Q;
      qa[i] += h;
      qb[i] -= h;
      const double dTdx = (T(qa, Qdot) - T(qb, Qdot)) / (2 * h);
      const double dUdx = (U(qa) - U(qb)) / (2 * h);
      const double Ni = Dp - dTdx + dUdx;
      maxErrN = std::max(maxErrN, std::abs(Ni - N[i]));
      maxN = std::max(maxN, std::abs(N[i]));
      maxInertial = std::max(maxInertial, std::abs(Dp - dTdx));
    }
    EXPECT_LT(maxErrM, 1e-10 * maxM) << "coupled " << coupled;
    // relative to the inertial part alone (the stiffness part dominates max |N|)
    EXPECT_LT(maxErrN, 1e-6 * maxInertial) << "coupled " << coupled << " max N " << maxN;
    RecordProperty(coupled ? "coupled_N_fd_error_over_inertial" : "uncoupled_N_fd_error_over_inertial",
                   fmt(maxErrN / maxInertial));
    RecordProperty(coupled ? "coupled_M_fd_relative_error" : "uncoupled_M_fd_relative_error", fmt(maxErrM / maxM));
  }
}

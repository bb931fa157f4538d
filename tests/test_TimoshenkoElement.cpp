// The Timoshenko element against closed-form textbook matrices (Przemieniecki's
// stiffness; the Euler-Bernoulli and Rayleigh consistent matrices), exact statics,
// and the structural properties every element matrix must have.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>

#include "flexmech/element/BeamProperties.h"
#include "flexmech/element/Dofs.h"
#include "flexmech/element/TimoshenkoElement.h"

using namespace flexmech;

namespace {

// A stocky steel shaft element (phi ~ 0.5) and the paper's rod.
BeamProperties shaftProperties(BeamTheory theory = BeamTheory::Timoshenko) {
  return BeamProperties::from(Material::fromModuli(207e9, 79.5e9, 7800), CrossSection::solidCircle(0.0185, 0.3),
                              theory);
}

Eigen::Matrix4d planarBlock(const Matrix12& A, int disp, int rot) {
  const int idx[4] = {disp, rot, 6 + disp, 6 + rot};
  Eigen::Matrix4d B;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) B(i, j) = A(idx[i], idx[j]);
  return B;
}

// Przemieniecki (1968), Theory of Matrix Structural Analysis, Eq. 5.116: bending
// stiffness in the x-y plane with shear parameter phi, dofs (v1, gamma1, v2, gamma2).
Eigen::Matrix4d przemienieckiStiffness(double EI, double l, double phi) {
  Eigen::Matrix4d K;
  K << 12, 6 * l, -12, 6 * l, 6 * l, (4 + phi) * l * l, -6 * l, (2 - phi) * l * l, -12, -6 * l, 12, -6 * l, 6 * l,
      (2 - phi) * l * l, -6 * l, (4 + phi) * l * l;
  return EI / ((1 + phi) * l * l * l) * K;
}

double relativeError(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) { return (A - B).norm() / B.norm(); }

}  // namespace

TEST(TimoshenkoElement, StiffnessMatchesPrzemieniecki) {
  for (double l : {0.02, 0.0635, 0.5}) {
    const BeamProperties p = shaftProperties();
    const TimoshenkoElement e(l, p);
    const Matrix12 K = e.calcStiffness();
    const double phi = p.calcPhiXY(l);
    EXPECT_LT(relativeError(planarBlock(K, Uy, Rz), przemienieckiStiffness(p.EIz, l, phi)), 1e-13);
    // x-z plane: Ry = -dUz/dx flips the sign of the displacement-rotation coupling.
    const Eigen::Vector4d flip(1, -1, 1, -1);
    const Eigen::Matrix4d Kxz = flip.asDiagonal() * przemienieckiStiffness(p.EIy, l, phi) * flip.asDiagonal();
    EXPECT_LT(relativeError(planarBlock(K, Uz, Ry), Kxz), 1e-13);
    EXPECT_NEAR(K(Ux, Ux), p.EA / l, 1e-12 * p.EA / l);
    EXPECT_NEAR(K(Ux, 6 + Ux), -p.EA / l, 1e-12 * p.EA / l);
    EXPECT_NEAR(K(Rx, Rx), p.GJ / l, 1e-12 * p.GJ / l);
    // No coupling between axial, torsion and the two bending planes.
    EXPECT_EQ(K(Ux, Uy), 0.0);
    EXPECT_EQ(K(Uy, Uz), 0.0);
    EXPECT_EQ(K(Rx, Ry), 0.0);
  }
}

TEST(TimoshenkoElement, EulerBernoulliAndRayleighConsistentMass) {
  const double l = 0.25;
  const BeamProperties eb = shaftProperties(BeamTheory::EulerBernoulli);
  Eigen::Matrix4d Mt;  // classic cubic-Hermite translational mass, rhoA l / 420
  Mt << 156, 22 * l, 54, -13 * l, 22 * l, 4 * l * l, 13 * l, -3 * l * l, 54, 13 * l, 156, -22 * l, -13 * l, -3 * l * l,
      -22 * l, 4 * l * l;
  Mt *= eb.rhoA * l / 420;
  EXPECT_LT(relativeError(planarBlock(TimoshenkoElement(l, eb).calcConsistentMass(), Uy, Rz), Mt), 1e-13);

  const BeamProperties ray = shaftProperties(BeamTheory::Rayleigh);
  Eigen::Matrix4d Mr;  // rotary inertia, rhoI / (30 l)
  Mr << 36, 3 * l, -36, 3 * l, 3 * l, 4 * l * l, -3 * l, -l * l, -36, -3 * l, 36, -3 * l, 3 * l, -l * l, -3 * l,
      4 * l * l;
  Mr *= ray.rhoIz / (30 * l);
  EXPECT_LT(relativeError(planarBlock(TimoshenkoElement(l, ray).calcConsistentMass(), Uy, Rz), Mt + Mr), 1e-13);
  // Gyroscopic (Nelson & McVaugh 1976): G(beta-block, gamma-block) = rhoIp D Int N_G^T N_G,
  // D = diag(-1, 1, -1, 1), and Int N_G^T N_G ds = Mr / rhoI.
  const Matrix12 G = TimoshenkoElement(l, ray).calcGyroscopic();
  const int wb[4] = {Uz, Ry, 6 + Uz, 6 + Ry}, vg[4] = {Uy, Rz, 6 + Uy, 6 + Rz};
  const Eigen::Vector4d D(-1, 1, -1, 1);
  const Eigen::Matrix4d expected = ray.rhoIp * D.asDiagonal() * (Mr / ray.rhoIz);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      EXPECT_NEAR(G(wb[i], vg[j]), expected(i, j), 1e-12 * expected.cwiseAbs().maxCoeff());
      EXPECT_NEAR(G(vg[j], wb[i]), -expected(i, j), 1e-12 * expected.cwiseAbs().maxCoeff());
    }
}

TEST(TimoshenkoElement, TimoshenkoConsistentMassMatchesPrzemieniecki) {
  // Przemieniecki (1968), Eqs. 11.41-11.42 (also Yokoyama 1990): consistent mass of the
  // element with shear, translational part rhoA l/(1+phi)^2 [...] and rotary part
  // rhoI/(l (1+phi)^2) [...], dofs (v1, gamma1, v2, gamma2).
  for (double l : {0.01, 0.0635, 0.5}) {
    const BeamProperties p = shaftProperties();
    const double f = p.calcPhiXY(l), d = (1 + f) * (1 + f);
    const double m11 = 13.0 / 35 + 7 * f / 10 + f * f / 3, m12 = (11.0 / 210 + 11 * f / 120 + f * f / 24) * l;
    const double m13 = 9.0 / 70 + 3 * f / 10 + f * f / 6, m14 = -(13.0 / 420 + 3 * f / 40 + f * f / 24) * l;
    const double m22 = (1.0 / 105 + f / 60 + f * f / 120) * l * l;
    const double m24 = -(1.0 / 140 + f / 60 + f * f / 120) * l * l;
    Eigen::Matrix4d Mt;
    Mt << m11, m12, m13, m14, m12, m22, -m14, m24, m13, -m14, m11, -m12, m14, m24, -m12, m22;
    Mt *= p.rhoA * l / d;
    const double r12 = (1.0 / 10 - f / 2) * l, r22 = (2.0 / 15 + f / 6 + f * f / 3) * l * l;
    const double r24 = (-1.0 / 30 - f / 6 + f * f / 6) * l * l;
    Eigen::Matrix4d Mr;
    Mr << 6.0 / 5, r12, -6.0 / 5, r12, r12, r22, -r12, r24, -6.0 / 5, -r12, 6.0 / 5, -r12, r12, r24, -r12, r22;
    Mr *= p.rhoIz / (l * d);
    EXPECT_LT(relativeError(planarBlock(TimoshenkoElement(l, p).calcConsistentMass(), Uy, Rz), Mt + Mr), 1e-13)
        << "l = " << l << ", phi = " << f;
  }
}

TEST(TimoshenkoElement, StaticCantileverIsExactWithOneElement) {
  // Clamp node 1, load node 2: tip v = P L^3/(3EI) + P L/(kGA) exactly (static shape functions).
  for (double L : {0.05, 0.3, 2.0}) {
    const BeamProperties p = shaftProperties();
    const Matrix12 K = TimoshenkoElement(L, p).calcStiffness();
    const Eigen::Matrix<double, 6, 6> Kff = K.bottomRightCorner<6, 6>();
    const double P = 1000, T = 50;
    Eigen::Matrix<double, 6, 1> f;
    f << P, P, -P, T, 0, 0;  // axial, both lateral loads, torque
    const Eigen::Matrix<double, 6, 1> u = Kff.fullPivLu().solve(f);
    const double bend = P * L * L * L / (3 * p.EIz) + P * L / p.kGAy;
    EXPECT_NEAR(u(Uy), bend, 1e-10 * bend);
    EXPECT_NEAR(u(Uz), -bend, 1e-10 * bend);
    EXPECT_NEAR(u(Rz), P * L * L / (2 * p.EIz), 1e-10 * P * L * L / (2 * p.EIz));
    EXPECT_NEAR(u(Ry), P * L * L / (2 * p.EIy), 1e-10 * P * L * L / (2 * p.EIy));  // -P on w: beta = +
    EXPECT_NEAR(u(Ux), P * L / p.EA, 1e-10 * P * L / p.EA);
    EXPECT_NEAR(u(Rx), T * L / p.GJ, 1e-10 * T * L / p.GJ);
  }
}

TEST(TimoshenkoElement, StaticTipMomentIsExact) {
  // A tip moment gives pure bending: v = M L^2/(2EI), gamma = M L/EI, no shear.
  const double L = 0.4, Mz = 20;
  const BeamProperties p = shaftProperties();
  const Eigen::Matrix<double, 6, 6> Kff = TimoshenkoElement(L, p).calcStiffness().bottomRightCorner<6, 6>();
  Eigen::Matrix<double, 6, 1> f = Eigen::Matrix<double, 6, 1>::Zero();
  f(Rz) = Mz;
  const Eigen::Matrix<double, 6, 1> u = Kff.fullPivLu().solve(f);
  EXPECT_NEAR(u(Uy), Mz * L * L / (2 * p.EIz), 1e-10 * Mz * L * L / (2 * p.EIz));
  EXPECT_NEAR(u(Rz), Mz * L / p.EIz, 1e-10 * Mz * L / p.EIz);
}

TEST(TimoshenkoElement, MatrixProperties) {
  for (BeamTheory t : {BeamTheory::Timoshenko, BeamTheory::Rayleigh, BeamTheory::EulerBernoulli}) {
    const TimoshenkoElement e(0.0635, shaftProperties(t));
    const Matrix12 K = e.calcStiffness(), M = e.calcConsistentMass(), G = e.calcGyroscopic();
    EXPECT_LT((K - K.transpose()).norm(), 1e-14 * K.norm());
    EXPECT_LT((M - M.transpose()).norm(), 1e-14 * M.norm());
    EXPECT_LT((G + G.transpose()).norm(), 1e-14 * (G.norm() + 1e-300));
    // Consistent mass: positive definite for Timoshenko and Rayleigh; the Euler-Bernoulli
    // element has no rotary inertia but cubic translations still give a definite matrix.
    EXPECT_EQ(Eigen::LLT<Matrix12>(M).info(), Eigen::Success);
    // Stiffness: positive semi-definite with exactly six zero eigenvalues.
    Eigen::SelfAdjointEigenSolver<Matrix12> eig(K);
    const auto& lambda = eig.eigenvalues();
    for (int i = 0; i < 6; ++i) EXPECT_LT(std::abs(lambda(i)), 1e-9 * lambda(11));
    EXPECT_GT(lambda(6), 1e-6 * lambda(11));
  }
}

TEST(TimoshenkoElement, RigidBodyNullSpaceAndKineticEnergy) {
  const double l = 0.2;
  const BeamProperties p = shaftProperties();
  const TimoshenkoElement e(l, p);
  const Matrix12 K = e.calcStiffness(), M = e.calcConsistentMass();
  using V12 = Eigen::Matrix<double, 12, 1>;
  // Six rigid motions about node 1: translations, and small rotations theta with
  // u(P) = theta x r: about z, v = x theta; about y, w = -x theta; about x, alpha = theta.
  std::vector<V12> rigid(6, V12::Zero());
  for (int d = 0; d < 3; ++d) rigid[d](d) = rigid[d](6 + d) = 1;
  rigid[3](Rx) = rigid[3](6 + Rx) = 1;
  rigid[4](Ry) = rigid[4](6 + Ry) = 1;
  rigid[4](6 + Uz) = -l;
  rigid[5](Rz) = rigid[5](6 + Rz) = 1;
  rigid[5](6 + Uy) = l;
  for (const V12& r : rigid) EXPECT_LT((K * r).norm(), 1e-9 * K.norm());
  // Kinetic energies of rigid motions are exact: mass, and inertia about node 1.
  const double m = p.rhoA * l;
  EXPECT_NEAR(rigid[1].dot(M * rigid[1]), m, 1e-12 * m);
  EXPECT_NEAR(rigid[3].dot(M * rigid[3]), p.torsionalInertia * l, 1e-12 * p.torsionalInertia * l);
  const double Iz1 = p.rhoA * l * l * l / 3 + p.rhoIz * l;
  EXPECT_NEAR(rigid[5].dot(M * rigid[5]), Iz1, 1e-12 * Iz1);
  const double Iy1 = p.rhoA * l * l * l / 3 + p.rhoIy * l;
  EXPECT_NEAR(rigid[4].dot(M * rigid[4]), Iy1, 1e-12 * Iy1);
}

TEST(TimoshenkoElement, PaperDofOrders) {
  const TimoshenkoElement e(0.0635, shaftProperties());
  const Matrix12 K = e.calcStiffness();
  const MatrixXd Ks = selectElementDofs(K, kPaperShaftOrder);  // [V W B Gamma alpha] x 2
  ASSERT_EQ(Ks.rows(), 10);
  EXPECT_EQ(Ks(0, 5), K(Uy, 6 + Uy));                        // V_i with V_{i+1}
  EXPECT_EQ(Ks(3, 0), K(Rz, Uy));                            // Gamma_i with V_i
  EXPECT_EQ(Ks(4, 9), K(Rx, 6 + Rx));                        // alpha_i with alpha_{i+1}
  const MatrixXd Kr = selectElementDofs(K, kPaperRodOrder);  // [u v w beta gamma] x 2
  EXPECT_EQ(Kr(0, 5), K(Ux, 6 + Ux));
  EXPECT_EQ(Kr(3, 2), K(Ry, Uz));
}

TEST(TimoshenkoElement, RejectsBadLength) {
  EXPECT_THROW(TimoshenkoElement(0.0, shaftProperties()), std::invalid_argument);
  EXPECT_THROW(TimoshenkoElement(-0.1, shaftProperties()), std::invalid_argument);
}

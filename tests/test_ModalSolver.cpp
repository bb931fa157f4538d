// Modal solver on systems with closed-form answers: a damped oscillator, a
// two-mass chain, a spinning rigid disk on tilt springs, and a spinning simply
// supported Rayleigh shaft (gyroscopic forward and backward whirl).
#include <gtest/gtest.h>

#include <cmath>

#include "flexmech/element/BeamModel.h"
#include "flexmech/element/ModalSolver.h"
#include "flexmech_analytic/ExactBeam.h"
#include "published/Friswell591Model.h"

using namespace flexmech;

TEST(ModalSolver, DampedOscillator) {
  const double m = 2.0, k = 800.0, c = 8.0;
  MatrixXd M(1, 1), K(1, 1), C(1, 1);
  M << m;
  K << k;
  C << c;
  const auto modes = calcStateSpaceModes(M, C, K);
  ASSERT_EQ(modes.size(), 1u);
  const double wn = std::sqrt(k / m), zeta = c / (2 * std::sqrt(k * m));
  EXPECT_NEAR(modes[0].naturalFrequency, wn, 1e-12 * wn);
  EXPECT_NEAR(modes[0].dampingRatio, zeta, 1e-12);
  EXPECT_NEAR(modes[0].dampedFrequency, wn * std::sqrt(1 - zeta * zeta), 1e-12 * wn);
}

TEST(ModalSolver, OverdampedRootsAreReal) {
  MatrixXd M(1, 1), K(1, 1), C(1, 1);
  M << 1;
  K << 1;
  C << 4;  // zeta = 2: roots -2 +- sqrt(3)
  const auto modes = calcStateSpaceModes(M, C, K);
  ASSERT_EQ(modes.size(), 2u);
  EXPECT_EQ(modes[0].dampedFrequency, 0.0);
  EXPECT_NEAR(modes[0].eigenvalue.real(), -2 + std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(modes[1].eigenvalue.real(), -2 - std::sqrt(3.0), 1e-12);
}

TEST(ModalSolver, TwoMassChainUndamped) {
  // Ground - k - m - k - m: omega^2 = (3 -+ sqrt5)/2 k/m.
  const double m = 1.5, k = 600;
  MatrixXd M = MatrixXd::Identity(2, 2) * m, K(2, 2);
  K << 2 * k, -k, -k, k;
  const UndampedModes modes = calcUndampedModes(M, K);
  EXPECT_NEAR(modes.omega(0), std::sqrt((3 - std::sqrt(5.0)) / 2 * k / m), 1e-12);
  EXPECT_NEAR(modes.omega(1), std::sqrt((3 + std::sqrt(5.0)) / 2 * k / m), 1e-12);
  // M-orthonormal shapes.
  EXPECT_LT((modes.shapes.transpose() * M * modes.shapes - MatrixXd::Identity(2, 2)).norm(), 1e-12);
  const auto complexModes = calcStateSpaceModes(M, MatrixXd::Zero(2, 2), K);
  EXPECT_NEAR(complexModes[1].dampedFrequency, modes.omega(1), 1e-10);
}

TEST(ModalSolver, SpinningDiskTiltWhirl) {
  // A rigid disk held by tilt springs k_t: I_D theta.. +- I_P Omega theta. + k_t theta = 0 gives
  // I_D w^2 -+ I_P Omega w - k_t = 0: forward w_f = (I_P Omega + sqrt((I_P Omega)^2 + 4 I_D k_t)) / (2 I_D),
  // backward w_b = (-I_P Omega + sqrt(...)) / (2 I_D).
  const double Ip = 0.0018, Id = 0.0009, kt = 2.0e4, spin = 3000;
  MatrixXd M = MatrixXd::Zero(2, 2), G = MatrixXd::Zero(2, 2), K = MatrixXd::Identity(2, 2) * kt;
  M(0, 0) = M(1, 1) = Id;
  G(0, 1) = Ip;  // [Ry, Rz] as in RigidDisk::calcGyroscopic
  G(1, 0) = -Ip;
  const LateralPairs tilt{{0, 1}};
  const auto modes = calcStateSpaceModes(M, spin * G, K, tilt);
  ASSERT_EQ(modes.size(), 2u);
  const double root = std::sqrt(Ip * Ip * spin * spin + 4 * Id * kt);
  const double wb = (-Ip * spin + root) / (2 * Id), wf = (Ip * spin + root) / (2 * Id);
  EXPECT_NEAR(modes[0].dampedFrequency, wb, 1e-9 * wb);
  EXPECT_NEAR(modes[1].dampedFrequency, wf, 1e-9 * wf);
  EXPECT_EQ(modes[0].whirl, Whirl::Backward);
  EXPECT_EQ(modes[1].whirl, Whirl::Forward);
  // Reversing the spin swaps the senses, not the frequencies.
  const auto reversed = calcStateSpaceModes(M, -spin * G, K, tilt);
  EXPECT_EQ(reversed[1].whirl, Whirl::Backward);
  EXPECT_NEAR(reversed[1].dampedFrequency, wf, 1e-9 * wf);
}

TEST(ModalSolver, MasslessCoordinatesAreCondensed) {
  // Ground - k1 - m - k2 - (massless point) - k3 - ground: the massless point is a
  // series spring, omega^2 = (k1 + k2 k3 / (k2 + k3)) / m.
  const double m = 3.0, k1 = 100, k2 = 200, k3 = 600;
  MatrixXd M = MatrixXd::Zero(2, 2), K(2, 2);
  M(0, 0) = m;
  K << k1 + k2, -k2, -k2, k2 + k3;
  const double exact = std::sqrt((k1 + k2 * k3 / (k2 + k3)) / m);
  const UndampedModes modes = calcUndampedModes(M, K);
  ASSERT_EQ(modes.omega.size(), 1);
  EXPECT_NEAR(modes.omega(0), exact, 1e-12 * exact);
  EXPECT_NEAR(modes.shapes(1, 0) / modes.shapes(0, 0), k2 / (k2 + k3), 1e-12);  // static relation
  EXPECT_NEAR(calcStateSpaceModes(M, MatrixXd::Zero(2, 2), K)[0].dampedFrequency, exact, 1e-12 * exact);
}

TEST(ModalSolver, RejectsMassWithoutStiffnessOrDefiniteness) {
  MatrixXd M = MatrixXd::Zero(2, 2), K = MatrixXd::Zero(2, 2);
  M(0, 0) = 1;
  K(0, 0) = 1;  // the massless coordinate has no stiffness either
  EXPECT_THROW(calcUndampedModes(M, K), std::runtime_error);
  MatrixXd Msing(2, 2);
  Msing << 1, 1, 1, 1;  // singular but no zero row: not a massless coordinate
  EXPECT_THROW(calcUndampedModes(Msing, MatrixXd::Identity(2, 2)), std::runtime_error);
  EXPECT_THROW(calcStateSpaceModes(Msing, MatrixXd::Zero(2, 2), MatrixXd::Identity(2, 2)), std::runtime_error);
}

TEST(ModalSolver, SpinningSimplySupportedShaftWhirl) {
  // Rayleigh shaft (rotary and gyroscopic inertia, no shear), L/r = 10 so that the
  // gyroscopic split is large; analytic whirl from
  // (rhoA + rhoId k^2) w^2 -/+ rhoIp Omega k^2 w - EI k^4 = 0, k = n pi / L.
  const Material m = Material::fromModuli(207e9, 79.5e9, 7800);
  const double r = 0.0185, L = 10 * r;
  const BeamProperties p = BeamProperties::from(m, CrossSection::solidCircle(r), BeamTheory::Rayleigh);
  const int n = 24;
  BeamModel model = BeamModel::uniform(L, n, p);
  model.setCarriedDofs({Uy, Uz, Ry, Rz});
  model.fix(0, {Uy, Uz});
  model.fix(n, {Uy, Uz});
  const SystemMatrices s = model.assemble(MassRepresentation::Consistent);
  const double w1 = analytic::calcRayleighShaftWhirl(L, p.EIz, p.rhoA, p.rhoIz, p.rhoIp, 0.0, 1).forward;
  for (double spin : {0.0, 0.5 * w1, 2.0 * w1}) {
    const auto modes = calcSpinningModes(s, spin);
    std::vector<double> forward, backward;
    for (const ComplexMode& mode : modes) {
      EXPECT_NEAR(mode.dampingRatio, 0.0, 1e-9);
      if (mode.whirl == Whirl::Forward) forward.push_back(mode.dampedFrequency);
      if (mode.whirl == Whirl::Backward) backward.push_back(mode.dampedFrequency);
    }
    for (int mode = 1; mode <= 2; ++mode) {
      const analytic::WhirlPair exact =
          analytic::calcRayleighShaftWhirl(L, p.EIz, p.rhoA, p.rhoIz, p.rhoIp, spin, mode);
      if (spin == 0.0) {
        // No spin: each frequency is double and no whirl sense is defined; compare the pairs.
        EXPECT_NEAR(modes[2 * mode - 2].dampedFrequency / exact.forward, 1.0, 1e-5);
        EXPECT_NEAR(modes[2 * mode - 1].dampedFrequency / exact.forward, 1.0, 1e-5);
        continue;
      }
      ASSERT_GE(forward.size(), 2u);
      ASSERT_GE(backward.size(), 2u);
      EXPECT_NEAR(forward[mode - 1] / exact.forward, 1.0, 1e-5) << "spin " << spin << " mode " << mode;
      EXPECT_NEAR(backward[mode - 1] / exact.backward, 1.0, 1e-5) << "spin " << spin << " mode " << mode;
    }
  }
}

TEST(ModalSolver, PublishedBenchmarkFriswellExample591) {
  // The element layer with the benchmark's own discretization (6 consistent-mass
  // Timoshenko elements, Cowper's shear factor) against the published frequencies at
  // 0 and 4000 rev/min, with forward/backward labels rising/falling with speed.
  using B = published::Friswell591;
  const SystemMatrices s = published::assembleFriswell591();
  const auto still = calcSpinningModes(s, 0.0);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(still[2 * k].dampedFrequency / B::at0rpm[k], 1.0, 1e-6) << "0 rpm mode " << k + 1;
    EXPECT_NEAR(still[2 * k + 1].dampedFrequency / B::at0rpm[k], 1.0, 1e-6) << "0 rpm mode " << k + 1;
  }
  const auto spinning = calcSpinningModes(s, B::speed4000rpm);
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(spinning[k].dampedFrequency / B::at4000rpm[k], 1.0, 1e-6) << "4000 rpm mode " << k + 1;
    EXPECT_EQ(spinning[k].whirl, k % 2 == 0 ? Whirl::Backward : Whirl::Forward) << "4000 rpm mode " << k + 1;
  }
}

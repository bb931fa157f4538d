// Reaction forces of the quick-return mechanism (QuickReturnMechanism.h: joint on the
// rod, pin A on the rod) against the rod's linear momentum balance,
//     sum_i m_i a_Gi = F_A + F_joint      (no gravity in these scenes),
// the left side from Simbody's kinematics of every rod body (the root at A and the
// node bodies), the right side from the mobilizer reaction and the constraint's
// multipliers: independent computations. The rod's elastic and damping forces are
// mobility forces between its own bodies (the nodes are children of the root), so
// they cancel in the sum.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>

#include "flexmech/machines/QuickReturnMechanism.h"
#include "flexmech/scene/SceneModel.h"
#include "support/MechanismRig.h"
#include "paper/PaperQuickReturn.h"

namespace fm = flexmech;

namespace {

struct Balance {
  double worstError = 0;   ///< max |m a_G - F_A - F_J| over the samples [N]
  double peakForce = 0;    ///< max |F_A| + |F_J| [N]
  double peakInertia = 0;  ///< max |sum m a_G| [N]
};

SimTK::Vec3 rodMomentumRate(const fm::FlexibleRod& rod, const SimTK::State& s) {
  SimTK::Vec3 p(0);
  for (int i = 0; i < rod.getNumNodes(); ++i) {
    const SimTK::MobilizedBody& b = rod.getNodeBody(i);
    const SimTK::MassProperties& mp = b.getBodyMassProperties(s);
    p += mp.getMass() * b.findStationAccelerationInGround(s, mp.getMassCenter());
  }
  return p;
}

using flexmech::validation::integrateWithSamples;

Balance checkBalance(const SimTK::MultibodySystem& system, const SimTK::State& initial,
                     const fm::QuickReturnMechanism& mech, double tEnd, int samples) {
  Balance b;
  integrateWithSamples(system, initial, 1e-7, tEnd, samples, [&](const SimTK::State& s) {
    const SimTK::Vec3 FA = mech.calcPivotForceOnRod(s), FJ = mech.calcJointForceOnRod(s);
    const SimTK::Vec3 ma = rodMomentumRate(mech.getRod(), s);
    b.worstError = std::max(b.worstError, (ma - FA - FJ).norm());
    b.peakForce = std::max(b.peakForce, FA.norm() + FJ.norm());
    b.peakInertia = std::max(b.peakInertia, ma.norm());
  });
  return b;
}

// The balance holds to rounding, with forces and inertia loads that are not small.
void expectBalance(const char* name, const Balance& b, double minForce) {
  std::printf("%s: max |m a_G - F_A - F_J| %.3e N, max |F_A| + |F_J| %.3e N, max |m a_G| %.3e N\n", name, b.worstError,
              b.peakForce, b.peakInertia);
  EXPECT_GT(b.peakForce, minForce);
  EXPECT_GT(b.peakInertia, 0.1 * minForce);
  EXPECT_LT(b.worstError, 1e-8 * b.peakForce);
}

using Uncoupled = flexmech::validation::UncoupledMechanismRig;

}  // namespace

TEST(MechanismReactions, RodMomentumBalanceUncoupled) {
  // l_c = 0.1 l_g: the rod swings +-6 deg and the joint pushes hard.
  fm::QuickReturnOptions o = fm::paper::quickReturnOptions();
  o.crankLength = 0.1 * o.pivotDistance;
  o.rod = fm::paper::rodDescription(4);
  const Uncoupled u(o);
  expectBalance("uncoupled", checkBalance(u.system, u.state, *u.mech, 0.25 * 2 * M_PI / o.crankSpeed, 20), 10.0);
}

TEST(MechanismReactions, RodMomentumBalanceCoupledScene) {
  // The paper's coupled scene: the joint's pin (the crank on station 11) moves with the
  // rotor's deflection.
  const fm::scene::SceneModel scene(fm::scene::SceneDocument::load(FLEXMECH_EXAMPLE_SCENES_DIR "/paper_coupled.toml"));
  expectBalance("coupled", checkBalance(scene.getSystem(), scene.getInitialState(), scene.getMechanism(), 0.004, 8),
                1.0);
}

TEST(MechanismReactions, PinForceMatchesRigidRodDynamics) {
  // A 100 times stiffer rod (l_c = 0.1 l_g) follows the exact kinematics of
  // QuickReturnGeometry: theta, theta' = phi' omega, theta'' = phi'' omega^2. Rigid rod
  // of mass m, centre G at L/2: m a_G = m (L/2) (theta'' y_F - theta'^2 x_F); the
  // frictionless joint pushes along y_F with s f = I_A theta'' (I_A = m L^2/3 + rho I_z L);
  // so F_A = m a_G - f y_F, computed here without Simbody. The stiff rod's small elastic
  // vibration rides on the measured force: least-squares gain and residual over half a revolution.
  fm::QuickReturnOptions o = fm::paper::quickReturnOptions();
  o.crankLength = 0.1 * o.pivotDistance;
  o.rod = fm::paper::rodDescription(2);
  for (fm::BeamProperties& p : o.rod.elements)
    for (double* k : {&p.EA, &p.EIy, &p.EIz, &p.kGAy, &p.kGAz}) *k *= 100;
  const Uncoupled u(o);
  const fm::BeamProperties& bp = o.rod.elements[0];
  const double L = 1.0, m = bp.rhoA * L, IA = m * L * L / 3 + bp.rhoIz * L, w = o.crankSpeed;
  // Along the rod (x_F: centripetal) and across it (y_F: the rod's and the joint's
  // share of I_A theta''), each with its own gain.
  double dot[2] = {0, 0}, predicted2[2] = {0, 0}, residual2[2] = {0, 0}, peak[2] = {0, 0};
  const int samples = 200;
  integrateWithSamples(u.system, u.state, 1e-6, M_PI / w, samples, [&](const SimTK::State& s) {
    const fm::QuickReturnKinematics q = u.mech->getGeometry().calc(u.mech->calcCrankAngle(s));
    const double th = q.angle, thDot = q.dAngle * w, thDDot = q.ddAngle * w * w;
    const SimTK::Vec3 xF(0, std::sin(th), -std::cos(th)), yF(0, std::cos(th), std::sin(th));
    const double predicted[2] = {-m * (L / 2) * thDot * thDot, m * (L / 2) * thDDot - IA * thDDot / q.station};
    const SimTK::Vec3 meas = u.mech->calcPivotForceOnRod(s);
    const double measured[2] = {~meas * xF, ~meas * yF};
    for (int c = 0; c < 2; ++c) {
      dot[c] += measured[c] * predicted[c];
      predicted2[c] += predicted[c] * predicted[c];
      residual2[c] += (measured[c] - predicted[c]) * (measured[c] - predicted[c]);
      peak[c] = std::max(peak[c], std::abs(predicted[c]));
    }
  });
  for (int c = 0; c < 2; ++c) {
    const double gain = dot[c] / predicted2[c], rms = std::sqrt(residual2[c] / predicted2[c]);
    std::printf(
        "pin force %s the rod: peak predicted %.3e N, least-squares gain measured/predicted %.5f, "
        "rms(measured - predicted) / rms(predicted) %.4f\n",
        c == 0 ? "along" : "across", peak[c], gain, rms);
    EXPECT_GT(peak[c], 10.0);
    EXPECT_NEAR(gain, 1.0, 0.02);
    // Along the rod the stiff rod's vibration hardly shows (measured: 0.7 % rms);
    // across it the first bending mode rides on the force at about the force's own
    // size, so only the gain is checked there.
    if (c == 0) {
      EXPECT_LT(rms, 0.03);
    }
  }
}

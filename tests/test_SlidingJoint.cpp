// SlidingJoint: the velocity and acceleration errors are the exact time derivatives of
// the position errors (finite differences along an arbitrary trajectory on which the
// joint station crosses a node), and Simbody's projection holds the residual at the
// constraint tolerance over 10 revolutions with l_c = 0.1 l_g, the station crossing a
// node twice per revolution and staying continuous.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "flexmech/element/BeamModel.h"
#include "flexmech/mechanism/QuickReturnMechanism.h"
#include "support/MechanismRig.h"

namespace fm = flexmech;

namespace {

// The rig realized to Position only, as these tests need.
struct Scene : flexmech::validation::UncoupledMechanismRig {
  explicit Scene(const fm::QuickReturnOptions& o) : UncoupledMechanismRig(o, SimTK::Stage::Position) {}
};

fm::QuickReturnOptions longCrank(int elements, double smoothing, double crankRatio = 0.1) {
  fm::QuickReturnOptions o;
  o.crankLength = crankRatio * o.pivotDistance;
  o.rod = fm::RodDescription::paper(elements);
  // A node exactly at l_g: the joint crosses it twice per revolution.
  o.rod.stations = fm::BeamModel::calcMeshStations(1.0, elements, {o.pivotDistance});
  o.smoothing = smoothing;
  return o;
}

}  // namespace

TEST(SlidingJoint, ErrorsAreExactTimeDerivativesAcrossNodes) {
  for (double smoothing : {0.25, 0.0}) {
    Scene sc(longCrank(4, smoothing));
    const SimTK::State& s0 = sc.state;
    const int nq = s0.getNQ(), mp = 3;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> r(-1, 1);
    SimTK::Vector q0 = s0.getQ(), qd(nq), qdd(nq);
    for (int i = 0; i < nq; ++i) {
      q0[i] += 1e-4 * r(rng);
      qd[i] = 1e-1 * r(rng);
      qdd[i] = 10 * r(rng);
    }
    // Crank coordinate (first mobilizer created) turns fast: the station sweeps l_g.
    qd[0] = 100;
    const double nodeX = sc.mech->getOptions().pivotDistance;
    auto at = [&](double t, SimTK::State& s) {
      s.updQ() = q0 + t * qd + 0.5 * t * t * qdd;
      s.updU() = qd + t * qdd;
      sc.system.realize(s, SimTK::Stage::Velocity);
    };
    SimTK::State s = s0;
    const double h = 1e-5;
    double worstV = 0, worstA = 0, sMin = 1, sMax = 0;
    int tested = 0;
    for (int k = 1; k < 200; ++k) {
      const double t = k * 5e-5;
      at(t, s);
      const double st = sc.mech->calcJointState(s).station;
      sMin = std::min(sMin, st);
      sMax = std::max(sMax, st);
      if (smoothing == 0 && std::abs(st - nodeX) < 2e-3) continue;  // C0 kink: FD undefined
      SimTK::Vector pverr(mp), paerr;
      for (int i = 0; i < mp; ++i) pverr[i] = s.getUErr()[i];
      sc.matter.calcConstraintAccelerationErrors(s, qdd, paerr);
      // Fourth-order central differences.
      SimTK::State sp = s0, sm = s0, sp2 = s0, sm2 = s0;
      at(t + h, sp);
      at(t - h, sm);
      at(t + 2 * h, sp2);
      at(t - 2 * h, sm2);
      for (int i = 0; i < mp; ++i) {
        const double dp = (8 * (sp.getQErr()[i] - sm.getQErr()[i]) - (sp2.getQErr()[i] - sm2.getQErr()[i])) / (12 * h);
        const double dv = (8 * (sp.getUErr()[i] - sm.getUErr()[i]) - (sp2.getUErr()[i] - sm2.getUErr()[i])) / (12 * h);
        worstV = std::max(worstV, std::abs(dp - pverr[i]) / (1e-3 + std::abs(pverr[i])));
        worstA = std::max(worstA, std::abs(dv - paerr[i]) / (1 + std::abs(paerr[i])));
      }
      ++tested;
    }
    std::printf("smoothing %.2f: %d samples, station %.4f..%.4f, worst rel. error of pverr %.2e, paerr %.2e\n",
                smoothing, tested, sMin, sMax, worstV, worstA);
    EXPECT_LT(sMin, nodeX);
    EXPECT_GT(sMax, nodeX);
    EXPECT_GT(tested, 150);
    EXPECT_LT(worstV, 1e-6);
    EXPECT_LT(worstA, 1e-5);
  }
}

namespace {
struct RunResult {
  double worstResidual = 0, worstJump = 0, rateMax = 0, dt = 0;
  int crossings = 0, steps = 0, failures = 0, projections = 0;
  int failuresNear = 0, samplesNear = 0, samples = 0;
};
RunResult run(int elements, double smoothing, double revolutions, double tol, double crankRatio = 0.1) {
  Scene sc(longCrank(elements, smoothing, crankRatio));
  SimTK::RungeKuttaMersonIntegrator integ(sc.system);
  integ.setAccuracy(1e-5);
  integ.setConstraintTolerance(tol);
  SimTK::TimeStepper ts(sc.system, integ);
  ts.initialize(sc.state);
  const double omega = sc.mech->getOptions().crankSpeed, T = revolutions * 2 * M_PI / omega;
  RunResult r;
  r.samples = static_cast<int>(400 * revolutions);
  r.dt = T / r.samples;
  const double lg = sc.mech->getOptions().pivotDistance;
  double prev = sc.mech->calcJointState(integ.getState()).station;
  int failuresBefore = 0;
  for (int k = 1; k <= r.samples; ++k) {
    ts.stepTo(k * r.dt);
    const SimTK::State& s = integ.getState();
    sc.system.realize(s, SimTK::Stage::Velocity);
    const fm::SlidingJointState j = sc.mech->calcJointState(s);
    r.worstResidual = std::max(r.worstResidual, sc.mech->calcResidual(s));
    r.worstJump = std::max(r.worstJump, std::abs(j.station - prev));
    r.rateMax = std::max(r.rateMax, std::abs(j.stationRate));
    if ((prev - lg) * (j.station - lg) < 0) ++r.crossings;
    // Error-test failures in this sample interval, attributed to the node when the
    // station is within 5 mm of it (about 1 ms of travel at the crossing speed).
    const int f = integ.getNumErrorTestFailures();
    if (std::abs(j.station - lg) < 5e-3 || std::abs(prev - lg) < 5e-3) {
      r.failuresNear += f - failuresBefore;
      ++r.samplesNear;
    }
    failuresBefore = f;
    prev = j.station;
  }
  r.steps = integ.getNumStepsTaken();
  r.failures = integ.getNumErrorTestFailures();
  r.projections = integ.getNumProjections();
  std::printf("l_c = %.2f l_g, %d elements, smoothing %.2f, %.0f rev: max residual %.2e (tol %.0e), %d node crossings, max station "
              "step %.2e m (sdot bound %.2e), steps %d, error-test failures %d (%.2f per sample near the node, %.2f "
              "away), projections %d\n",
              crankRatio, elements, smoothing, revolutions, r.worstResidual, tol, r.crossings, r.worstJump, r.rateMax * r.dt,
              r.steps, r.failures, double(r.failuresNear) / std::max(1, r.samplesNear),
              double(r.failures - r.failuresNear) / std::max(1, r.samples - r.samplesNear), r.projections);
  return r;
}
}  // namespace

TEST(SlidingJoint, ResidualHeldOverTenRevolutionsWhileCrossingNodes) {
  const double tol = 1e-8;
  const RunResult r = run(2, 0.25, 10, tol);
  EXPECT_LE(r.worstResidual, tol);
  EXPECT_EQ(r.crossings, 20);
  EXPECT_LE(r.worstJump, 1.05 * r.rateMax * r.dt);  // continuous: no jump beyond what sdot allows
  // The paper's short crank: the station stays near l_g (crossing the node there).
  const RunResult p = run(2, 0.25, 10, tol, 0.01);
  EXPECT_LE(p.worstResidual, tol);
  EXPECT_LE(p.worstJump, 1.05 * p.rateMax * p.dt);
}

TEST(SlidingJoint, NodeCrossingCostIsSmall) {
  // Measured: the error-test failure rate while the station is near the node,
  // against the rate elsewhere, with and without the smoothing (4 elements, 1 rev).
  const RunResult smooth = run(4, 0.25, 1, 1e-8), plain = run(4, 0.0, 1, 1e-8);
  const double nearSmooth = double(smooth.failuresNear) / smooth.samplesNear;
  const double awaySmooth = double(smooth.failures - smooth.failuresNear) / (smooth.samples - smooth.samplesNear);
  EXPECT_LE(smooth.worstResidual, 1e-8);
  EXPECT_LE(plain.worstResidual, 1e-8);
  EXPECT_LT(nearSmooth, 2 * awaySmooth + 0.5);
}

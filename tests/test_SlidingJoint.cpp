// SlidingJoint: the velocity and acceleration errors are the exact time derivatives of
// the position errors (finite differences along an arbitrary trajectory on which the
// joint station crosses a node), and Simbody's projection holds the residual at the
// constraint tolerance over 10 revolutions with l_c = 0.1 l_g, the station crossing a
// node twice per revolution and staying continuous.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

#include "flexmech/element/BeamModel.h"
#include "flexmech/machines/QuickReturnMechanism.h"
#include "flexmech/forces/Bearing.h"
#include "flexmech/element/CrossSection.h"
#include "flexmech/element/Material.h"
#include "support/MechanismRig.h"
#include "paper/PaperQuickReturn.h"

namespace fm = flexmech;

namespace {

// The rig realized to Position only, as these tests need.
struct Scene : flexmech::validation::UncoupledMechanismRig {
  explicit Scene(const fm::QuickReturnOptions& o) : UncoupledMechanismRig(o, SimTK::Stage::Position) {}
};

fm::QuickReturnOptions longCrank(int elements, double smoothing, double crankRatio = 0.1) {
  fm::QuickReturnOptions o = fm::paper::quickReturnOptions();
  o.crankLength = crankRatio * o.pivotDistance;
  o.rod = fm::paper::rodDescription(elements);
  // A node exactly at l_g: the joint crosses it twice per revolution.
  o.rod.stations = fm::BeamModel::calcMeshStations(1.0, elements, {o.pivotDistance});
  o.smoothing = smoothing;
  return o;
}

}  // namespace

namespace {
struct DerivativeCheck {
  double worstV = 0, worstA = 0, worstG = 0, sMin = 1, sMax = 0;
  int tested = 0;
};
// Along an arbitrary trajectory q(t) = q0 + t qd + t^2/2 qdd (the first
// coordinate turning at 100 rad/s: the station sweeps the rod), the velocity and
// acceleration errors against fourth-order central differences of the position
// and velocity errors, and the constraint forces against the velocity errors
// (G from calcG, G^T from calcGTranspose: they must be transposes). `skipNear`: stations
// within 2 mm of it are skipped (a C0 kink where differences are undefined);
// `step`: the differences' time step.
DerivativeCheck checkDerivatives(const SimTK::MultibodySystem& system, const SimTK::SimbodyMatterSubsystem& matter,
                                 const fm::QuickReturnMechanism& mech, const SimTK::State& s0, int mp,
                                 double skipNear = -1, double step = 1e-5) {
  const int nq = s0.getNQ();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> r(-1, 1);
  SimTK::Vector q0 = s0.getQ(), qd(nq), qdd(nq);
  for (int i = 0; i < nq; ++i) {
    q0[i] += 1e-4 * r(rng);
    qd[i] = 1e-1 * r(rng);
    qdd[i] = 10 * r(rng);
  }
  qd[0] = 100;
  auto at = [&](double t, SimTK::State& s) {
    s.updQ() = q0 + t * qd + 0.5 * t * t * qdd;
    s.updU() = qd + t * qdd;
    system.realize(s, SimTK::Stage::Velocity);
  };
  DerivativeCheck c;
  SimTK::State s = s0;
  const double h = step;
  for (int k = 1; k < 200; ++k) {
    const double t = k * 5e-5;
    at(t, s);
    const double st = mech.calcJointState(s).station;
    c.sMin = std::min(c.sMin, st);
    c.sMax = std::max(c.sMax, st);
    if (skipNear > 0 && std::abs(st - skipNear) < 2e-3) continue;
    SimTK::Vector pverr(mp), paerr;
    for (int i = 0; i < mp; ++i) pverr[i] = s.getUErr()[i];
    matter.calcConstraintAccelerationErrors(s, qdd, paerr);
    SimTK::State sp = s0, sm = s0, sp2 = s0, sm2 = s0;
    at(t + h, sp);
    at(t - h, sm);
    at(t + 2 * h, sp2);
    at(t - 2 * h, sm2);
    for (int i = 0; i < mp; ++i) {
      const double dp = (8 * (sp.getQErr()[i] - sm.getQErr()[i]) - (sp2.getQErr()[i] - sm2.getQErr()[i])) / (12 * h);
      const double dv = (8 * (sp.getUErr()[i] - sm.getUErr()[i]) - (sp2.getUErr()[i] - sm2.getUErr()[i])) / (12 * h);
      c.worstV = std::max(c.worstV, std::abs(dp - pverr[i]) / (1e-3 + std::abs(pverr[i])));
      c.worstA = std::max(c.worstA, std::abs(dv - paerr[i]) / (1 + std::abs(paerr[i])));
    }
    if (k % 40 == 0) {
      SimTK::Matrix G, Gt;
      matter.calcG(s, G);
      matter.calcGTranspose(s, Gt);
      double scale = 0, diff = 0;
      for (int i = 0; i < G.nrow(); ++i)
        for (int j = 0; j < G.ncol(); ++j) {
          scale = std::max(scale, std::abs(G(i, j)));
          diff = std::max(diff, std::abs(G(i, j) - Gt(j, i)));
        }
      c.worstG = std::max(c.worstG, diff / scale);
    }
    ++c.tested;
  }
  return c;
}
}  // namespace

TEST(SlidingJoint, ErrorsAreExactTimeDerivativesAcrossNodes) {
  for (double smoothing : {0.25, 0.0}) {
    Scene sc(longCrank(4, smoothing));
    const double nodeX = sc.mech->getOptions().pivotDistance;
    const DerivativeCheck c =
        checkDerivatives(sc.system, sc.matter, *sc.mech, sc.state, 3, smoothing == 0 ? nodeX : -1);
    std::printf("smoothing %.2f: %d samples, station %.4f..%.4f, worst rel. error of pverr %.2e, paerr %.2e, G %.1e\n",
                smoothing, c.tested, c.sMin, c.sMax, c.worstV, c.worstA, c.worstG);
    EXPECT_LT(c.sMin, nodeX);
    EXPECT_GT(c.sMax, nodeX);
    EXPECT_GT(c.tested, 150);
    EXPECT_LT(c.worstV, 1e-6);
    EXPECT_LT(c.worstA, 1e-5);
    EXPECT_LT(c.worstG, 1e-12);
  }
}

// Issue 13: the same exactness on a modal rod (rocker plus carriers: the node
// values are combinations of modal coordinates) ...
TEST(SlidingJoint, ErrorsAreExactOnAModalRod) {
  fm::QuickReturnOptions o = longCrank(6, 0.25);
  o.rod.representation = fm::BeamRepresentation::Modal;
  o.rod.modal.modes = 6;
  Scene sc(o);
  // A shorter step than for the node rod: on the 40-element basis mesh the
  // smoothing windows are 6 mm wide and the static-correction shapes bend
  // sharply at l_g, so the fields' high derivatives are large. The truncation
  // error falls as h^4 (paerr 1.4e-2, 1.1e-4, 1.7e-10 at h = 1e-5, 3e-6, 1e-6 s
  // here): the analytic derivatives are exact.
  const DerivativeCheck c = checkDerivatives(sc.system, sc.matter, *sc.mech, sc.state, 3, -1, 1e-6);
  std::printf("modal rod: %d samples, station %.4f..%.4f, pverr %.2e, paerr %.2e, G %.1e\n", c.tested, c.sMin, c.sMax,
              c.worstV, c.worstA, c.worstG);
  EXPECT_GT(c.sMax - c.sMin, 0.05);
  EXPECT_GT(c.tested, 150);
  EXPECT_LT(c.worstV, 1e-6);
  EXPECT_LT(c.worstA, 1e-5);
  EXPECT_LT(c.worstG, 1e-12);
}

// ... and with the pin on a modal shaft's station (no body there: the pin's
// motion from the station's dofs, its forces on the shaft's modal coordinates).
TEST(SlidingJoint, ErrorsAreExactWithThePinOnAModalShaftStation) {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  fm::ShaftDescription d =
      fm::ShaftDescription::uniform(0.3, 6,
                                    fm::BeamProperties::from(fm::Material::fromModuli(207e9, 79.5e9, 7800),
                                                             fm::CrossSection::solidCircle(0.0185, 0.3)),
                                    "shaft");
  d.representation = fm::BeamRepresentation::Modal;
  d.modal.cutoff = 2 * M_PI * 3000;
  d.modalInterfaceNodes = {0, 5, 6};
  d.modalMomentNodes = {6};
  fm::FlexibleShaft shaft(matter, forces, d);
  for (int node : {0, 5}) fm::Bearing::isotropic(forces, shaft, node, 1e6, 0);
  fm::QuickReturnOptions o = longCrank(6, 0.25);
  o.rod.representation = fm::BeamRepresentation::Modal;
  o.rod.modal.modes = 4;
  const SimTK::Rotation R_BC(SimTK::Mat33(0, 0, 1, 1, 0, 0, 0, 1, 0), true);
  fm::QuickReturnMechanism mech(matter, forces, shaft, 6, R_BC, o, SimTK::Transform(SimTK::Vec3(0.3, 0, 0)));
  SimTK::State s = system.realizeTopology();
  shaft.setSpinRate(s, 100);
  system.realize(s, SimTK::Stage::Position);
  mech.initialize(s);
  system.realize(s, SimTK::Stage::Position);
  // The reference spin is the first coordinate: it turns the crank at 100 rad/s.
  ASSERT_EQ(int(shaft.getReferenceBody().getFirstQIndex(s)), 0);
  const DerivativeCheck c = checkDerivatives(system, matter, mech, s, 3, -1, 1e-6);  // step: as for the modal rod
  std::printf("pin on a modal station: %d samples, station %.4f..%.4f, pverr %.2e, paerr %.2e, G %.1e\n", c.tested,
              c.sMin, c.sMax, c.worstV, c.worstA, c.worstG);
  EXPECT_GT(c.sMax - c.sMin, 0.03);
  EXPECT_GT(c.tested, 150);
  EXPECT_LT(c.worstV, 1e-6);
  EXPECT_LT(c.worstA, 1e-5);
  EXPECT_LT(c.worstG, 1e-12);
}

// Issue 14: the joint keeps what it shares within a stage in the State's cache,
// not in the constraint: two States of one system stepped alternately give
// bit-identical results to each stepped alone.
TEST(SlidingJoint, TwoStatesSteppedAlternatelyEqualEachAlone) {
  fm::QuickReturnOptions o = longCrank(4, 0.25);
  Scene sc(o);
  SimTK::State a = sc.state, b = sc.state;
  b.updQ()[0] += 0.3;  // another crank angle
  sc.system.realize(b, SimTK::Stage::Position);
  sc.mech->initialize(b);
  auto stepper = [&](const SimTK::State& s0) {
    auto integ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(sc.system);
    integ->setAccuracy(1e-6);
    integ->setConstraintTolerance(1e-9);
    auto ts = std::make_unique<SimTK::TimeStepper>(sc.system, *integ);
    ts->initialize(s0);
    return std::pair{std::move(integ), std::move(ts)};
  };
  auto alone = [&](const SimTK::State& s0) {
    auto [integ, ts] = stepper(s0);
    for (int k = 1; k <= 20; ++k) ts->stepTo(1e-4 * k);
    return ts->getState().getQ();
  };
  const SimTK::Vector qa = alone(a), qb = alone(b);
  auto [ia, ta] = stepper(a);
  auto [ib, tb] = stepper(b);
  for (int k = 1; k <= 20; ++k) {
    ta->stepTo(1e-4 * k);
    tb->stepTo(1e-4 * k);
  }
  for (int i = 0; i < qa.size(); ++i) {
    EXPECT_EQ(ta->getState().getQ()[i], qa[i]) << i;
    EXPECT_EQ(tb->getState().getQ()[i], qb[i]) << i;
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
  std::printf(
      "l_c = %.2f l_g, %d elements, smoothing %.2f, %.0f rev: max residual %.2e (tol %.0e), %d node crossings, max "
      "station "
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

TEST(SlidingJoint, StationSolveThatDoesNotConvergeIsAnError) {
  // Issue 14: the joint's Newton solve for the station s with s + u(s) = X must not
  // be used when it has not converged. NaN axial displacements of the rod (its
  // rotations finite, so Simbody's own checks pass) make it run out of iterations:
  // realizing the state throws naming the joint, the pin's position and the last
  // station, never returning a station. (In a run the runner turns this into a
  // failure keeping its rows: test_GeneralizedAlphaStepper,
  // StiffNodeRodRunsTenTimesAboveTheExplicitLimit, where RK4 above its stability
  // limit blows the rod up and the joint reports it.)
  fm::QuickReturnOptions o = fm::paper::quickReturnOptions(6);
  Scene sc(o);
  SimTK::State bad = sc.state;
  for (int n = 1; n < sc.mech->getRod().getNumNodes(); ++n)
    sc.mech->getRod().setNodeDisplacement(bad, n, fm::Ux, SimTK::NaN);
  try {
    sc.system.realize(bad, SimTK::Stage::Acceleration);
    ADD_FAILURE() << "NaN coordinates accepted";
  } catch (const std::exception& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("sliding joint: the station where the pin meets the rod did not converge (pin at x = "),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("last station"), std::string::npos) << what;
  }
  // The same state with finite displacements realizes (the check is not the error).
  SimTK::State good = sc.state;
  for (int n = 1; n < sc.mech->getRod().getNumNodes(); ++n)
    sc.mech->getRod().setNodeDisplacement(good, n, fm::Ux, 1e-5);
  EXPECT_NO_THROW(sc.system.realize(good, SimTK::Stage::Acceleration));
}

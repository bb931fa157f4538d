// The quick-return mechanism assembled from Crank, FlexibleRod and SlidingJoint
// (uncoupled scene): rigid limit, rod modes with the crank held still, energy balance,
// element convergence of the tip deflection, quasi-static limit; options without a
// machine refused.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

#include "flexmech/element/BeamModel.h"
#include "flexmech/element/CrossSection.h"
#include "flexmech/element/Material.h"
#include "flexmech/element/ModalSolver.h"
#include "flexmech/machines/QuickReturnMechanism.h"
#include "flexmech_analytic/ExactBeam.h"
#include "support/MechanismRig.h"
#include "paper/PaperQuickReturn.h"

namespace fm = flexmech;
namespace an = flexmech::analytic;

namespace {

using Scene = flexmech::validation::UncoupledMechanismRig;

fm::RodDescription scaledPaperRod(int elements, double stiffnessScale) {
  fm::RodDescription d = fm::paper::rodDescription(elements);
  for (fm::BeamProperties& p : d.elements) {
    p.EA *= stiffnessScale;
    p.EIy *= stiffnessScale;
    p.EIz *= stiffnessScale;
    p.kGAy *= stiffnessScale;
    p.kGAz *= stiffnessScale;
  }
  return d;
}

}  // namespace

TEST(QuickReturnMechanism, RigidLimitFollowsExactKinematicsAndTimeRatio) {
  fm::QuickReturnOptions o = fm::paper::quickReturnOptions();
  o.crankLength = 0.1 * o.pivotDistance;
  o.rod = scaledPaperRod(2, 100);  // 100x stiffer: deflections 1 % of the real rod's
  Scene sc(o);
  const double omega = o.crankSpeed, T = 2 * M_PI / omega;
  double worstAngle = 0, worstStation = 0, worstAxialForce = 0, torqueDotRigid = 0, rigidSquared = 0, peakTorque = 0;
  std::vector<double> t, theta;
  sc.run(T, 800, 1e-6, [&](const SimTK::State& s) {
    const double p0 = sc.mech->calcCrankAngle(s);
    const fm::QuickReturnKinematics k = sc.mech->getGeometry().calc(p0);
    // A frictionless joint pushes across the rod: the axial share of its force is of
    // the order of the rod's slope.
    const SimTK::Vec3 f = sc.mech->calcJointForceOnRod(s);
    const SimTK::Vec3 axis = sc.mech->getRod().getRootBody().getBodyRotation(s).x();
    if (f.norm() > 0) worstAxialForce = std::max(worstAxialForce, std::abs(~f * axis) / f.norm());
    // Its moment about A drives the (nearly rigid) rod: I_A thetaddot, I_A = rhoA L^3/3 + rhoI L.
    const SimTK::MobilizedBody& root = sc.mech->getRod().getRootBody();
    const SimTK::Vec3 z = root.getBodyRotation(s).z();
    const SimTK::Vec3 r =
        sc.mech->getCrank().getBody().findStationLocationInGround(s, sc.mech->getCrank().getPinStation()) -
        root.getBodyOriginLocation(s);
    // (rigid angular acceleration from the kinematics; the root's own acceleration
    // carries the stiff rod's fast elastic oscillation, which averages out below).
    const double torque = ~(r % f) * z, thetaDDot = k.ddAngle * omega * omega;
    const fm::BeamProperties& bp = o.rod.elements[0];
    const double rigid = (bp.rhoA / 3 + bp.rhoIz) * thetaDDot;
    torqueDotRigid += torque * rigid;
    rigidSquared += rigid * rigid;
    peakTorque = std::max(peakTorque, std::abs(torque));
    worstAngle = std::max(worstAngle, std::abs(std::remainder(sc.mech->getRod().getRootAngle(s) - k.angle, 2 * M_PI)));
    worstStation = std::max(worstStation, std::abs(sc.mech->calcJointState(s).station - k.station));
    t.push_back(s.getTime());
    theta.push_back(sc.mech->getRod().getRootAngle(s));
  });
  // Times of the rod-angle extremes: least-squares parabola over +-40 samples around
  // the extreme sample (averages out the small elastic oscillation).
  auto extremeTime = [&](bool isMax) {
    size_t i0 = 0;
    for (size_t i = 0; i < theta.size(); ++i)
      if (isMax ? theta[i] > theta[i0] : theta[i] < theta[i0]) i0 = i;
    Eigen::MatrixXd A(81, 4);
    Eigen::VectorXd b(81);
    for (int j = -40; j <= 40; ++j) {
      const size_t i = std::clamp<long>(static_cast<long>(i0) + j, 0, static_cast<long>(t.size()) - 1);
      const double x = t[i] - t[i0];
      A.row(j + 40) << 1, x, x * x, x * x * x;
      b(j + 40) = theta[i];
    }
    const Eigen::Vector4d c = A.colPivHouseholderQr().solve(b);
    // Root of the cubic's derivative c1 + 2 c2 x + 3 c3 x^2 nearest x = 0 (Newton).
    double x = -c(1) / (2 * c(2));
    for (int it = 0; it < 20; ++it) x -= (c(1) + 2 * c(2) * x + 3 * c(3) * x * x) / (2 * c(2) + 6 * c(3) * x);
    return t[i0] + x;
  };
  const std::vector<double> extremes{std::min(extremeTime(true), extremeTime(false)),
                                     std::max(extremeTime(true), extremeTime(false))};
  const double stroke = extremes[1] - extremes[0];
  const double ratio = std::max(stroke, T - stroke) / std::min(stroke, T - stroke);
  std::printf(
      "rigid limit: max |theta - phi| %.2e rad, max |s - x_r1| %.2e m, time ratio %.6f (exact %.6f), "
      "axial share of the joint force %.1e\n",
      worstAngle, worstStation, ratio, sc.mech->getGeometry().calcTimeRatio(), worstAxialForce);
  EXPECT_LT(worstAxialForce, 1e-3);
  const double gain = torqueDotRigid / rigidSquared;
  std::printf("joint moment about A: peak %.3e N m, least-squares ratio to I_A thetaddot %.4f\n", peakTorque, gain);
  EXPECT_GT(peakTorque, 1.0);
  EXPECT_NEAR(gain, 1.0, 0.05);
  EXPECT_LT(worstAngle, 1e-4);
  EXPECT_LT(worstStation, 1e-6);
  EXPECT_NEAR(ratio, sc.mech->getGeometry().calcTimeRatio(), 3e-3);
}

namespace {
// Modes of the linearized constrained model with the crank held still; each mode is
// classified by where its kinetic energy sits: in-plane bending (v, gamma, the rod's
// pin angle), axial (u) or out-of-plane (w, beta).
struct ClassifiedModes {
  std::vector<double> inPlane, outOfPlane;
  double station = 0;
};
ClassifiedModes rodModes(int elements, bool rotational, bool nodeAtJoint) {
  fm::QuickReturnOptions o = fm::paper::quickReturnOptions(elements);
  // Crank at phi0 = 0: the joint at x_r1 = sqrt(l_g^2 + l_c^2).
  const double x0 = std::hypot(o.pivotDistance, o.crankLength);
  if (nodeAtJoint) o.rod.stations = fm::BeamModel::calcMeshStations(1.0, elements, {x0});
  o.crankSpeed = 0;
  o.rotationalCondition = rotational;
  Scene sc(o);
  const fm::ConstrainedLinearization L = fm::linearizeConstrained(sc.system, sc.state);
  const fm::UndampedModes m = fm::calcUndampedModes(L.Mr, L.Kr);
  const fm::FlexibleRod& rod = sc.mech->getRod();
  std::vector<int> group(sc.state.getNU(), 0);  // 0 in-plane, 1 axial, 2 out-of-plane
  for (int i = 1; i < rod.getNumNodes(); ++i) {
    const fm::NodeLink& l = rod.getNodeLink(i);
    const int first = l.body.getFirstUIndex(sc.state);
    group[first + l.mobility[fm::Ux]] = 1;
    group[first + l.mobility[fm::Uz]] = 2;
    group[first + l.mobility[fm::Ry]] = 2;
  }
  ClassifiedModes out;
  out.station = sc.mech->calcJointState(sc.state).station;
  for (Eigen::Index k = 0; k < m.omega.size(); ++k) {
    const Eigen::VectorXd x = L.N * m.shapes.col(k);
    const Eigen::VectorXd e = x.cwiseProduct(L.M * x);
    double g[3] = {0, 0, 0};
    for (int i = 0; i < e.size(); ++i) g[group[i]] += e(i);
    if (g[0] > g[1] && g[0] > g[2]) out.inPlane.push_back(m.omega(k));
    if (g[2] > g[0] && g[2] > g[1]) out.outOfPlane.push_back(m.omega(k));
  }
  return out;
}
}  // namespace

TEST(QuickReturnMechanism, RodModesWithCrankHeldStillMatchExactBeam) {
  const fm::BeamProperties p = fm::paper::rodProperties();
  const an::UniformBeam beam{1.0, p.EIz, p.kGAy, p.rhoA, p.rhoIz};
  for (bool rotational : {true, false}) {
    // With Eq. (33) the joint clamps the rod (w = beta = 0): a node at the joint lets
    // the discrete spans decouple as the exact ones do. (With the joint inside an
    // element, one cubic must satisfy both conditions there: the first out-of-plane
    // mode is then 4.7 % stiff at 16 elements.) Without it, the joint sits inside an
    // element of the uniform mesh.
    const ClassifiedModes m = rodModes(16, rotational, rotational);
    const double s = m.station;
    // In plane: pinned at A, simple support at the joint, free overhang.
    const std::vector<double> inPlane =
        an::calcExactBendingFrequencies({beam, an::EndCondition::Pinned, an::EndCondition::Free, {s}}, 2);
    // Out of plane: w = beta = 0 at A (clamped); at the joint w = 0, and with Eq. (33)
    // also beta = 0 (the two spans decouple: clamped-clamped and clamped-free).
    std::vector<double> outOfPlane;
    if (rotational) {
      an::UniformBeam left = beam, right = beam;
      left.length = s;
      right.length = 1.0 - s;
      outOfPlane = an::calcExactBendingFrequencies({left, an::EndCondition::Clamped, an::EndCondition::Clamped, {}}, 2);
      for (double w :
           an::calcExactBendingFrequencies({right, an::EndCondition::Clamped, an::EndCondition::Free, {}}, 2))
        outOfPlane.push_back(w);
      std::sort(outOfPlane.begin(), outOfPlane.end());
      outOfPlane.resize(2);
    } else {
      outOfPlane = an::calcExactBendingFrequencies({beam, an::EndCondition::Clamped, an::EndCondition::Free, {s}}, 2);
    }
    ASSERT_GE(m.inPlane.size(), 2u);
    ASSERT_GE(m.outOfPlane.size(), 2u);
    for (int k = 0; k < 2; ++k) {
      std::printf(
          "Eq. (33) %s, joint at %.5f m: in-plane mode %d %.3f Hz (exact %.3f), out-of-plane %.3f Hz (exact %.3f)\n",
          rotational ? "on " : "off", s, k + 1, m.inPlane[k] / (2 * M_PI), inPlane[k] / (2 * M_PI),
          m.outOfPlane[k] / (2 * M_PI), outOfPlane[k] / (2 * M_PI));
      EXPECT_NEAR(m.inPlane[k] / inPlane[k], 1.0, 0.01) << "in-plane mode " << k + 1;
      EXPECT_NEAR(m.outOfPlane[k] / outOfPlane[k], 1.0, 0.01) << "out-of-plane mode " << k + 1;
    }
  }
}

TEST(QuickReturnMechanism, DriveWorkEqualsEnergyChange) {
  fm::QuickReturnOptions o = fm::paper::quickReturnOptions();
  o.crankLength = 0.1 * o.pivotDistance;
  o.rod = fm::paper::rodDescription(4);
  Scene sc(o);
  const fm::MechanismEnergy e0 = sc.mech->calcEnergy(sc.state);
  double worst = 0, workMax = 0;
  sc.run(0.5 * 2 * M_PI / o.crankSpeed, 100, 1e-7, [&](const SimTK::State& s) {
    const fm::MechanismEnergy e = sc.mech->calcEnergy(s);
    worst = std::max(worst, std::abs(e.kinetic + e.elastic - e0.kinetic - e0.elastic - e.driveWork));
    workMax = std::max(workMax, std::abs(e.driveWork));
    EXPECT_EQ(e.dissipated, 0);
  });
  std::printf("energy: max |dE - W| %.2e J, max |W| %.3e J\n", worst, workMax);
  EXPECT_GT(workMax, 1e-2);
  EXPECT_LT(worst, 1e-5 * workMax);
}

TEST(QuickReturnMechanism, TipDeflectionConvergesWithElements) {
  // An eighth of a revolution (about one period of the first rod mode) of the paper's
  // uncoupled scene (l_c = 0.01 l_g); tip v history
  // of 2, 4, 6, 8 elements against 16.
  const int meshes[5] = {2, 4, 6, 8, 16};
  std::vector<std::vector<double>> v(5);
  double peak16 = 0;
  for (int m = 0; m < 5; ++m) {
    fm::QuickReturnOptions o = fm::paper::quickReturnOptions(meshes[m]);
    Scene sc(o);
    sc.run(0.125 * 2 * M_PI / o.crankSpeed, 40, 1e-6,
           [&](const SimTK::State& s) { v[m].push_back(sc.mech->calcTipDeflection(s).v); });
  }
  for (double x : v[4]) peak16 = std::max(peak16, std::abs(x));
  double diff[4];
  for (int m = 0; m < 4; ++m) {
    diff[m] = 0;
    for (size_t k = 0; k < v[m].size(); ++k) diff[m] = std::max(diff[m], std::abs(v[m][k] - v[4][k]));
    std::printf("%2d elements: max |v - v16| = %.3e m (%.2f %% of peak %.3e m)\n", meshes[m], diff[m],
                100 * diff[m] / peak16, peak16);
  }
  EXPECT_GT(diff[0], diff[1]);
  EXPECT_GT(diff[1], diff[3]);
  EXPECT_LT(diff[3], 0.05 * peak16);
}

TEST(QuickReturnMechanism, QuasiStaticLimitMatchesStaticInertiaLoading) {
  // Slow crank (10 rad/s), started where the rod's angular acceleration is zero
  // (phi0 = -pi/2) so that no free vibration is excited.
  fm::QuickReturnOptions o = fm::paper::quickReturnOptions();
  o.crankLength = 0.1 * o.pivotDistance;
  o.crankSpeed = 10;
  o.initialCrankAngle = -M_PI / 2;
  o.rod = fm::paper::rodDescription(8);
  Scene sc(o);
  const fm::BeamProperties p = fm::paper::rodProperties();
  double worst = 0, peak = 0;
  int compared = 0;
  sc.run(0.25 * 2 * M_PI / o.crankSpeed, 4, 1e-8, [&](const SimTK::State& s) {
    const double p0 = sc.mech->calcCrankAngle(s);
    const fm::QuickReturnKinematics k = sc.mech->getGeometry().calc(p0);
    const double alpha = k.ddAngle * o.crankSpeed * o.crankSpeed;  // rod's angular acceleration
    // Static solution of the element layer: rod in the rigid frame through A and J,
    // v = 0 at A and at the joint, loaded by f = -M_consistent a_rigid with
    // a(Uy) = x alpha, a(Rz) = alpha.
    fm::BeamModel beam(fm::BeamModel::calcMeshStations(1.0, 40, {k.station}), std::vector<fm::BeamProperties>(40, p));
    beam.setCarriedDofs({fm::Uy, fm::Rz});
    beam.fix(0, fm::Uy);
    beam.fix(beam.findNode(k.station), fm::Uy);
    const fm::SystemMatrices m = beam.assemble(fm::MassRepresentation::Consistent);
    Eigen::VectorXd a(m.coordinates.size());
    for (size_t i = 0; i < m.coordinates.size(); ++i)
      a(i) = m.coordinates[i].dof == fm::Uy ? beam.getStation(m.coordinates[i].node) * alpha : alpha;
    const Eigen::VectorXd x = m.K.ldlt().solve(-m.M * a);
    const double vStatic = x(m.indexOf(beam.getNumNodes() - 1, fm::Uy));
    const double vSim = sc.mech->calcTipDeflection(s).v;
    std::printf("phi0 %+.4f: tip v simulated %.5e m, static %.5e m\n", p0, vSim, vStatic);
    if (std::abs(vStatic) > 1e-9) {
      worst = std::max(worst, std::abs(vSim - vStatic));
      peak = std::max(peak, std::abs(vStatic));
      ++compared;
    }
  });
  EXPECT_GE(compared, 3);
  EXPECT_LT(worst, 0.03 * peak);
}

TEST(QuickReturnMechanism, WeldedCrankOnDrivenBodyReproducesUncoupledScene) {
  // The coupled constructor (crank welded to a body) with that body on a Pin driven at
  // the same constant speed must reproduce the uncoupled scene.
  fm::QuickReturnOptions o = fm::paper::quickReturnOptions(2);
  o.crankLength = 0.1 * o.pivotDistance;
  const double tEnd = 0.004;
  Scene reference(o);
  std::vector<double> vRef;
  reference.run(tEnd, 8, 1e-8, [&](const SimTK::State& s) { vRef.push_back(reference.mech->calcTipDeflection(s).v); });

  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  // Shaft end: z along the paper's X, x along Y at angle 0 (the crank frame C).
  SimTK::MobilizedBody::Pin shaft(
      matter.Ground(), SimTK::Transform(SimTK::Rotation(SimTK::Mat33(0, 0, 1, 1, 0, 0, 0, 1, 0), true)),
      SimTK::Body::Rigid(SimTK::MassProperties(1, SimTK::Vec3(0), SimTK::Inertia(1e-3))), SimTK::Transform());
  SimTK::Constraint::ConstantSpeed(shaft, o.crankSpeed);
  fm::QuickReturnMechanism mech(matter, forces, shaft, SimTK::Transform(), o);
  SimTK::State s = system.realizeTopology();
  shaft.setOneU(s, SimTK::MobilizerUIndex(0), o.crankSpeed);
  system.realize(s, SimTK::Stage::Position);
  mech.initialize(s);
  SimTK::RungeKuttaMersonIntegrator integ(system);
  integ.setAccuracy(1e-8);
  integ.setConstraintTolerance(1e-9);
  SimTK::TimeStepper ts(system, integ);
  ts.initialize(s);
  double peak = 0, worst = 0;
  for (int k = 1; k <= 8; ++k) {
    ts.stepTo(tEnd * k / 8);
    const double v = mech.calcTipDeflection(integ.getState()).v;
    // The crank centre does not move here: the frame through the actual pin is the
    // paper's frame.
    EXPECT_NEAR(mech.calcTipDeflectionInPinFrame(integ.getState()).v, v, 1e-12);
    peak = std::max(peak, std::abs(vRef[k - 1]));
    worst = std::max(worst, std::abs(v - vRef[k - 1]));
  }
  EXPECT_GT(peak, 1e-5);
  EXPECT_LT(worst, 1e-4 * peak);
}

// The library has no default mechanism: options that leave out the machine's data
// are refused by every constructor, naming the first missing field; the same
// options with a machine of one's own (not the paper's) build, and start on the
// triangle's closed form.
TEST(QuickReturnMechanism, OptionsWithoutAMachineAreRefusedNamingTheField) {
  const fm::BeamProperties steel =
      fm::BeamProperties::from(fm::Material::fromModuli(207e9, 79.5e9, 7800), fm::CrossSection::solidCircle(0.01, 0.3));
  auto refusal = [](const fm::QuickReturnOptions& o, bool welded = false) -> std::string {
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter(system);
    SimTK::GeneralForceSubsystem forces(system);
    try {
      if (welded)
        fm::QuickReturnMechanism mechanism(matter, forces, matter.Ground(), SimTK::Transform(), o);
      else
        fm::QuickReturnMechanism mechanism(matter, forces, o);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "accepted";
  };
  auto says = [](const std::string& message, const std::string& part) {
    return message.find(part) != std::string::npos;
  };
  fm::QuickReturnOptions o;
  for (bool welded : {false, true}) {
    const std::string m = refusal(o, welded);
    EXPECT_TRUE(says(m, "QuickReturnOptions: pivotDistance") && says(m, "is not set")) << m;
  }
  o.pivotDistance = 0.3;
  EXPECT_TRUE(says(refusal(o), "crankLength (l_c, the crank's length) is not set")) << refusal(o);
  o.crankLength = 0.03;
  EXPECT_TRUE(says(refusal(o), "crankMass (m_c, the crank's mass) is not set")) << refusal(o);
  o.crankMass = -0.1;
  EXPECT_TRUE(says(refusal(o), "crankMass (m_c, the crank's mass) must be positive and finite (got -0.1 kg)"))
      << refusal(o);
  o.crankMass = 0.1;
  EXPECT_TRUE(says(refusal(o), "rod is not set (no stations)")) << refusal(o);
  o.rod = fm::RodDescription::uniform(0.32, 4, steel, "short rod");
  EXPECT_TRUE(says(refusal(o),
                   "the joint must stay on the rod: l_g + l_c = 0.33 m is not below the length 0.32 m of "
                   "rod 'short rod'"))
      << refusal(o);
  o.rod = fm::RodDescription::uniform(0.5, 4, steel, "steel rod");
  o.crankLength = 0.3;
  EXPECT_TRUE(says(refusal(o), "must be shorter than the pivot distance")) << refusal(o);
  o.crankLength = 0.03;
  o.crankSpeed = std::nan("");
  EXPECT_TRUE(says(refusal(o), "crankSpeed and initialCrankAngle must be finite")) << refusal(o);
  o.crankSpeed = 20;
  o.rod.stations[2] = o.rod.stations[1];  // the rod's own check, reached through the options
  EXPECT_TRUE(says(refusal(o), "rod 'steel rod': stations must increase")) << refusal(o);
  o.rod = fm::RodDescription::uniform(0.5, 4, steel, "steel rod");
  EXPECT_NO_THROW(fm::paper::quickReturnOptions().validate());

  // A machine of one's own builds. Its start is the triangle O-J-A: J = l_c (cos, sin)
  // of the crank angle in (Y, Z), A = (0, l_g), the rod's x axis (sin theta, -cos theta)
  // along J - A, and the rate is dtheta/dphi0 times the crank speed.
  o.initialCrankAngle = 0.7;
  EXPECT_EQ(refusal(o), "accepted");
  Scene sc(o, SimTK::Stage::Position);
  auto theta = [&](double p0) {
    return std::atan2(o.crankLength * std::cos(p0), o.pivotDistance - o.crankLength * std::sin(p0));
  };
  const double h = 1e-6;
  const double rate = (theta(0.7 + h) - theta(0.7 - h)) / (2 * h) * o.crankSpeed;
  EXPECT_NEAR(sc.mech->getRod().getRootAngle(sc.state), theta(0.7), 1e-12);
  EXPECT_NEAR(sc.mech->getRod().getRootRate(sc.state), rate, 1e-8 * std::abs(rate));
  EXPECT_LT(sc.mech->calcResidual(sc.state), 1e-12);
}

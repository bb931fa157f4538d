// Modes of the quick-return mechanism coupled to the paper's geared rotor
// (CoupledModes.h): limits against the rod alone with the crank held still and
// the rotor alone, independence of the finite-difference step and of the
// constraint elimination, a conservative system's imaginary eigenvalues, and the
// operating point against the exact kinematics.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

#include "flexmech/analyses/CoupledModes.h"
#include "flexmech/scene/SceneModel.h"
#include "paper/PaperGearedRotor.h"
#include "paper/PaperQuickReturn.h"

namespace fm = flexmech;

namespace {

constexpr double kSpeed = 100;  // the driving shaft [rad/s]

fm::RodDescription scaledRod(int elements, double stiffnessScale, double massScale) {
  fm::RodDescription d = fm::paper::rodDescription(elements);
  for (fm::BeamProperties& p : d.elements) {
    for (double* k : {&p.EA, &p.EIy, &p.EIz, &p.kGAy, &p.kGAz, &p.GJ}) *k *= stiffnessScale;
    for (double* m : {&p.rhoA, &p.rhoIy, &p.rhoIz, &p.rhoIp, &p.torsionalInertia}) *m *= massScale;
  }
  return d;
}

// Station 11 of the driven shaft and the crank frame on it (SceneModel's placement:
// crank x along the node's y at zero spin, z along the shaft axis).
struct Station11 {
  SimTK::MobilizedBody body;
  SimTK::Transform X_BC, X_GO;
};
Station11 station11(fm::PaperGearedRotor& r) {
  const auto [shaft, node] = r.getStationNode(11);
  EXPECT_EQ(shaft, 1);
  const fm::FlexibleShaft& s = r.getDrivenShaft();
  EXPECT_TRUE(s.getX_PS().R().isSameRotationToWithinAngle(SimTK::Rotation(), 1e-15));
  return {s.getNodeBody(node), SimTK::Transform(SimTK::Rotation(SimTK::Mat33(0, 0, 1, 1, 0, 0, 0, 1, 0), true)),
          SimTK::Transform(s.getX_PS().p() + SimTK::Vec3(s.getStation(node), 0, 0))};
}

// The paper's geared rotor with the mechanism's crank welded on station 11.
struct Coupled {
  fm::PaperGearedRotor rotor;
  std::unique_ptr<fm::QuickReturnMechanism> mech;
  std::unique_ptr<fm::CoupledModalAnalysis> analysis;
  Coupled(const fm::GearedRotorParameters& p, const fm::QuickReturnOptions& o) : rotor(p) {
    const Station11 st = station11(rotor);
    mech =
        std::make_unique<fm::QuickReturnMechanism>(rotor.updMatter(), rotor.updForces(), st.body, st.X_BC, o, st.X_GO);
    analysis = std::make_unique<fm::CoupledModalAnalysis>(rotor.getRotorModel(), *mech);
  }
};

// The rotor alone, with the crank's rigid body welded where the coupled model has it.
std::vector<fm::ComplexMode> rotorAloneModes(const fm::GearedRotorParameters& p, const fm::QuickReturnOptions& o) {
  fm::PaperGearedRotor rotor(p);
  Station11 st = station11(rotor);
  SimTK::MobilizedBody::Weld(st.body, st.X_BC,
                             SimTK::Body::Rigid(fm::Crank::calcMassProperties(o.crankLength, o.crankMass)),
                             SimTK::Transform());
  return rotor.getRotorModel().calcModes(kSpeed);
}

// The rod alone, its crank on a Pin to Ground held still at phi0.
struct RodAlone {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  std::unique_ptr<fm::QuickReturnMechanism> mech;
  explicit RodAlone(const fm::QuickReturnOptions& o) {
    mech = std::make_unique<fm::QuickReturnMechanism>(matter, forces, o);
    system.realizeTopology();
  }
  std::vector<fm::CoupledMode> modes(double phi0, double crankSpeed = 0.0) const {
    return fm::CoupledModalAnalysis(system, *mech).calcModes(phi0, crankSpeed);
  }
};

std::vector<const fm::CoupledMode*> select(const std::vector<fm::CoupledMode>& modes, fm::ModeLocation where) {
  std::vector<const fm::CoupledMode*> out;
  for (const fm::CoupledMode& m : modes)
    if (m.location == where && m.dampedFrequency > 0) out.push_back(&m);
  return out;
}

double hz(double w) { return w / (2 * M_PI); }

}  // namespace

TEST(CoupledModes, OperatingPointFollowsTheExactKinematics) {
  fm::QuickReturnOptions o = fm::paper::quickReturnOptions();
  o.crankLength = 0.1 * o.pivotDistance;  // a large rod swing, so the rate is far from zero
  Coupled c(fm::GearedRotorParameters(), o);
  for (double phi0 : {0.0, 1.0, 2.5, -2.0}) {
    const SimTK::State s = c.analysis->calcOperatingPoint(phi0, kSpeed);
    const fm::QuickReturnKinematics k = c.mech->getGeometry().calc(phi0);
    // The crank on the driven shaft turns at -(N1/N2) Omega = -100 rad/s.
    EXPECT_NEAR(std::remainder(c.mech->calcCrankAngle(s) - phi0, 2 * M_PI), 0, 1e-9);
    EXPECT_NEAR(std::remainder(c.mech->getRod().getRootAngle(s) - k.angle, 2 * M_PI), 0, 1e-9) << phi0;
    EXPECT_NEAR(c.mech->getRod().getRootRate(s), k.dAngle * -kSpeed, 1e-9 * kSpeed) << phi0;
    EXPECT_NEAR(c.mech->calcJointState(s).station, k.station, 1e-9);
  }
  EXPECT_THROW(c.analysis->calcOperatingPoint(NAN, kSpeed), std::invalid_argument);
}

TEST(CoupledModes, StiffRotorGivesTheRodAloneFrequencies) {
  // Bearings, mesh and shafts made s times stiffer (s = 1e2, 1e4, 1e6): the crank moves
  // less and less, and the rod's coupled frequencies must approach those of the rod with
  // the crank held still (the remaining shift is the shafts' bending and tilt compliance
  // under the joint's force and moment, of order 1/s; the rod turns at
  // phi'(phi0) * 100 rad/s = 1 rad/s, whose centrifugal and Coriolis terms are ~1e-7).
  fm::QuickReturnOptions o = fm::paper::quickReturnOptions(8);
  const double phi0 = 0.7;
  const std::vector<fm::CoupledMode> alone = RodAlone(o).modes(phi0);
  const auto a = select(alone, fm::ModeLocation::Rod);
  ASSERT_GE(a.size(), 6u);
  auto worstShift = [&](double s) {
    fm::GearedRotorParameters p;
    p.bearingStiffness *= s;
    p.mesh.meshStiffness *= s;
    p.youngsModulus *= s;
    p.shearModulus *= s;
    const std::vector<fm::CoupledMode> coupled = Coupled(p, o).analysis->calcModes(phi0, kSpeed);
    const auto r = select(coupled, fm::ModeLocation::Rod);
    EXPECT_GE(r.size(), 6u);
    double worst = 0;
    for (size_t k = 0; k < 6 && k < r.size(); ++k) {
      std::printf("stiffness x %.0e, rod mode %zu: alone %9.3f Hz, coupled %9.3f Hz (rod share %.4f, zeta %.2e)\n", s,
                  k + 1, hz(a[k]->dampedFrequency), hz(r[k]->dampedFrequency), r[k]->rodEnergyShare,
                  r[k]->dampingRatio);
      worst = std::max(worst, std::abs(r[k]->dampedFrequency / a[k]->dampedFrequency - 1));
    }
    std::printf("stiffness x %.0e: largest relative shift from the rod alone %.2e\n", s, worst);
    return worst;
  };
  const double paper = worstShift(1), s2 = worstShift(1e2), s4 = worstShift(1e4), s6 = worstShift(1e6);
  EXPECT_GT(paper, 0.1);  // the paper's rotor moves the rod's frequencies a lot
  EXPECT_LT(s4, 0.05 * s2);
  EXPECT_LT(s6, 0.05 * s4);
  EXPECT_LT(s6, 1e-5);
}

TEST(CoupledModes, LightSoftRodGivesTheRotorAloneModes) {
  // Rod mass and stiffness both scaled by s = 1e-2, 1e-4, 1e-6 (its own frequencies
  // unchanged): the rotor carries the crank and a vanishing rod, so its frequencies,
  // damping ratios (bearing and mesh damping) and whirl (gyroscopic terms at
  // 100 rad/s) must tend to those of the rotor alone with the crank welded on. At
  // phi0 = 0 the spin angles are zero, as in RotorModel's reference state (the crank
  // is not axisymmetric). Modes with zeta > 0.9 (nearly critically damped bearing
  // modes, whose small imaginary parts are ill-conditioned) are left out.
  const fm::GearedRotorParameters p;
  fm::QuickReturnOptions paperRod = fm::paper::quickReturnOptions();
  const std::vector<fm::ComplexMode> aloneAll = rotorAloneModes(p, paperRod);
  std::vector<const fm::ComplexMode*> alone;
  for (const fm::ComplexMode& m : aloneAll)
    if (m.dampedFrequency > 0 && m.dampingRatio < 0.9) alone.push_back(&m);
  ASSERT_GE(alone.size(), 8u);
  auto worstShift = [&](double s, bool checkDampingAndWhirl) {
    fm::QuickReturnOptions o = fm::paper::quickReturnOptions();
    o.rod = scaledRod(6, s, s);
    const std::vector<fm::CoupledMode> coupled = Coupled(p, o).analysis->calcModes(0.0, kSpeed);
    std::vector<const fm::CoupledMode*> c;
    for (const fm::CoupledMode* m : select(coupled, fm::ModeLocation::Rotor))
      if (m->dampingRatio < 0.9) c.push_back(m);
    EXPECT_GE(c.size(), 8u);
    double worst = 0;
    for (size_t k = 0; k < 8 && k < c.size(); ++k) {
      std::printf(
          "rod scaled %.0e, rotor mode %zu: alone %9.3f Hz zeta %.4f %-8s | coupled %9.3f Hz zeta %.4f %-8s "
          "(rod share %.2e)\n",
          s, k + 1, hz(alone[k]->dampedFrequency), alone[k]->dampingRatio, fm::toString(alone[k]->whirl),
          hz(c[k]->dampedFrequency), c[k]->dampingRatio, fm::toString(c[k]->whirl), c[k]->rodEnergyShare);
      worst = std::max(worst, std::abs(c[k]->dampedFrequency / alone[k]->dampedFrequency - 1));
      if (checkDampingAndWhirl) {
        EXPECT_NEAR(c[k]->dampingRatio, alone[k]->dampingRatio, 1e-4 * alone[k]->dampingRatio) << "mode " << k + 1;
        EXPECT_EQ(c[k]->whirl, alone[k]->whirl) << "mode " << k + 1;
      }
    }
    std::printf("rod scaled %.0e: largest relative shift from the rotor alone %.2e\n", s, worst);
    return worst;
  };
  const double s2 = worstShift(1e-2, false), s4 = worstShift(1e-4, false), s6 = worstShift(1e-6, true);
  EXPECT_LT(s4, 0.05 * s2);
  EXPECT_LT(s6, 0.05 * s4);
  EXPECT_LT(s6, 1e-5);
}

TEST(CoupledModes, IndependentOfStepAndOfTheConstraintElimination) {
  fm::QuickReturnOptions o = fm::paper::quickReturnOptions(4);
  Coupled c(fm::GearedRotorParameters(), o);
  const double phi0 = 2.0;
  fm::ConstrainedLinearizationOptions coarse, fine;
  coarse.qStep = 1e-5;
  coarse.relativeUStep = 1e-5;
  fine.qStep = 1e-8;
  fine.relativeUStep = 1e-8;
  c.analysis->setLinearizationOptions(coarse);
  const fm::ConstrainedLinearization L = c.analysis->linearize(phi0, kSpeed);
  const std::vector<fm::CoupledMode> a = c.analysis->calcModes(L);
  c.analysis->setLinearizationOptions(fine);
  const std::vector<fm::CoupledMode> b = c.analysis->calcModes(phi0, kSpeed);
  // Elimination by coordinate partitioning instead of the orthonormal null space:
  // independent coordinates chosen by a column-pivoted QR of G, dq_d = -G_d^-1 G_i dq_i.
  const Eigen::Index m = L.G.rows(), n = L.G.cols();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(L.G);
  const Eigen::Index rank = qr.rank();
  const Eigen::VectorXi perm = qr.colsPermutation().indices();
  Eigen::MatrixXd Gd(m, rank), Gi(m, n - rank);
  for (Eigen::Index j = 0; j < rank; ++j) Gd.col(j) = L.G.col(perm(j));
  for (Eigen::Index j = rank; j < n; ++j) Gi.col(j - rank) = L.G.col(perm(j));
  const Eigen::MatrixXd dep = -Gd.colPivHouseholderQr().solve(Gi);
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(n, n - rank);
  for (Eigen::Index j = 0; j < rank; ++j) T.row(perm(j)) = dep.row(j);
  for (Eigen::Index j = rank; j < n; ++j) T(perm(j), j - rank) = 1;
  ASSERT_LT((L.G * T).norm(), 1e-9 * L.G.norm() * T.norm());
  ASSERT_EQ(T.cols(), L.N.cols());
  const std::vector<fm::ComplexMode> t =
      fm::calcStateSpaceModes(T.transpose() * L.M * T, T.transpose() * L.C * T, T.transpose() * L.K * T);
  ASSERT_GE(a.size(), 15u);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), t.size());
  for (int k = 0; k < 15; ++k) {
    EXPECT_NEAR(a[k].dampedFrequency / b[k].dampedFrequency, 1.0, 1e-6) << "mode " << k + 1;
    EXPECT_NEAR(a[k].dampingRatio, b[k].dampingRatio, 1e-6) << "mode " << k + 1;
    EXPECT_NEAR(a[k].dampedFrequency / t[k].dampedFrequency, 1.0, 1e-9) << "mode " << k + 1;
    EXPECT_NEAR(a[k].dampingRatio, t[k].dampingRatio, 1e-9) << "mode " << k + 1;
    EXPECT_EQ(a[k].location, b[k].location) << "mode " << k + 1;
  }
}

TEST(CoupledModes, ConservativeSystemAtRestHasImaginaryEigenvalues) {
  fm::QuickReturnOptions o = fm::paper::quickReturnOptions(4);
  fm::GearedRotorParameters p;
  p.bearingDamping.setZero();
  p.mesh.meshDamping = 0;
  Coupled c(p, o);
  const std::vector<fm::CoupledMode> modes = c.analysis->calcModes(1.0, 0.0);
  double worst = 0;
  for (const fm::CoupledMode& m : modes) {
    ASSERT_GT(m.dampedFrequency, 0) << "a real root in an undamped, supported system";
    worst = std::max(worst, std::abs(m.eigenvalue.real()) / std::abs(m.eigenvalue));
  }
  std::printf("%zu modes, largest |Re lambda| / |lambda| %.2e\n", modes.size(), worst);
  EXPECT_LT(worst, 1e-9);
  // With the paper's bearing and mesh damping the same modes decay.
  Coupled damped(fm::GearedRotorParameters(), o);
  double most = 0;
  for (const fm::CoupledMode& m : damped.analysis->calcModes(1.0, 0.0)) most = std::max(most, m.dampingRatio);
  EXPECT_GT(most, 1e-2);
}

TEST(CoupledModes, SceneFileGivesTheSameModesAsTheAssembledModel) {
  // examples/scenes/paper_coupled.toml (SceneModel) against the same system assembled
  // here from PaperGearedRotor and QuickReturnMechanism: equal data, equal modes.
  const fm::scene::SceneModel scene(fm::scene::SceneDocument::load(FLEXMECH_EXAMPLE_SCENES_DIR "/paper_coupled.toml"));
  const std::vector<fm::CoupledMode> a = scene.getMechanismModes().calcModes(0.3, kSpeed);
  const std::vector<fm::CoupledMode> b =
      Coupled(fm::GearedRotorParameters(), fm::paper::quickReturnOptions()).analysis->calcModes(0.3, kSpeed);
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < 20; ++k) {
    EXPECT_NEAR(a[k].dampedFrequency / b[k].dampedFrequency, 1.0, 1e-8) << "mode " << k + 1;
    EXPECT_NEAR(a[k].dampingRatio, b[k].dampingRatio, 1e-8) << "mode " << k + 1;
    EXPECT_EQ(a[k].location, b[k].location) << "mode " << k + 1;
  }
}

// Issue 13: the modal rod (rocker plus 6 modes and the pin's static shapes at
// l_g, on a 40-element consistent basis) with its crank held still at several
// crank angles, so that the pin sits at several stations s around l_g (the
// paper's crank, l_c = 0.01 l_g), against the full consistent-mass model of the
// same mesh held at s: in plane hinged at A and supported at s (v = 0), out of
// plane clamped at A and at s (w = beta = 0, the rotational condition).
//  - In plane (the rocker takes the support): the first two modes within 0.1 %
//    at every s.
//  - Out of plane the joint is a clamp at a moving station, which shapes at l_g
//    represent exactly only at s = l_g: there, with the static corrections
//    unscaled, the first out-of-plane mode within 0.1 %. Measured, and stated in
//    FlexibleRod.h: 6 mm away it is 2.7 % stiff; the default mass scaling of the
//    static corrections (ModalCarriers.h) moves it 0.5-0.6 % low at s = l_g. The
//    tip v of the paper's scenes is in plane (modal_trade.md).
namespace {

// The modal rod (6 modes, out-of-plane static corrections at `stations` stations
// over l_g -+ l_c, mass-scaled or not) with its crank held at phi0, against the full
// consistent-mass model of the same basis mesh held at the pin's station s.
struct PinPosition {
  double phi0, s;
  double inPlane[2], exactIn[2];  // first two in-plane modes [rad/s]
  double outOfPlane, exactOut;    // first out-of-plane mode [rad/s]
};
std::vector<PinPosition> compareModalRodWithTheFullModel(int stations, bool scaled,
                                                         const std::vector<double>& crankAngles) {
  fm::QuickReturnOptions o = fm::paper::quickReturnOptions();
  o.rod.representation = fm::BeamRepresentation::Modal;
  o.rod.modal.modes = 6;
  o.rod.outOfPlaneCorrectionStations = stations;
  if (!scaled) o.rod.modal.staticCorrectionFrequency = 1e9;  // no mass scaling
  const RodAlone rig(o);
  const fm::FlexibleRod& rod = rig.mech->getRod();
  std::vector<PinPosition> out;
  for (double phi0 : crankAngles) {
    const fm::CoupledModalAnalysis analysis(rig.system, *rig.mech);
    const SimTK::State op = analysis.calcOperatingPoint(phi0, 0.0);
    const double s = rig.mech->calcJointState(op).station;
    std::vector<double> nodes = rod.getNodeStations();
    if (std::abs(s - *std::lower_bound(nodes.begin(), nodes.end(), s)) > 1e-9)
      nodes.insert(std::upper_bound(nodes.begin(), nodes.end(), s), s);
    const fm::BeamModel model(nodes, std::vector<fm::BeamProperties>(nodes.size() - 1, rod.getNodeElements().front()));
    const int at = model.findNode(s, 1e-8);
    EXPECT_GE(at, 0);
    // The modal model's modes split by plane: a mode is out of plane when the
    // out-of-plane carriers hold most of its kinetic energy.
    std::vector<double> inPlane, outOfPlane;
    const fm::ConstrainedLinearization L = analysis.linearize(phi0, 0.0);
    const fm::ModalCarriers& outBlock = rod.getModalBlocks().back();  // in plane first, then out of plane
    std::vector<int> outIndex;
    for (int k = 0; k < outBlock.getNumCoordinates(); ++k) {
      const fm::CarrierCoordinate& c = outBlock.getCoordinate(k);
      outIndex.push_back(int(c.body.getFirstUIndex(op)) + c.mobility);
    }
    for (const fm::CoupledMode& m : analysis.calcModes(L)) {
      if (m.dampedFrequency <= 1) continue;
      double outEnergy = 0, all = 0;
      for (Eigen::Index i = 0; i < m.coordinates.size(); ++i) {
        const double e = L.M(i, i) * std::norm(m.coordinates(i));
        all += e;
        if (std::find(outIndex.begin(), outIndex.end(), int(i)) != outIndex.end()) outEnergy += e;
      }
      (outEnergy > 0.5 * all ? outOfPlane : inPlane).push_back(m.dampedFrequency);
    }
    std::vector<double> exactIn, exactOut;
    for (bool plane : {true, false}) {
      fm::BeamModel m = model;
      if (plane) {
        m.setCarriedDofs({fm::Uy, fm::Rz});
        m.fix(0, fm::Uy);
        m.fix(at, fm::Uy);
      } else {
        m.setCarriedDofs({fm::Uz, fm::Ry});
        m.fix(0, {fm::Uz, fm::Ry});
        m.fix(at, {fm::Uz, fm::Ry});
      }
      const fm::SystemMatrices sys = m.assemble(fm::MassRepresentation::Consistent);
      const Eigen::VectorXd w = fm::calcUndampedModes(sys.M, sys.K).omega;
      for (int k = 0; k < 3; ++k) (plane ? exactIn : exactOut).push_back(w(k));
    }
    EXPECT_GE(inPlane.size(), 2u);
    EXPECT_GE(outOfPlane.size(), 1u);
    if (inPlane.size() < 2 || outOfPlane.empty()) continue;
    out.push_back({phi0, s, {inPlane[0], inPlane[1]}, {exactIn[0], exactIn[1]}, outOfPlane[0], exactOut[0]});
  }
  return out;
}

}  // namespace

TEST(CoupledModes, ModalRodMatchesTheFullModelAtSeveralPinPositions) {
  const double l_g = fm::paper::quickReturnOptions().pivotDistance;
  for (bool scaled : {false, true}) {
    const char* label = scaled ? "scaled" : "unscaled";
    const std::vector<PinPosition> pins = compareModalRodWithTheFullModel(1, scaled, {0.0, 1.2, 2.5});
    ASSERT_EQ(pins.size(), 3u);
    for (const PinPosition& p : pins) {
      for (int k = 0; k < 2; ++k) {
        std::printf("%s, phi0 %.2f, s = %.5f m, in-plane mode %d: modal %.3f Hz, full %.3f Hz (%+.4f %%)\n", label,
                    p.phi0, p.s, k + 1, hz(p.inPlane[k]), hz(p.exactIn[k]), 100 * (p.inPlane[k] / p.exactIn[k] - 1));
        EXPECT_NEAR(p.inPlane[k] / p.exactIn[k], 1.0, 1e-3) << "phi0 " << p.phi0 << " in-plane mode " << k + 1;
      }
      std::printf("%s, phi0 %.2f, s = %.5f m, out-of-plane mode 1: modal %.3f Hz, full %.3f Hz (%+.4f %%)\n", label,
                  p.phi0, p.s, hz(p.outOfPlane), hz(p.exactOut), 100 * (p.outOfPlane / p.exactOut - 1));
      if (!scaled && std::abs(p.s - l_g) < 1e-4) EXPECT_NEAR(p.outOfPlane / p.exactOut, 1.0, 1e-3) << "phi0 " << p.phi0;
    }
  }
}

// Out-of-plane static corrections at K stations spread evenly over the pin's
// range l_g -+ l_c (RodDescription::outOfPlaneCorrectionStations), unscaled as
// above: the first out-of-plane mode against the full model, printed for K = 1,
// 2, 3, 5, 9, 17 at the three pin positions above and at 24 crank angles over a
// revolution. Measured (worst over the 24 angles): 2.9 % (K = 1), 1.5 % (2),
// 0.75 % (3), 0.38 % (5), 0.19 % (9), 0.097 % (17): the error falls linearly with
// the stations' spacing (0.13 % per mm here), since a clamp between stations
// needs the static shape of a load at its own station, which has a kink there
// that shapes at other stations only approach. K = 17 (0.75 mm apart for the
// paper's l_c = 6 mm) is the smallest K that is within 0.1 % at every pin
// position (K = 15 reaches 0.11 %), and it is asserted; the in-plane modes stay
// within 0.1 % for every K. With the default mass scaling of a time run
// (ModalCarriers.h) the same sweep measured 2.2 % (K = 1) and 0.66-0.67 % for
// every K >= 3: there the scaling, not the stations, sets the error.
TEST(CoupledModes, OutOfPlaneCorrectionsOverThePinRangeMatchTheFullModel) {
  std::vector<double> revolution;
  for (int i = 0; i < 24; ++i) revolution.push_back(0.05 + 2 * M_PI * i / 24);
  std::map<int, double> worst;
  for (int K : {1, 2, 3, 5, 9, 17}) {
    for (const std::vector<double>& angles : {std::vector<double>{0.0, 1.2, 2.5}, revolution}) {
      const std::vector<PinPosition> pins = compareModalRodWithTheFullModel(K, false, angles);
      ASSERT_EQ(pins.size(), angles.size());
      for (const PinPosition& p : pins) {
        const double e = p.outOfPlane / p.exactOut - 1;
        if (angles.size() == 3)
          std::printf("K = %d, phi0 %.2f, s = %.5f m, out-of-plane mode 1: modal %.3f Hz, full %.3f Hz (%+.4f %%)\n", K,
                      p.phi0, p.s, hz(p.outOfPlane), hz(p.exactOut), 100 * e);
        worst[K] = std::max(worst[K], std::abs(e));
        if (K == 17) EXPECT_NEAR(p.outOfPlane / p.exactOut, 1.0, 1e-3) << "K 17, phi0 " << p.phi0 << ", s " << p.s;
        for (int k = 0; k < 2; ++k)  // the in-plane modes keep their accuracy
          EXPECT_NEAR(p.inPlane[k] / p.exactIn[k], 1.0, 1e-3) << "K " << K << " phi0 " << p.phi0;
      }
    }
    std::printf("K = %d: worst out-of-plane error %.4f %% (the three positions and 24 crank angles)\n", K,
                100 * worst[K]);
  }
  // More stations, closer together: better at every step (Ritz spaces of
  // finer station sets; the mesh follows the stations).
  EXPECT_LT(worst[3], worst[1]);
  EXPECT_LT(worst[5], worst[3]);
  EXPECT_LT(worst[9], worst[5]);
  EXPECT_LT(worst[17], worst[9]);
}

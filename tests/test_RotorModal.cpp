// Modal analysis of Simbody rotors: gyroscopic whirl against the analytic
// spinning Rayleigh beam, the overhung disk against the element layer's
// state-space solution, critical speeds from the Campbell diagram, and the
// paper's geared rotor (independent pure-Eigen assembly, pressure-angle
// independence with isotropic bearings, dependence with anisotropic ones).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "published/FriswellExample591.h"
#include "flexmech/element/BeamModel.h"
#include "flexmech/element/ModalSolver.h"
#include "flexmech/forces/Bearing.h"
#include "flexmech/analyses/Campbell.h"
#include "flexmech/bodies/FlexibleShaft.h"
#include "paper/PaperGearedRotor.h"
#include "flexmech/analyses/RotorModel.h"
#include "flexmech/analyses/ConstrainedLinearization.h"

namespace {

using flexmech::BeamProperties;
using flexmech::ComplexMode;
using flexmech::FlexibleShaft;
using flexmech::LinearizationMethod;
using flexmech::NodeCoordinates;
using flexmech::ShaftDescription;
using flexmech::Whirl;

struct Rig {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter;
  SimTK::GeneralForceSubsystem forces;
  Rig() : matter(system), forces(system) {}
};

std::vector<ComplexMode> oscillating(const std::vector<ComplexMode>& all, double above = 1.0) {
  std::vector<ComplexMode> out;
  for (const auto& m : all)
    if (m.dampedFrequency > above) out.push_back(m);
  return out;
}

// Spinning simply supported Rayleigh shaft, mode n (k = n pi / L):
//   (rhoA + rhoId k^2) w^2 -/+ rhoIp Omega k^2 w - EI k^4 = 0,
// forward (+) and backward (-) whirl roots.
struct RayleighWhirl {
  double forward, backward;
};
RayleighWhirl rayleighWhirl(const BeamProperties& p, double L, int n, double spin) {
  const double k = n * M_PI / L;
  const double a = p.rhoA + p.rhoIy * k * k, b = p.rhoIp * spin * k * k, c = p.EIy * k * k * k * k;
  const double root = std::sqrt(b * b + 4 * a * c);
  return {(b + root) / (2 * a), (-b + root) / (2 * a)};
}

// Simply supported Rayleigh shaft: end nodes pinned (tilts and spin, no
// translation), interior nodes the paper's five coordinates.
struct SimplySupported {
  Rig rig;
  FlexibleShaft shaft;
  flexmech::RotorModel model;
  SimplySupported(const BeamProperties& p, double L, int n)
      : shaft(rig.matter, rig.forces, describe(p, L, n)), model(rig.system) {
    model.addShaft(shaft);
  }
  static ShaftDescription describe(const BeamProperties& p, double L, int n) {
    ShaftDescription d = ShaftDescription::uniform(L, n, p, "simply supported");
    d.nodeCoordinates = {{0, NodeCoordinates::Pinned}, {n, NodeCoordinates::Pinned}};
    return d;
  }
};

BeamProperties rayleighSteel(double radius) {
  return BeamProperties::from(flexmech::Material::fromModuli(207e9, 79.5e9, 7800),
                              flexmech::CrossSection::solidCircle(radius, 0.3), flexmech::BeamTheory::Rayleigh);
}

}  // namespace

// Analytic benchmark (validation/published/README.md explains why it is not a
// published table): first two forward/backward whirl pairs of a spinning
// simply supported Rayleigh shaft, L = 1 m, r = 50 mm, Omega = 5000 rad/s.
TEST(RotorModal, SpinningSimplySupportedShaftMatchesAnalyticWhirl) {
  const double L = 1.0, spin = 5000;
  const BeamProperties p = rayleighSteel(0.05);
  SimplySupported s(p, L, 40);
  const auto modes = oscillating(s.model.calcModes(spin));
  std::vector<double> forward, backward;
  for (const auto& m : modes) {
    if (m.whirl == Whirl::Forward) forward.push_back(m.dampedFrequency);
    if (m.whirl == Whirl::Backward) backward.push_back(m.dampedFrequency);
  }
  ASSERT_GE(forward.size(), 2u);
  ASSERT_GE(backward.size(), 2u);
  for (int n = 1; n <= 2; ++n) {
    const RayleighWhirl exact = rayleighWhirl(p, L, n, spin);
    EXPECT_NEAR(forward[n - 1] / exact.forward, 1.0, n == 1 ? 5e-4 : 2e-3) << "mode " << n;
    EXPECT_NEAR(backward[n - 1] / exact.backward, 1.0, n == 1 ? 5e-4 : 2e-3) << "mode " << n;
    const double split = forward[n - 1] - backward[n - 1], exactSplit = exact.forward - exact.backward;
    EXPECT_NEAR(split / exactSplit, 1.0, 0.02) << "gyroscopic split, mode " << n;
    std::printf("Rayleigh shaft mode %d: forward %.3f (exact %.3f), backward %.3f (exact %.3f) rad/s\n", n,
                forward[n - 1], exact.forward, backward[n - 1], exact.backward);
  }
}

// The 1x forward critical speed from the Campbell diagram: w = Omega in the
// whirl equation gives Omega_c = sqrt(EI k^4 / (rhoA + (rhoId - rhoIp) k^2)).
TEST(RotorModal, CampbellDiagramFindsTheForwardCriticalSpeed) {
  const double L = 1.0;
  const BeamProperties p = rayleighSteel(0.05);
  SimplySupported s(p, L, 16);
  std::vector<double> speeds;
  for (int j = 0; j <= 40; ++j) speeds.push_back(50.0 * j);
  const auto diagram = flexmech::calcCampbellDiagram(
      [&](double w) { return oscillating(s.model.calcModes(w, LinearizationMethod::ForceElements)); }, speeds, 4);
  const double k = M_PI / L;
  const double exact = std::sqrt(p.EIy * std::pow(k, 4) / (p.rhoA + (p.rhoIy - p.rhoIp) * k * k));
  const auto critical = flexmech::findCriticalSpeeds(diagram, {1.0});
  const flexmech::CriticalSpeed* forward = nullptr;
  for (const auto& c : critical)
    if (c.whirl == Whirl::Forward && (!forward || c.speed < forward->speed)) forward = &c;
  ASSERT_NE(forward, nullptr);
  EXPECT_NEAR(forward->speed / exact, 1.0, 2e-3);
  // Backward 1x crossing lies below the non-spinning frequency.
  bool backward = false;
  for (const auto& c : critical) backward = backward || (c.whirl == Whirl::Backward && c.speed < exact);
  EXPECT_TRUE(backward);
}

// Overhung disk on a flexible shaft on two damped bearings: every mode of the
// Simbody model equals the element layer's gyroscopic state-space solution
// with the same lumping, whirl labels included.
TEST(RotorModal, OverhungDiskMatchesElementLayerStateSpace) {
  const BeamProperties p = BeamProperties::from(flexmech::Material::fromModuli(207e9, 79.5e9, 7800),
                                                flexmech::CrossSection::solidCircle(0.015, 0.3));
  const flexmech::RigidDisk disk{5.0, 0.05, 0.03};
  Rig rig;
  ShaftDescription d = ShaftDescription::uniform(0.5, 10, p, "overhung");
  d.disks.push_back({10, disk});
  FlexibleShaft shaft(rig.matter, rig.forces, d);
  auto b0 = flexmech::Bearing::isotropic(rig.forces, shaft, 0, 5e6, 200);
  auto b7 = flexmech::Bearing::isotropic(rig.forces, shaft, 7, 5e6, 200);
  flexmech::RotorModel model(rig.system);
  model.addShaft(shaft);
  model.addBearing(b0);
  model.addBearing(b7);

  flexmech::BeamModel beam = d.toBeamModel();
  beam.addBearing(0, 5e6 * Eigen::Matrix2d::Identity(), 200 * Eigen::Matrix2d::Identity());
  beam.addBearing(7, 5e6 * Eigen::Matrix2d::Identity(), 200 * Eigen::Matrix2d::Identity());
  beam.setCarriedDofs(flexmech::carriedDofs(NodeCoordinates::LateralTorsion));
  const auto ref = beam.assemble(d.mass);
  for (double spin : {1000.0, 3000.0}) {
    const auto simbody = oscillating(model.calcModes(spin));
    const auto eigen = oscillating(flexmech::calcSpinningModes(ref, spin));
    ASSERT_GE(simbody.size(), 8u);
    int forward = 0, backward = 0;
    for (size_t k = 0; k < 8; ++k) {
      EXPECT_NEAR(simbody[k].dampedFrequency / eigen[k].dampedFrequency, 1.0, 1e-7) << k;
      EXPECT_NEAR(simbody[k].dampingRatio, eigen[k].dampingRatio, 1e-7) << k;
      EXPECT_EQ(simbody[k].whirl, eigen[k].whirl) << "mode " << k;
      forward += simbody[k].whirl == Whirl::Forward;
      backward += simbody[k].whirl == Whirl::Backward;
    }
    EXPECT_GE(forward, 3);
    EXPECT_GE(backward, 3);
  }
}

namespace {

// The paper's geared rotor assembled independently from the element layer: two
// BeamModels side by side, the mesh k_h h h^T on (V, W, phi) of the gears, the
// driven shaft's gyroscopic matrix at its counter-rotating speed, and the
// prescribed spin of station 1 eliminated.
struct EigenGearedRotor {
  Eigen::MatrixXd M, K, C;
};
EigenGearedRotor eigenGearedRotor(const flexmech::GearedRotorParameters& p) {
  const BeamProperties props = [&] {
    auto s = flexmech::CrossSection::solidCircle(p.shaftRadius, 0.3);
    s.setShearFactor(p.shearFactor);
    return BeamProperties::from(flexmech::Material::fromModuli(p.youngsModulus, p.shearModulus, p.density), s);
  }();
  auto shaftModel = [&](const std::vector<double>& x, int bearing2) {
    flexmech::BeamModel m(x, std::vector<BeamProperties>(x.size() - 1, props));
    m.addDisk(2, p.gear);
    m.addBearing(0, p.bearingStiffness, p.bearingDamping);
    m.addBearing(bearing2, p.bearingStiffness, p.bearingDamping);
    m.setCarriedDofs({flexmech::Uy, flexmech::Uz, flexmech::Rx, flexmech::Ry, flexmech::Rz});
    return m;
  };
  const auto s1 = shaftModel(p.drivingStations, 4).assemble(p.mass);
  const auto s2 = shaftModel(p.drivenStations, 4).assemble(p.mass);
  const int n1 = static_cast<int>(s1.M.rows()), n = n1 + static_cast<int>(s2.M.rows());
  const double ratio = -double(p.mesh.teeth1) / p.mesh.teeth2;
  EigenGearedRotor g;
  g.M = g.K = g.C = Eigen::MatrixXd::Zero(n, n);
  g.M.topLeftCorner(n1, n1) = s1.M;
  g.M.bottomRightCorner(n - n1, n - n1) = s2.M;
  g.K.topLeftCorner(n1, n1) = s1.K;
  g.K.bottomRightCorner(n - n1, n - n1) = s2.K;
  g.C.topLeftCorner(n1, n1) = s1.C + p.speed * s1.G;
  g.C.bottomRightCorner(n - n1, n - n1) = s2.C + ratio * p.speed * s2.G;
  // Mesh: h = [s, c, r1, -s, -c, r2] with the line of action rotated by the
  // pressure angle from the normal to the centre line (here written from the
  // geometry: n = sin(phi_p) d + cos(phi_p) t, d along the centre line).
  const double th = p.mesh.centreLineAngle, pa = p.mesh.pressureAngle;
  const Eigen::Vector2d dir(std::cos(th), std::sin(th)), t(-std::sin(th), std::cos(th));
  const Eigen::Vector2d lineOfAction = std::sin(pa) * dir + std::cos(pa) * t;
  const int idx[6] = {s1.indexOf(2, flexmech::Uy),      s1.indexOf(2, flexmech::Uz),
                      s1.indexOf(2, flexmech::Rx),      n1 + s2.indexOf(2, flexmech::Uy),
                      n1 + s2.indexOf(2, flexmech::Uz), n1 + s2.indexOf(2, flexmech::Rx)};
  const double h[6] = {lineOfAction(0),  lineOfAction(1),  p.mesh.baseRadius1,
                       -lineOfAction(0), -lineOfAction(1), p.mesh.baseRadius2};
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 6; ++b) {
      g.K(idx[a], idx[b]) += p.mesh.meshStiffness * h[a] * h[b];
      g.C(idx[a], idx[b]) += p.mesh.meshDamping * h[a] * h[b];
    }
  // Prescribed speed at station 1: drop node 0's spin of the driving shaft.
  const int drop = s1.indexOf(0, flexmech::Rx);
  auto without = [&](const Eigen::MatrixXd& A) {
    Eigen::MatrixXd R(n - 1, n - 1);
    for (int i = 0, ri = 0; i < n; ++i) {
      if (i == drop) continue;
      for (int j = 0, rj = 0; j < n; ++j) {
        if (j == drop) continue;
        R(ri, rj++) = A(i, j);
      }
      ++ri;
    }
    return R;
  };
  g.M = without(g.M);
  g.K = without(g.K);
  g.C = without(g.C);
  return g;
}

std::vector<double> firstFrequencies(const std::vector<ComplexMode>& modes, int count) {
  std::vector<double> f;
  for (const auto& m : modes)
    if (m.dampedFrequency > 1e-3 && static_cast<int>(f.size()) < count) f.push_back(m.dampedFrequency);
  return f;
}

}  // namespace

// The paper's geared rotor (NOTES.md data, E = 207 GPa, prescribed speed at
// station 1): both linearization routes agree, its first ten damped natural
// frequencies at 100 rad/s equal an independent pure-Eigen assembly, and they
// are printed for the closing note.
TEST(RotorModal, PapersGearedRotorFirstTenFrequencies) {
  flexmech::PaperGearedRotor rotor;
  const flexmech::RotorModel& model = rotor.getRotorModel();
  const auto fd = model.linearize(100, LinearizationMethod::FiniteDifference);
  const auto fe = model.linearize(100, LinearizationMethod::ForceElements);
  EXPECT_LT((fd.K - fe.K).norm(), 1e-7 * fe.K.norm());
  EXPECT_LT((fd.C - fe.C).norm(), 1e-6 * fe.C.norm());
  EXPECT_EQ(fd.coordinates.size(), 54u);  // 11 nodes x 5, minus the prescribed spin

  const auto simbody = flexmech::calcStateSpaceModes(fd.M, fd.C, fd.K, fd.whirlPairs);
  const EigenGearedRotor ref = eigenGearedRotor(rotor.getParameters());
  const auto eigen = flexmech::calcStateSpaceModes(ref.M, ref.C, ref.K);
  const auto fs = firstFrequencies(simbody, 10), fr = firstFrequencies(eigen, 10);
  ASSERT_EQ(fs.size(), 10u);
  ASSERT_EQ(fr.size(), 10u);
  int k = 0;
  for (const auto& m : simbody) {
    if (!(m.dampedFrequency > 1e-3)) continue;
    EXPECT_NEAR(fs[k] / fr[k], 1.0, 1e-8) << "mode " << k + 1;
    std::printf("paper geared rotor mode %2d: %12.4f rad/s = %10.4f Hz, zeta = %.5f, %s\n", k + 1, m.dampedFrequency,
                m.dampedFrequency / (2 * M_PI), m.dampingRatio, toString(m.whirl));
    if (++k == 10) break;
  }
}

// Rao, Chang & Shiau (1995): with isotropic bearings the natural frequencies
// do not depend on the pressure angle (rotating the line of action is a
// rotation of the whole axisymmetric system); with anisotropic bearings they do.
TEST(RotorModal, PressureAngleMattersOnlyWithAnisotropicBearings) {
  auto frequencies = [](double pressureAngle, const Eigen::Matrix2d& K) {
    flexmech::GearedRotorParameters p;
    p.mesh.pressureAngle = pressureAngle;
    p.bearingStiffness = K;
    flexmech::PaperGearedRotor rotor(p);
    return firstFrequencies(rotor.getRotorModel().calcModes(100, LinearizationMethod::ForceElements), 12);
  };
  const Eigen::Matrix2d iso = 1e6 * Eigen::Matrix2d::Identity();
  Eigen::Matrix2d aniso = iso;
  aniso(1, 1) = 1e7;
  const auto f0 = frequencies(0, iso), fa0 = frequencies(0, aniso);
  for (double deg : {22.5, 45.0}) {
    const auto f = frequencies(deg * M_PI / 180, iso);
    for (size_t k = 0; k < f0.size(); ++k) EXPECT_NEAR(f[k] / f0[k], 1.0, 1e-9) << deg << " deg, mode " << k;
    const auto fa = frequencies(deg * M_PI / 180, aniso);
    double change = 0;
    for (size_t k = 0; k < fa0.size(); ++k) change = std::max(change, std::abs(fa[k] / fa0[k] - 1));
    EXPECT_GT(change, 1e-3) << deg << " deg";
  }
}

// Composition: a rigid body welded to a node body (here an axisymmetric hub,
// centroid on the axis) is an ordinary Simbody body, and the rotor's modes
// equal those of the same hub given to the shaft as a RigidDisk.
TEST(RotorModal, WeldedBodyActsLikeTheEquivalentDisk) {
  const BeamProperties p = BeamProperties::from(flexmech::Material::fromModuli(207e9, 79.5e9, 7800),
                                                flexmech::CrossSection::solidCircle(0.015, 0.3));
  const flexmech::RigidDisk hub{2.0, 0.004, 0.0025};
  auto modes = [&](bool welded) {
    Rig rig;
    ShaftDescription d = ShaftDescription::uniform(0.4, 8, p, "shaft with hub");
    if (!welded) d.disks.push_back({8, hub});
    FlexibleShaft shaft(rig.matter, rig.forces, d);
    if (welded) {
      const SimTK::Body::Rigid body(SimTK::MassProperties(
          hub.mass, SimTK::Vec3(0), SimTK::Inertia(hub.polarInertia, hub.diametralInertia, hub.diametralInertia)));
      SimTK::MobilizedBody::Weld(shaft.updNodeBody(8), SimTK::Transform(), body, SimTK::Transform());
    }
    auto b0 = flexmech::Bearing::isotropic(rig.forces, shaft, 0, 2e6, 100);
    auto b6 = flexmech::Bearing::isotropic(rig.forces, shaft, 6, 2e6, 100);
    flexmech::RotorModel model(rig.system);
    model.addShaft(shaft);
    model.addBearing(b0);
    model.addBearing(b6);
    return oscillating(model.calcModes(2000));
  };
  const auto a = modes(true), b = modes(false);
  ASSERT_GE(a.size(), 10u);
  for (size_t k = 0; k < 10; ++k) {
    EXPECT_NEAR(a[k].dampedFrequency / b[k].dampedFrequency, 1.0, 1e-8) << k;
    EXPECT_NEAR(a[k].dampingRatio, b[k].dampingRatio, 1e-8) << k;
  }
}

namespace {

// The modes of a shaft on two bearings with cross-coupled K and C, the one at
// node 6 either to Ground or to a pedestal welded to Ground at an angle (the
// bearing frame H at the node's station with the shaft frame's orientation).
std::vector<ComplexMode> twoBearingModes(const ShaftDescription& d, bool toPedestal) {
  Eigen::Matrix2d K, C;
  K << 3e6, 4e5, -2e5, 1e6;
  C << 150, 10, 10, 80;
  Rig rig;
  FlexibleShaft shaft(rig.matter, rig.forces, d);
  flexmech::Bearing b0(rig.forces, shaft, 0, K, C);
  flexmech::Bearing b6;
  flexmech::RotorModel model(rig.system);
  if (toPedestal) {
    const SimTK::Body::Rigid heavy(SimTK::MassProperties(50, SimTK::Vec3(0), SimTK::Inertia(1)));
    const SimTK::Transform X_GP(SimTK::Rotation(0.7, SimTK::XAxis), SimTK::Vec3(0.2, 0.3, -0.1));
    SimTK::MobilizedBody::Weld pedestal(rig.matter.Ground(), X_GP, heavy, SimTK::Transform());
    const SimTK::Transform X_PH = ~X_GP * SimTK::Transform(SimTK::Vec3(shaft.getStation(6), 0, 0));
    b6 = flexmech::Bearing(rig.forces, shaft, 6, pedestal, X_PH, K, C);
  } else {
    b6 = flexmech::Bearing(rig.forces, shaft, 6, K, C);
    model.addBearing(b6);
  }
  model.addShaft(shaft);
  model.addBearing(b0);
  return oscillating(model.calcModes(1500));
}

void expectSameModes(const std::vector<ComplexMode>& a, const std::vector<ComplexMode>& b, size_t count) {
  ASSERT_GE(a.size(), count);
  ASSERT_GE(b.size(), count);
  for (size_t k = 0; k < count; ++k) {
    EXPECT_NEAR(a[k].dampedFrequency / b[k].dampedFrequency, 1.0, 1e-7) << k;
    EXPECT_NEAR(a[k].dampingRatio, b[k].dampingRatio, 1e-7) << k;
  }
}

}  // namespace

// A bearing to a housing body: a pedestal welded to Ground, with the bearing
// frame placed at the node's station in the pedestal, gives exactly the modes
// of the same bearing to Ground (the general path measures the deflection from
// frames and applies the force pair by body forces).
TEST(RotorModal, BearingToAHousingBodyEqualsBearingToGround) {
  const BeamProperties p = BeamProperties::from(flexmech::Material::fromModuli(207e9, 79.5e9, 7800),
                                                flexmech::CrossSection::solidCircle(0.015, 0.3));
  const ShaftDescription d = ShaftDescription::uniform(0.4, 6, p, "shaft");
  expectSameModes(twoBearingModes(d, true), twoBearingModes(d, false), 10);
}

// The same on a modal shaft (no node body: the bearing reads the node's (V, W)
// from the modal coordinates and applies the force as their generalized forces):
// a pedestal welded to Ground gives the modes of the bearing to Ground; and on a
// pedestal that moves (on springs, undamped bearings) the energy of the shaft,
// the pedestal, its springs and the bearing is kept, which holds only if the
// pedestal takes exactly the reaction the node feels.
TEST(RotorModal, BearingToAHousingOnAModalShaftEqualsBearingToGroundAndKeepsEnergy) {
  const BeamProperties p = BeamProperties::from(flexmech::Material::fromModuli(207e9, 79.5e9, 7800),
                                                flexmech::CrossSection::solidCircle(0.015, 0.3));
  ShaftDescription d = ShaftDescription::uniform(0.4, 6, p, "shaft");
  d.representation = flexmech::BeamRepresentation::Modal;
  d.modal.modes = 6;
  d.modal.basisElements = 24;
  d.modalInterfaceNodes = {0, 6};
  expectSameModes(twoBearingModes(d, true), twoBearingModes(d, false), 6);
  const Eigen::Matrix2d K = (Eigen::Matrix2d() << 3e6, 4e5, -2e5, 1e6).finished();

  // A moving pedestal: a 5 kg body on a Translation with springs to Ground, the
  // bearing at node 6 undamped, the shaft deflected and let go.
  Rig rig;
  FlexibleShaft shaft(rig.matter, rig.forces, d);
  flexmech::Bearing b0(rig.forces, shaft, 0, K.transpose() * 0.5 + K * 0.5, Eigen::Matrix2d::Zero());
  const SimTK::Body::Rigid light(SimTK::MassProperties(5, SimTK::Vec3(0), SimTK::Inertia(0.1)));
  SimTK::MobilizedBody::Translation pedestal(rig.matter.Ground(), SimTK::Transform(SimTK::Vec3(0.4, 0, 0)), light,
                                             SimTK::Transform());
  for (int k = 0; k < 3; ++k)
    SimTK::Force::MobilityLinearSpring(rig.forces, pedestal, SimTK::MobilizerUIndex(k), 2e6, 0);
  const flexmech::Bearing b6(rig.forces, shaft, 6, pedestal, SimTK::Transform(), 2e6 * Eigen::Matrix2d::Identity(),
                             Eigen::Matrix2d::Zero());
  SimTK::State s = rig.system.realizeTopology();
  const flexmech::ModalCarriers& lateral = shaft.getModalBlocks().at(0);
  Eigen::VectorXd eta = Eigen::VectorXd::Zero(lateral.getNumCoordinates());
  eta(0) = 1e-3;
  eta(1) = -5e-4;
  lateral.setQ(s, eta);
  pedestal.setOneQ(s, 1, 2e-4);  // about the shaft's own deflection at node 6
  SimTK::RungeKuttaMersonIntegrator integ(rig.system);
  integ.setAccuracy(1e-10);
  SimTK::TimeStepper ts(rig.system, integ);
  ts.initialize(s);
  rig.system.realize(integ.getState(), SimTK::Stage::Dynamics);
  const double E0 = rig.system.calcEnergy(integ.getState());
  ts.stepTo(0.05);
  rig.system.realize(integ.getState(), SimTK::Stage::Dynamics);
  const double E1 = rig.system.calcEnergy(integ.getState());
  EXPECT_GT(std::abs(b6.calcDeflection(integ.getState())(0)) + std::abs(b6.calcDeflection(integ.getState())(1)), 0);
  std::printf("modal shaft on a moving pedestal: E0 %.9g J, |E - E0| / E0 after 0.05 s %.2e\n", E0,
              std::abs(E1 - E0) / E0);
  // Measured: 7e-11; without the pedestal's reaction -F, 2.3e-4.
  EXPECT_NEAR(E1, E0, 1e-7 * E0);
}

// A shaft whose parent is a user body (a frame welded to Ground at an angle),
// with its bearings to that body, has the modes of the same shaft on Ground.
TEST(RotorModal, ShaftOnAUserParentBodyEqualsShaftOnGround) {
  const BeamProperties p = BeamProperties::from(flexmech::Material::fromModuli(207e9, 79.5e9, 7800),
                                                flexmech::CrossSection::solidCircle(0.015, 0.3));
  auto modes = [&](bool onFrame) {
    Rig rig;
    const ShaftDescription d = ShaftDescription::uniform(0.4, 6, p, "shaft");
    flexmech::RotorModel model(rig.system);
    std::vector<flexmech::Bearing> bearings;
    if (onFrame) {
      const SimTK::Body::Rigid frameBody(SimTK::MassProperties(10, SimTK::Vec3(0), SimTK::Inertia(1)));
      SimTK::MobilizedBody::Weld frame(rig.matter.Ground(),
                                       SimTK::Transform(SimTK::Rotation(0.4, SimTK::ZAxis), SimTK::Vec3(1, 2, 3)),
                                       frameBody, SimTK::Transform());
      const SimTK::Transform X_PS(SimTK::Rotation(-0.3, SimTK::YAxis), SimTK::Vec3(0.1, 0, 0));
      FlexibleShaft shaft(rig.matter, rig.forces, d, frame, X_PS);
      for (int node : {0, 6})
        bearings.emplace_back(rig.forces, shaft, node, frame,
                              X_PS * SimTK::Transform(SimTK::Vec3(shaft.getStation(node), 0, 0)),
                              2e6 * Eigen::Matrix2d::Identity(), 120 * Eigen::Matrix2d::Identity());
      model.addShaft(shaft);
      return oscillating(model.calcModes(1500));
    }
    FlexibleShaft shaft(rig.matter, rig.forces, d);
    for (int node : {0, 6}) bearings.push_back(flexmech::Bearing::isotropic(rig.forces, shaft, node, 2e6, 120));
    model.addShaft(shaft);
    return oscillating(model.calcModes(1500));
  };
  const auto a = modes(true), b = modes(false);
  ASSERT_GE(a.size(), 10u);
  for (size_t k = 0; k < 10; ++k) {
    EXPECT_NEAR(a[k].dampedFrequency / b[k].dampedFrequency, 1.0, 1e-7) << k;
    EXPECT_NEAR(a[k].dampingRatio, b[k].dampingRatio, 1e-7) << k;
    EXPECT_EQ(a[k].whirl, b[k].whirl) << k;
  }
}

// Published benchmark (validation/published/README.md): Friswell et al. (2010)
// Example 5.9.1. The Simbody model with node-body inertia (rigid half elements, 24
// elements) within 1 % of the published frequencies at 0 and 4000 rev/min.
TEST(RotorModal, PublishedBenchmarkFriswellExample591) {
  using B = flexmech::published::Friswell591;
  const flexmech::Material m = flexmech::Material::fromModuli(B::E, B::G, B::density);
  const BeamProperties p =
      BeamProperties::from(m, flexmech::CrossSection::solidCircle(B::diameter / 2, m.calcPoissonRatio()));
  const int n = 24;
  ShaftDescription d = ShaftDescription::uniform(B::length, n, p, "Friswell 5.9.1");
  for (int i = 0; i < 2; ++i) {
    flexmech::RigidDisk disk;
    B::diskInertia(i, disk.mass, disk.polarInertia, disk.diametralInertia);
    d.disks.push_back({static_cast<int>(std::lround(B::diskStation[i] / B::length * n)), disk});
  }
  Rig rig;
  FlexibleShaft shaft(rig.matter, rig.forces, d);
  std::vector<flexmech::Bearing> bearings;
  for (int node : {0, n})
    bearings.push_back(flexmech::Bearing::isotropic(rig.forces, shaft, node, B::bearingStiffness, 0.0));
  flexmech::RotorModel model(rig.system);
  model.addShaft(shaft);
  for (const auto& b : bearings) model.addBearing(b);
  auto lateral = [](const std::vector<ComplexMode>& all) {
    std::vector<double> f;
    for (const auto& mode : all)
      if (mode.dampedFrequency > 1.0 && mode.whirl != Whirl::None) f.push_back(mode.dampedFrequency);
    return f;
  };
  const auto still = lateral(model.calcModes(1e-6));  // spin ~0: whirl pairs still labelled
  const auto spinning = lateral(model.calcModes(B::speed4000rpm));
  ASSERT_GE(still.size(), 6u);
  ASSERT_GE(spinning.size(), 6u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(still[2 * k] / B::at0rpm[k], 1.0, 0.01) << "0 rpm mode " << k + 1;
    EXPECT_NEAR(still[2 * k + 1] / B::at0rpm[k], 1.0, 0.01) << "0 rpm mode " << k + 1;
  }
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(spinning[k] / B::at4000rpm[k], 1.0, 0.01) << "4000 rpm mode " << k + 1;
    std::printf("Friswell 5.9.1 at 4000 rpm, mode %d: %.3f rad/s (published %.3f, %+.3f %%)\n", k + 1, spinning[k],
                B::at4000rpm[k], 100 * (spinning[k] / B::at4000rpm[k] - 1));
  }
}

// A constraint of the user's own is reduced through the null space of its Jacobian
// (issue 16; it used to be refused): the modes equal those of linearizeConstrained
// (ConstrainedLinearization.h, unloaded) about the same steady-spin state, and come
// back on the labelled coordinates with the held mobility at rest and whirl labels.
TEST(RotorModal, UserConstraintIsReducedAsLinearizeConstrainedDoes) {
  const BeamProperties p = BeamProperties::from(flexmech::Material::fromModuli(207e9, 79.5e9, 7800),
                                                flexmech::CrossSection::solidCircle(0.015, 0.3));
  Rig rig;
  FlexibleShaft shaft(rig.matter, rig.forces, ShaftDescription::uniform(0.5, 4, p));
  auto b0 = flexmech::Bearing::isotropic(rig.forces, shaft, 0, 5e6, 200);
  auto b4 = flexmech::Bearing::isotropic(rig.forces, shaft, 4, 5e6, 200);
  SimTK::Constraint::ConstantSpeed hold(shaft.updNodeBody(2), SimTK::MobilizerUIndex(0), 0.0);
  flexmech::RotorModel model(rig.system);
  model.addShaft(shaft);
  model.addBearing(b0);
  model.addBearing(b4);
  const flexmech::LinearizedRotor lin = model.linearize(100.0);
  const int n = static_cast<int>(lin.coordinates.size());
  ASSERT_EQ(lin.basis.cols(), n - 1);
  const std::vector<flexmech::ComplexMode> modes = flexmech::calcRotorModes(lin);

  flexmech::ConstrainedLinearizationOptions options;
  options.operatingLoads = false;
  const flexmech::ConstrainedLinearization c =
      flexmech::linearizeConstrained(rig.system, model.calcSteadySpinState(100.0), options);
  const std::vector<flexmech::ComplexMode> reference = flexmech::calcStateSpaceModes(c.Mr, c.Cr, c.Kr);
  const int held = lin.indexOfMobility(shaft.getNodeBody(2).getMobilizedBodyIndex(), 0);
  ASSERT_GE(held, 0);
  int compared = 0, labelled = 0;
  for (size_t k = 0; k < modes.size() && compared < 8; ++k) {
    if (modes[k].dampedFrequency <= 0) continue;
    EXPECT_NEAR(modes[k].dampedFrequency, reference[k].dampedFrequency, 1e-6 * reference[k].dampedFrequency) << k;
    EXPECT_NEAR(modes[k].dampingRatio, reference[k].dampingRatio, 1e-6 * std::abs(reference[k].dampingRatio) + 1e-9)
        << k;
    EXPECT_LT(std::abs(modes[k].shape(held)), 1e-9) << k;
    labelled += modes[k].whirl != flexmech::Whirl::None;
    ++compared;
  }
  EXPECT_EQ(compared, 8);
  EXPECT_GT(labelled, 0);
}

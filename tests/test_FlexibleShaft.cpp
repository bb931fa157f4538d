// The Simbody shaft against the pure-Eigen element layer: mobilizer kinematics
// against the paper's rotation sequence written out here, linearized matrices
// and modes against BeamModel with the same lumping, convergence to the
// consistent-mass reference, and input checks.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "flexmech/element/BeamModel.h"
#include "flexmech/element/ModalSolver.h"
#include "flexmech/forces/Bearing.h"
#include "flexmech/bodies/FlexibleShaft.h"
#include "flexmech/analyses/RotorModel.h"

namespace {

using flexmech::BeamModel;
using flexmech::BeamProperties;
using flexmech::FlexibleShaft;
using flexmech::LinearizationMethod;
using flexmech::MassRepresentation;
using flexmech::NodeCoordinates;
using flexmech::ShaftDescription;

BeamProperties steel(double radius, flexmech::BeamTheory theory = flexmech::BeamTheory::Timoshenko) {
  return BeamProperties::from(flexmech::Material::fromModuli(207e9, 79.5e9, 7800),
                              flexmech::CrossSection::solidCircle(radius, 0.3), theory);
}

struct Rig {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter;
  SimTK::GeneralForceSubsystem forces;
  Rig() : matter(system), forces(system) {}
};

double relDiff(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  return (A - B).norm() / std::max(B.norm(), 1e-300);
}

// Reorder BeamModel's reduced matrix into the Simbody linearization's coordinate order.
Eigen::MatrixXd reorder(const flexmech::SystemMatrices& s, const Eigen::MatrixXd& A,
                        const flexmech::LinearizedRotor& lin) {
  const int n = static_cast<int>(lin.coordinates.size());
  Eigen::MatrixXd R(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int bi = s.indexOf(lin.coordinates[i].node, lin.coordinates[i].dof);
      const int bj = s.indexOf(lin.coordinates[j].node, lin.coordinates[j].dof);
      EXPECT_GE(bi, 0);
      EXPECT_GE(bj, 0);
      R(i, j) = A(bi, bj);
    }
  return R;
}

}  // namespace

// Each node kind places its body exactly at R_GB = R_GS Rz(Gamma) Ry(B) Rx(phi),
// p = X_GS (x + u, V, W), with a large spin on the last axis.
TEST(FlexibleShaft, NodeKinematicsFollowThePapersRotationSequence) {
  struct Case {
    NodeCoordinates c;
    flexmech::LateralTorsionMobilizer m;
  };
  const Case cases[] = {{NodeCoordinates::Full6, flexmech::LateralTorsionMobilizer::FunctionBased},
                        {NodeCoordinates::LateralTorsion, flexmech::LateralTorsionMobilizer::FunctionBased},
                        {NodeCoordinates::LateralTorsion, flexmech::LateralTorsionMobilizer::BushingWithLockedAxial},
                        {NodeCoordinates::LateralOnly, flexmech::LateralTorsionMobilizer::FunctionBased},
                        {NodeCoordinates::TorsionOnly, flexmech::LateralTorsionMobilizer::FunctionBased},
                        {NodeCoordinates::Pinned, flexmech::LateralTorsionMobilizer::FunctionBased}};
  for (const Case& k : cases) {
    Rig rig;
    ShaftDescription d = ShaftDescription::uniform(0.4, 2, steel(0.02));
    d.coordinates = k.c;
    d.lateralTorsionMobilizer = k.m;
    const SimTK::Transform X_GS(SimTK::Rotation(0.3, SimTK::YAxis) * SimTK::Rotation(-0.2, SimTK::XAxis),
                                SimTK::Vec3(0.1, 0.2, 0.3));
    FlexibleShaft shaft(rig.matter, rig.forces, d, X_GS);
    rig.system.realizeTopology();
    SimTK::State s = rig.system.getDefaultState();
    const double value[6] = {0.003, 0.01, -0.02, 123.4, 0.05, -0.04};  // u V W phi B Gamma
    double v[6] = {0, 0, 0, 0, 0, 0};
    const int node = 1;
    for (int dof = 0; dof < 6; ++dof)
      if (shaft.carries(node, dof)) {
        shaft.setNodeDisplacement(s, node, dof, value[dof]);
        v[dof] = value[dof];
      }
    rig.system.realize(s, SimTK::Stage::Position);
    const SimTK::Transform X_GB = shaft.getNodeBody(node).getBodyTransform(s);
    const SimTK::Rotation R = X_GS.R() * SimTK::Rotation(v[flexmech::Rz], SimTK::ZAxis) *
                              SimTK::Rotation(v[flexmech::Ry], SimTK::YAxis) *
                              SimTK::Rotation(v[flexmech::Rx], SimTK::XAxis);
    const SimTK::Vec3 p = X_GS * SimTK::Vec3(0.2 + v[flexmech::Ux], v[flexmech::Uy], v[flexmech::Uz]);
    EXPECT_LT((X_GB.R().asMat33() - R.asMat33()).norm(), 1e-12) << toString(k.c);
    EXPECT_LT((X_GB.p() - p).norm(), 1e-14) << toString(k.c);
    for (int dof = 0; dof < 6; ++dof)
      EXPECT_NEAR(shaft.getNodeDisplacement(s, node, dof), v[dof], 1e-15) << toString(k.c) << " " << dof;
  }
}

// Linearized Simbody matrices equal BeamModel's (same lumping): M exactly, K
// and C (with the spinning gyroscopic term) to finite-difference precision,
// with cross-coupled anisotropic bearings and a disk; both linearization
// routes; LateralTorsion and Full6 nodes; two lumpings. Damped modes agree too.
TEST(FlexibleShaft, LinearizationEqualsBeamModelWithSameLumping) {
  Eigen::Matrix2d Kb, Cb;
  Kb << 2e6, 3e5, -1e5, 1e6;
  Cb << 300, 20, 20, 100;
  const flexmech::RigidDisk disk{3.0, 0.02, 0.011};
  for (MassRepresentation rep : {MassRepresentation::RigidHalfElements, MassRepresentation::RowSum}) {
    for (NodeCoordinates nc : {NodeCoordinates::LateralTorsion, NodeCoordinates::Full6}) {
      Rig rig;
      ShaftDescription d = ShaftDescription::uniform(0.6, 6, steel(0.02));
      d.mass = rep;
      d.coordinates = nc;
      d.disks.push_back({4, disk});
      FlexibleShaft shaft(rig.matter, rig.forces, d);
      flexmech::Bearing b0(rig.forces, shaft, 0, Kb, Cb), b6(rig.forces, shaft, 6, Kb, Cb);
      flexmech::RotorModel model(rig.system);
      model.addShaft(shaft);
      model.addBearing(b0);
      model.addBearing(b6);

      BeamModel beam = d.toBeamModel();
      beam.addBearing(0, Kb, Cb);
      beam.addBearing(6, Kb, Cb);
      beam.setCarriedDofs(flexmech::carriedDofs(nc));
      const flexmech::SystemMatrices ref = beam.assemble(rep);

      for (double spin : {0.0, 800.0}) {
        for (LinearizationMethod method : {LinearizationMethod::FiniteDifference, LinearizationMethod::ForceElements}) {
          const flexmech::LinearizedRotor lin = model.linearize(spin, method);
          ASSERT_EQ(lin.coordinates.size(), ref.coordinates.size());
          EXPECT_LT(relDiff(lin.M, reorder(ref, ref.M, lin)), 1e-13);
          EXPECT_LT(relDiff(lin.K, reorder(ref, ref.K, lin)), 1e-8);
          const Eigen::MatrixXd Cref = reorder(ref, ref.C + spin * ref.G, lin);
          EXPECT_LT((lin.C - Cref).norm(), 1e-6 * std::max(1.0, Cref.norm()));
        }
        // Oscillating modes only (the free torsional rigid mode is a root near 0).
        auto oscillating = [](const std::vector<flexmech::ComplexMode>& all) {
          std::vector<flexmech::ComplexMode> out;
          for (const auto& m : all)
            if (m.dampedFrequency > 1.0) out.push_back(m);
          return out;
        };
        const auto simbody = oscillating(model.calcModes(spin));
        const auto eigen = oscillating(flexmech::calcSpinningModes(ref, spin));
        int compared = 0;
        for (size_t k = 0; k < eigen.size() && compared < 12; ++k) {
          EXPECT_NEAR(simbody[k].dampedFrequency, eigen[k].dampedFrequency, 1e-7 * eigen[k].dampedFrequency);
          EXPECT_NEAR(simbody[k].dampingRatio, eigen[k].dampingRatio, 1e-7);
          // (Whirl labels are compared in the isotropic overhung-disk test: with
          // these cross-coupled bearings some orbits are nearly straight lines and
          // the sense is decided by rounding.)
          ++compared;
        }
        EXPECT_EQ(compared, 12);
      }
    }
  }
}

// As elements are refined, the lumped Simbody frequencies converge to the
// consistent-mass frequencies of a fine element-layer model.
TEST(FlexibleShaft, LumpedFrequenciesConvergeToConsistentMass) {
  const BeamProperties p = steel(0.02);
  auto lateral = [](const Eigen::VectorXd& omega) {  // distinct nonzero values
    std::vector<double> out;
    for (int i = 0; i < omega.size(); ++i)
      if (omega(i) > 1 && (out.empty() || omega(i) > out.back() * (1 + 1e-6))) out.push_back(omega(i));
    return out;
  };
  BeamModel fine = BeamModel::uniform(0.8, 64, p);
  fine.addBearing(0, 1e7 * Eigen::Matrix2d::Identity(), Eigen::Matrix2d::Zero());
  fine.addBearing(64, 1e7 * Eigen::Matrix2d::Identity(), Eigen::Matrix2d::Zero());
  fine.setCarriedDofs({flexmech::Uy, flexmech::Uz, flexmech::Ry, flexmech::Rz});
  const flexmech::SystemMatrices fs = fine.assemble(MassRepresentation::Consistent);
  const std::vector<double> ref = lateral(flexmech::calcUndampedModes(fs.M, fs.K).omega);

  double previous = 1e300;
  for (int n : {4, 8, 16}) {
    Rig rig;
    ShaftDescription d = ShaftDescription::uniform(0.8, n, p);
    d.coordinates = NodeCoordinates::LateralOnly;
    FlexibleShaft shaft(rig.matter, rig.forces, d);
    auto b0 = flexmech::Bearing::isotropic(rig.forces, shaft, 0, 1e7, 0);
    auto bn = flexmech::Bearing::isotropic(rig.forces, shaft, n, 1e7, 0);
    flexmech::RotorModel model(rig.system);
    model.addShaft(shaft);
    model.addBearing(b0);
    model.addBearing(bn);
    const auto lin = model.linearize(0.0);
    const std::vector<double> f = lateral(flexmech::calcUndampedModes(lin.M, lin.K).omega);
    double err = 0;
    for (int k = 0; k < 3; ++k) err = std::max(err, std::abs(f[k] / ref[k] - 1));
    EXPECT_LT(err, previous) << n << " elements";
    previous = err;
    if (n == 16) {
      EXPECT_LT(err, 0.01);
    }
  }
}

TEST(FlexibleShaft, BadInputsThrowNamingTheValue) {
  Rig rig;
  ShaftDescription d = ShaftDescription::uniform(0.5, 2, steel(0.02));
  d.stations[1] = 0.6;  // beyond station 2
  try {
    FlexibleShaft(rig.matter, rig.forces, d);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("0.6"), std::string::npos) << e.what();
  }
  ShaftDescription a = ShaftDescription::uniform(0.5, 2, steel(0.02));
  a.elements[1] = BeamProperties::from(flexmech::Material::fromModuli(207e9, 79.5e9, 7800),
                                       flexmech::CrossSection::rectangle(0.02, 0.04));
  EXPECT_THROW(FlexibleShaft(rig.matter, rig.forces, a), std::invalid_argument);
  ShaftDescription eb = ShaftDescription::uniform(0.5, 2, steel(0.02, flexmech::BeamTheory::EulerBernoulli));
  eb.mass = MassRepresentation::RowSum;  // no rotary inertia for the tilts
  try {
    FlexibleShaft(rig.matter, rig.forces, eb);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no inertia"), std::string::npos) << e.what();
  }
  ShaftDescription ok = ShaftDescription::uniform(0.5, 2, steel(0.02));
  ok.coordinates = NodeCoordinates::TorsionOnly;
  FlexibleShaft torsion(rig.matter, rig.forces, ok);
  EXPECT_THROW(flexmech::Bearing::isotropic(rig.forces, torsion, 0, 1e6, 0), std::invalid_argument);
  EXPECT_THROW(torsion.getMobility(0, flexmech::Uy), std::invalid_argument);
  EXPECT_THROW(torsion.getNodeBody(3), std::out_of_range);
}

// The linearization reduces a constraint it was not told about through the null
// space of its Jacobian (the held mobility drops out of every mode), and refuses a
// non-shaft coordinate with the ForceElements method.
TEST(FlexibleShaft, LinearizationReducesUnknownConstraintsAndRejectsForeignCoordinates) {
  {
    Rig rig;
    FlexibleShaft shaft(rig.matter, rig.forces, ShaftDescription::uniform(0.5, 4, steel(0.02)));
    SimTK::MobilizedBody node = shaft.updNodeBody(2);
    SimTK::Constraint::ConstantSpeed(node, SimTK::MobilizerUIndex(2), 10.0);
    flexmech::Bearing::isotropic(rig.forces, shaft, 0, 1e6, 0);
    flexmech::Bearing::isotropic(rig.forces, shaft, 4, 1e6, 0);
    flexmech::RotorModel model(rig.system);
    model.addShaft(shaft);
    const flexmech::LinearizedRotor lin = model.linearize(0);
    const int n = static_cast<int>(lin.coordinates.size());
    ASSERT_EQ(lin.basis.rows(), n);
    EXPECT_EQ(lin.basis.cols(), n - 1);
    const int held = lin.indexOfMobility(node.getMobilizedBodyIndex(), 2);
    ASSERT_GE(held, 0);
    for (const flexmech::ComplexMode& m : flexmech::calcRotorModes(lin)) EXPECT_LT(std::abs(m.shape(held)), 1e-9);
  }
  {
    Rig rig;
    FlexibleShaft shaft(rig.matter, rig.forces, ShaftDescription::uniform(0.5, 4, steel(0.02)));
    const SimTK::Body::Rigid arm(SimTK::MassProperties(0.1, SimTK::Vec3(0, 0.05, 0), SimTK::Inertia(1e-3)));
    SimTK::MobilizedBody::Pin(shaft.updNodeBody(4), SimTK::Transform(), arm, SimTK::Transform());
    flexmech::RotorModel model(rig.system);
    model.addShaft(shaft);
    EXPECT_THROW(model.linearize(0, LinearizationMethod::ForceElements), std::invalid_argument);
    EXPECT_EQ(model.linearize(0, LinearizationMethod::FiniteDifference).coordinates.size(), 5u * 5 + 1);
  }
}

// ---------------------------------------------------------------- modal representation
namespace {

// The paper's driven shaft (stations 6..11) with its gear, on two bearings; modal
// with the bearings, the gear and the crank station as interface nodes.
ShaftDescription paperDrivenShaft(double cutoff, int basisElements = 40) {
  ShaftDescription d;
  d.name = "driven";
  d.stations = {0.0, 0.0635, 0.127, 0.1905, 0.254, 0.284};
  d.elements.assign(5, steel(0.0185));
  flexmech::RigidDisk gear;
  gear.mass = 1.84;
  gear.polarInertia = 0.0018;
  gear.diametralInertia = 0.0009;
  d.disks.push_back({2, gear});
  d.representation = flexmech::BeamRepresentation::Modal;
  d.modal.cutoff = cutoff;
  d.modal.basisElements = basisElements;
  d.modalInterfaceNodes = {0, 4, 2, 5};
  d.modalMomentNodes = {5};
  return d;
}

// The same shaft as a full consistent-mass model on the basis mesh, bearings included.
flexmech::SystemMatrices fullModel(const ShaftDescription& d, double k, double c, std::vector<int> carried) {
  const flexmech::BasisMesh mesh = flexmech::makeBasisMesh(d.stations, d.elements, d.modal.basisElements);
  BeamModel m = mesh.toBeamModel();
  for (const auto& sd : d.disks) m.addDisk(mesh.nodeOf[sd.node], sd.disk);
  for (int node : {0, 4})
    m.addBearing(mesh.nodeOf[node], Eigen::Matrix2d::Identity() * k, Eigen::Matrix2d::Identity() * c);
  m.setCarriedDofs(std::move(carried));
  return m.assemble(MassRepresentation::Consistent);
}

}  // namespace

// Issue 13: a unit force at the crank station (node 5) and at the gear (node 2):
// the modal shaft's static deflection, from Simbody's linearized stiffness of the
// whole system (carriers, bearings through the node maps), equals the full
// model's at every station, because the basis carries the static corrections.
TEST(FlexibleShaft, ModalStaticDeflectionEqualsFullModel) {
  const double k = 1e6;
  ShaftDescription withModes = paperDrivenShaft(2 * M_PI * 3000), staticOnly = withModes;
  staticOnly.modal.cutoff = 0;  // modes = 0: rigid modes and static corrections only
  staticOnly.modal.modes = 0;
  for (const ShaftDescription& d : {withModes, staticOnly}) {
    SCOPED_TRACE(d.modal.modes == 0 ? "modes = 0" : "cutoff 3 kHz");
    Rig rig;
    FlexibleShaft shaft(rig.matter, rig.forces, d);
    std::vector<flexmech::Bearing> bearings;
    for (int node : {0, 4}) bearings.push_back(flexmech::Bearing::isotropic(rig.forces, shaft, node, k, 0.0));
    flexmech::RotorModel model(rig.system);
    model.addShaft(shaft);
    for (const auto& b : bearings) model.addBearing(b);
    const flexmech::LinearizedRotor lin = model.linearize(0.0);
    // The lateral carriers among the linearized coordinates.
    const flexmech::ModalCarriers& lateral = shaft.getModalBlocks().at(0);
    std::vector<int> index;
    for (int j = 0; j < lateral.getNumCoordinates(); ++j)
      for (size_t i = 0; i < lin.coordinates.size(); ++i)
        if (lin.coordinates[i].mobility.body == lateral.getCoordinate(j).body.getMobilizedBodyIndex() &&
            lin.coordinates[i].mobility.mobility == lateral.getCoordinate(j).mobility)
          index.push_back(int(i));
    ASSERT_EQ(index.size(), size_t(lateral.getNumCoordinates()));
    Eigen::MatrixXd K(index.size(), index.size());
    for (size_t a = 0; a < index.size(); ++a)
      for (size_t b = 0; b < index.size(); ++b) K(a, b) = lin.K(index[a], index[b]);

    const flexmech::SystemMatrices full = fullModel(d, k, 0, {flexmech::Uy, flexmech::Uz, flexmech::Ry, flexmech::Rz});
    const flexmech::BasisMesh mesh = flexmech::makeBasisMesh(d.stations, d.elements, d.modal.basisElements);
    auto isCoordinate = [&](size_t a, const flexmech::ModalTerm& t) {
      const flexmech::CarrierCoordinate& c = lateral.getCoordinate(int(a));
      return c.body.getMobilizedBodyIndex() == t.carrier.getMobilizedBodyIndex() && c.mobility == t.mobility;
    };
    for (int loaded : {5, 2}) {
      Eigen::VectorXd f = Eigen::VectorXd::Zero(index.size());  // generalized force of a unit V force
      for (const flexmech::ModalTerm& t : shaft.getNodeLink(loaded).modal[flexmech::Uy])
        for (size_t a = 0; a < index.size(); ++a)
          if (isCoordinate(a, t)) f(a) += t.coefficient;
      const Eigen::VectorXd q = K.fullPivLu().solve(f);
      Eigen::VectorXd F = Eigen::VectorXd::Zero(full.M.rows());
      F(full.indexOf(mesh.nodeOf[loaded], flexmech::Uy)) = 1;
      const Eigen::VectorXd exact = full.K.ldlt().solve(F);
      for (int node = 0; node < shaft.getNumNodes(); ++node) {
        double v = 0;
        for (const flexmech::ModalTerm& t : shaft.getNodeLink(node).modal[flexmech::Uy])
          for (size_t a = 0; a < index.size(); ++a)
            if (isCoordinate(a, t)) v += t.coefficient * q(a);
        const double expected = exact(full.indexOf(mesh.nodeOf[node], flexmech::Uy));
        EXPECT_NEAR(v, expected, 1e-6 * std::abs(exact(full.indexOf(mesh.nodeOf[loaded], flexmech::Uy))))
            << "load at node " << loaded << ", deflection at node " << node;
      }
    }
  }
}

namespace {
std::vector<double> lateralFrequencies(const std::vector<flexmech::ComplexMode>& modes, double below) {
  std::vector<double> f;
  for (const auto& m : modes)
    if (m.dampedFrequency > 1.0 && m.dampedFrequency < below) f.push_back(m.dampedFrequency);
  return f;
}
}  // namespace

// Issue 13: the modal shaft's own linearization in Simbody (carriers, reference
// spin body, gyroscopic force, damped bearings) against the full consistent-mass
// model's state-space modes, below a third of the cut-off, at several speeds.
TEST(FlexibleShaft, ModalEigenvaluesMatchFullModelAtSeveralSpeeds) {
  const double k = 1e6, c = 30, cutoff = 2 * M_PI * 6000;
  const ShaftDescription d = paperDrivenShaft(cutoff);
  Rig rig;
  FlexibleShaft shaft(rig.matter, rig.forces, d);
  std::vector<flexmech::Bearing> bearings;
  for (int node : {0, 4}) bearings.push_back(flexmech::Bearing::isotropic(rig.forces, shaft, node, k, c));
  flexmech::RotorModel model(rig.system);
  model.addShaft(shaft);
  for (const auto& b : bearings) model.addBearing(b);
  const flexmech::SystemMatrices full =
      fullModel(d, k, c, {flexmech::Uy, flexmech::Uz, flexmech::Rx, flexmech::Ry, flexmech::Rz});
  for (double speed : {0.0, 500.0, 2000.0}) {
    const std::vector<double> reduced = lateralFrequencies(model.calcModes(speed), cutoff / 3);
    const std::vector<double> exact = lateralFrequencies(flexmech::calcSpinningModes(full, speed), cutoff / 3);
    ASSERT_EQ(reduced.size(), exact.size()) << speed;
    ASSERT_GE(exact.size(), 4u);
    for (size_t i = 0; i < exact.size(); ++i) EXPECT_NEAR(reduced[i] / exact[i], 1.0, 1e-3) << speed << " mode " << i;
  }
  // Whirl labels from the modal shaft's physical node motion (RotorModel.h) equal
  // the full model's, for its lateral modes below the cut-off at 2000 rad/s.
  const auto reducedModes = model.calcModes(2000.0);
  const auto exactModes = flexmech::calcSpinningModes(full, 2000.0);
  int labelled = 0;
  for (size_t i = 0; i < exactModes.size() && exactModes[i].dampedFrequency < cutoff / 3; ++i) {
    if (exactModes[i].dampedFrequency <= 1.0 || exactModes[i].whirl == flexmech::Whirl::None) continue;
    size_t nearest = 0;  // forward and backward twins can lie within 0.1 % of each other
    for (size_t j = 1; j < reducedModes.size(); ++j)
      if (std::abs(reducedModes[j].dampedFrequency - exactModes[i].dampedFrequency) <
          std::abs(reducedModes[nearest].dampedFrequency - exactModes[i].dampedFrequency))
        nearest = j;
    EXPECT_EQ(reducedModes[nearest].whirl, exactModes[i].whirl)
        << "mode at " << exactModes[i].dampedFrequency << " rad/s";
    ++labelled;
  }
  EXPECT_GE(labelled, 4);
}

// The lateral and torsion blocks of a modal shaft draw from one pool of Ground
// carriers (ModalCarriers.h): N coordinates in all ride on N/3 Translations and a
// last one or two Sliders, so no block keeps a remainder of its own, and no body
// is left with a free axis (the mobilities are the reference spin and the N
// coordinates). Each block reads back only its own axes of a shared body, and
// the layout changes nothing physical: every mode below a third of the highest
// kept one, lateral and torsion, equals the full consistent-mass model's.
TEST(FlexibleShaft, ModalBlocksShareGroundCarriers) {
  // Three lowest modes: 17 lateral and 4 torsion coordinates, 7 bodies shared
  // where blocks of their own would take 9.
  const double k = 1e6, c = 30, below = 2 * M_PI * 1400;  // a third of the highest kept mode
  ShaftDescription d = paperDrivenShaft(0);
  d.modal.modes = 3;
  Rig rig;
  FlexibleShaft shaft(rig.matter, rig.forces, d);
  std::vector<flexmech::Bearing> bearings;
  for (int node : {0, 4}) bearings.push_back(flexmech::Bearing::isotropic(rig.forces, shaft, node, k, c));
  const std::vector<flexmech::ModalCarriers>& blocks = shaft.getModalBlocks();
  ASSERT_EQ(blocks.size(), 2u);
  const int lateral = blocks[0].getNumCoordinates(), torsion = blocks[1].getNumCoordinates(), n = lateral + torsion;
  ASSERT_EQ(lateral, 17);
  ASSERT_EQ(torsion, 4);
  const int carriers = n / 3 + n % 3;
  ASSERT_LT(carriers, lateral / 3 + lateral % 3 + torsion / 3 + torsion % 3) << "a case where sharing saves bodies";
  EXPECT_EQ(rig.matter.getNumBodies(), 2 + carriers) << "Ground, the reference body and the carriers";
  EXPECT_EQ(int(shaft.getBodies().size()), 1 + carriers) << "a shared carrier listed once";
  EXPECT_EQ(blocks[0].getCarrierBodies().back().getMobilizedBodyIndex(),
            blocks[1].getCarrierBodies().front().getMobilizedBodyIndex())
      << "the lateral block's last Translation holds torsion coordinates";
  rig.system.realizeTopology();
  SimTK::State s = rig.system.getDefaultState();
  EXPECT_EQ(s.getNU(), 1 + n);

  const Eigen::VectorXd etaL = Eigen::VectorXd::LinSpaced(lateral, 1, lateral) * 1e-6;
  const Eigen::VectorXd etaT = Eigen::VectorXd::LinSpaced(torsion, -1, -double(torsion)) * 1e-5;
  blocks[0].setQ(s, etaL);
  blocks[1].setQ(s, etaT);
  blocks[0].setU(s, 3 * etaL);
  blocks[1].setU(s, 3 * etaT);
  EXPECT_LE((blocks[0].getQ(s) - etaL).norm(), 1e-15 * etaL.norm());
  EXPECT_LE((blocks[1].getQ(s) - etaT).norm(), 1e-15 * etaT.norm());
  EXPECT_LE((blocks[0].getU(s) - 3 * etaL).norm(), 1e-15 * etaL.norm());
  EXPECT_LE((blocks[1].getU(s) - 3 * etaT).norm(), 1e-15 * etaT.norm());

  flexmech::RotorModel model(rig.system);
  model.addShaft(shaft);
  for (const auto& b : bearings) model.addBearing(b);
  const flexmech::SystemMatrices full =
      fullModel(d, k, c, {flexmech::Uy, flexmech::Uz, flexmech::Rx, flexmech::Ry, flexmech::Rz});
  const std::vector<double> reduced = lateralFrequencies(model.calcModes(0.0), below);
  const std::vector<double> exact = lateralFrequencies(flexmech::calcSpinningModes(full, 0.0), below);
  ASSERT_EQ(reduced.size(), exact.size());
  ASSERT_GE(exact.size(), 4u);
  for (size_t i = 0; i < exact.size(); ++i) EXPECT_NEAR(reduced[i] / exact[i], 1.0, 1e-3) << "mode " << i;
}

// Issue 13: Friswell et al. Example 5.9.1 with a modal shaft whose basis is the
// example's own 6-element consistent mesh: the published frequencies at 0 and
// 4000 rev/min within 0.1 %, from Simbody's linearization.
TEST(FlexibleShaft, ModalFriswellExample591FromItsOwnMesh) {
  const double D = 0.05, L = 1.5, rho = 7810;
  const flexmech::Material m = flexmech::Material::fromModuli(211e9, 81.2e9, rho);
  ShaftDescription d = ShaftDescription::uniform(
      L, 6, BeamProperties::from(m, flexmech::CrossSection::solidCircle(D / 2, m.calcPoissonRatio())),
      "Friswell 5.9.1");
  for (auto [node, diameter] : {std::pair{2, 0.28}, {4, 0.35}}) {
    flexmech::RigidDisk disk;
    disk.mass = rho * M_PI / 4 * (diameter * diameter - D * D) * 0.07;
    disk.polarInertia = disk.mass * (diameter * diameter + D * D) / 8;
    disk.diametralInertia = disk.polarInertia / 2 + disk.mass * 0.07 * 0.07 / 12;
    d.disks.push_back({node, disk});
  }
  d.representation = flexmech::BeamRepresentation::Modal;
  d.modal.cutoff = 2500;
  d.modal.basisElements = 6;
  d.modalInterfaceNodes = {0, 6};
  Rig rig;
  FlexibleShaft shaft(rig.matter, rig.forces, d);
  std::vector<flexmech::Bearing> bearings;
  for (int node : {0, 6}) bearings.push_back(flexmech::Bearing::isotropic(rig.forces, shaft, node, 1e6, 0.0));
  flexmech::RotorModel model(rig.system);
  model.addShaft(shaft);
  for (const auto& b : bearings) model.addBearing(b);
  const double published0[3] = {86.65811435, 274.31285391, 716.78631221};
  const double published4000[6] = {85.389467, 87.7958637, 251.78460413, 294.71333087, 600.17936195, 827.07536193};
  // Torsion does not couple with the lateral motion in the linearization: its
  // modes are the torsion block's own frequencies, left out of the comparison.
  const Eigen::VectorXd torsion = shaft.getModalBlocks().at(1).calcCarrierFrequencies();
  auto lateralOnly = [&](std::vector<double> f) {
    f.erase(
        std::remove_if(f.begin(), f.end(), [&](double x) { return ((torsion.array() - x).abs() < 1e-6 * x).any(); }),
        f.end());
    return f;
  };
  const std::vector<double> still = lateralOnly(lateralFrequencies(model.calcModes(0.0), 1000));
  const std::vector<double> spinning = lateralOnly(lateralFrequencies(model.calcModes(4000 * M_PI / 30), 1000));
  ASSERT_GE(still.size(), 6u);
  ASSERT_GE(spinning.size(), 6u);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(still[i] / published0[i / 2], 1.0, 1e-3) << "0 rpm mode " << i;
    EXPECT_NEAR(spinning[i] / published4000[i], 1.0, 1e-3) << "4000 rpm mode " << i;
  }
}

// Issue 13: undamped, a spinning modal shaft on bearings (no drive) released from
// a lateral deflection keeps its energy over 100 revolutions: the gyroscopic
// force does no work and the carriers' elastic forces are conservative.
TEST(FlexibleShaft, ModalUndampedEnergyConservedOver100Revolutions) {
  ShaftDescription d = paperDrivenShaft(2 * M_PI * 3000);
  Rig rig;
  FlexibleShaft shaft(rig.matter, rig.forces, d);
  std::vector<flexmech::Bearing> bearings;
  for (int node : {0, 4}) bearings.push_back(flexmech::Bearing::isotropic(rig.forces, shaft, node, 1e6, 0.0));
  rig.system.realizeTopology();
  SimTK::State s = rig.system.getDefaultState();
  const double spin = 2000;
  shaft.setSpinRate(s, spin);
  const flexmech::ModalCarriers& lateral = shaft.getModalBlocks().at(0);
  Eigen::VectorXd eta = Eigen::VectorXd::Zero(lateral.getNumCoordinates());
  eta(0) = 1e-4;  // a rigid-mode displacement and an elastic one
  eta(4) = 2e-5;
  lateral.setQ(s, eta);
  rig.system.realize(s, SimTK::Stage::Dynamics);
  const double E0 = rig.system.calcEnergy(s);
  SimTK::RungeKuttaMersonIntegrator integ(rig.system);
  integ.setAccuracy(1e-9);
  SimTK::TimeStepper ts(rig.system, integ);
  ts.initialize(s);
  ts.stepTo(100 * 2 * M_PI / spin);
  rig.system.realize(ts.getState(), SimTK::Stage::Dynamics);
  const double E1 = rig.system.calcEnergy(ts.getState());
  // The integrator's relative accuracy is 1e-9; the drift is a fraction of it.
  std::printf("energy %.12g -> %.12g J, drift %.3g of E0\n", E0, E1, (E1 - E0) / E0);
  EXPECT_LT(std::abs(E1 - E0), 1e-9 * E0) << E0 << " " << E1;
  EXPECT_NEAR(shaft.getNodeVelocity(ts.getState(), 0, flexmech::Rx), spin, 1e-6 * spin);
}

// FlexibleRod: its linearization equals the element layer's model (with and without
// torsion), the torsion option leaves the planar scene unchanged, and a rod turning
// through full revolutions carries no spurious strain (only the centrifugal stretch,
// computed independently with BeamModel), and a node or dof that does not exist is
// refused naming the rod.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "flexmech/element/BeamModel.h"
#include "flexmech/element/ModalSolver.h"
#include "flexmech/bodies/FlexibleRod.h"
#include "flexmech/machines/QuickReturnMechanism.h"
#include "paper/PaperQuickReturn.h"

namespace fm = flexmech;

TEST(FlexibleRod, LinearizationMatchesElementLayer) {
  // Rod welded to Ground: the Simbody model's frequencies against BeamModel with the
  // same node inertia (RigidHalfElements), node 0 clamped; without and with torsion.
  for (bool torsion : {false, true}) {
    fm::RodDescription d = fm::paper::rodDescription(4);
    d.torsion = torsion;
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter(system);
    SimTK::GeneralForceSubsystem forces(system);
    fm::FlexibleRod rod(matter, forces, d, matter.Ground(), SimTK::Transform(), fm::RodRoot::Weld);
    SimTK::State s = system.realizeTopology();
    const fm::ConstrainedLinearization L = fm::linearizeConstrained(system, s);
    const fm::UndampedModes simbody = fm::calcUndampedModes(L.Mr, L.Kr);

    fm::BeamModel beam = d.toBeamModel();
    if (torsion) {
      beam.fix(0, {fm::Ux, fm::Uy, fm::Uz, fm::Rx, fm::Ry, fm::Rz});
    } else {
      beam.setCarriedDofs({fm::Ux, fm::Uy, fm::Uz, fm::Ry, fm::Rz});
      beam.fix(0, {fm::Ux, fm::Uy, fm::Uz, fm::Ry, fm::Rz});
    }
    const fm::SystemMatrices m = beam.assemble(fm::kDefaultNodeMass);
    const fm::UndampedModes reference = fm::calcUndampedModes(m.M, m.K);
    ASSERT_EQ(simbody.omega.size(), reference.omega.size());
    for (Eigen::Index i = 0; i < reference.omega.size(); ++i)
      EXPECT_NEAR(simbody.omega(i) / reference.omega(i), 1.0, 1e-6) << "mode " << i << " torsion " << torsion;
  }
}

TEST(FlexibleRod, TorsionOptionLeavesPlanarSceneUnchanged) {
  // The uncoupled quick-return scene does not excite torsion: carrying it (Bushing
  // nodes) must give the same tip deflection as the 5-coordinate nodes.
  double v[2];
  for (int torsion = 0; torsion < 2; ++torsion) {
    fm::QuickReturnOptions o = fm::paper::quickReturnOptions(2);
    o.rod.torsion = torsion == 1;
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter(system);
    SimTK::GeneralForceSubsystem forces(system);
    fm::QuickReturnMechanism mech(matter, forces, o);
    SimTK::State s = system.realizeTopology();
    mech.initialize(s);
    SimTK::RungeKuttaMersonIntegrator integ(system);
    integ.setAccuracy(1e-8);
    SimTK::TimeStepper ts(system, integ);
    ts.initialize(s);
    ts.stepTo(0.003);
    v[torsion] = mech.calcTipDeflection(integ.getState()).v;
  }
  EXPECT_GT(std::abs(v[0]), 1e-5);
  EXPECT_NEAR(v[1], v[0], 1e-6 * std::abs(v[0]));
}

TEST(FlexibleRod, FullRevolutionsCarryNoSpuriousStrain) {
  // Pinned at A, turned at constant speed: starting from the centrifugal equilibrium
  // (K - w^2 m) u = w^2 m (x + c) of the axial model, nothing may change over two
  // revolutions; the transverse coordinates stay zero.
  const double omega = 60;
  const fm::RodDescription d = fm::paper::rodDescription(6);
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  fm::FlexibleRod rod(matter, forces, d, matter.Ground(), SimTK::Transform(), fm::RodRoot::Pin);
  SimTK::MobilizedBody root = rod.getRootBody();
  SimTK::Constraint::ConstantSpeed(root, omega);

  fm::BeamModel axial = d.toBeamModel();
  axial.setCarriedDofs({fm::Ux});
  axial.fix(0, fm::Ux);
  const fm::SystemMatrices a = axial.assemble(fm::kDefaultNodeMass);
  const int n = rod.getNumNodes() - 1;
  Eigen::VectorXd mass(n), arm(n);
  for (int i = 1; i <= n; ++i) {
    mass(i - 1) = rod.getNodeInertia(i).mass;
    arm(i - 1) = rod.getStation(i) + rod.getNodeInertia(i).centroid.x();
  }
  const Eigen::MatrixXd A = a.K - omega * omega * Eigen::MatrixXd(mass.asDiagonal());
  const Eigen::VectorXd u = A.ldlt().solve(omega * omega * mass.cwiseProduct(arm));

  SimTK::State s = system.realizeTopology();
  rod.setRootRate(s, omega);
  for (int i = 1; i <= n; ++i) rod.setNodeDisplacement(s, i, fm::Ux, u(i - 1));
  SimTK::RungeKuttaMersonIntegrator integ(system);
  integ.setAccuracy(1e-8);
  SimTK::TimeStepper ts(system, integ);
  ts.initialize(s);
  double worstAxial = 0, worstTransverse = 0;
  const double T = 2 * 2 * M_PI / omega;
  for (int k = 1; k <= 30; ++k) {
    ts.stepTo(T * k / 30);
    const SimTK::State& st = integ.getState();
    for (int i = 1; i <= n; ++i) {
      worstAxial = std::max(worstAxial, std::abs(rod.getNodeDisplacement(st, i, fm::Ux) - u(i - 1)));
      for (int dof : {fm::Uy, fm::Uz, fm::Ry, fm::Rz})
        worstTransverse = std::max(worstTransverse, std::abs(rod.getNodeDisplacement(st, i, dof)));
    }
  }
  EXPECT_GT(rod.getRootAngle(integ.getState()), 4 * M_PI - 1e-6);
  EXPECT_LT(worstAxial, 1e-5 * u(n - 1)) << "tip stretch " << u(n - 1);
  EXPECT_LT(worstTransverse, 1e-12);
}

TEST(FlexibleRod, OutOfRangeNodeOrDofThrowsNamingTheRod) {
  // Every accessor that takes a node or a dof goes through FlexibleBeam's checked
  // paths: std::out_of_range naming the rod, never an unchecked index.
  const fm::RodDescription d = fm::RodDescription::uniform(0.5, 4, fm::paper::rodDescription(1).elements[0], "link");
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  const fm::FlexibleRod rod(matter, forces, d, matter.Ground(), SimTK::Transform(), fm::RodRoot::Pin);
  SimTK::State s = system.realizeTopology();
  SimTK::Vector mobilityForces(s.getNU(), 0.0);
  ASSERT_EQ(rod.getNumNodes(), 5);
  const std::vector<std::pair<std::string, std::function<void()>>> calls{
      {"getStation(5)", [&] { rod.getStation(5); }},
      {"getStation(-1)", [&] { rod.getStation(-1); }},
      {"getNodeBody(5)", [&] { rod.getNodeBody(5); }},
      {"getNodeInertia(7)", [&] { rod.getNodeInertia(7); }},
      {"getNodeLink(5)", [&] { rod.getNodeLink(5); }},
      {"carries(1, 6)", [&] { rod.carries(1, 6); }},
      {"carries(1, -1)", [&] { rod.carries(1, -1); }},
      {"getNodeDisplacement(5, Ux)", [&] { rod.getNodeDisplacement(s, 5, fm::Ux); }},
      {"getNodeDisplacement(1, 6)", [&] { rod.getNodeDisplacement(s, 1, 6); }},
      {"getNodeVelocity(1, -1)", [&] { rod.getNodeVelocity(s, 1, -1); }},
      {"setNodeDisplacement(9, Uy)", [&] { rod.setNodeDisplacement(s, 9, fm::Uy, 0); }},
      {"setNodeVelocity(1, 6)", [&] { rod.setNodeVelocity(s, 1, 6, 0); }},
      {"addInNodeForce(5, Uy)", [&] { rod.addInNodeForce(s, 5, fm::Uy, 1, mobilityForces); }},
      {"addInNodeForce(2, 8)", [&] { rod.addInNodeForce(s, 2, 8, 1, mobilityForces); }},
  };
  for (const auto& [name, call] : calls) {
    try {
      call();
      ADD_FAILURE() << name << " did not throw";
    } catch (const std::out_of_range& e) {
      EXPECT_EQ(std::string(e.what()).rfind("rod 'link': ", 0), 0u) << name << ": " << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << name << " threw something other than std::out_of_range: " << e.what();
    }
  }
  // The checked paths still answer for the last node and dof.
  EXPECT_DOUBLE_EQ(rod.getStation(4), 0.5);
  EXPECT_TRUE(rod.carries(4, fm::Rz));
  EXPECT_EQ(mobilityForces.normRMS(), 0.0);  // nothing was added by the refused calls
}

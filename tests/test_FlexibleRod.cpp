// FlexibleRod: its linearization equals the element layer's model (with and without
// torsion), the torsion option leaves the planar scene unchanged, and a rod turning
// through full revolutions carries no spurious strain (only the centrifugal stretch,
// computed independently with BeamModel); a node or dof that does not exist is
// refused naming the rod; a modal rod's out-of-plane static corrections over the
// pin's range are exact in statics at each station, and what they cannot build is
// refused naming the option; its out-of-plane carriers on pooled Ground bodies are the
// same model as Sliders on the rocker.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "flexmech/element/BeamModel.h"
#include "flexmech/element/ModalSolver.h"
#include "flexmech/bodies/FlexibleRod.h"
#include "flexmech/machines/QuickReturnMechanism.h"
#include "flexmech/run/SimulationRunner.h"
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

namespace {

// A modal rod of the paper's section on a Pin to Ground, its out-of-plane static
// corrections at `stations` stations over l_g -+ l_c.
struct ModalRod {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  std::unique_ptr<fm::FlexibleRod> rod;
  ModalRod(int stations, double l_g, double l_c, const fm::ModalOptions& modal = {}) {
    fm::RodDescription d = fm::paper::rodDescription(6);
    d.representation = fm::BeamRepresentation::Modal;
    d.modal = modal;
    if (d.modal.modes == fm::ModalOptions::kModesNotGiven && d.modal.cutoff == 0) d.modal.modes = 6;
    d.modalSupportStation = l_g;
    d.modalPinRange = l_c;
    d.outOfPlaneCorrectionStations = stations;
    rod = std::make_unique<fm::FlexibleRod>(matter, forces, d, matter.Ground(), SimTK::Transform());
  }
};

// The option named by a ModalOptionError from building `make`, and its message.
template <class F>
std::pair<std::string, std::string> refusal(F&& make) {
  try {
    make();
  } catch (const fm::ModalOptionError& e) {
    return {e.option, e.what()};
  } catch (const std::exception& e) {
    return {"(not a ModalOptionError)", e.what()};
  }
  return {"(accepted)", ""};
}

}  // namespace

// Static corrections make the reduced model exact in statics for the loads they
// are made of: a unit force (Uz) or moment (Ry) at each of the K stations over
// l_g -+ l_c gives, in the out-of-plane basis, the full clamped model's own static
// deflection along the whole rod. Each station is a node of the basis mesh, and
// K = 1 keeps the one station l_g (the default: the mesh and basis of before).
TEST(FlexibleRod, ModalOutOfPlaneCorrectionsAreExactInStaticsAtEachStation) {
  const double l_g = 0.6, l_c = 0.05;
  for (int K : {1, 2, 3, 5}) {
    SCOPED_TRACE("K = " + std::to_string(K));
    const ModalRod r(K, l_g, l_c);
    const fm::FlexibleRod& rod = *r.rod;
    std::vector<double> stations{l_g};
    if (K > 1) {
      stations.clear();
      for (int k = 0; k < K; ++k) stations.push_back(l_g - l_c + 2 * l_c * k / (K - 1));
    }
    const fm::ModalBasis& basis = rod.getModalBlocks().back().getBasis();  // out of plane
    EXPECT_EQ(basis.getNumStaticCorrections(), 2 * K);
    // The full consistent-mass model of the same mesh, clamped at A.
    fm::BeamModel clamped(rod.getNodeStations(), rod.getNodeElements());
    clamped.setCarriedDofs({fm::Uz, fm::Ry});
    clamped.fix(0, {fm::Uz, fm::Ry});
    const fm::SystemMatrices sys = clamped.assemble(fm::MassRepresentation::Consistent);
    ASSERT_EQ(basis.getShapes().rows(), sys.K.rows());
    double worst = 0;
    for (double x : stations) {
      const int node = clamped.findNode(x, 1e-9);
      ASSERT_GE(node, 0) << "no basis node at " << x;
      for (int dof : {fm::Uz, fm::Ry}) {
        Eigen::VectorXd f = Eigen::VectorXd::Zero(sys.K.rows());
        f(sys.indexOf(node, dof)) = 1;
        const Eigen::VectorXd exact = sys.K.ldlt().solve(f);
        const Eigen::VectorXd reduced = basis.getShapes() * basis.calcStaticResponse(f);
        worst = std::max(worst, (reduced - exact).norm() / exact.norm());
      }
    }
    EXPECT_LT(worst, 1e-8);
    // A load away from the stations (the node before the first, outside the
    // range) is not exact: the check above would pass for the wrong reason otherwise.
    const int away = clamped.findNode(stations.front(), 1e-9) - 1;
    Eigen::VectorXd f = Eigen::VectorXd::Zero(sys.K.rows());
    f(sys.indexOf(away, fm::Uz)) = 1;
    const Eigen::VectorXd exact = sys.K.ldlt().solve(f);
    const Eigen::VectorXd reduced = basis.getShapes() * basis.calcStaticResponse(f);
    EXPECT_GT((reduced - exact).norm() / exact.norm(), 1e-4);
  }
}

// Bad values are refused naming the option (the scene reports it against
// mechanism.rod.out_of_plane_corrections).
TEST(FlexibleRod, ModalOutOfPlaneCorrectionsRefuseWhatTheyCannotBuild) {
  const std::string key = "out_of_plane_corrections";
  auto expectRefused = [&](std::pair<std::string, std::string> got, const std::string& fragment) {
    EXPECT_EQ(got.first, key) << got.second;
    EXPECT_NE(got.second.find(fragment), std::string::npos) << got.second;
  };
  expectRefused(refusal([] { ModalRod(0, 0.6, 0.05); }), "must be >= 1 (got 0)");
  expectRefused(refusal([] { ModalRod(-2, 0.6, 0.05); }), "must be >= 1 (got -2)");
  expectRefused(refusal([] { ModalRod(3, 0.6, 0); }), "need the joint's range");
  expectRefused(refusal([] { ModalRod(3, 0.6, 0.5); }), "does not lie within the rod");
  expectRefused(refusal([] { ModalRod(41, 0.6, 0.05); }), "basis mesh of 40 elements");
  fm::ModalOptions coarse;
  coarse.basisElements = 8;  // 5 stations of the description, l_g and 7 more: 13 spans
  expectRefused(refusal([&] { ModalRod(8, 0.6, 0.05, coarse); }), "cannot hold them");
  fm::ModalOptions none;
  none.staticCorrections = false;
  expectRefused(refusal([&] { ModalRod(3, 0.6, 0.05, none); }), "need static_corrections = true");
  // Stations 1e-5 m apart: elements so short that the cantilever's first mode
  // (about 250 rad/s) falls below the rigid-mode threshold (1e-6 of the highest,
  // 8.6e8 rad/s); 1e-4 m apart the six shapes are kept.
  expectRefused(refusal([] { ModalRod(3, 0.6, 1e-5); }), "cannot be told from rigid ones");
  EXPECT_EQ(ModalRod(3, 0.6, 1e-4).rod->getModalBlocks().back().getBasis().getNumStaticCorrections(), 6);
  // The pin range is the mechanism's (the crank length), not a modal option.
  const auto negative = refusal([] { ModalRod(1, 0.6, -0.01); });
  EXPECT_EQ(negative.first, "(not a ModalOptionError)");
  EXPECT_NE(negative.second.find("pin range must be finite and >= 0"), std::string::npos) << negative.second;
}

// A rocker pinned to Ground keeps its out-of-plane carriers on pooled Ground bodies
// (FlexibleRod.cpp: their shapes have no part along the rigid rotation and they
// slide along the pin's axis); on any other parent they stay Sliders on the rocker.
// The two layouts are one model: the same rod on a body welded to Ground (so on the
// Slider layout), started from the same modal state with the rocker turning, gives
// the same modal coordinates and rocker angle over 20 ms of fixed-step RK4 (1e-5 s), to
// rounding, with fewer bodies.
TEST(FlexibleRod, ModalOutOfPlaneCarriersOnGroundAreTheCarriersOnTheRocker) {
  struct Scene {
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter{system};
    SimTK::GeneralForceSubsystem forces{system};
    std::unique_ptr<fm::FlexibleRod> rod;
    SimTK::State state;
    explicit Scene(bool onGround) {
      fm::RodDescription d = fm::paper::rodDescription(6);
      d.representation = fm::BeamRepresentation::Modal;
      d.modal.modes = 8;
      d.modalSupportStation = 0.6;
      SimTK::MobilizedBody parent = matter.Ground();
      if (!onGround)
        parent = SimTK::MobilizedBody::Weld(
            matter.Ground(), SimTK::Transform(),
            SimTK::Body::Rigid(SimTK::MassProperties(1, SimTK::Vec3(0), SimTK::Inertia(1))), SimTK::Transform());
      rod = std::make_unique<fm::FlexibleRod>(matter, forces, d, parent, SimTK::Transform());
      state = system.realizeTopology();
      const std::vector<fm::ModalCarriers>& blocks = rod->getModalBlocks();
      for (const fm::ModalCarriers& b : blocks) {
        const int n = b.getNumCoordinates();
        b.setQ(state, Eigen::VectorXd::LinSpaced(n, 1e-4, -2e-4));
        b.setU(state, Eigen::VectorXd::LinSpaced(n, -0.05, 0.08));
      }
      rod->getRootBody().setOneU(state, 0, 20.0);  // rad/s
    }
  };
  Scene pooled(true), sliders(false);
  const std::vector<fm::ModalCarriers>& outOfPlane = pooled.rod->getModalBlocks();
  ASSERT_EQ(outOfPlane.size(), 2u);
  const int n = outOfPlane[1].getNumCoordinates();
  for (int k = 0; k < n; ++k) EXPECT_TRUE(outOfPlane[1].getCoordinate(k).alongGroundAxis) << k;
  EXPECT_FALSE(sliders.rod->getModalBlocks()[1].getCoordinate(0).alongGroundAxis);
  EXPECT_EQ(sliders.rod->getBodies().size() - pooled.rod->getBodies().size(), static_cast<size_t>(n - (n / 3 + n % 3)));

  auto run = [](Scene& scene) {
    std::vector<fm::Probe> probes;
    const fm::FlexibleRod* rod = scene.rod.get();
    probes.push_back({"rocker", [rod](const SimTK::State& s) { return rod->getRootBody().getOneQ(s, 0); }});
    for (int b = 0; b < 2; ++b)
      for (int k = 0; k < rod->getModalBlocks()[b].getNumCoordinates(); ++k)
        probes.push_back({"eta" + std::to_string(b) + "_" + std::to_string(k),
                          [rod, b, k](const SimTK::State& s) { return rod->getModalBlocks()[b].getQ(s)(k); }});
    fm::RunSettings settings;
    settings.duration = 0.02;
    settings.outputInterval = 1e-3;
    settings.integrator.type = "rk4-fixed";
    settings.integrator.fixedStep = 1e-5;
    settings.showProgress = false;
    std::ostringstream csv;
    const fm::RunResult r = fm::runSimulation(scene.system, scene.state, probes, settings, csv);
    EXPECT_TRUE(r.completed) << r.failure;
    return csv.str();
  };
  std::istringstream a(run(pooled)), b(run(sliders));
  std::string rowA, rowB;
  double largest = 0, difference = 0;
  int rows = 0;
  std::getline(a, rowA);
  std::getline(b, rowB);
  ASSERT_EQ(rowA, rowB);  // the same columns
  while (std::getline(a, rowA) && std::getline(b, rowB)) {
    ++rows;
    std::istringstream ca(rowA), cb(rowB);
    std::string x, y;
    for (int c = 0; std::getline(ca, x, ',') && std::getline(cb, y, ','); ++c) {
      if (c < 2) continue;  // time and the rocker angle (compared below)
      largest = std::max(largest, std::abs(std::stod(x)));
      difference = std::max(difference, std::abs(std::stod(x) - std::stod(y)));
    }
    std::istringstream ra(rowA), rb(rowB);
    std::getline(ra, x, ',');
    std::getline(rb, y, ',');
    std::getline(ra, x, ',');
    std::getline(rb, y, ',');
    EXPECT_NEAR(std::stod(x), std::stod(y), 1e-12 * (1 + std::abs(std::stod(x))));
  }
  EXPECT_EQ(rows, 21);
  EXPECT_GT(largest, 1e-5);
  EXPECT_LT(difference, 1e-10 * largest) << difference << " of " << largest;
}

// BeamElasticForce, the element force of a node shaft and a node rod: its strain
// energy is the element layer's 1/2 d^T K d (on a shaft whose nodes all carry a
// large common spin, which the twist form must cancel exactly, and on a rod), its
// forces are minus the gradient of that energy, and with stiffness-proportional
// damping the power balance u.f = -dU/dt - P_d holds with P_d = betaK ud^T K ud
// (the element layer's K again), so the energy of a free damped rod only falls.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <utility>

#include "flexmech/bodies/FlexibleRod.h"
#include "flexmech/bodies/FlexibleShaft.h"
#include "flexmech/element/BeamModel.h"

namespace fm = flexmech;

namespace {

fm::BeamProperties steel(double radius) {
  return fm::BeamProperties::from(fm::Material::fromModuli(207e9, 79.5e9, 7800), fm::CrossSection::solidCircle(radius));
}

// A smooth deflection, different for every node and dof, of amplitude ~1e-3.
double deflection(int node, int dof) { return 1e-3 * std::sin(1.3 * node + 0.7 * dof + 0.2) * (dof >= fm::Rx ? 2 : 1); }

// 1/2 d^T K d and the vector d on the element layer's full K (all six dofs of all nodes).
struct Reference {
  Eigen::MatrixXd K;
  Eigen::VectorXd d;
};
Reference reference(const fm::BeamModel& model, const std::function<double(int, int)>& value) {
  const fm::SystemMatrices m = model.assembleFull(fm::MassRepresentation::RigidHalfElements);
  Reference r{m.K, Eigen::VectorXd(m.K.rows())};
  for (size_t i = 0; i < m.coordinates.size(); ++i) r.d(i) = value(m.coordinates[i].node, m.coordinates[i].dof);
  return r;
}

// Mobility forces of one force element alone.
SimTK::Vector forcesOf(const SimTK::Force& force, const SimTK::MultibodySystem& system, const SimTK::State& s) {
  SimTK::Vector_<SimTK::SpatialVec> bodyForces(system.getMatterSubsystem().getNumBodies(), SimTK::SpatialVec(0));
  SimTK::Vector_<SimTK::Vec3> particleForces(0);
  SimTK::Vector mobilityForces(s.getNU(), 0.0);
  force.calcForceContribution(s, bodyForces, particleForces, mobilityForces);
  return mobilityForces;
}

}  // namespace

TEST(BeamElasticForce, ShaftEnergyIsTheElementLayersAndIgnoresACommonSpin) {
  fm::ShaftDescription d = fm::ShaftDescription::uniform(0.8, 5, steel(0.02), "input");
  d.coordinates = fm::NodeCoordinates::Full6;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  const fm::FlexibleShaft shaft(matter, forces, d);
  SimTK::State s = system.realizeTopology();
  const double spin = 1e3;  // rad: an accumulated spin, common to every node
  for (int i = 0; i < shaft.getNumNodes(); ++i)
    for (int dof = 0; dof < fm::kDofsPerNode; ++dof)
      shaft.setNodeDisplacement(s, i, dof, deflection(i, dof) + (dof == fm::Rx ? spin : 0));
  system.realize(s, SimTK::Stage::Position);
  const Reference r = reference(d.toBeamModel(), deflection);
  const double U = 0.5 * r.d.dot(r.K * r.d);
  ASSERT_GT(U, 0);
  // Rounding bound of the twist form: eps * spin / twist ~ 2e-16 * 1e3 / 1e-3 per
  // twist, twice that in the energy; 1e-8 leaves a factor 20.
  EXPECT_NEAR(shaft.getElasticForce().calcPotentialEnergy(s) / U, 1.0, 1e-8);
  // The forces are -K d on every node dof (the spin offset is in no force either).
  const SimTK::Vector f = forcesOf(shaft.getElasticForce(), system, s);
  const Eigen::VectorXd expected = -(r.K * r.d);
  const fm::SystemMatrices m = d.toBeamModel().assembleFull(fm::MassRepresentation::RigidHalfElements);
  double worst = 0;
  for (size_t i = 0; i < m.coordinates.size(); ++i) {
    const fm::MobilityRef ref = shaft.getMobility(m.coordinates[i].node, m.coordinates[i].dof);
    const SimTK::MobilizedBody& body = matter.getMobilizedBody(ref.body);
    const double fi = ref.sign * f[int(body.getFirstUIndex(s)) + ref.mobility];
    worst = std::max(worst, std::abs(fi - expected(i)));
  }
  EXPECT_LT(worst, 1e-8 * expected.cwiseAbs().maxCoeff());
  EXPECT_EQ(shaft.getElasticForce().calcDissipatedPower(s), 0.0);
}

TEST(BeamElasticForce, RodEnergyForcesAndDampingPowerAreTheElementLayers) {
  // Rod welded at A, torsion carried: every dof of nodes 1..n. With betaK the
  // force is -K (q + betaK qdot); its power u.f must be -dU/dt - P_d, with
  // dU/dt by central differences along qdot and P_d = betaK qdot^T K qdot.
  const double betaK = 2e-5;
  fm::RodDescription d = fm::RodDescription::uniform(0.5, 4, steel(0.01), "link");
  d.torsion = true;
  d.stiffnessDamping = betaK;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  const fm::FlexibleRod rod(matter, forces, d, matter.Ground(), SimTK::Transform(), fm::RodRoot::Weld);
  SimTK::State s = system.realizeTopology();
  auto displacement = [](int node, int dof) { return node == 0 ? 0.0 : deflection(node, dof); };
  auto rate = [](int node, int dof) { return node == 0 ? 0.0 : 30 * deflection(node + 2, dof); };
  for (int i = 1; i < rod.getNumNodes(); ++i)
    for (int dof = 0; dof < fm::kDofsPerNode; ++dof) {
      rod.setNodeDisplacement(s, i, dof, displacement(i, dof));
      rod.setNodeVelocity(s, i, dof, rate(i, dof));
    }
  system.realize(s, SimTK::Stage::Velocity);
  const fm::BeamModel model = d.toBeamModel();
  const Reference q = reference(model, displacement), u = reference(model, rate);
  EXPECT_NEAR(rod.calcPotentialEnergy(s) / (0.5 * q.d.dot(q.K * q.d)), 1.0, 1e-10);
  const double Pd = betaK * u.d.dot(u.K * u.d);
  ASSERT_GT(Pd, 0);
  EXPECT_NEAR(rod.calcDissipatedPower(s) / Pd, 1.0, 1e-10);

  const SimTK::Vector f = forcesOf(rod.getElasticForce(), system, s);
  const double power = ~s.getU() * f;
  const double h = 1e-7;
  SimTK::State plus = s, minus = s;
  plus.updQ() += h * s.getU();
  minus.updQ() -= h * s.getU();
  system.realize(plus, SimTK::Stage::Position);
  system.realize(minus, SimTK::Stage::Position);
  const double dUdt = (rod.calcPotentialEnergy(plus) - rod.calcPotentialEnergy(minus)) / (2 * h);
  EXPECT_NEAR(power, -dUdt - Pd, 1e-6 * (std::abs(dUdt) + Pd));
  // C = betaK K on the carried dofs.
  const fm::LinearForceMatrices lin = rod.getElasticForce().calcLinearMatrices();
  EXPECT_LT((lin.C - betaK * lin.K).cwiseAbs().maxCoeff(), 1e-12 * lin.C.cwiseAbs().maxCoeff());
}

TEST(BeamElasticForce, DampedRodEnergyOnlyFallsUndampedKeepsIt) {
  // Released from the same deflection: without damping the total energy (kinetic +
  // strain) stays within the integrator's accuracy; with betaK it never rises and
  // falls. Every mode loses energy at least as fast as the first bending mode,
  // exp(-betaK w1^2 t) with w1 = 1.875^2 sqrt(EI / (rhoA L^4)) ~ 363 rad/s, so
  // after 0.02 s at most ~95 % is left; 99 % is the bound checked.
  auto run = [](double betaK, double& worstRise) {
    fm::RodDescription d = fm::RodDescription::uniform(0.5, 4, steel(0.01), "link");
    d.stiffnessDamping = betaK;
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter(system);
    SimTK::GeneralForceSubsystem forces(system);
    const fm::FlexibleRod rod(matter, forces, d, matter.Ground(), SimTK::Transform(), fm::RodRoot::Weld);
    SimTK::State s = system.realizeTopology();
    for (int i = 1; i < rod.getNumNodes(); ++i)
      for (int dof : {fm::Uy, fm::Uz, fm::Ry, fm::Rz}) rod.setNodeDisplacement(s, i, dof, deflection(i, dof));
    SimTK::RungeKuttaMersonIntegrator integ(system);
    integ.setAccuracy(1e-9);
    SimTK::TimeStepper ts(system, integ);
    ts.initialize(s);
    auto energy = [&](const SimTK::State& st) { return system.calcKineticEnergy(st) + rod.calcPotentialEnergy(st); };
    const double E0 = energy(integ.getState());
    double previous = E0;
    worstRise = 0;
    for (int k = 1; k <= 40; ++k) {
      ts.stepTo(5e-4 * k);
      const double E = energy(integ.getState());
      worstRise = std::max(worstRise, (E - previous) / E0);
      previous = E;
    }
    return previous / E0;
  };
  double rise = 0;
  const double undamped = run(0, rise);
  EXPECT_NEAR(undamped, 1.0, 1e-6);
  const double damped = run(2e-5, rise);
  std::printf("E(0.02 s) / E(0): undamped %.9f, damped %.4f (largest rise %.1e)\n", undamped, damped, rise);
  EXPECT_LT(rise, 1e-7);
  EXPECT_LT(damped, 0.99);
}

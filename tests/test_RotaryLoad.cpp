// RotaryLoad (RotaryLoad.h): the generalized torque a load torque and a rotary
// damper put on a node's spin, their powers as an EnergyAccount, and the refusals,
// against the definitions -T_L and -c phi. evaluated by hand. Built on a bare
// Simbody system (the scene's use is tests/test_SceneLoads.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "flexmech/bodies/FlexibleShaft.h"
#include "flexmech/element/BeamProperties.h"
#include "flexmech/forces/RotaryLoad.h"

namespace {

using flexmech::FlexibleShaft;
using flexmech::RotaryLoad;
using flexmech::ShaftDescription;

struct Rig {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter;
  SimTK::GeneralForceSubsystem forces;
  Rig() : matter(system), forces(system) {}
};

ShaftDescription shaftOf(flexmech::NodeCoordinates coordinates) {
  ShaftDescription d =
      ShaftDescription::uniform(0.5, 2,
                                flexmech::BeamProperties::from(flexmech::Material::fromModuli(207e9, 79.5e9, 7800),
                                                               flexmech::CrossSection::solidCircle(0.01, 0.3)));
  d.coordinates = coordinates;
  return d;
}

// The generalized force a Simbody force puts on the spin of `node` [N m].
double spinTorque(const Rig& rig, const FlexibleShaft& shaft, int node, const SimTK::Force& force,
                  const SimTK::State& s) {
  SimTK::Vector_<SimTK::SpatialVec> bodyForces;
  SimTK::Vector_<SimTK::Vec3> particleForces;
  SimTK::Vector mobilityForces;
  force.calcForceContribution(s, bodyForces, particleForces, mobilityForces);
  const flexmech::MobilityRef m = shaft.getMobility(node, flexmech::Rx);
  const SimTK::MobilizedBody& body = rig.matter.getMobilizedBody(m.body);
  return m.sign * body.getOneFromUPartition(s, SimTK::MobilizerUIndex(m.mobility), mobilityForces);
}

TEST(RotaryLoad, TorqueAndDamperPutTheirTorqueOnTheSpinAndAccountForTheirPower) {
  Rig rig;
  FlexibleShaft shaft(rig.matter, rig.forces, shaftOf(flexmech::NodeCoordinates::TorsionOnly));
  const RotaryLoad load = RotaryLoad::constantTorque(rig.forces, shaft, 2, 3.5);
  const RotaryLoad damper = RotaryLoad::damper(rig.forces, shaft, 1, 0.25);
  SimTK::State s = rig.system.realizeTopology();
  shaft.setSpinRate(s, 40);
  rig.system.realize(s, SimTK::Stage::Dynamics);
  const double w = shaft.getNodeVelocity(s, 1, flexmech::Rx);
  ASSERT_DOUBLE_EQ(w, 40);
  EXPECT_DOUBLE_EQ(load.calcTorque(s), -3.5);
  EXPECT_DOUBLE_EQ(spinTorque(rig, shaft, 2, load.getForce(), s), -3.5);
  EXPECT_DOUBLE_EQ(spinTorque(rig, shaft, 1, load.getForce(), s), 0);
  EXPECT_DOUBLE_EQ(damper.calcTorque(s), -0.25 * 40);
  EXPECT_DOUBLE_EQ(spinTorque(rig, shaft, 1, damper.getForce(), s), -0.25 * 40);
  // A load torque's power leaves as a negative input; a damper's is dissipated.
  EXPECT_DOUBLE_EQ(load.calcAbsorbedPower(s), 3.5 * 40);
  EXPECT_DOUBLE_EQ(load.calcInputPower(s), -3.5 * 40);
  EXPECT_DOUBLE_EQ(load.calcDissipatedPower(s), 0);
  EXPECT_DOUBLE_EQ(damper.calcDissipatedPower(s), 0.25 * 40 * 40);
  EXPECT_DOUBLE_EQ(damper.calcInputPower(s), 0);
  EXPECT_DOUBLE_EQ(damper.calcPotentialEnergy(s), 0);
  // A negative spin: the load torque keeps its sign (a weight, not friction); the
  // damper opposes the spin.
  shaft.setSpinRate(s, -40);
  rig.system.realize(s, SimTK::Stage::Dynamics);
  EXPECT_DOUBLE_EQ(spinTorque(rig, shaft, 2, load.getForce(), s), -3.5);
  EXPECT_DOUBLE_EQ(spinTorque(rig, shaft, 1, damper.getForce(), s), 0.25 * 40);
}

TEST(RotaryLoad, RefusesANegativeDampingANonFiniteTorqueAndANodeWithoutSpin) {
  Rig rig;
  FlexibleShaft shaft(rig.matter, rig.forces, shaftOf(flexmech::NodeCoordinates::TorsionOnly));
  FlexibleShaft lateral(rig.matter, rig.forces, shaftOf(flexmech::NodeCoordinates::LateralOnly));
  EXPECT_THROW(RotaryLoad::damper(rig.forces, shaft, 1, -0.1), std::invalid_argument);
  EXPECT_THROW(RotaryLoad::constantTorque(rig.forces, shaft, 1, std::nan("")), std::invalid_argument);
  EXPECT_THROW(RotaryLoad::damper(rig.forces, lateral, 1, 0.1), std::invalid_argument);
  try {
    RotaryLoad::constantTorque(rig.forces, lateral, 1, 1.0);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("does not carry the spin"), std::string::npos) << e.what();
  }
}

}  // namespace

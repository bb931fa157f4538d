// BeamDescription: the checks a shaft and a rod share give one message, differing
// only in the kind and name that start it (a station that does not increase, a NaN
// station, the wrong number of elements, a bad element property, a bad uniform
// beam, a node inertia no rigid body has), and the shared node inertias conserve
// the beam's mass and its first moment (sum m_i = rho A L, sum m_i x_Ci = rho A L^2/2),
// in the description and in the built shaft and rod.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

#include "flexmech/bodies/BeamDescription.h"
#include "flexmech/bodies/FlexibleRod.h"
#include "flexmech/bodies/FlexibleShaft.h"

namespace fm = flexmech;

namespace {

const double kRho = 7800, kRadius = 0.02;

fm::BeamProperties steel(double radius = kRadius) {
  return fm::BeamProperties::from(fm::Material::fromModuli(207e9, 79.5e9, kRho), fm::CrossSection::solidCircle(radius));
}

// The message thrown by f, which must be std::invalid_argument.
std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("wrong exception type: ") + e.what();
  }
  return "nothing thrown";
}

// The shaft's and the rod's message for the same change to the same beam: each must
// start with its kind and name, and the rest must be the same words.
void expectSameRefusal(const std::function<void(fm::BeamDescription&)>& change, const std::string& says) {
  fm::ShaftDescription shaft = fm::ShaftDescription::uniform(1.0, 4, steel(), "input");
  fm::RodDescription rod = fm::RodDescription::uniform(1.0, 4, steel(), "link");
  change(shaft);
  change(rod);
  const std::string s = refusal([&] { shaft.validate(); });
  const std::string r = refusal([&] { rod.validate(); });
  const std::string shaftStart = "shaft 'input': ", rodStart = "rod 'link': ";
  ASSERT_EQ(s.rfind(shaftStart, 0), 0u) << s;
  ASSERT_EQ(r.rfind(rodStart, 0), 0u) << r;
  EXPECT_EQ(s.substr(shaftStart.size()), r.substr(rodStart.size()));
  EXPECT_NE(s.find(says), std::string::npos) << s;
  // The bodies refuse the description with the same message.
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  EXPECT_EQ(refusal([&] { fm::FlexibleShaft(matter, forces, shaft); }), s);
  EXPECT_EQ(refusal([&] { fm::FlexibleRod(matter, forces, rod, matter.Ground(), SimTK::Transform()); }), r);
}

}  // namespace

TEST(BeamDescription, NonIncreasingStationGivesTheSameMessageForShaftAndRod) {
  expectSameRefusal([](fm::BeamDescription& d) { d.stations[2] = d.stations[1]; },
                    "stations must increase; station 2 (0.25 m) is not beyond station 1 (0.25 m)");
}

TEST(BeamDescription, NanStationGivesTheSameMessageForShaftAndRod) {
  // Before the fold the rod reported a NaN station as "stations must increase".
  expectSameRefusal([](fm::BeamDescription& d) { d.stations[3] = std::numeric_limits<double>::quiet_NaN(); },
                    "station 3 is not finite (got nan)");
  expectSameRefusal([](fm::BeamDescription& d) { d.stations[4] = std::numeric_limits<double>::infinity(); },
                    "station 4 is not finite (got inf)");
}

TEST(BeamDescription, WrongElementCountGivesTheSameMessageForShaftAndRod) {
  expectSameRefusal([](fm::BeamDescription& d) { d.elements.pop_back(); },
                    "5 stations need 4 element properties (got 3)");
  expectSameRefusal([](fm::BeamDescription& d) { d.stations.resize(1); }, "at least two stations are needed (got 1)");
}

TEST(BeamDescription, BadElementPropertyGivesTheSameMessageForShaftAndRod) {
  expectSameRefusal([](fm::BeamDescription& d) { d.elements[1].rhoA = std::numeric_limits<double>::quiet_NaN(); },
                    "element 1: rhoA [kg/m] must be positive and finite (got nan)");
  // The shared checks come first: the shaft's axisymmetry check does not see this one.
  expectSameRefusal([](fm::BeamDescription& d) { d.elements[2].EIy = -1; },
                    "element 2: EIy [N m^2] must be positive and finite (got -1)");
  expectSameRefusal([](fm::BeamDescription& d) { d.elements[0].kGAy = d.elements[0].kGAz = 0; },
                    "element 0: kGAy [N] must be positive (got 0)");
  expectSameRefusal([](fm::BeamDescription& d) { d.elements[3].rhoIp = -2; },
                    "element 3: rhoIp [kg m] must be zero or positive and finite (got -2)");
}

TEST(BeamDescription, ConsistentMassOnNodeBodiesGivesTheSameMessageForShaftAndRod) {
  expectSameRefusal([](fm::BeamDescription& d) { d.mass = fm::MassRepresentation::Consistent; },
                    "the consistent mass matrix couples nodes and cannot be held by node bodies");
}

TEST(BeamDescription, BadUniformBeamGivesTheSameMessageForShaftAndRod) {
  for (double length : {-1.0, 0.0, std::numeric_limits<double>::quiet_NaN()}) {
    const std::string s = refusal([&] { fm::ShaftDescription::uniform(length, 4, steel(), "x"); });
    const std::string r = refusal([&] { fm::RodDescription::uniform(length, 4, steel(), "x"); });
    EXPECT_EQ(s.rfind("shaft 'x': length must be positive and finite (got ", 0), 0u) << s;
    EXPECT_EQ(s.substr(6), r.substr(4)) << s << " / " << r;
  }
  const std::string s = refusal([&] { fm::ShaftDescription::uniform(1, 0, steel(), "x"); });
  const std::string r = refusal([&] { fm::RodDescription::uniform(1, 0, steel(), "x"); });
  EXPECT_EQ(s, "shaft 'x': number of elements must be at least 1 (got 0)");
  EXPECT_EQ(r, "rod 'x': number of elements must be at least 1 (got 0)");
}

TEST(BeamDescription, NodeInertiaNoRigidBodyHasGivesTheSameMessageForShaftAndRod) {
  // hrz on a short, thick end element puts a polar moment above twice the tilt
  // moment on the last node (test_NodeMass): both bodies refuse it naming the node.
  fm::ShaftDescription shaft;
  fm::RodDescription rod;
  for (fm::BeamDescription* d : {static_cast<fm::BeamDescription*>(&shaft), static_cast<fm::BeamDescription*>(&rod)}) {
    d->name = "thick";
    d->stations = {0.0, 0.254, 0.284};
    d->elements = {steel(0.0185), steel(0.0185)};
    d->mass = fm::MassRepresentation::HRZ;
  }
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  const std::string s = refusal([&] { fm::FlexibleShaft(matter, forces, shaft); });
  const std::string r = refusal([&] { fm::FlexibleRod(matter, forces, rod, matter.Ground(), SimTK::Transform()); });
  EXPECT_EQ(s.rfind("shaft 'thick': node 2 (station 0.284 m) with mass 'hrz': ", 0), 0u) << s;
  EXPECT_EQ(s.substr(6), r.substr(4)) << s << " / " << r;
  EXPECT_NE(s.find("polar moment exceeds the sum"), std::string::npos) << s;
}

TEST(BeamDescription, NodeInertiasConserveMassAndFirstMomentForShaftAndRod) {
  // Uneven stations: sum m_i = rho A L and sum m_i (x_i + c_i) = rho A L^2 / 2
  // (the beam's centroid at L/2) under every node-body representation.
  const double L = 0.9, A = M_PI * kRadius * kRadius;
  const double mass = kRho * A * L, firstMoment = mass * L / 2;
  const std::vector<double> stations{0.0, 0.1, 0.25, 0.45, 0.9};
  fm::ShaftDescription shaft;
  fm::RodDescription rod;
  for (fm::BeamDescription* d : {static_cast<fm::BeamDescription*>(&shaft), static_cast<fm::BeamDescription*>(&rod)}) {
    d->stations = stations;
    d->elements.assign(stations.size() - 1, steel());
  }
  for (fm::MassRepresentation rep :
       {fm::MassRepresentation::RigidHalfElements, fm::MassRepresentation::RowSum, fm::MassRepresentation::HRZ})
    for (const fm::BeamDescription* d :
         {static_cast<const fm::BeamDescription*>(&shaft), static_cast<const fm::BeamDescription*>(&rod)}) {
      const std::vector<fm::NodeInertia> nodes = d->calcNodeInertias(rep);
      ASSERT_EQ(nodes.size(), stations.size());
      double m = 0, mx = 0;
      for (size_t i = 0; i < nodes.size(); ++i) {
        m += nodes[i].mass;
        mx += nodes[i].mass * (stations[i] + nodes[i].centroid.x());
      }
      EXPECT_NEAR(m / mass, 1.0, 1e-12) << d->name << " " << fm::toString(rep);
      EXPECT_NEAR(mx / firstMoment, 1.0, 1e-12) << d->name << " " << fm::toString(rep);
    }

  // The built bodies hold exactly these inertias (the shaft without disks).
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  const fm::FlexibleShaft builtShaft(matter, forces, shaft);
  const fm::FlexibleRod builtRod(matter, forces, rod, matter.Ground(), SimTK::Transform());
  double shaftMass = 0, rodMass = 0;
  for (int i = 0; i < builtShaft.getNumNodes(); ++i) shaftMass += builtShaft.getNodeInertia(i).mass;
  for (int i = 0; i < builtRod.getNumNodes(); ++i) rodMass += builtRod.getNodeInertia(i).mass;
  EXPECT_NEAR(shaftMass / mass, 1.0, 1e-12);
  EXPECT_NEAR(rodMass / mass, 1.0, 1e-12);
}

TEST(BeamDescription, ShaftAndRodKeepTheirDefaultsAndOwnChecks) {
  // The fold keeps each description's name and defaults, and the checks that are
  // its own: the rod's pivot at 0 and damping, the shaft's axisymmetric section.
  EXPECT_EQ(fm::ShaftDescription().name, "shaft");
  EXPECT_EQ(fm::RodDescription().name, "rod");
  EXPECT_EQ(fm::ShaftDescription().mass, fm::kDefaultNodeMass);
  EXPECT_EQ(fm::RodDescription().mass, fm::kDefaultNodeMass);
  fm::RodDescription rod = fm::RodDescription::uniform(1.0, 2, steel(), "link");
  rod.stations = {0.1, 0.5, 1.0};
  EXPECT_EQ(refusal([&] { rod.validate(); }), "rod 'link': the first station is the pivot A and must be 0 (got 0.1)");
  rod.stations = {0.0, 0.5, 1.0};
  rod.stiffnessDamping = -1;
  EXPECT_NE(refusal([&] { rod.validate(); }).find("stiffness damping must be >= 0"), std::string::npos);
  fm::ShaftDescription shaft = fm::ShaftDescription::uniform(1.0, 2, steel(), "input");
  shaft.stations = {0.1, 0.5, 1.0};  // a shaft may start anywhere
  EXPECT_NO_THROW(shaft.validate());
  shaft.elements[1].EIy *= 2;
  EXPECT_NE(refusal([&] { shaft.validate(); }).find("element 1 is not axisymmetric"), std::string::npos);
}

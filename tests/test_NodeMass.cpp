// Node mass representations: what each conserves (mass, rigid-body inertia), the
// rigid-body block form that Simbody's MassProperties can hold, and the
// representations' names.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "flexmech/element/BeamProperties.h"
#include "flexmech/element/NodeMass.h"
#include "support/BeamCases.h"

using namespace flexmech;

namespace {

BeamProperties rodProperties() {
  // The paper's rod: rhoA = 7.15 kg/m, I = 0.5208e-6 m^4, square 50 mm.
  return BeamProperties::from(Material::fromModuli(70e9, 80e9, 2860),
                              CrossSection::general(0.0025, 0.5208e-6, 0.5208e-6, 0.88e-6, 0.886));
}

const MassRepresentation kLumped[] = {MassRepresentation::RowSum, MassRepresentation::HRZ,
                                      MassRepresentation::RigidHalfElements};

using V12 = Eigen::Matrix<double, 12, 1>;

V12 rigidRotationAboutZAtNode1(double l) {
  V12 r = V12::Zero();
  r(Rz) = r(6 + Rz) = 1;
  r(6 + Uy) = l;
  return r;
}

}  // namespace

TEST(NodeMass, EveryRepresentationKeepsTheMass) {
  const TimoshenkoElement e(0.15, rodProperties());
  const double m = e.getProperties().rhoA * e.getLength();
  for (MassRepresentation r : {MassRepresentation::Consistent, MassRepresentation::RowSum, MassRepresentation::HRZ,
                               MassRepresentation::RigidHalfElements}) {
    const Matrix12 M = calcElementMass(e, r);
    for (int d : {Ux, Uy, Uz}) {
      V12 t = V12::Zero();
      t(d) = t(6 + d) = 1;
      EXPECT_NEAR(t.dot(M * t), m, 1e-12 * m) << toString(r) << " dof " << dofName(d);
    }
    EXPECT_EQ(Eigen::LLT<Matrix12>(M).info(), Eigen::Success) << toString(r);
    EXPECT_LT((M - M.transpose()).norm(), 1e-15 * M.norm());
  }
}

TEST(NodeMass, RigidHalfElementsKeepTheRigidBodyInertia) {
  // The rigid pieces have the element's true inertia: a rigid rotation about node 1
  // has kinetic energy rhoA l^3/3 + rhoI l exactly, as the consistent matrix does.
  const double l = 0.15;
  const TimoshenkoElement e(l, rodProperties());
  const BeamProperties& p = e.getProperties();
  const V12 r = rigidRotationAboutZAtNode1(l);
  const double exact = p.rhoA * l * l * l / 3 + p.rhoIz * l;
  EXPECT_NEAR(r.dot(calcElementMass(e, MassRepresentation::RigidHalfElements) * r), exact, 1e-12 * exact);
  EXPECT_NEAR(r.dot(calcElementMass(e, MassRepresentation::Consistent) * r), exact, 1e-12 * exact);
  // Point masses at the nodes (row-sum) give m/2 l^2 + rhoI l instead: 50 % too much.
  const double rowSum = p.rhoA * l / 2 * l * l + p.rhoIz * l;
  EXPECT_NEAR(r.dot(calcElementMass(e, MassRepresentation::RowSum) * r), rowSum, 1e-12 * rowSum);
}

TEST(NodeMass, RigidHalfElementInertiaAboutTheNode) {
  const double l = 0.2;
  const TimoshenkoElement e(l, rodProperties());
  const BeamProperties& p = e.getProperties();
  const NodeInertia n1 = calcNodeInertia(e, 0, MassRepresentation::RigidHalfElements);
  const NodeInertia n2 = calcNodeInertia(e, 1, MassRepresentation::RigidHalfElements);
  EXPECT_DOUBLE_EQ(n1.mass, p.rhoA * l / 2);
  EXPECT_DOUBLE_EQ(n1.centroid.x(), l / 4);
  EXPECT_DOUBLE_EQ(n2.centroid.x(), -l / 4);
  // Parallel-axis check: inertia about the node = about the centroid + m d^2, with the
  // slender-bar centroidal value m (l/2)^2 / 12 plus the sections' rotary inertia.
  const double m = n1.mass, half = l / 2;
  EXPECT_NEAR(n1.inertiaAboutNode(2, 2), m * half * half / 12 + m * (l / 4) * (l / 4) + p.rhoIz * half, 1e-14);
  EXPECT_NEAR(n1.inertiaAboutNode(0, 0), p.torsionalInertia * half, 1e-18);
}

TEST(NodeMass, BlockRoundTripAndSum) {
  NodeInertia a;
  a.mass = 2.0;
  a.centroid = Eigen::Vector3d(0.1, -0.02, 0.03);
  a.inertiaAboutNode << 0.3, 0.01, 0.0, 0.01, 0.2, 0.0, 0.0, 0.0, 0.25;
  const NodeInertia b = NodeInertia::fromBlock(a.calcBlock());
  EXPECT_DOUBLE_EQ(b.mass, 2.0);
  EXPECT_LT((b.centroid - a.centroid).norm(), 1e-15);
  EXPECT_LT((b.inertiaAboutNode - a.inertiaAboutNode).norm(), 1e-15);
  // Blocks add like rigid bodies joined at the node.
  NodeInertia c = a;
  NodeInertia d;
  d.mass = 1.0;
  d.centroid = Eigen::Vector3d(-0.1, 0, 0);
  d.inertiaAboutNode = Eigen::Matrix3d::Identity() * 0.05;
  c += d;
  EXPECT_LT((c.calcBlock() - (a.calcBlock() + d.calcBlock())).norm(), 1e-14);
  // A block that is no rigid body is refused.
  Matrix6 bad = a.calcBlock();
  bad(1, 1) *= 2;
  EXPECT_THROW(NodeInertia::fromBlock(bad), std::invalid_argument);
}

TEST(NodeMass, HrzIsTheScaledConsistentDiagonal) {
  const TimoshenkoElement e(0.1, rodProperties());
  const Matrix12 Mc = e.calcConsistentMass(), Mh = calcElementMass(e, MassRepresentation::HRZ);
  EXPECT_TRUE(Mh.isDiagonal());
  const double f = Mh(Uy, Uy) / Mc(Uy, Uy);
  EXPECT_NEAR(Mh(Rz, Rz) / Mc(Rz, Rz), f, 1e-14);  // same factor in the x-y plane
  EXPECT_NEAR(Mh(6 + Rz, 6 + Rz) / Mc(6 + Rz, 6 + Rz), f, 1e-14);
  EXPECT_NEAR(Mh(Ux, Ux), e.getProperties().rhoA * 0.1 / 2, 1e-15);
}

TEST(NodeMass, NamesRoundTrip) {
  for (MassRepresentation r : kLumped) EXPECT_EQ(massRepresentationFromString(toString(r)), r);
  try {
    massRepresentationFromString("lumpy");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rigid-half-elements"), std::string::npos);
  }
  EXPECT_THROW(calcNodeInertia(TimoshenkoElement(0.1, rodProperties()), 0, MassRepresentation::Consistent),
               std::invalid_argument);
}

TEST(NodeMass, LumpedGyroscopicUsesPolarInertia) {
  const TimoshenkoElement e(0.1, rodProperties());
  const Matrix12 G = calcElementGyroscopic(e, MassRepresentation::RigidHalfElements);
  const double polar = e.getProperties().rhoIp * 0.1 / 2;
  EXPECT_DOUBLE_EQ(G(Ry, Rz), polar);
  EXPECT_DOUBLE_EQ(G(6 + Rz, 6 + Ry), -polar);
  EXPECT_LT((G + G.transpose()).norm(), 1e-18);
  // Summed over the element it equals the consistent matrix's coupling of two rigid
  // tilts (a rigid rotation about y moves node 2 by w = -l theta, about z by v = +l theta).
  V12 tiltY = V12::Zero(), tiltZ = V12::Zero();
  tiltY(Ry) = tiltY(6 + Ry) = 1;
  tiltY(6 + Uz) = -0.1;
  tiltZ = rigidRotationAboutZAtNode1(0.1);
  EXPECT_NEAR(tiltY.dot(G * tiltZ), tiltY.dot(e.calcGyroscopic() * tiltZ), 1e-15);
}

// The measured starting point in shared/notes/mass-representation.md (an independent
// Eigen/numpy model of the paper's rod, in-plane, a node on the joint): errors of the
// first three modes in percent at 6, 8 and 16 elements, to the notes' printed
// precision, and the default's lower highest frequency.
TEST(NodeMass, ReproducesTheMeasuredStartingPoint) {
  const BeamProperties p = rodProperties();
  const auto& rodCase = validation::standardSupportCases()[3];
  const std::vector<double> exact = validation::calcExactPlanarFrequencies(1.0, p, rodCase, 3);
  const double exactHz[] = {136.098, 414.871, 1142.828};
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(exact[k] / (2 * 3.14159265358979323846), exactHz[k], 1e-3);
  struct Row {
    int n;
    MassRepresentation rep;
    double e1, e2, e3, highestKHz, step;
  };
  const Row rows[] = {
      {6, MassRepresentation::Consistent, +0.02, +0.08, +0.73, 21.4, 0.01},
      {6, MassRepresentation::RowSum, -6.42, -2.31, -17.3, 17.1, 0.1},
      {6, MassRepresentation::HRZ, -7.12, -3.13, -19.8, 9.9, 0.1},
      {6, MassRepresentation::RigidHalfElements, +0.05, -2.37, -10.0, 5.4, 0.1},
      {8, MassRepresentation::RowSum, -2.96, -1.10, -8.44, 20.9, 0.01},
      {8, MassRepresentation::RigidHalfElements, -0.03, -1.49, -5.36, 8.1, 0.01},
      {16, MassRepresentation::HRZ, -0.72, -0.21, -1.92, 39.8, 0.01},
      {16, MassRepresentation::RigidHalfElements, -0.01, -0.37, -1.39, 22.5, 0.01},
  };
  for (const Row& r : rows) {
    double highest = 0;
    const auto e = validation::calcRelativeErrors(
        validation::calcElasticFrequencies(validation::makePlanarModel(1.0, p, rodCase, r.n), r.rep, 3, &highest),
        exact);
    // Half a unit in the last printed digit.
    EXPECT_NEAR(100 * e[0], r.e1, 0.005 + 1e-9) << r.n << " " << toString(r.rep);
    EXPECT_NEAR(100 * e[1], r.e2, 0.005 + 1e-9) << r.n << " " << toString(r.rep);
    EXPECT_NEAR(100 * e[2], r.e3, r.step / 2 + 1e-9) << r.n << " " << toString(r.rep);
    EXPECT_NEAR(highest / (2 * 3.14159265358979323846) / 1000, r.highestKHz, 0.05 + 1e-9)
        << r.n << " " << toString(r.rep);
  }
}

TEST(NodeMass, DefaultHasTheLowestHighestFrequency) {
  const BeamProperties p = rodProperties();
  const auto& rodCase = validation::standardSupportCases()[3];
  for (int n : {6, 8, 16}) {
    const BeamModel model = validation::makePlanarModel(1.0, p, rodCase, n);
    double top[4] = {};
    const MassRepresentation reps[] = {MassRepresentation::Consistent, MassRepresentation::RowSum,
                                       MassRepresentation::HRZ, kDefaultNodeMass};
    for (int i = 0; i < 4; ++i) validation::calcElasticFrequencies(model, reps[i], 1, &top[i]);
    for (int i = 0; i < 3; ++i) EXPECT_LT(top[3], top[i]) << n << " elements vs " << toString(reps[i]);
  }
}

// Issue 15: hrz on a short, thick element (the geared rotor's 0.03 m overhang, radius
// 18.5 mm) gives a node a tilt inertia below half its polar inertia, which no rigid
// body has; rigid halves of elements never do. Simbody refuses such a body.
TEST(NodeMass, NonRigidInertiaIsFoundBeforeSimbodySeesIt) {
  const BeamProperties shaft =
      BeamProperties::from(Material::fromModuli(207e9, 79.5e9, 7800), CrossSection::solidCircle(0.0185));
  const std::vector<double> stations{0.0, 0.254, 0.284};
  const std::vector<BeamProperties> elements{shaft, shaft};
  const auto hrz = calcBeamNodeInertias(stations, elements, MassRepresentation::HRZ);
  ASSERT_EQ(hrz.size(), 3u);
  EXPECT_NE(describeNonRigidInertia(hrz[2]).find("polar moment exceeds the sum"), std::string::npos)
      << describeNonRigidInertia(hrz[2]);
  for (const NodeInertia& n : calcBeamNodeInertias(stations, elements, MassRepresentation::RigidHalfElements))
    EXPECT_EQ(describeNonRigidInertia(n), "");
  NodeInertia thinDisk;  // the limit: polar = twice diametral
  thinDisk.mass = 1;
  thinDisk.inertiaAboutNode.diagonal() << 2e-3, 1e-3, 1e-3;
  EXPECT_EQ(describeNonRigidInertia(thinDisk), "");
  thinDisk.inertiaAboutNode(0, 0) = 2.001e-3;
  EXPECT_NE(describeNonRigidInertia(thinDisk), "");
  NodeInertia offCentre = thinDisk;  // fine about the node, but not about its centroid
  offCentre.inertiaAboutNode.diagonal() << 1e-3, 1e-3, 1e-3;
  offCentre.centroid = Eigen::Vector3d(0.1, 0, 0);
  EXPECT_NE(describeNonRigidInertia(offCentre).find("centroid"), std::string::npos)
      << describeNonRigidInertia(offCentre);
}

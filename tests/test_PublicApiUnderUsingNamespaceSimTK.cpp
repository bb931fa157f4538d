// Every public header, then the idiom of every Simbody example: `using namespace SimTK;`
// at global scope, and flexmech's namespace beside it. The file compiling is most of
// the test: before the fix, the first use of a fixed-size Eigen type of the API
// (Bearing's 2x2 matrices, GearMesh's 6-vectors) after the directive failed deep in
// Eigen, and flexmech::Vector/Matrix were ambiguous with SimTK::Vector/Matrix.
// The tests then run a small machine through those calls.
#include <gtest/gtest.h>

#include <cmath>
#include <type_traits>

#include "flexmech/Version.h"
#include "flexmech/element/BeamModel.h"
#include "flexmech/element/BeamProperties.h"
#include "flexmech/element/CrossSection.h"
#include "flexmech/element/Dofs.h"
#include "flexmech/element/Element.h"
#include "flexmech/element/Material.h"
#include "flexmech/element/ModalBasis.h"
#include "flexmech/element/ModalSolver.h"
#include "flexmech/element/NodeMass.h"
#include "flexmech/element/RigidDisk.h"
#include "flexmech/element/ShapeFunctions.h"
#include "flexmech/element/TimoshenkoElement.h"
#include "flexmech/analyses/ConstrainedLinearization.h"
#include "flexmech/analyses/CoupledModes.h"
#include "flexmech/bodies/Crank.h"
#include "flexmech/bodies/FlexibleRod.h"
#include "flexmech/machines/QuickReturnGeometry.h"
#include "flexmech/machines/QuickReturnMechanism.h"
#include "flexmech/bodies/RodCenterline.h"
#include "flexmech/constraints/SlidingJoint.h"
#include "flexmech/run/BodyPolyline.h"
#include "flexmech/run/GeneralizedAlphaStepper.h"
#include "flexmech/run/IntegratorSettings.h"
#include "flexmech/run/PolylineDecorations.h"
#include "flexmech/run/ProgressBar.h"
#include "flexmech/run/SimulationRunner.h"
#include "flexmech/run/VtkSeriesWriter.h"
#include "flexmech/scene/SceneMaterials.h"
#include "flexmech/scene/SceneModel.h"
#include "flexmech/scene/SceneReader.h"
#include "flexmech/bodies/BeamRepresentation.h"
#include "flexmech/forces/Bearing.h"
#include "flexmech/analyses/Campbell.h"
#include "flexmech/forces/Drive.h"
#include "flexmech/bodies/FlexibleShaft.h"
#include "flexmech/forces/GearMesh.h"
#include "flexmech/constraints/LinearCoordinateConstraint.h"
#include "flexmech/forces/LinearForce.h"
#include "flexmech/bodies/ModalCarriers.h"
#include "flexmech/bodies/NodeLink.h"
#include "flexmech/machines/PaperGearedRotor.h"
#include "flexmech/forces/PowerMeter.h"
#include "flexmech/analyses/RotorModel.h"
#include "flexmech/forces/ShaftElasticForce.h"
#include "flexmech/forces/Unbalance.h"

using namespace SimTK;
using namespace flexmech;

// Under both directives the unqualified names are Simbody's: flexmech's dynamic Eigen
// aliases must not compete with them.
static_assert(std::is_same_v<Vector, SimTK::Vector>);
static_assert(std::is_same_v<Matrix, SimTK::Matrix>);
static_assert(std::is_same_v<VectorXd, Eigen::VectorXd>);
static_assert(std::is_same_v<MatrixXd, Eigen::MatrixXd>);

namespace {

BeamProperties steel() {
  return BeamProperties::from(Material::fromModuli(207e9, 79.5e9, 7800), CrossSection::solidCircle(0.02, 0.3),
                              BeamTheory::Timoshenko);
}

struct Rig {
  MultibodySystem system;
  SimbodyMatterSubsystem matter;
  GeneralForceSubsystem forces;
  Rig() : matter(system), forces(system) {}
};

}  // namespace

// A shaft on an anisotropic bearing pair, given Eigen::Matrix2d arguments: the bearing
// reports its matrices and the node deflection it sees, and its energy is 1/2 d^T K d.
TEST(PublicApiUnderUsingNamespaceSimTK, ShaftOnBearingsWithFixedSizeEigenTypes) {
  Rig rig;
  FlexibleShaft shaft(rig.matter, rig.forces, ShaftDescription::uniform(0.4, 4, steel()));
  Eigen::Matrix2d K;
  K << 2e6, 1e5, 1e5, 3e6;
  const Eigen::Matrix2d C = 50 * Eigen::Matrix2d::Identity();
  Bearing left(rig.forces, shaft, 0, K, C);
  Bearing right = Bearing::isotropic(rig.forces, shaft, 4, 1e6, 0);
  State s = rig.system.realizeTopology();
  shaft.setNodeDisplacement(s, 0, Uy, 1e-4);
  shaft.setNodeDisplacement(s, 0, Uz, -2e-4);
  rig.system.realize(s, Stage::Velocity);

  const Eigen::Vector2d d = left.calcDeflection(s);
  EXPECT_NEAR(d(0), 1e-4, 1e-15);
  EXPECT_NEAR(d(1), -2e-4, 1e-15);
  EXPECT_EQ(left.getStiffness(), K);
  EXPECT_EQ(left.getDamping()(1, 1), 50);
  EXPECT_NEAR(left.calcPotentialEnergy(s), 0.5 * d.dot(K * d), 1e-15);
  EXPECT_EQ(right.calcDeflection(s).norm(), 0);
  EXPECT_EQ(left.calcDeflectionRate(s).norm(), 0);

  // Simbody's own Vector and the mobility forces it takes, unqualified.
  rig.system.realize(s, Stage::Dynamics);
  Vector mobilityForces(rig.matter.getNumMobilities(), 0.0);
  shaft.addInNodeForce(s, 2, Uy, 3.0, mobilityForces);
  EXPECT_EQ(mobilityForces.normInf(), 3.0);
}

// Two parallel shafts in mesh: GearMesh's 6-vector of coordinates gives delta = h^T q.
TEST(PublicApiUnderUsingNamespaceSimTK, GearMeshCoordinatesAreFixedSizeEigenVectors) {
  Rig rig;
  FlexibleShaft s1(rig.matter, rig.forces, ShaftDescription::uniform(0.3, 2, steel(), "s1"));
  FlexibleShaft s2(rig.matter, rig.forces, ShaftDescription::uniform(0.3, 2, steel(), "s2"),
                   Transform(Vec3(0, 0.09, 0)));
  GearMeshParameters p;
  p.meshStiffness = 1e8;
  p.pressureAngle = 20 * Pi / 180;
  p.baseRadius1 = 0.03;
  p.baseRadius2 = 0.06;
  p.teeth1 = 20;
  p.teeth2 = 40;
  p.nominalSpeed1 = 100;
  GearMesh mesh(rig.forces, s1, 1, s2, 1, p);
  State s = rig.system.realizeTopology();
  s1.setNodeDisplacement(s, 1, Uy, 1e-5);
  s2.setNodeDisplacement(s, 1, Uz, -3e-6);
  s1.setNodeDisplacement(s, 1, Rx, 2e-4);
  rig.system.realize(s, Stage::Velocity);

  const Eigen::Matrix<double, 6, 1> q = mesh.getCoordinates(s);
  EXPECT_EQ(q(0), 1e-5);
  EXPECT_EQ(q(4), -3e-6);
  EXPECT_EQ(q(2), 2e-4);
  EXPECT_NEAR(mesh.calcDeflection(s), p.calcH().dot(q), 1e-18);
  EXPECT_EQ(mesh.getCoordinateRates(s).norm(), 0);
  const Eigen::Vector2d n = p.calcLineOfAction();
  EXPECT_NEAR(n.norm(), 1, 1e-15);
}

// The element layer's fixed-size matrices, and its dynamic aliases, under both directives.
TEST(PublicApiUnderUsingNamespaceSimTK, ElementLayerMatrices) {
  const TimoshenkoElement element(0.1, steel());
  const Matrix12 K = element.calcStiffness();
  EXPECT_LT((K - K.transpose()).norm(), 1e-9 * K.norm());
  const MatrixXd reduced = selectElementDofs(K, kPaperShaftOrder);
  EXPECT_EQ(reduced.rows(), 10);
  const VectorXd ones = VectorXd::Ones(10);
  EXPECT_GT(ones.dot(reduced * ones), -1e-6 * K.norm());
}

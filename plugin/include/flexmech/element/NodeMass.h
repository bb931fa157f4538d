#pragma once
/** @file
How an element's inertia is represented. Simbody carries inertia on bodies, so a
beam made of node bodies holds one 6x6 spatial inertia per node and cannot hold
the consistent (coupled) mass matrix. The representations, per element of
length l, mass m = rhoA l, as two 6x6 node blocks:

  Consistent         the full 12x12 matrix of TimoshenkoElement (reference;
                     not representable on node bodies).
  RowSum             m/2 on each translation, rhoIp l/2 on torsion, rhoI l/2 on
                     each tilt; no coupling.
  HRZ                Hinton-Rock-Zienkiewicz: the consistent diagonal, scaled
                     so each translation's entries sum to m; every rotational
                     entry is scaled by the same factor as the translations of
                     the same bending plane (torsion by its own, which is 1).
  RigidHalfElements  the node body is the rigid half of the element next to
                     it: mass m/2 with its centroid l/4 inside the element, and
                     its inertia about the node,
                     rhoI l/2 + rhoA (l/2)^3/3 for each tilt, rhoIp l/2 torsion;
                     the offset couples the node's translation to its tilt.

The node block of a body with mass mu, centroid c (from the node) and inertia
I_N about the node, in the order [translation; rotation], is

    [ mu 1        -mu [c x] ]
    [ mu [c x]     I_N      ]

(kinetic energy 1/2 mu |v + w x c|^2 + ... with v, w the node's velocities).
A node's inertia is the sum of the blocks of the elements on either side of it.
*/
#include <Eigen/Core>
#include <string>
#include <vector>

#include "flexmech/element/Dofs.h"
#include "flexmech/element/TimoshenkoElement.h"

namespace flexmech {

enum class MassRepresentation { Consistent, RowSum, HRZ, RigidHalfElements };

/// The default for node bodies. Chosen from validation/mass_representation (report
/// in validation/reports/mass_representation.md): on the paper's rod and shaft it
/// gives the smallest error of the first mode (rod in-plane, 6 elements: +0.05 %
/// against -6.4 % row-sum and -7.1 % HRZ; driving shaft with its gear, 4 elements:
/// all three modes within 0.6 %) and the lowest highest frequency (5.4 kHz
/// against 17.1 and 9.9 kHz), so an explicit integrator may take about 3x longer
/// steps. It is also what a Simbody body naturally holds: the true mass, centroid
/// and inertia of the beam next to the node.
constexpr MassRepresentation kDefaultNodeMass = MassRepresentation::RigidHalfElements;

/// "consistent", "row-sum", "hrz", "rigid-half-elements".
const char* toString(MassRepresentation representation);
/// Inverse of toString; throws std::invalid_argument listing the allowed names.
MassRepresentation massRepresentationFromString(const std::string& name);

/// Rigid-body inertia of a node body in its own frame (the beam frame at the node).
struct NodeInertia {
  double mass = 0;                                             ///< [kg]
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();          ///< p_NC [m]
  Eigen::Matrix3d inertiaAboutNode = Eigen::Matrix3d::Zero();  ///< [kg m^2]

  /// The 6x6 block in [Ux Uy Uz Rx Ry Rz] order (see the file comment).
  Matrix6 calcBlock() const;
  /// Inverse of calcBlock for a block of that form; throws if it is not.
  static NodeInertia fromBlock(const Matrix6& block);
  NodeInertia& operator+=(const NodeInertia& other);
};

/// The element's 12x12 mass matrix under a representation (block diagonal for
/// every representation but Consistent).
Matrix12 calcElementMass(const TimoshenkoElement& element, MassRepresentation representation);

/// Gyroscopic matrix (per unit spin) consistent with the representation: the
/// consistent element matrix, or the lumped polar inertia of each node body
/// (G(Ry,Rz) = +Ixx, G(Rz,Ry) = -Ixx of its block).
Matrix12 calcElementGyroscopic(const TimoshenkoElement& element, MassRepresentation representation);

/// Node-body inertia contributed by one element to its node 1 (end = 0) or
/// node 2 (end = 1). Not defined for Consistent (throws).
NodeInertia calcNodeInertia(const TimoshenkoElement& element, int end, MassRepresentation representation);

/// The node inertias of a beam (stations, one BeamProperties per element): the
/// element halves next to each node, as FlexibleShaft and FlexibleRod build them.
std::vector<NodeInertia> calcBeamNodeInertias(const std::vector<double>& stations,
                                              const std::vector<BeamProperties>& elements,
                                              MassRepresentation representation);

/// "" if a rigid body can have this inertia, else what is wrong: each principal
/// moment must not exceed the sum of the other two (about the node and about
/// the centroid) and no product may exceed half a moment (Simbody refuses such a
/// body with an internal error). A lumped representation (hrz, row-sum) on a
/// short, thick element can break it: its tilt inertia falls below half the
/// polar inertia. The test is at least as strict as Simbody's own.
std::string describeNonRigidInertia(const NodeInertia& inertia);

}  // namespace flexmech

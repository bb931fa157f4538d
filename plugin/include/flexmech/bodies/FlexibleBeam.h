#pragma once
/** @file
What every flexible beam body is to the forces and constraints that act on it:
a chain of FE nodes whose six physical dofs each (Dofs.h: Ux Uy Uz Rx Ry Rz,
the paper's u V W phi B Gamma, in the beam's frame) map linearly to Simbody
coordinates (NodeLink.h), in either representation (BeamRepresentation.h):

  node bodies  a dof is one signed coordinate of the node's own mobilizer;
  modal        a dof is a combination of modal coordinates (ModalCarriers.h),
               plus at most one coordinate of a reference body.

FlexibleShaft (a spinning rotor shaft on bearings) and FlexibleRod (the
quick-return mechanism's rocking rod) are the two beams; each builds its node
links and modal blocks, and this base answers, once for both, which node
carries which dof, reads and sets node dofs, and applies node forces, with the
range checks and messages in one place (std::out_of_range naming the beam for a
node or dof that does not exist).

What else the two share lives next to this class:
  BeamDescription.h   the description's common part (stations, elements, mass,
                      representation, modal options), its checks and messages
                      (validateBeam) and the node inertias of the element halves
                      (calcNodeInertias, requireRigidNodeInertia); ShaftDescription
                      and RodDescription derive from it;
  NodeLink.h          the map from a node's dofs to Simbody coordinates.
Each beam keeps its own mobilizers (the sign tables in FlexibleShaft.h and
FlexibleRod.h), its own modal bases and its own extra checks.
*/
#include <string>
#include <vector>

#include "flexmech/SimbodyHeaders.h"
#include "flexmech/element/Dofs.h"
#include "flexmech/bodies/BeamRepresentation.h"
#include "flexmech/bodies/ModalCarriers.h"
#include "flexmech/bodies/NodeLink.h"

namespace flexmech {

class FlexibleBeam {
 public:
  virtual ~FlexibleBeam() = default;

  BeamRepresentation getRepresentation() const { return representation_; }
  bool isModal() const { return representation_ == BeamRepresentation::Modal; }

  /// The node's dof map (NodeLink.h), for forces and constraints that act on
  /// nodes. Throws std::out_of_range for a node that does not exist.
  const NodeLink& getNodeLink(int node) const;
  /// Does the node carry dof (Ux..Rz of Dofs.h)? Throws std::out_of_range for a
  /// node or dof that does not exist.
  bool carries(int node, int dof) const;

  /// Node displacement / rate in the beam frame (zero for a dof the node does
  /// not carry). Reads q or u only: no realization needed.
  double getNodeDisplacement(const SimTK::State& state, int node, int dof) const;
  double getNodeVelocity(const SimTK::State& state, int node, int dof) const;
  /// All node displacements, numNodes x 6 (Dofs.h columns).
  Eigen::MatrixXd getNodeDisplacements(const SimTK::State& state) const;
  /// Sets a dof that is one coordinate of its own (node bodies; a modal shaft's
  /// spin). Throws std::invalid_argument for a dof the node does not carry or
  /// that is a combination of modal coordinates (set those through the blocks).
  void setNodeDisplacement(SimTK::State& state, int node, int dof, double value) const;
  void setNodeVelocity(SimTK::State& state, int node, int dof, double value) const;
  /// Adds a generalized force conjugate to the node's physical dof (through
  /// the map's transpose, NodeLink.h).
  void addInNodeForce(const SimTK::State& state, int node, int dof, double force, SimTK::Vector& mobilityForces) const;

  /// A modal beam's blocks of modal coordinates (empty for node bodies).
  const std::vector<ModalCarriers>& getModalBlocks() const { return blocks_; }

 protected:
  /// kind ("shaft", "rod") and name appear in every message.
  FlexibleBeam(std::string kind, std::string name, BeamRepresentation representation)
      : kind_(std::move(kind)), beamName_(std::move(name)), representation_(representation) {}
  FlexibleBeam(const FlexibleBeam&) = default;
  FlexibleBeam& operator=(const FlexibleBeam&) = default;

  /// "shaft 'driving'": the start of a message about this beam.
  std::string describe() const { return kind_ + " '" + beamName_ + "'"; }

  std::vector<NodeLink> links_;        ///< one per node, filled by the derived class's build
  std::vector<ModalCarriers> blocks_;  ///< modal representation only

 private:
  const NodeLink& checkedLink(int node, int dof) const;
  std::string kind_, beamName_;
  BeamRepresentation representation_;
};

}  // namespace flexmech

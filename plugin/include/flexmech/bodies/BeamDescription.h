#pragma once
/** @file
What a flexible beam is made of, as data: the part of a body's description that
a shaft (ShaftDescription, FlexibleShaft.h) and a rod (RodDescription,
FlexibleRod.h) share, and the checks and node inertias that follow from it alone.

  stations        node stations x_i along the beam's own x axis [m], strictly
                  increasing; the beam's frame is the body's (the shaft frame S,
                  the rod frame F)
  elements        one Timoshenko element per pair of neighbouring stations
                  (BeamProperties.h: N, N m^2, kg/m, kg m)
  mass            how node bodies hold the element inertia (NodeMass.h) [kg, kg m^2]
  representation  node bodies or modal coordinates (BeamRepresentation.h),
                  with the modal options

Everything else (a shaft's disks and node coordinates, a rod's torsion, damping
and pivot) belongs to the derived descriptions, which check it on top of
validateBeam. Data only: no Simbody object is made here.
*/
#include <string>
#include <utility>
#include <vector>

#include "flexmech/element/BeamProperties.h"
#include "flexmech/element/NodeMass.h"
#include "flexmech/bodies/BeamRepresentation.h"

namespace flexmech {

struct BeamDescription {
  std::string name = "beam";             ///< named in every message
  std::vector<double> stations;          ///< node stations along the beam axis [m], increasing
  std::vector<BeamProperties> elements;  ///< one per element (stations.size() - 1)
  MassRepresentation mass = kDefaultNodeMass;
  BeamRepresentation representation = BeamRepresentation::Nodes;
  ModalOptions modal;  ///< Modal only

  int getNumNodes() const { return static_cast<int>(stations.size()); }

  /// The checks every beam needs, each throwing std::invalid_argument whose
  /// message starts with "<kind> '<name>'" ("shaft 'driving'", "rod 'rod'"):
  /// at least two stations, one element per pair of stations, every station
  /// finite and beyond the one before, every element's rigidities and inertias
  /// positive and finite (shear rigidity may be +inf, rotary inertias zero),
  /// no consistent mass on node bodies, and the modal options of a modal beam.
  void validateBeam(const std::string& kind) const;

  /// Node-body inertias (in the beam frame at each node) of the element halves
  /// next to each node under `representation` (calcBeamNodeInertias, NodeMass.h):
  /// they sum to the beam's mass, sum_e rhoA_e l_e [kg].
  std::vector<NodeInertia> calcNodeInertias(MassRepresentation representation) const;
  /// The same under the description's own `mass`.
  std::vector<NodeInertia> calcNodeInertias() const { return calcNodeInertias(mass); }
  /// Throws std::invalid_argument "<kind> '<name>': node i (station x m) with mass
  /// '<mass>': <why>" if no rigid body has the node's inertia
  /// (describeNonRigidInertia, NodeMass.h): Simbody would refuse that body with
  /// an internal error.
  void requireRigidNodeInertia(const std::string& kind, int node, const NodeInertia& inertia) const;

 protected:
  BeamDescription() = default;
  explicit BeamDescription(std::string beamName) : name(std::move(beamName)) {}
  /// numElements equal elements over [0, length]; throws std::invalid_argument
  /// naming the beam for a length that is not positive and finite or no element.
  void assignUniform(const std::string& kind, double length, int numElements, const BeamProperties& properties);
  /// "shaft 'driving'".
  std::string describe(const std::string& kind) const { return kind + " '" + name + "'"; }
};

}  // namespace flexmech

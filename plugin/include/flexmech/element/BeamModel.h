#pragma once
/** @file
Assembly of a straight beam (a shaft or a rod) from Timoshenko elements, for the
pure-Eigen reference model and for modal analysis.

The beam lies along the x axis of its frame B; node i sits at station x_i
(strictly increasing, arbitrary spacing). Element e joins nodes e and e+1 and
has its own BeamProperties (stepped shafts). Rigid disks, grounded springs and
dampers (bearings, with full 2x2 stiffness and damping on Uy, Uz) attach at
nodes.

Boundary conditions are imposed by elimination: a fixed dof, or a dof the model
does not carry (setCarriedDofs, e.g. {Uy, Rz} for in-plane bending), is removed
from the assembled matrices. The result's coordinates are listed in
SystemMatrices::coordinates as (node, dof) pairs, node-major.

    M q.. + (C + Omega G) q. + K q = f
*/
#include <Eigen/Core>
#include <utility>
#include <vector>

#include "flexmech/element/Dofs.h"
#include "flexmech/element/NodeMass.h"
#include "flexmech/element/RigidDisk.h"
#include "flexmech/element/TimoshenkoElement.h"

namespace flexmech {

struct NodeDof {
  int node = 0;
  int dof = 0;
  bool operator==(const NodeDof& o) const { return node == o.node && dof == o.dof; }
};

struct SystemMatrices {
  MatrixXd M, K, C, G;  ///< reduced to the retained coordinates
  std::vector<NodeDof> coordinates;
  /// Index of (node, dof) among the retained coordinates, or -1.
  int indexOf(int node, int dof) const;
  /// Expand a reduced vector to all 6 dofs of all nodes (eliminated dofs zero).
  MatrixXd expandToNodes(const Eigen::VectorXd& reduced, int numNodes) const;
};

class BeamModel {
 public:
  /// Stations [m] strictly increasing (at least two), one BeamProperties per
  /// element (stations.size() - 1 of them). Throws std::invalid_argument with
  /// the index of the offending station or element.
  BeamModel(std::vector<double> stations, std::vector<BeamProperties> elementProperties);
  /// numElements equal elements over [0, length].
  static BeamModel uniform(double length, int numElements, const BeamProperties& properties);
  /// Stations for numElements elements over [0, length] with a node on every
  /// required interior station (supports, disks): each span between required
  /// stations gets a share of the elements in proportion to its length (at least
  /// one), and its elements are equal.
  static std::vector<double> calcMeshStations(double length, int numElements, std::vector<double> requiredStations);

  int getNumNodes() const { return static_cast<int>(stations_.size()); }
  int getNumElements() const { return static_cast<int>(elements_.size()); }
  double getStation(int node) const { return stations_.at(node); }
  const std::vector<double>& getStations() const { return stations_; }
  const TimoshenkoElement& getElement(int e) const { return elements_.at(e); }
  /// Node at station x (within tol), or -1.
  int findNode(double x, double tol = 1e-9) const;

  void addDisk(int node, const RigidDisk& disk);
  /// Grounded spring and damper on one dof.
  void addSpring(int node, int dof, double stiffness, double damping = 0);
  /// Bearing on (Uy, Uz): force = -K [v w]^T - C [v. w.]^T, cross terms allowed.
  void addBearing(int node, const Eigen::Matrix2d& stiffness, const Eigen::Matrix2d& damping);
  void fix(int node, int dof);
  void fix(int node, const std::vector<int>& dofs);
  /// Dofs every node carries; the others are eliminated. Default: all six.
  void setCarriedDofs(std::vector<int> dofs);

  SystemMatrices assemble(MassRepresentation representation) const;
  /// Full unreduced 6n x 6n matrices (no elimination), for tests and adapters.
  SystemMatrices assembleFull(MassRepresentation representation) const;

 private:
  struct NodeSpring {
    int node;
    Eigen::Matrix<double, 6, 6> K, C;
  };
  std::vector<double> stations_;
  std::vector<TimoshenkoElement> elements_;
  std::vector<std::pair<int, RigidDisk>> disks_;
  std::vector<NodeSpring> springs_;
  std::vector<NodeDof> fixed_;
  std::vector<int> carried_{Ux, Uy, Uz, Rx, Ry, Rz};
  void checkNode(int node, const char* what) const;
};

}  // namespace flexmech

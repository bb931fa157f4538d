#pragma once
/** @file
A Timoshenko shaft as Simbody node bodies (the paper's section 2.1.2).

Frames and coordinates
----------------------
The shaft frame S is fixed in a parent body P (Ground by default) at X_PS; the
shaft axis is S's x axis and node i sits at (x_i, 0, 0) in S. S is the
non-rotating frame of the paper (its O-XYZ): a node's coordinates are

    V, W      lateral displacements of the node along S_y, S_z        [m]
    Gamma     small tilt about S_z, applied first                      [rad]
    B         small tilt about the once-rotated y' axis, applied second [rad]
    phi       spin about the twice-rotated x'' (the section's normal),
              applied last: phi = Omega t + alpha                        [rad]
    u         axial displacement along S_x (only NodeCoordinates::Full6) [m]

so that the node body's orientation is R_SB = Rz(Gamma) Ry(B) Rx(phi)
(paper's Fig. 3) and its origin is at p_SB = (x_i + u, V, W). In the element
layer's names (Dofs.h): Uy = V, Uz = W, Rx = phi (torsion alpha plus the nominal
spin), Ry = B, Rz = Gamma, Ux = u.

Mobilizers. The sequence is realised with a MobilizedBody::Bushing (body-fixed
X-Y-Z angles, translation in F) whose F frame is rotated so that F_x = S_z,
F_y = -S_y, F_z = S_x (right-handed; the sign on F_y is forced by handedness):

    q0 = Gamma,  q1 = -B,  q2 = phi,  q3 = W,  q4 = -V,  q5 = u,

and u = qdot for every coordinate. The large spin sits on the last axis, so the
Bushing's singularity (middle angle +-90 deg) is never approached. Each
NodeCoordinates choice uses the cheapest correct mobilizer we measured
(validation/bench/bench_node_mobilizers.cpp: a 10-element shaft, 11 nodes, two
bearings; one realize(Acceleration) after a q change, and RK-Merson at
accuracy 1e-6 over 5 ms; Debian Simbody 3.7, this machine):

    kind           coordinates        mobilizer                         nu   rhs [us]  per step [us]
    Full6          V W B Gamma phi u  MobilizedBody::Bushing            66     65       411
    LateralTorsion V W B Gamma phi    FunctionBased, 5 coordinates      55     88       641
      (alternative)                   Bushing + ConstantCoordinate(u)   66    210      1778
    LateralOnly    V W B Gamma        FunctionBased, 4 coordinates      44     72       512
    TorsionOnly    phi                MobilizedBody::Pin about S_x      11     17       117
    Pinned         B Gamma phi        MobilizedBody::Gimbal             33     25       164

(The rows were measured with the FunctionBased LateralTorsion mobilizer; the
default Custom one, LateralTorsionMobilizer below, is cheaper still.)

LateralTorsion, the default: the lateral motion (V, W, B, Gamma) and the spin
with its torsion (phi), without the axial u. It is the usual node of rotor
dynamics (the paper's five coordinates too): bending, gyroscopics and torsion
couple through gears and bearings, while a shaft's axial modes lie far above
its bending ones and spur gears on radial bearings put no axial load on it
(a helical gear or a thrust bearing would: use Full6), so dropping u leaves
out nothing that is excited and no free axial rigid mode to hold. It is a mobilizer
with the Bushing's frames, signs and angle sequence minus u: the FunctionBased
one costs 1.35x a Bushing per evaluation, 2.4x less than locking the Bushing's
u with a constraint (which also costs projections). Full6 is the cheapest per
step but adds a free axial rigid mode unless something holds u; it is there
for scenes that want axial motion. LateralOnly nodes do not rotate (non-rotating lateral analyses);
Pinned nodes are a simple support (no translation) that still spins.

Inertia. Node body i carries the inertia of the elements next to it by the
chosen MassRepresentation (NodeMass.h; default RigidHalfElements, the
smallest first-mode error and the lowest highest frequency of the three node
lumpings, kDefaultNodeMass) plus the rigid disks and gears at the
node (mass, polar I_P about S_x, diametral I_D). Simbody's rigid-body dynamics
of these spinning bodies gives the gyroscopic terms of Eqs. (3) and (4) by
itself; no gyroscopic force is added.

Elastic forces. All elements of the shaft act through one Force::Custom
(BeamElasticForce.h, the rod's too, here without damping): U = 1/2 sum_e
q_e^T K_e q_e with q_e built from the node coordinates above, applied as
mobility forces -dU/dq.

Assumptions (stated where used):
 - small lateral and torsional deflections (the elastic potential is the
   element's quadratic form in the node coordinates, exact in those
   coordinates, so the forces are conservative for any motion);
 - shaft sections axisymmetric (EIy = EIz, kGAy = kGAz): the elastic
   stiffness is then the same in the non-rotating frame S as in the rotating
   section frame, which is what lets K act on the non-rotating V, W, B, Gamma;
   a non-axisymmetric section throws;
 - the torsional twist of an element is phi_2 - phi_1 (spin angles differenced
   before use, so a large accumulated spin loses no precision); a node that
   does not carry phi is taken as not rotating (phi = 0).

Modal representation (ShaftDescription::representation = Modal; BeamRepresentation.h)
------------------------------------------------------------------------------------
The shaft becomes a reference body R on a MobilizedBody::Pin about S_x, which
carries the rigid spin phi_R and the shaft's polar inertia, plus modal
coordinates (ModalCarriers.h) of a fine consistent-mass model of basisElements
elements with a node on every station:

  lateral (V, W, B, Gamma)  free-free modes of the shaft with its disks (the
      four rigid modes included: the bearings hold them), plus residual static
      shapes of unit forces (V, W) at every interface node (bearings, gears,
      the drive; tilts too at nodes with a station body or a moment node,
      where a moment acts: the crank's pin). Carriers on the
      parent, which must be Ground: S is non-rotating, so there is no coupling.
      Gyroscopics: -phi_R. G_r eta. with G_r = Phi^T G Phi (disks' polar
      inertia and the elements' rho I_p), phi_R. the reference body's rate.
  torsion (alpha)  modes relative to R: with a prescribed-speed drive at
      modalSpinNode the basis holds alpha = 0 there, so that node's spin is
      R's pin angle exactly and Drive.h prescribes it unchanged; otherwise
      free-free modes without the rigid one (R carries it). Static shapes of
      unit torques at the interface nodes.
  node dofs  V = Phi_V eta, ..., phi = phi_R + Phi_alpha eta_t (NodeLink.h).

Neglected or approximate: everything of second order in the deflection (the
lateral motion's effect on the spin, the torsion rate in the gyroscopic
moment); geometric stiffening; axial motion (u not carried). With a drive
node, the torsion modes are not orthogonal to the rigid spin: the coupling
phi_R. L^T eta_t. (L = Phi_t^T M_t 1) is left out of the kinetic energy and its
rate L^T eta_t.. out of the drive torque. At constant prescribed speed it
changes nothing else (its Lagrange term on eta is L phi_R.. = 0), and the two
omissions cancel in the energy balance.

Station bodies. A force element that needs a body at a node (a crank welded to
it, a user's part) gets one through modalStationBodies: a node body with the
Full6 mobilizer whose six coordinates a linear constraint slaves to the modal
coordinates (V, W, B, Gamma, phi from the map above, u = 0). It carries a share
of the node's diagonal consistent-mass entries (10 %, less if the basis mass
would lose positive definiteness), which the basis model's mass matrix gives
up, so the total inertia is unchanged and Simbody's O(n) dynamics has the
inertia it needs. Other nodes have no body:
getNodeBody throws for them.
*/
#include <string>
#include <utility>
#include <vector>

#include "flexmech/SimbodyHeaders.h"
#include "flexmech/element/BeamModel.h"
#include "flexmech/element/BeamProperties.h"
#include "flexmech/element/NodeMass.h"
#include "flexmech/element/RigidDisk.h"
#include "flexmech/bodies/BeamDescription.h"
#include "flexmech/bodies/BeamRepresentation.h"
#include "flexmech/bodies/FlexibleBeam.h"
#include "flexmech/forces/LinearForce.h"
#include "flexmech/bodies/ModalCarriers.h"
#include "flexmech/bodies/NodeLink.h"
#include "flexmech/forces/BeamElasticForce.h"

namespace flexmech {

enum class NodeCoordinates { LateralTorsion, Full6, LateralOnly, TorsionOnly, Pinned };
const char* toString(NodeCoordinates coordinates);
/// Element-layer dofs (Dofs.h) a node of this kind carries, in Dofs.h order.
std::vector<int> carriedDofs(NodeCoordinates coordinates);

/// How a LateralTorsion node removes the Bushing's axial coordinate: Custom (default) is
/// the Bushing's kinematics without it, written out (bodies/NodeMobilizer.h in the
/// sources); FunctionBased the same kinematics from Simbody's generic function-based
/// mobilizer (about 1.5x dearer per node, kept for comparison); BushingWithLockedAxial
/// a Bushing whose axial coordinate a constraint holds at zero (about 3x dearer).
enum class LateralTorsionMobilizer { Custom, FunctionBased, BushingWithLockedAxial };

struct ShaftDisk {
  int node = 0;
  RigidDisk disk;
};

/// Everything needed to build a shaft: data only, checked by validate(). The
/// stations (along S_x), elements, mass, representation and modal options are
/// the beam's (BeamDescription.h); the rest is the shaft's own.
struct ShaftDescription : BeamDescription {
  ShaftDescription() : BeamDescription("shaft") {}

  std::vector<ShaftDisk> disks;                                   ///< disks and gears at nodes
  NodeCoordinates coordinates = NodeCoordinates::LateralTorsion;  ///< every node's default
  std::vector<std::pair<int, NodeCoordinates>> nodeCoordinates;   ///< per-node overrides
  LateralTorsionMobilizer lateralTorsionMobilizer = LateralTorsionMobilizer::Custom;
  std::vector<int> modalInterfaceNodes;  ///< Modal: nodes where forces act (static corrections)
  std::vector<int> modalStationBodies;   ///< Modal: nodes that get a slaved node body
  std::vector<int> modalMomentNodes;     ///< Modal: nodes where moments act too (tilt corrections)
  int modalSpinNode = -1;                ///< Modal: node of a prescribed-speed drive (-1: none)

  /// numElements equal elements over [0, length].
  static ShaftDescription uniform(double length, int numElements, const BeamProperties& properties,
                                  std::string name = "shaft");
  NodeCoordinates getNodeCoordinates(int node) const;
  /// Throws std::invalid_argument naming the shaft, the item and the value: the
  /// beam's checks (BeamDescription::validateBeam), then axisymmetric sections,
  /// disks and node coordinates on existing nodes, and the modal shaft's options.
  void validate() const;
  /// The pure-Eigen model with the same stations, elements and disks (no
  /// bearings, nothing fixed, all six dofs): the reference the tests use.
  BeamModel toBeamModel() const;
};

class FlexibleShaft : public FlexibleBeam {
 public:
  /// Builds the node bodies as children of `parent`, with S at X_PS in the
  /// parent's body frame, and the elastic force. Throws std::invalid_argument
  /// for a bad description (see ShaftDescription::validate) or a carried
  /// coordinate without inertia (e.g. a tilt with zero rotary inertia).
  FlexibleShaft(SimTK::SimbodyMatterSubsystem& matter, SimTK::GeneralForceSubsystem& forces,
                const ShaftDescription& description, const SimTK::MobilizedBody& parent,
                const SimTK::Transform& X_PS = SimTK::Transform());
  /// As above, child of Ground.
  FlexibleShaft(SimTK::SimbodyMatterSubsystem& matter, SimTK::GeneralForceSubsystem& forces,
                const ShaftDescription& description, const SimTK::Transform& X_GS = SimTK::Transform());

  const ShaftDescription& getDescription() const { return description_; }
  const std::string& getName() const { return description_.name; }
  int getNumNodes() const { return description_.getNumNodes(); }
  double getStation(int node) const;
  const SimTK::Transform& getX_PS() const { return X_PS_; }
  SimTK::MobilizedBodyIndex getParentIndex() const { return parentIndex_; }

  /// The node's mobilized body: weld a crank, a coupling or an impeller to it.
  /// A modal shaft has bodies only at its modalStationBodies (throws otherwise).
  const SimTK::MobilizedBody& getNodeBody(int node) const;
  SimTK::MobilizedBody& updNodeBody(int node);
  /// Every body of the shaft, each once: node bodies, or the reference body,
  /// the carriers (which the modal blocks share) and the station bodies.
  std::vector<SimTK::MobilizedBody> getBodies() const;
  /// Modal shaft: the reference body (spin) and the blocks (lateral, torsion).
  const SimTK::MobilizedBody& getReferenceBody() const;
  NodeCoordinates getNodeCoordinates(int node) const;
  /// Inertia of node body `node` in its own frame (elements and disks).
  const NodeInertia& getNodeInertia(int node) const;

  // getNodeLink, carries, get/setNodeDisplacement, get/setNodeVelocity,
  // addInNodeForce, getModalBlocks: FlexibleBeam.h.

  /// The node's mobility carrying `dof` and its sign (dof = sign * q).
  /// Throws std::invalid_argument if the node does not carry it.
  MobilityRef getMobility(int node, int dof) const;
  /// Mobilities held by constraints (the axial coordinate of a LateralTorsion node
  /// built as BushingWithLockedAxial): not free coordinates.
  std::vector<MobilityRef> getLockedMobilities() const;

  /// Sets the spin rate (phi dot) of every node that carries phi, no deflection rate.
  void setSpinRate(SimTK::State& state, double omega) const;
  /// Sets the rigid spin angle of every node that carries phi, no deflection.
  void setSpinAngle(SimTK::State& state, double angle) const;
  const BeamElasticForce& getElasticForce() const;
  /// The strain energy and dissipation of either representation (EnergyAccount.h):
  /// the element force of node bodies, the modal force on the modal coordinates
  /// (which dissipates only through a modal damping C_r, zero unless one is set).
  const EnergyAccount& getElasticEnergyAccount() const;

  /// Gyroscopic matrix per unit spin rate on all carried Ry, Rz dofs of
  /// spinning nodes: G(B, Gamma) = +I_xx, G(Gamma, B) = -I_xx of the node body
  /// (the element layer's convention, RigidDisk.h), damping-like: C = Omega G.
  LinearForceMatrices calcGyroscopicMatrices() const;

 private:
  void build(SimTK::SimbodyMatterSubsystem& matter, SimTK::GeneralForceSubsystem& forces,
             const SimTK::MobilizedBody& parent);
  ShaftDescription description_;
  SimTK::Transform X_PS_;
  SimTK::MobilizedBodyIndex parentIndex_;
  std::vector<NodeInertia> inertias_;
  std::vector<MobilityRef> locked_;
  BeamElasticForce elastic_;
  // Modal representation
  void buildModal(SimTK::SimbodyMatterSubsystem& matter, SimTK::GeneralForceSubsystem& forces,
                  const SimTK::MobilizedBody& parent);
  SimTK::MobilizedBody reference_;
  ModalElasticForce modalForce_;
  std::vector<std::pair<int, SimTK::MobilizedBody>> stationBodies_;
};

}  // namespace flexmech

#pragma once
/** @file
A flexible Timoshenko rod as Simbody node bodies, described relative to a
reference frame that rides on a parent body: the quick-return rod of the paper
(section 2.2.2), or any flexible link.

Frames, coordinates and the gauge
---------------------------------
The rod frame F is the body frame of the root body (node 0). The root body sits
on a Pin at A (the pin's F frame X_PA in the parent; the pin turns about its z
axis, which for the paper is the crank/shaft axis), or is welded to the parent.
F's x axis runs along the undeformed rod, y lies in the plane of motion, z is
the pin axis. Node i (material station x_i along F_x, x_0 = 0 at A) is a child
of the root body and carries, relative to F,

    u, v, w       translation of the node from (x_i, 0, 0) along F_x, F_y, F_z  [m]
    gamma, beta   small tilts of the section: gamma about F_z first, then beta
                  about the once-rotated y axis                                  [rad]

(Dofs.h: Ux, Uy, Uz, Rz, Ry), and optionally the torsion alpha about the
section normal, applied last (Rx; RodDescription::torsion). Mobilizer, built on
an F frame rotated as in FlexibleShaft.h (M_x = F_z, M_y = -F_y, M_z = F_x):

    without torsion  MobilizedBody::FunctionBased, 5 coordinates, qdot = u:
                     q0 = gamma, q1 = -beta, q2 = w, q3 = -v, q4 = u
    with torsion     MobilizedBody::Bushing, 6 coordinates, qdot = u:
                     q0 = gamma, q1 = -beta, q2 = alpha, q3 = w, q4 = -v, q5 = u

(the Bushing is the cheaper mobilizer per step; the paper's rod carries no
torsion, and in the planar uncoupled scene torsion is not excited.)

Gauge. Node 0 is the root body itself: u = v = w = beta = 0 at A (the paper's
hinge, "u1, v1, w1, beta1 all zero") and its gamma is identically zero relative
to F, i.e. F is clamped to the root section (a tangent frame). The rod's rigid
rotation about A is then the pin angle and nothing else, so no rigid rotation is
represented twice. (The paper instead prescribes the frame from the crank angle,
Eqs. (27)-(28), and leaves gamma_1 free; the probes of QuickReturnMechanism.h
re-express the tip in that frame.) Because the strain is computed from the node
coordinates relative to F only, a rod turning through any number of revolutions
carries no spurious strain (test_FlexibleRod).

Inertia: node body i holds the element halves next to it by the chosen
MassRepresentation (default kDefaultNodeMass = RigidHalfElements, NodeMass.h).

Elastic force: the shaft's BeamElasticForce over all elements, U = 1/2 sum_e
q_e^T K_e q_e (TimoshenkoElement::calcStiffness; the torsion rows act only with
torsion = true), applied as mobility forces -dU/dq (conservative at any
amplitude), plus optional stiffness-proportional damping f = -betaK K_e qdot_e
(default 0; its power is reported).

Modal representation (RodDescription::representation = Modal; BeamRepresentation.h)
-----------------------------------------------------------------------------------
The root body becomes a rocker that carries the rod's large rigid rotation about
A, and the deflection relative to it is a few modal coordinates (ModalCarriers.h)
of a fine consistent-mass model of basisElements elements (the "nodes" of a
modal rod are that model's nodes, so every station of the description is one):

  in plane   (v, gamma)  modes of the span hinged at A and supported at the
                         mean pin station l_g (modalSupportStation): the chord
                         gauge, F runs from A through the rod's point at l_g,
                         and the rocker angle takes the joint's transverse
                         motion. Carriers slide along F_y at x = L_k =
                         r^T M phi_k (r: the rigid rotation about A), so the
                         floating-frame coupling with the rocker is exact to
                         first order; the rocker's inertia about A is
                         J_A - sum L_k^2 (J_A = r^T M r).
  out of plane (w, beta) modes of the rod clamped at A (w = beta = 0, the
                         paper's hinge) plus, with static corrections, the
                         residual static shapes of a unit force and moment at
                         l_g, where the joint holds w and beta, or at each of
                         K stations spread evenly over the joint's range
                         [l_g - l_c, l_g + l_c] (outOfPlaneCorrectionStations,
                         modalPinRange; each a basis-mesh node). Carriers slide
                         along F_z at A: no coupling with the rocking (L_k = 0,
                         and F_z is the pin's axis). So a rocker pinned or
                         welded to Ground puts them on pooled Ground bodies
                         (abstract coordinates, as a shaft's, ModalCarriers.h),
                         on any other parent on Sliders along the rocker's z:
                         one model (test_FlexibleRod), fewer bodies. Measured on
                         the coupled modal scene (rod 8 modes = 4 + 4 and 2
                         corrections, shafts 0): the rod's 6 out-of-plane
                         Sliders become 2 Translations, 24 bodies to 20
                         (Ground included); 0.2 s at generalized-alpha 2e-4 s in
                         2.05e9 -> 1.84e9 instructions (callgrind), rk4-fixed
                         rows equal to 4e-16 m in tip v.
  measured (test_CoupledModes, crank held, paper's crank): in-plane modes
             within 0.03 % wherever the pin sits; out of plane the joint is
             a clamp at a moving station, which shapes at l_g represent
             exactly only there: the first out-of-plane mode is 2.7 % stiff
             with the pin 6 mm away, and the static corrections' mass scaling
             (ModalCarriers.h) lowers it by 0.6 %. The paper's tip v is in
             plane. With K stations over l_g -+ l_c (unscaled, worst over a
             revolution): 2.9 % (K = 1), 1.5 % (2), 0.75 % (3), 0.38 % (5),
             0.19 % (9), 0.097 % (17): linear in the stations' spacing, as a
             clamp between stations needs the static shape of its own station
             (a kink there), which the others only approach. K = 17 is the
             smallest within 0.1 % and costs 2K correction coordinates. In a
             time run the corrections' mass scaling sets a floor of about
             0.67 % for every K >= 3 (2.2 % at K = 1); on the coupled modal
             scene K = 3 costs 1.12 and K = 17 about 2.0 times the CPU of
             K = 1, and moves the tip-v peak by under 1e-8 m. Hence K = 1 by
             default: over the coupled scene's 0.2 s, the converged modal
             model (12 rod modes, 80-element bases) with K = 17 differs from
             K = 1 by 1.7e-5 of the tip-v peak and 4.9e-4 of the tip-w peak,
             and the scene's default modes (6) keep the same error against
             either (tip v 5.4e-4, tip w 2.6e-3) at K = 1, 3 and 17.
  neglected: axial deflection u (the first axial mode is 7.8e3 rad/s, and the
             paper frame's tip u is a second-order frame term), torsion,
             geometric stiffening, the rotary inertia's coupling with the
             rocking beyond L_k, terms of second order in the deflection.

The rocker holds the rod's mass at A (dynamics about the fixed pin need only its
inertia about A); the pin's reaction force is therefore not the rod's and is
refused (calcPivotForceOnRod). `modes` counts the lowest normal modes of the two
planes together.
*/
#include <string>
#include <vector>

#include "flexmech/SimbodyHeaders.h"
#include "flexmech/element/BeamModel.h"
#include "flexmech/element/BeamProperties.h"
#include "flexmech/element/NodeMass.h"
#include "flexmech/bodies/BeamDescription.h"
#include "flexmech/bodies/BeamRepresentation.h"
#include "flexmech/bodies/FlexibleBeam.h"
#include "flexmech/bodies/ModalCarriers.h"
#include "flexmech/bodies/NodeLink.h"
#include "flexmech/forces/BeamElasticForce.h"
#include "flexmech/forces/EnergyAccount.h"

namespace flexmech {

/// Everything needed to build a rod: the beam's stations (from A, 0, to the tip,
/// L, along F_x), elements, mass, representation and modal options
/// (BeamDescription.h), and the rod's own options.
struct RodDescription : BeamDescription {
  RodDescription() : BeamDescription("rod") {}

  double stiffnessDamping = 0;     ///< betaK [s]: f = -betaK K qdot
  bool torsion = false;            ///< carry the torsion angle (Bushing nodes)
  double modalSupportStation = 0;  ///< Modal: the in-plane basis support, l_g [m] (0: L/2)
  /// Modal: the joint's half-range about modalSupportStation, l_c [m]: the pin
  /// slides over [l_g - l_c, l_g + l_c] (0: not given; needed for K > 1).
  double modalPinRange = 0;
  /// Modal: K, the stations of the out-of-plane static corrections, spread
  /// evenly over [l_g - l_c, l_g + l_c] (ends included); 1: at l_g alone.
  int outOfPlaneCorrectionStations = 1;

  static RodDescription uniform(double length, int numElements, const BeamProperties& properties,
                                std::string name = "rod");
  /// The tip station L [m] (the first is the pivot A, 0).
  double getLength() const { return stations.back(); }
  /// Throws std::invalid_argument naming the rod and the offending value: the
  /// beam's checks (BeamDescription::validateBeam), then the first station at
  /// the pivot (0), the modal rod's options and the damping.
  void validate() const;
  /// The pure-Eigen model (all six dofs, nothing fixed).
  BeamModel toBeamModel() const;
};

enum class RodRoot { Pin, Weld };

class FlexibleRod : public FlexibleBeam, public EnergyAccount {
 public:
  FlexibleRod(SimTK::SimbodyMatterSubsystem& matter, SimTK::GeneralForceSubsystem& forces,
              const RodDescription& description, const SimTK::MobilizedBody& parent, const SimTK::Transform& X_PA,
              RodRoot root = RodRoot::Pin);

  const RodDescription& getDescription() const { return description_; }
  /// Nodes: the description's nodes, or a modal rod's basis-model nodes.
  int getNumNodes() const { return static_cast<int>(nodeStations_.size()); }
  /// Station of a node [m]. Throws std::out_of_range naming the rod for a node
  /// that does not exist (as every accessor taking a node or a dof does).
  double getStation(int node) const;
  const std::vector<double>& getNodeStations() const { return nodeStations_; }
  const std::vector<BeamProperties>& getNodeElements() const { return nodeElements_; }
  /// The root body (node 0, or a modal rod's rocker): its body frame is the rod frame F.
  const SimTK::MobilizedBody& getRootBody() const { return links_[0].body; }
  /// Node body (node representation only; throws for a modal rod).
  const SimTK::MobilizedBody& getNodeBody(int node) const;
  /// Every body of the rod: node bodies, or the rocker and the carriers.
  std::vector<SimTK::MobilizedBody> getBodies() const;
  const NodeInertia& getNodeInertia(int node) const;
  RodRoot getRoot() const { return root_; }
  // Modal rod: getModalBlocks() (FlexibleBeam.h) holds in plane, then out of plane.
  /// Zero deflection and deflection rate relative to F (either representation).
  void setUndeformed(SimTK::State& state) const;

  /// Pin angle of the root (rad) and its rate; Pin root only.
  double getRootAngle(const SimTK::State& state) const;
  double getRootRate(const SimTK::State& state) const;
  void setRootAngle(SimTK::State& state, double angle) const;
  void setRootRate(SimTK::State& state, double rate) const;

  // Node dofs relative to F (0 for node 0 and for Rx, which is not carried):
  // getNodeLink, carries, get/setNodeDisplacement(s), get/setNodeVelocity,
  // addInNodeForce in FlexibleBeam.h; set works on node bodies only.

  /// Strain energy [J] and power dissipated by the stiffness damping [W]
  /// (EnergyAccount.h; P_in = 0).
  double calcPotentialEnergy(const SimTK::State& state) const override;
  double calcDissipatedPower(const SimTK::State& state) const override;
  double calcInputPower(const SimTK::State&) const override { return 0; }
  /// The element force of a node rod (BeamElasticForce.h, the shaft's too:
  /// stiffness and the stiffness-proportional damping); throws for a modal rod.
  const BeamElasticForce& getElasticForce() const;
  /// Element stiffness matrices (Dofs.h order, 12x12).
  const std::vector<Matrix12>& getElementStiffness() const { return stiffness_; }

 private:
  void buildNodes(SimTK::GeneralForceSubsystem& forces, const SimTK::MobilizedBody& parent,
                  const SimTK::Transform& X_PA);
  void buildModal(SimTK::SimbodyMatterSubsystem& matter, SimTK::GeneralForceSubsystem& forces,
                  const SimTK::MobilizedBody& parent, const SimTK::Transform& X_PA);
  RodDescription description_;
  RodRoot root_;
  std::vector<double> nodeStations_;
  std::vector<BeamProperties> nodeElements_;
  std::vector<NodeInertia> inertias_;
  std::vector<Matrix12> stiffness_;
  BeamElasticForce elastic_;  // node bodies only
  ModalElasticForce modalForce_;
};

}  // namespace flexmech

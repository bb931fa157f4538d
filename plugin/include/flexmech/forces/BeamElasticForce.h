#pragma once
/** @file
The elastic force of all elements of one node-body beam (a shaft or a rod,
FlexibleBeam.h), as one Force::Custom, with optional stiffness-proportional
damping.

For element e joining nodes a and b (12 physical dofs, Dofs.h order):

    q_e = [u_a V_a W_a 0 B_a Gamma_a | u_b V_b W_b (phi_b - phi_a) B_b Gamma_b]
    U_e = 1/2 q_e^T K_e q_e                      K_e: TimoshenkoElement::calcStiffness
    f_e = -K_e (q_e + betaK qdot_e)   as generalized forces on the nodes'
                                      coordinates (NodeLink.h)
    P_d = sum_e betaK qdot_e^T K_e qdot_e >= 0   (the damping's dissipated power)

Torsion is written with the twist phi_b - phi_a in place of the two spin angles.
That is the same quadratic form (K_e's torsion block is GJ/l [1 -1; -1 1] and is
coupled to nothing else: checked at construction), and it keeps a large
accumulated spin (phi ~ Omega t) from cancelling digits. A node that does not
carry a dof contributes zero for it (a node without phi does not rotate).

Why mobility forces, not body forces: the potential is defined in the node
coordinates, and -dU/dq applied on exactly those coordinates is the exact
gradient, so the force is conservative at any amplitude when betaK = 0 (the
energy tests rely on it) and its linearization is exactly K_e, with C_e =
betaK K_e (the modal tests rely on that). Body forces would need the
mobilizers' Jacobians to be equivalent.

Units: N, N m per coordinate; betaK [s]; potential energy J; power W.
*/
#include <string>
#include <vector>

#include "flexmech/SimbodyHeaders.h"
#include "flexmech/element/Dofs.h"
#include "flexmech/forces/EnergyAccount.h"
#include "flexmech/forces/LinearForce.h"
#include "flexmech/bodies/NodeLink.h"

namespace flexmech {

class BeamElasticForce : public SimTK::Force::Custom, public EnergyAccount {
 public:
  /// Empty handle.
  BeamElasticForce() = default;
  /// Element e joins nodes[e] and nodes[e+1]; stiffness.size() == nodes.size() - 1;
  /// stiffnessDamping is betaK [s] (0: none). Throws std::invalid_argument if the
  /// sizes disagree, a K_e couples torsion to another dof or betaK is negative or
  /// not finite.
  BeamElasticForce(SimTK::GeneralForceSubsystem& forces, std::vector<NodeLink> nodes, std::vector<Matrix12> stiffness,
                   std::string name, double stiffnessDamping = 0);

  /// Element vector q_e of element e in the state (see the file comment).
  Eigen::Matrix<double, 12, 1> calcElementVector(const SimTK::State& state, int element) const;
  /// Strain energy of the whole beam [J] (EnergyAccount.h).
  double calcPotentialEnergy(const SimTK::State& state) const override;
  /// Power removed by the stiffness-proportional damping [W] (0 without it).
  double calcDissipatedPower(const SimTK::State& state) const override;
  /// Always 0: nothing enters from outside [W].
  double calcInputPower(const SimTK::State&) const override { return 0; }
  /// Assembled stiffness K on all carried node dofs, and C = betaK K.
  LinearForceMatrices calcLinearMatrices() const;

 private:
  class Impl;
  const Impl& getImpl() const;
};

}  // namespace flexmech

#pragma once
/** @file
A reduced (modal) basis for a flexible body: the few shapes a scene needs,
computed at set-up from a fine, consistent-mass Timoshenko model. Pure Eigen.

Given the assembled model M q.. + (C + Omega G) q. + K q = f (BeamModel.h, its
boundary conditions already imposed), the basis is

    q = Phi eta,      Phi = [ Phi_n  Phi_r ]

  Phi_n  the kept normal modes: the rigid modes (omega = 0) unless the
         caller carries them elsewhere (keepRigidModes = false: a shaft's free
         spin is its reference body), then the lowest `numModes` elastic
         modes, or every elastic mode with omega <= `cutoff`;
  Phi_r  residual-flexibility (static correction) shapes, one per unit load
         f_j at a listed (node, dof): the part of the static deflection that
         the kept modes miss,
             r_j = sum over dropped elastic modes k of phi_k phi_k^T f_j / omega_k^2
         (the mode-acceleration idea, MacNeal's residual flexibility). r_j is
         M- and K-orthogonal to every kept mode, so the two blocks decouple.
         Dependent shapes are dropped (relative tolerance 1e-9 on their
         M-Gram matrix, or with energyIndependence on the Gram matrix in the
         energy norm), and the remaining ones are re-diagonalized among
         themselves.

Result: Phi^T M Phi = 1 and Phi^T K Phi = diag(omega^2): each column is one
coordinate of unit modal mass and one modal spring, which is what the Simbody
adapters need (a unit-mass carrier body per coordinate). G and C are projected
as they are (dense, small): G_r = Phi^T G Phi, C_r = Phi^T C Phi.

What the basis guarantees (tested):
 - the kept modes are the full model's modes exactly;
 - a static load in the span of the listed unit loads gives exactly the full
   model's static deflection (everywhere, not only at the load);
 - the reduced eigenvalues are Rayleigh-Ritz upper bounds of the full ones.
What it neglects: the dynamics of dropped modes beyond their static response;
everything stays linear about the reference configuration (small deflection;
no geometric stiffening unless it is in K).

The highest reduced frequency is reported (getMaxFrequency): with explicit
integrators it sets the step, and static-correction shapes can bring back a
high frequency (a shape that is local to a short element), so it is worth
printing when static corrections are added.
*/
#include <Eigen/Core>
#include <vector>

#include "flexmech/element/BeamModel.h"

namespace flexmech {

struct ModalBasisOptions {
  int numModes = -1;           ///< keep the lowest numModes elastic modes (-1: use cutoff)
  double cutoff = 0;           ///< or keep every elastic mode with omega <= cutoff [rad/s]
  bool keepRigidModes = true;  ///< rigid modes (omega ~ 0) join the basis
  /// Unit loads (node, dof) whose residual static shapes join the basis.
  std::vector<NodeDof> staticCorrections;
  /// Judge the static shapes' independence in the energy norm (each scaled to
  /// unit strain energy) instead of by their M-Gram matrix: for loads at
  /// nearby stations, whose shapes differ mostly by a local kink, small in
  /// displacement but not in energy (ModalBasis.cpp). Off by default, which
  /// keeps the bases (and the order within equal frequencies) of before.
  bool energyIndependence = false;
  /// Throws std::invalid_argument naming the option: neither or both of
  /// numModes (>= 0) and cutoff (> 0), a non-finite value.
  void validate() const;
};

class ModalBasis {
 public:
  ModalBasis() = default;
  /// Throws std::invalid_argument when the options cannot be met by this
  /// model (more modes than it has, a cut-off that leaves the basis empty, a
  /// static correction at a dof the model eliminated), and std::runtime_error
  /// when M is not positive definite.
  ModalBasis(const SystemMatrices& system, const ModalBasisOptions& options);

  int getNumCoordinates() const { return static_cast<int>(omega_.size()); }
  int getNumNormalModes() const { return numNormal_; }  ///< rigid and elastic
  int getNumStaticCorrections() const { return getNumCoordinates() - numNormal_; }
  /// Frequencies of the reduced coordinates [rad/s]: normal modes ascending,
  /// then the static-correction block ascending.
  const Eigen::VectorXd& getFrequencies() const { return omega_; }
  double getMaxFrequency() const;
  /// Phi: model coordinates x reduced coordinates.
  const MatrixXd& getShapes() const { return shapes_; }
  const std::vector<NodeDof>& getModelCoordinates() const { return coordinates_; }
  /// Reduced matrices: M_r = 1 and K_r = diag(omega^2) by construction.
  MatrixXd calcReducedStiffness() const;
  const MatrixXd& getReducedGyroscopic() const { return G_; }
  const MatrixXd& getReducedDamping() const { return C_; }
  /// Row of Phi for (node, dof): the dof's displacement per unit of each
  /// reduced coordinate; zero if the model eliminated the dof.
  Eigen::RowVectorXd getRow(int node, int dof) const;
  /// The reduced coordinates of the static response to force vector f on the
  /// model's coordinates (eta = K_r^-1 Phi^T f; rigid coordinates get 0).
  Eigen::VectorXd calcStaticResponse(const Eigen::VectorXd& f) const;

 private:
  MatrixXd shapes_, G_, C_;
  Eigen::VectorXd omega_;
  std::vector<NodeDof> coordinates_;
  int numNormal_ = 0;
};

/// Frequencies [rad/s] below which a mode counts as rigid (omega <= this) for
/// a model whose largest frequency is omegaMax.
double rigidModeThreshold(double omegaMax);

}  // namespace flexmech

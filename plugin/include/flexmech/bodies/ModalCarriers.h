#pragma once
/** @file
Modal coordinates in Simbody: each reduced coordinate of a ModalBasis
(element/ModalBasis.h) becomes the q of a one-dof carrier body, and one
Force::Custom holds them with the reduced stiffness.

Why carriers. Simbody has no flexible body type, and MobilizedBody::Custom
allows at most six mobilities, but a coordinate with unit modal mass is exactly
a unit point mass on a MobilizedBody::Slider: its kinetic energy is 1/2 eta.^2,
which is what an M-orthonormal basis gives (Phi^T M Phi = 1). Where the carrier
sits decides how the mode couples with its parent's motion (ModalBasis is
linear about the parent's frame):

  carriers on Ground (a shaft's lateral and torsion modes, in the non-rotating
  frame S; a rod's out-of-plane block when its rocker is pinned to Ground,
  FlexibleRod.h): no coupling. They are abstract coordinates, so they share
  unit-mass bodies at Ground's origin (q = the body's position in Ground along
  one of its axes): Simbody's cost grows with bodies and constrained
  mobilizers, not with coordinates, and a constraint reads such a q from the
  body's kinematics (ModalTerm::alongGroundAxis) without the per-mobilizer
  q-force conversion. The blocks of one body draw their coordinates from one
  GroundCarrierPool, so N coordinates in all take floor(N/3) + N % 3 bodies
  (ceil(N/3) unless two are left over): a MobilizedBody::Translation for each
  full three, in the order the blocks ask, and the last one or two on Sliders
  along Ground x. A Translation with an unused axis would leave a coordinate
  that no force holds: a zero-frequency mode in every linearization, and
  drift. A shared body holds coordinates of two blocks; each block reads and
  writes only its own axes.
  Measured with bench_step on a quiet machine, the modal scene's evaluation
  against the node scene's in the same run: 0.84 with one Slider per
  coordinate read as constrained q, 0.57 with three to a Translation per
  block, 87 us; a lone modal shaft with 16 modes: 24.7 us, then 13.3 us.
  Sharing the pool across a shaft's blocks, on
  examples/scenes/paper_coupled_modal.toml with rod modes = 4 and shaft modes
  = 0: the driving shaft's 10 lateral + 2 torsion coordinates ride on 4
  bodies instead of 6, the driven shaft's 14 + 4 on 6 instead of 8, 20 bodies
  in all instead of 24; a 0.05 s run at a fixed RK4 step of 1.6e-4 s costs
  792 M instructions in runSimulation instead of 872 M (callgrind, -9 %), and
  bench_step's evaluation 52-55 us instead of 60-63 us (a shared, noisy
  machine); a 0.2 s run's probes are the same to the last digit but the
  total energy's (5e-16 relative: the order of the sum over bodies). With
  the scene's defaults (shaft modes = 1: blocks of 10 + 3 and 15 + 4) the
  block remainders add up to one coordinate, so 24 bodies either way;
  carrier on a rotating parent (the rod's rocker), sliding along the parent's
  y axis at x = L_k: T = 1/2 [eta.^2 + 2 L_k theta. eta. + theta.^2 (L_k^2 + eta^2)],
  which is the floating-frame kinetic energy of a planar bending mode with
  L_k = r^T M phi_k (r the rigid rotation), provided the parent's own inertia
  is reduced by sum L_k^2 (FlexibleRod.h).

A carrier body has one mass for all its mobilities, so a Ground carrier's q is
the mass-normalised coordinate q_k = sqrt(m_k) eta_k (m_k its modal mass,
below): eta_k = scale_k q_k with scale_k = 1/sqrt(m_k), and unit mass gives
T = 1/2 m_k eta.^2 as required. A Slider on a moving parent keeps q = eta and
mass m_k. Either way ModalTerm coefficients include the scale, so a node dof is
sum_k c_k q_k.

Equations (per block, eta = the carriers' q, Omega from an optional spin
coordinate, e.g. a modal shaft's reference body):

    M_r eta.. + (C_r + Omega G_r) eta. + K_r eta = Phi^T f_applied

M_r = 1 for the normal modes. A static-correction coordinate (ModalBasis.h) of
frequency omega_k above the limit omega_s gets modal mass (omega_k/omega_s)^2, so
it vibrates at omega_s instead: selective mass scaling of the residual shapes
only. Statics are untouched (K_r is), the kept modes are untouched (the blocks
are M- and K-orthogonal), and a residual shape still responds quasi-statically
to anything well below omega_s: its dynamic amplification error is about
(omega/omega_s)^2, against omega_k that no explicit step could afford. The
spurious inertia lives in the residual shapes alone and is reported
(getModalMass); the work-precision study measures what it costs.

    potential energy     U   = 1/2 eta^T K_r eta           [J]
    dissipated power     P_d = eta.^T C_r eta.              [W]
(G_r is skew, so the gyroscopic force does no work.) The time derivative of
Omega in the gyroscopic term is neglected: the spin is taken as given by the
reference body, whose own equation does not see the gyroscopic reaction (a
second-order term in the deflection rates).
*/
#include <functional>
#include <string>
#include <vector>

#include "flexmech/SimbodyHeaders.h"
#include "flexmech/element/ModalBasis.h"
#include "flexmech/bodies/BeamRepresentation.h"
#include "flexmech/bodies/NodeLink.h"
#include "flexmech/forces/EnergyAccount.h"

namespace flexmech {

/// Where reduced coordinate k lives: eta_k = scale * q, q the mobility
/// `mobility` of `body`.
struct CarrierCoordinate {
  SimTK::MobilizedBody body;
  int mobility = 0;
  double scale = 1;
  bool alongGroundAxis = false;  ///< see ModalTerm
};

/// Ground carrier slots shared by the blocks of one body (the file comment):
/// slot i is axis i % 3 of a Translation while a full three remains, else a
/// Slider of its own. Bodies are added as slots are taken, so the pool must be
/// told the total beforehand, and every slot must be taken (isFull) before the
/// system's topology is realized, or a Translation keeps a free axis.
class GroundCarrierPool {
 public:
  GroundCarrierPool(SimTK::SimbodyMatterSubsystem& matter, int numCoordinates);
  /// The next slot (alongGroundAxis, unit-mass body); throws std::logic_error
  /// when all are taken.
  CarrierCoordinate take(double scale);
  int getNumCoordinates() const { return size_; }
  bool isFull() const { return taken_ == size_; }
  const std::vector<SimTK::MobilizedBody>& getBodies() const { return bodies_; }

 private:
  SimTK::MobilizedBody ground_;
  int size_ = 0, taken_ = 0;
  std::vector<SimTK::MobilizedBody> bodies_;
};

class ModalCarriers {
 public:
  ModalCarriers() = default;
  /// The carriers of every reduced coordinate, children of `parent`: on Ground,
  /// from a pool of this block's own (X_PF unused: the coordinates are
  /// abstract); on any other parent, one Slider per coordinate along the x axis
  /// of the frame X_PF(k) in the parent.
  /// staticCorrectionFrequency: omega_s of the file comment (0: no scaling).
  ModalCarriers(SimTK::SimbodyMatterSubsystem& matter, ModalBasis basis, const SimTK::MobilizedBody& parent,
                const std::function<SimTK::Transform(int)>& X_PF, double staticCorrectionFrequency = 0);
  /// The carriers on Ground, the next basis.getNumCoordinates() slots of `pool`,
  /// which other blocks of the same body share.
  ModalCarriers(ModalBasis basis, GroundCarrierPool& pool, double staticCorrectionFrequency = 0);

  int getNumCoordinates() const { return static_cast<int>(coordinates_.size()); }
  const ModalBasis& getBasis() const { return basis_; }
  const CarrierCoordinate& getCoordinate(int k) const { return coordinates_.at(k); }
  /// The distinct carrier bodies, in order of their first coordinate. A body
  /// from a GroundCarrierPool may also be listed by another block.
  const std::vector<SimTK::MobilizedBody>& getCarrierBodies() const { return bodies_; }
  /// Modal mass of each coordinate (1, or raised for a stiff static correction).
  const Eigen::VectorXd& getModalMass() const { return mass_; }
  /// Frequencies the carriers vibrate at: sqrt(K_r / M_r) [rad/s].
  Eigen::VectorXd calcCarrierFrequencies() const;
  /// The nonzero terms of (basis node, dof): dof = sum_k c_k q_k (the carriers'
  /// coordinates, scale included).
  std::vector<ModalTerm> calcTerms(int basisNode, int dof) const;
  /// The modal coordinates eta (not the carriers' q) and their rates.
  Eigen::VectorXd getQ(const SimTK::State& state) const;
  Eigen::VectorXd getU(const SimTK::State& state) const;
  void setQ(SimTK::State& state, const Eigen::VectorXd& eta) const;
  void setU(SimTK::State& state, const Eigen::VectorXd& etaDot) const;

 private:
  ModalBasis basis_;
  Eigen::VectorXd mass_;
  std::vector<CarrierCoordinate> coordinates_;
  std::vector<SimTK::MobilizedBody> bodies_;

  void setModalMass(double staticCorrectionFrequency);
  void takeFrom(GroundCarrierPool& pool);
};

/// A basis model's mesh over a beam's stations: basisElements elements with a
/// node on every original station and on each of `extra`; each new element
/// takes the properties of the original element that contains it.
struct BasisMesh {
  std::vector<double> stations;
  std::vector<BeamProperties> elements;
  std::vector<int> nodeOf;       ///< original node -> basis node
  int findNode(double x) const;  ///< node at x (within 1e-9 m), -1 if none
  BeamModel toBeamModel() const { return BeamModel(stations, elements); }
};
BasisMesh makeBasisMesh(const std::vector<double>& stations, const std::vector<BeamProperties>& elements,
                        int basisElements, const std::vector<double>& extra = {});

/// Elastic modes each block keeps: the lowest `modes` of all blocks together, or
/// every one <= cutoff. elasticFrequencies: per block, ascending [rad/s]. Throws
/// std::invalid_argument naming `where` when more modes are asked than exist or
/// the cut-off lies below the first mode.
std::vector<int> selectModeCounts(const std::vector<Eigen::VectorXd>& elasticFrequencies, const ModalOptions& options,
                                  const std::string& where);

/// omega_s for a body's static corrections: the option, or else the highest
/// kept elastic mode over all blocks (at least the cut-off); 0 (no scaling) when
/// options.scaleStaticCorrections is false.
double calcStaticCorrectionLimit(const std::vector<Eigen::VectorXd>& elasticFrequencies, const std::vector<int>& counts,
                                 const ModalOptions& options);

/// K_r, C_r and G_r on one or more blocks of carriers (see the file comment).
class ModalElasticForce : public SimTK::Force::Custom, public EnergyAccount {
 public:
  ModalElasticForce() = default;
  /// `spinBody`/`spinMobility`: the coordinate whose rate is Omega (invalid
  /// body: no gyroscopic term). `gyroscopic[b]` says whether block b feels it.
  ModalElasticForce(SimTK::GeneralForceSubsystem& forces, std::vector<const ModalCarriers*> blocks,
                    std::vector<bool> gyroscopic, const SimTK::MobilizedBody& spinBody, int spinMobility);
  /// Strain energy [J] and power of the modal damping [W] (EnergyAccount.h); P_in = 0.
  double calcPotentialEnergy(const SimTK::State& state) const override;
  double calcDissipatedPower(const SimTK::State& state) const override;
  double calcInputPower(const SimTK::State&) const override { return 0; }

 private:
  class Impl;
  const Impl& getImpl() const;
};

}  // namespace flexmech

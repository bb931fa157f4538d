#pragma once
/** @file
Linearization of an assembled Simbody rotor about steady spin, for modal
analysis (damped frequencies, damping ratios, whirl) and Campbell diagrams.

Reference state: every node of shaft s spins at Omega_s = ratio_s * Omega
(Omega the reference speed, the driving shaft's; ratio -N1/N2 for a driven
shaft), all deflections zero, at t = 0. About it the equations of motion

    M x.. + C x. + K x = 0,      x: the free coordinates, physical signs

are obtained in one of two ways, which the tests check against each other:

  FiniteDifference  M = Simbody's calcM; K = dr/dq and C = dr/du by central
                    differences of the residual
                    r(q, u) = calcResidualForceIgnoringConstraints(applied
                    forces of all force subsystems at (q, u), udot = 0),
                    valid because every flexmech mobilizer has qdot = u. This
                    linearizes whatever is in the system (also user bodies
                    with nq = nu) and includes Simbody's own gyroscopic terms.
  ForceElements     M = calcM; K, C assembled from the elements' own matrices
                    (ShaftElasticForce, Bearing, GearMesh, any added
                    LinearForceMatrices) and C += sum_s Omega_s G_s with G_s the
                    node bodies' polar inertias (FlexibleShaft::
                    calcGyroscopicMatrices). Needs every free coordinate to be
                    a shaft coordinate.

Free coordinates: all mobilities of the system minus those held by
constraints that the model knows of: a prescribed-speed drive's spin (its
perturbation is zero: row and column removed) and axial coordinates locked by
Constraint::ConstantCoordinate. Other constraints are not handled (throws if
the system has constraints the model was not told about, pointing to
linearizeConstrained of flexmech/analyses/ConstrainedLinearization.h, which
linearizes any constrained system).

Physical coordinates: a shaft coordinate is the element-layer dof (V, W,
phi, B, Gamma, u) of its node, sign-corrected from the Simbody coordinate;
a non-shaft coordinate is the Simbody coordinate itself.

Whirl (ModalSolver.h): a shaft's (V, W) pairs feed the classification; the
pair is swapped for a shaft spinning in the negative sense (the driven shaft
of an external gear pair), so "forward" means whirling with the shaft's own
spin for both shafts.
*/
#include <functional>
#include <vector>

#include "flexmech/SimbodyHeaders.h"
#include "flexmech/element/ModalSolver.h"
#include "flexmech/forces/Bearing.h"
#include "flexmech/forces/Drive.h"
#include "flexmech/bodies/FlexibleShaft.h"
#include "flexmech/forces/GearMesh.h"
#include "flexmech/forces/LinearForce.h"

namespace flexmech {

enum class LinearizationMethod { FiniteDifference, ForceElements };

struct RotorCoordinate {
  int shaft = -1;  ///< index in the model's shafts, -1 for a non-shaft coordinate
  int node = -1;
  int dof = -1;    ///< Dofs.h, -1 for a non-shaft coordinate
  MobilityRef mobility;
  int uIndex = -1; ///< index in the system's u
};

struct LinearizedRotor {
  double speed = 0;  ///< reference speed Omega [rad/s]
  MatrixXd M, K, C;    ///< C includes the gyroscopic terms at this speed
  std::vector<RotorCoordinate> coordinates;
  LateralPairs whirlPairs;
  /// Modal shafts (FlexibleShaft.h): their coordinates are carriers, labelled
  /// with node -1 and the block's kind of dof (Uy lateral, Rx torsion). The
  /// physical V and W of their nodes are these rows over the coordinates, and
  /// whirl is classified on them (physicalPairs index the rows).
  MatrixXd physicalLateral;
  LateralPairs physicalPairs;
  /// Index of (shaft, node, dof) among the coordinates, or -1.
  int indexOf(int shaft, int node, int dof) const;
};

/// Damped modes of a linearization (ModalSolver.h), sorted by frequency; the
/// whirl of a modal shaft's modes from its nodes' physical motion.
std::vector<ComplexMode> calcRotorModes(const LinearizedRotor& linearization);

class RotorModel {
 public:
  /// Keeps a reference to the system (which must outlive the model); its
  /// topology is realized when first needed, so parts may be added later.
  explicit RotorModel(const SimTK::MultibodySystem& system);

  /// Returns the shaft's index. speedRatio: Omega_s / Omega (must be finite).
  int addShaft(const FlexibleShaft& shaft, double speedRatio = 1.0);
  void addBearing(const Bearing& bearing);
  void addGearMesh(const GearMesh& mesh);
  /// Any other linear force for the ForceElements method.
  void addLinearForce(std::function<LinearForceMatrices()> matrices);
  /// The drive acts on a shaft spinning at speedRatio * Omega.
  void setDrive(const Drive& drive, double speedRatio = 1.0);
  int getNumShafts() const { return static_cast<int>(shafts_.size()); }
  const FlexibleShaft& getShaft(int i) const { return shafts_.at(i).shaft; }
  /// Omega_s / Omega of shaft i.
  double getSpeedRatio(int i) const { return shafts_.at(i).ratio; }
  const SimTK::MultibodySystem& getSystem() const { return system_; }

  /// The reference state at speed Omega (realized to Stage::Velocity).
  SimTK::State calcSteadySpinState(double speed) const;
  LinearizedRotor linearize(double speed,
                            LinearizationMethod method = LinearizationMethod::FiniteDifference) const;
  /// Damped modes of the linearization (ModalSolver.h), sorted by frequency.
  std::vector<ComplexMode> calcModes(double speed,
                                     LinearizationMethod method = LinearizationMethod::FiniteDifference) const;

  /// Central-difference steps: q [m or rad], u relative to max(1, |Omega_s|).
  void setFiniteDifferenceSteps(double qStep, double relativeUStep);

 private:
  struct ShaftEntry { FlexibleShaft shaft; double ratio; };
  const SimTK::MultibodySystem& system_;
  std::vector<ShaftEntry> shafts_;
  std::vector<std::function<LinearForceMatrices()>> forces_;
  Drive drive_;
  double driveRatio_ = 1;
  double qStep_ = 1e-7, uStep_ = 1e-7;
};

}  // namespace flexmech

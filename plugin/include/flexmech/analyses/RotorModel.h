#pragma once
/** @file
Linearization of an assembled Simbody rotor about steady spin, for modal
analysis (damped frequencies, damping ratios, whirl) and Campbell diagrams.

Reference state: every node of shaft s spins at Omega_s = ratio_s * Omega
(Omega the reference speed, the driving shaft's; ratio -N1/N2 for a driven
shaft), every rotating body of the user's (addRotatingBody: a motor's rotor on a
Pin, a coupling hub) turns at its ratio times Omega, every other coordinate is
at its default value and at rest, at t = 0. A body that turns with the shaft in
operation but is not declared stays at rest in the reference, and a force
between it and the shaft (a coupling's damping) is linearized about a slip of
Omega: declare it. About the reference the equations of motion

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
                    (BeamElasticForce, Bearing, GearMesh, any added
                    LinearForceMatrices) and C += sum_s Omega_s G_s with G_s the
                    node bodies' polar inertias (FlexibleShaft::
                    calcGyroscopicMatrices). Needs every free coordinate to be
                    a shaft coordinate. Every force of the system must be
                    known to the model: its elements (addShaft, addBearing,
                    addGearMesh, addLinearForce with the force), a force
                    differenced on request (addDifferencedForce: central
                    differences of that force's own generalized forces), or
                    an excitation left out on purpose (addExcitation:
                    Unbalance). Any other force is differenced once to see
                    whether it acts on the free coordinates: if it does
                    (its K or C above 1e-9 of the model's scale), linearize
                    throws naming it, never ignoring it; if it does not
                    (gravity on node origins, a constant torque, a
                    PowerMeter) it is harmless and passes.

Free coordinates: all mobilities of the system minus those held by
constraints that the model knows of: a prescribed-speed drive's spin (its
perturbation is zero: row and column removed) and axial coordinates locked by
Constraint::ConstantCoordinate.

Other constraints (the user's: a loop-closing joint, a coupling): with G the
Jacobian of all enabled constraints on the free coordinates' speeds at the
reference (rows of the known constraints vanish there), the motions obey
G x = 0, x = N eta with N an orthonormal null-space basis of G (FullPivLU,
relative threshold 1e-10; the same reduction as linearizeConstrained,
ConstrainedLinearization.h, with the same frozen-time assumptions, and
G x. = 0 for the speeds). M, K, C stay on the listed coordinates (so the
coordinate map and whirl pairs keep their meaning); LinearizedRotor::basis
holds N and calcRotorModes solves N^T M N eta.. + N^T C N eta. + N^T K N eta = 0
and returns the shapes N eta on the listed coordinates, whirl classified on
them. The constraint forces of the reference are not differentiated (no
geometric stiffness of operating loads: the reference is unloaded, as for the
unconstrained linearization); use linearizeConstrained with operatingLoads for
those.

Physical coordinates: a shaft coordinate is the element-layer dof (V, W,
phi, B, Gamma, u) of its node, sign-corrected from the Simbody coordinate;
a non-shaft coordinate is the Simbody coordinate itself.

Whirl (ModalSolver.h): a shaft's (V, W) pairs feed the classification; the
pair is swapped for a shaft spinning in the negative sense (the driven shaft
of an external gear pair), so "forward" means whirling with the shaft's own
spin for both shafts.
*/
#include <functional>
#include <utility>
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
  int dof = -1;  ///< Dofs.h, -1 for a non-shaft coordinate
  MobilityRef mobility;
  int uIndex = -1;  ///< index in the system's u
};

struct LinearizedRotor {
  double speed = 0;  ///< reference speed Omega [rad/s]
  MatrixXd M, K, C;  ///< C includes the gyroscopic terms at this speed
  std::vector<RotorCoordinate> coordinates;
  LateralPairs whirlPairs;
  /// Modal shafts (FlexibleShaft.h): their coordinates are carriers, labelled
  /// with node -1 and the block's kind of dof (Uy lateral, Rx torsion). The
  /// physical V and W of their nodes are these rows over the coordinates, and
  /// whirl is classified on them (physicalPairs index the rows).
  MatrixXd physicalLateral;
  LateralPairs physicalPairs;
  /// User constraints: x = basis * eta (columns orthonormal; empty when the
  /// model's own constraints are the only ones: basis = identity).
  MatrixXd basis;
  /// Index of (shaft, node, dof) among the coordinates, or -1.
  int indexOf(int shaft, int node, int dof) const;
  /// Index of a mobility (body, mobility within the mobilizer) among the coordinates, or -1.
  int indexOfMobility(SimTK::MobilizedBodyIndex body, int mobility) const;
};

/// Damped modes of a linearization (ModalSolver.h), sorted by frequency; the
/// whirl of a modal shaft's modes from its nodes' physical motion. With user
/// constraints (a non-empty basis) the reduced problem is solved and the shapes
/// are returned on the listed coordinates.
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
  /// Any other linear force for the ForceElements method. Give the Simbody force
  /// the matrices stand for, so that linearize knows it (see the file comment);
  /// without it the matrices are added and any force they stand for must be
  /// declared by addExcitation (to be ignored by the differencing check).
  void addLinearForce(std::function<LinearForceMatrices()> matrices);
  void addLinearForce(const SimTK::Force& force, std::function<LinearForceMatrices()> matrices);
  /// ForceElements: a Simbody force without matrices of its own (a LinearBushing,
  /// a MobilityLinearDamper), linearized by central differences of its own
  /// generalized forces on the free coordinates.
  void addDifferencedForce(const SimTK::Force& force);
  /// ForceElements: a force that is an excitation about the reference (an
  /// Unbalance), deliberately left out of K and C.
  void addExcitation(const SimTK::Force& force);
  /// A body of the user's that turns with the rotor: its mobility `mobility`
  /// (a Pin's angle: 0) has speed speedRatio * Omega in the reference state.
  /// Throws std::invalid_argument if the mobility does not exist or the ratio is
  /// not finite.
  void addRotatingBody(const SimTK::MobilizedBody& body, int mobility = 0, double speedRatio = 1.0);
  /// The drive acts on a shaft spinning at speedRatio * Omega.
  void setDrive(const Drive& drive, double speedRatio = 1.0);
  /// One more drive (a scene's [[drives]]): a prescribed speed or profile
  /// removes its spin coordinate like setDrive's; a torque drive's force is
  /// known as a differenced force (its slope -dT/dOmega: damping on the spin).
  void addDrive(const Drive& drive, double speedRatio = 1.0);
  int getNumShafts() const { return static_cast<int>(shafts_.size()); }
  const FlexibleShaft& getShaft(int i) const { return shafts_.at(i).shaft; }
  /// Omega_s / Omega of shaft i.
  double getSpeedRatio(int i) const { return shafts_.at(i).ratio; }
  const SimTK::MultibodySystem& getSystem() const { return system_; }

  /// The reference state at speed Omega (realized to Stage::Velocity).
  SimTK::State calcSteadySpinState(double speed) const;
  LinearizedRotor linearize(double speed, LinearizationMethod method = LinearizationMethod::FiniteDifference) const;
  /// Damped modes of the linearization (ModalSolver.h), sorted by frequency.
  std::vector<ComplexMode> calcModes(double speed,
                                     LinearizationMethod method = LinearizationMethod::FiniteDifference) const;

  /// Central-difference steps: q [m or rad], u relative to max(1, |Omega_s|).
  void setFiniteDifferenceSteps(double qStep, double relativeUStep);

 private:
  struct ShaftEntry {
    FlexibleShaft shaft;
    double ratio;
  };
  struct RotatingBody {
    SimTK::MobilizedBodyIndex body;
    int mobility;
    double ratio;
  };
  using ForceKey = std::pair<int, int>;  ///< (force subsystem index, force index)
  static ForceKey keyOf(const SimTK::Force& force);
  const SimTK::MultibodySystem& system_;
  std::vector<ShaftEntry> shafts_;
  std::vector<std::function<LinearForceMatrices()>> forces_;
  std::vector<ForceKey> knownForces_, excitations_;
  std::vector<SimTK::Force> differenced_;
  std::vector<RotatingBody> rotating_;
  Drive drive_;
  double driveRatio_ = 1;
  std::vector<std::pair<Drive, double>> moreDrives_;  ///< addDrive, with their speed ratios
  double qStep_ = 1e-7, uStep_ = 1e-7;
};

}  // namespace flexmech

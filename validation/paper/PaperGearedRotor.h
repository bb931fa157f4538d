#pragma once
/** @file
The paper's geared rotor-bearing system (section 2.1, data of its section 3
with its misprinted shaft modulus corrected, below), assembled from the
flexmech Simbody parts. Used by the example and the tests; every number can be
changed through the parameters.

Layout (paper station -> shaft node, with elementsPerSpan = 1):
    driving shaft  stations 1..5  at 0, 63.5, 127, 190.5, 254 mm -> nodes 0..4
    driven shaft   stations 6..10 at the same positions, 11 at 284 mm -> nodes 0..5
    bearings       stations 1, 5, 6, 10 (isotropic k = 1e6 N/m, c = 3000 N s/m)
    gears          stations 3 and 8: m = 1.84 kg, I_P = 0.0018, I_D = 0.0009 kg m^2,
                   28 teeth each, base radius 44.5 mm
    mesh           k_h = 1e8 N/m, c_h = 191.8 N s/m, pressure angle 0
    shaft          solid circle r = 18.5 mm, E = 207 GPa (the printed 20.7 GPa,
                   which would imply a Poisson ratio of -0.87, is selectable
                   through youngsModulus),
                   G = 79.5 GPa, rho = 7800 kg/m^3, shear factor 0.886
                   (Cowper's solid circle at nu = 0.3; the paper gives none)
    speed          100 rad/s on the driving shaft; the driven shaft turns at
                   -(N1/N2) times that about the same axis direction

Assumptions, each filling a gap of the paper (it does not say):
 - drive: prescribed constant speed at station 1 (node 0 of the driving shaft)
   by default; constant torque or free selectable;
 - the driven shaft lies at the centre distance (r1 + r2)/cos(phi_p) along
   the centre line (theta_c = 0: along +Y); the linear mesh model does not use
   the distance, only the line of action;
 - node coordinates: the paper's five per node (V, W, B, Gamma, phi);
 - the crank of the quick-return mechanism is not part of this rotor (weld it
   to node 5 of the driven shaft: getDrivenShaft().updNodeBody(...)).
*/
#include <memory>
#include <vector>

#include "flexmech/SimbodyHeaders.h"
#include "flexmech/forces/Bearing.h"
#include "flexmech/forces/Drive.h"
#include "flexmech/bodies/FlexibleShaft.h"
#include "flexmech/forces/GearMesh.h"
#include "flexmech/analyses/RotorModel.h"

namespace flexmech {

struct GearedRotorParameters {
  double youngsModulus = 207e9;  ///< [Pa]
  double shearModulus = 79.5e9;  ///< [Pa]
  double density = 7800;         ///< [kg/m^3]
  double shaftRadius = 0.0185;   ///< [m]
  double shearFactor = 0.886;
  std::vector<double> drivingStations{0, 0.0635, 0.127, 0.1905, 0.254};
  std::vector<double> drivenStations{0, 0.0635, 0.127, 0.1905, 0.254, 0.284};
  int elementsPerSpan = 1;                                               ///< subdivide every paper element
  Eigen::Matrix2d bearingStiffness = 1e6 * Eigen::Matrix2d::Identity();  ///< [N/m]
  Eigen::Matrix2d bearingDamping = 3000 * Eigen::Matrix2d::Identity();   ///< [N s/m]
  RigidDisk gear{1.84, 0.0018, 0.0009};
  GearMeshParameters mesh = defaultMesh();
  double speed = 100;  ///< driving shaft [rad/s]
  Drive::Kind drive = Drive::Kind::PrescribedSpeed;
  double driveTorque = 0;  ///< for Drive::Kind::ConstantTorque [N m]
  MassRepresentation mass = MassRepresentation::RigidHalfElements;
  NodeCoordinates coordinates = NodeCoordinates::LateralTorsion;

  static GearMeshParameters defaultMesh();
};

class PaperGearedRotor {
 public:
  explicit PaperGearedRotor(const GearedRotorParameters& parameters = GearedRotorParameters());
  PaperGearedRotor(const PaperGearedRotor&) = delete;
  PaperGearedRotor& operator=(const PaperGearedRotor&) = delete;

  const GearedRotorParameters& getParameters() const { return parameters_; }
  SimTK::MultibodySystem& updSystem() { return system_; }
  const SimTK::MultibodySystem& getSystem() const { return system_; }
  SimTK::SimbodyMatterSubsystem& updMatter() { return matter_; }
  SimTK::GeneralForceSubsystem& updForces() { return forces_; }
  const FlexibleShaft& getDrivingShaft() const { return *driving_; }
  const FlexibleShaft& getDrivenShaft() const { return *driven_; }
  FlexibleShaft& updDrivenShaft() { return *driven_; }
  /// Node of a paper station (1..11) and the shaft holding it (0 driving, 1 driven).
  std::pair<int, int> getStationNode(int paperStation) const;
  const std::vector<Bearing>& getBearings() const { return bearings_; }
  const GearMesh& getGearMesh() const { return mesh_; }
  const Drive& getDrive() const { return drive_; }
  /// Made on first use; the topology is realized when a state is first needed,
  /// so add any bodies of your own (a welded crank) before linearizing.
  const RotorModel& getRotorModel();

  /// The nominal state at the parameters' speed: both shafts spinning, no
  /// deflection (realizes the topology if needed).
  SimTK::State calcNominalState();
  /// T + U of all elements, bearings and mesh [J] (Stage::Velocity).
  double calcTotalEnergy(const SimTK::State& state) const;
  /// Sum of the bearings' and mesh's dissipated power [W].
  double calcDissipatedPower(const SimTK::State& state) const;

 private:
  GearedRotorParameters parameters_;
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  std::unique_ptr<FlexibleShaft> driving_, driven_;
  std::vector<Bearing> bearings_;
  GearMesh mesh_;
  Drive drive_;
  std::unique_ptr<RotorModel> model_;
};

}  // namespace flexmech

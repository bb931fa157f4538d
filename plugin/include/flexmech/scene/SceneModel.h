#pragma once
/** @file
A scene file turned into a Simbody system: the geared-rotor parts (shafts,
disks and gears, bearings, gear pairs, drive), the integrator and run settings,
and the probes that become CSV columns. The mechanism half (crank, rod, sliding
joint) joins this format when its parts exist.

Format (TOML, SI units: m, kg, s, N, Pa, rad/s; angles in degrees where the key
says _deg): every table and key, with its type, unit, range, default and
meaning, is defined once in the scene schema (SceneSchema.h, SceneSchema.cpp) and
printed by `flexmech keys`. Keys not listed there are errors, in every table of
the file (checkSceneKeys), also in tables no body uses.

Stations are given in metres and must be nodes of their shaft. Initial state:
undeformed, every shaft spinning at its nominal speed, the rod on the rigid
kinematics of its crank (the paper does not give an initial state). A scene
with an uncoupled mechanism needs no shafts.

Loads: [[unbalances]] are flexmech::Unbalance forces at shaft nodes
(m e phi.^2, steady speed assumed); [gravity] is Simbody's Force::Gravity on
every body's mass, refused when a shaft or the rod is modal (unit-mass carrier
bodies). A scene with gravity still starts undeformed: it sags from there.

Drives and loads (SceneLoads.cpp): [drive] (one, back-compatible) and any number
of [[drives]] (prescribed speed, constant or a profile of (t, speed); constant
torque; torque-speed curve) and [[loads]] (load torque, rotary damper) on shaft
nodes that carry the spin, or (`body` instead of shaft and station) on the one
mobility of a [[bodies]] entry's pin or slider joint. The nominal speed is [drive].speed, else the first
[[drives]] entry's initial speed; every other drive must start at its shaft's
share of it. Probes of kind "work" integrate the drives' and loads' work, the
excitation and the dissipation (PowerMeter z states), so that the energy balance
drives + excitation = (E(t) - E(0)) + dissipation + loads is read off the CSV.

Rigid bodies ([[bodies]], SceneBodies.cpp): plain Simbody MobilizedBody's built in
file order, so that a body's joint names a parent defined before it ("ground",
an earlier body, or a node of a node shaft). Each joint is a mobilizer (weld,
pin, slider, ball, universal, or a bushing: six coordinates with a linear spring
and damper, Force::LinearBushing); the joint frame sits at joint_in_parent in the
parent and joint_in_body in the body, both parallel to the parent's frame, so that
at zero joint coordinates the body frame is parallel to its parent's. Joints that
would close a loop are constraints instead ([[loops]]: ball, weld, point-on-line),
assembled at the start with the given joint angles held (Simbody's Assembler) and
the given rates held while the other speeds are projected onto the constraints.
[[couplings]] are Force::LinearBushing's between two of Ground, a body and a
shaft node; a bearing may name a body as its housing (Bearing.h: the reaction
acts on the housing).
*/
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "flexmech/SimbodyHeaders.h"
#include "flexmech/run/SimulationRunner.h"
#include "flexmech/run/VtkSeriesWriter.h"
#include "flexmech/scene/SceneReader.h"
#include "flexmech/forces/Bearing.h"
#include "flexmech/forces/Drive.h"
#include "flexmech/forces/PowerMeter.h"
#include "flexmech/forces/RotaryLoad.h"
#include "flexmech/bodies/FlexibleShaft.h"
#include "flexmech/forces/GearMesh.h"
#include "flexmech/analyses/RotorModel.h"
#include "flexmech/forces/Unbalance.h"
#include "flexmech/analyses/UnbalanceResponse.h"
#include "flexmech/analyses/StaticAnalysis.h"
#include "flexmech/analyses/CoupledModes.h"
#include "flexmech/machines/QuickReturnMechanism.h"

namespace flexmech::scene {

// Limits on sizes (stated in every message that refuses one): beyond them a
// scene would take hours to build or run, overflow a count, or lose the digits
// its results need.
constexpr int kMaxElements = 1000;          ///< per shaft ([[shafts]] stations - 1) and rod (elements)
constexpr int kMaxTeeth = 10000;            ///< per gear
constexpr double kMaxHarmonicOrder = 1000;  ///< transmission_error order
constexpr double kMaxSpeed = 1e6;           ///< [rad/s] drive.speed, crank speed, modes/campbell speeds
constexpr double kMaxLength = 1e3;          ///< [m] stations, origins, radii, mechanism lengths
constexpr double kMinAccuracy = 1e-14;      ///< integrator.accuracy
constexpr double kMinConstraintTolerance = 1e-15;
constexpr double kMaxDuration = 1e5;  ///< [s] run.duration
constexpr double kMaxRows = 1e7;      ///< run.duration / run.output_interval
constexpr double kMaxSteps = 1e9;     ///< run.duration / fixed_step (or max_step)

/// What a scene is built for. A time run raises the modal mass of stiff static
/// corrections so that none holds the explicit step (selective mass scaling,
/// ModalCarriers.h); an analysis (modes, Campbell diagrams, statics) keeps them at
/// their true mass, since it takes no step and the scaling would shift the modes
/// near its limit. Node bodies are built the same either way.
enum class ScenePurpose { TimeRun, Analysis };

/// The orientation R_GS of a shaft frame S whose x axis is `axis_G` ([[shafts]]
/// axis, SceneShaftAxis.cpp): the minimal rotation that takes Ground x onto the
/// axis, i.e. the rotation by acos(x . a) about x cross a. A vector normal to
/// both x and the axis keeps its direction: an axis in Ground's x-y plane keeps
/// S_z = G_z, one in the x-z plane keeps S_y = G_y (so an axis along Ground z has
/// S_y = G_y, S_z = -G_x). The axis -x, where that rotation is not unique, is taken
/// as a half turn about Ground z (S_y = -G_y, S_z = G_z). S_y and S_z are the
/// directions of the node coordinates V and W, so of bearings' kyy/kzz, of an
/// unbalance's zero phase (along S_y) and of a gear pair's centre-line angle
/// (measured from S_y towards S_z). Throws std::invalid_argument if the axis is
/// zero or not finite.
SimTK::Rotation calcShaftAxisRotation(const SimTK::Vec3& axis_G);

class SceneModel {
 public:
  /// Builds everything; throws SceneError naming the file, line and key.
  explicit SceneModel(const SceneDocument& document, ScenePurpose purpose = ScenePurpose::TimeRun);
  SceneModel(const SceneModel&) = delete;
  SceneModel& operator=(const SceneModel&) = delete;

  const std::string& getName() const { return name_; }
  const SimTK::MultibodySystem& getSystem() const { return system_; }
  /// To extend a scene from C++ with one's own Simbody parts (bodies, possibly on a
  /// shaft's node bodies through updShaft(i).updNodeBody(n), forces, constraints,
  /// probes), then run it with runSimulation. After adding parts, call
  /// rebuildInitialState(): the initial state made at construction belongs to the
  /// system as read. getRotor() linearizes the extended system (RotorModel.h): by
  /// finite differences, user constraints through the constrained reduction; tell
  /// it of user bodies that turn with the rotor (updRotor().addRotatingBody, else
  /// they are at rest in the reference) and, for the ForceElements method, of user
  /// forces on shaft coordinates (else it refuses them). getMechanismModes() was set
  /// up for the scene as read.
  SimTK::MultibodySystem& updSystem() { return system_; }
  SimTK::SimbodyMatterSubsystem& updMatterSubsystem() { return matter_; }
  SimTK::GeneralForceSubsystem& updForceSubsystem() { return forces_; }
  FlexibleShaft& updShaft(int i) { return *shafts_.at(i).shaft; }
  void addProbe(Probe probe) { probes_.push_back(std::move(probe)); }
  /// Realizes the extended system's topology and makes the initial state again as
  /// the constructor did (shafts at their nominal spin, the mechanism assembled);
  /// the user's own coordinates start at their default values (set them in
  /// updInitialState()).
  void rebuildInitialState();
  SimTK::State& updInitialState() { return initial_; }
  const RunSettings& getRunSettings() const { return run_; }
  const std::vector<Probe>& getProbes() const { return probes_; }
  /// Undeformed, spinning at the nominal speeds, realized to Stage::Velocity.
  const SimTK::State& getInitialState() const { return initial_; }
  /// The rotor for modal analysis and Campbell diagrams. Throws SceneError if the
  /// scene has no shafts, or a mechanism (use getMechanismModes: it linearizes
  /// about the mechanism's operating point at a crank angle, with the operating
  /// loads of the joint, which the rotor's steady-spin reference does not have).
  const RotorModel& getRotor() const;
  /// The same rotor, to declare the user's rotating bodies and forces (RotorModel.h).
  RotorModel& updRotor() { return const_cast<RotorModel&>(getRotor()); }
  /// Modes of a scene with a mechanism at a given crank angle (CoupledModes.h):
  /// coupled to the rotor, or the uncoupled mechanism alone. Throws SceneError if
  /// the scene has no mechanism.
  const CoupledModalAnalysis& getMechanismModes() const;
  bool hasMechanism() const { return mechanism_ != nullptr; }
  const QuickReturnMechanism& getMechanism() const { return *mechanism_; }
  double getNominalSpeed() const { return speed_; }
  /// The [[unbalances]] as read (shaft indices as in getShaft), for
  /// calcUnbalanceResponse (UnbalanceResponse.h).
  const std::vector<UnbalanceLoad>& getUnbalanceLoads() const { return unbalanceLoads_; }
  /// Every drive: [drive] first when it is not free, then [[drives]] in order
  /// (SceneLoads.cpp); getDriveShaft(i) is the index of its shaft, -1 for a drive
  /// on a body's joint.
  int getNumDrives() const { return static_cast<int>(drives_.size()); }
  const Drive& getDrive(int i) const { return drives_.at(i).drive; }
  int getDriveShaft(int i) const { return drives_.at(i).shaft; }
  /// The [[loads]] in order (RotaryLoad.h).
  int getNumLoads() const { return static_cast<int>(loads_.size()); }
  const RotaryLoad& getLoad(int i) const { return loads_.at(i); }

  /// A [[static_loads]] entry as read: at a node of a shaft (indices as in
  /// getShaft), force and moment in Ground.
  struct StaticPointLoad {
    int shaft = 0;
    int node = 0;
    SimTK::Vec3 force_G{0}, moment_G{0};
  };
  const std::vector<StaticPointLoad>& getStaticLoads() const { return staticLoads_; }
  /// Where each [[bearings]] entry acts (for its reaction: getBearings()[i]).
  struct BearingSite {
    int shaft = 0;
    int node = 0;
  };
  const std::vector<Bearing>& getBearings() const { return bearings_; }
  const std::vector<BearingSite>& getBearingSites() const { return bearingSites_; }

  int getNumShafts() const { return static_cast<int>(shafts_.size()); }
  /// One polyline per shaft through its node bodies, for VTK output.
  std::vector<VtkSeriesWriter::Polyline> getPolylines() const;
  const FlexibleShaft& getShaft(int i) const { return *shafts_.at(i).shaft; }

  /// The Simbody body of a [[bodies]] entry by its scene name (SceneBodies.cpp),
  /// e.g. to drive it or load it from C++; "ground" gives Ground. Throws SceneError
  /// (key 'bodies') naming the scene's bodies if there is no such body.
  const SimTK::MobilizedBody& findBody(const std::string& name) const;
  SimTK::MobilizedBody& updBody(const std::string& name);
  int getNumBodies() const { return static_cast<int>(bodies_.size()); }

 private:
  // A [[bodies]] entry (SceneBodies.cpp).
  struct BodyEntry {
    std::string name;
    std::string joint;  ///< the joint type ("pin", ...)
    SimTK::MobilizedBody body;
    SimTK::Transform X_GB0;  ///< at zero joint coordinates on undeformed shafts at zero spin angle
    bool hasInitialQ = false, hasInitialU = false;  ///< angle/position, rate/velocity given
    double q0 = 0, u0 = 0;                          ///< pin and slider: the joint's coordinate and its rate
    /// Points of the body frame drawn as its polyline: its joint, its mass centre,
    /// the joints of its children and its loop points.
    std::vector<SimTK::Vec3> outline;
  };
  void appendBodyPolylines(std::vector<VtkSeriesWriter::Polyline>& lines) const;
  void buildBodies(const SceneTable& root);
  void buildLoops(const SceneTable& root);
  void buildCouplings(const SceneTable& root);
  void setBodyInitialConditions(SimTK::State& state) const;
  /// Pin bodies given a rate turn with the rotor in its reference state.
  void addRotatingBodies(RotorModel& rotor) const;
  /// kind = "body" or "reaction"; false for other kinds.
  bool buildBodyProbe(const SceneTable& t, const std::string& kind, Probe& probe) const;
  /// A body of [[bodies]] named by `key` of `t` (index), or -1 for "ground".
  int findBodyIndex(const SceneTable& t, const std::string& key) const;
  /// The body frame's pose at zero joint coordinates and undeformed shafts: of
  /// body `index`, Ground (-1), or a shaft node.
  SimTK::Transform calcDefaultPose(int index) const;
  SimTK::Transform calcDefaultNodePose(int shaft, int node) const;
  SimTK::MobilizedBody& updBodyOrGround(int index);
  struct ShaftEntry {
    std::string name;
    std::unique_ptr<FlexibleShaft> shaft;
    double speedRatio = 1;
    SimTK::Vec3 origin;
    SimTK::Rotation R_GS;  // the [[shafts]] axis key (calcShaftAxisRotation)
    bool placed = false;
  };
  void buildShafts(const SceneTable& root);
  void markModalInterfaces(const SceneTable& root, std::vector<ShaftDescription>& descriptions) const;
  void buildBearings(const SceneTable& root);
  void buildGearPairs(const SceneTable& root);
  void buildDrive(const SceneTable& root);
  // SceneLoads.cpp: [[drives]], [[loads]] and the work probes.
  // A drive's or load's target: a shaft node's spin (shaft, node), or the one
  // mobility of a pin or slider body (body, shaft = -1).
  struct SpinTarget {
    int shaft = -1;
    int node = -1;
    int body = -1;
  };
  // [[drives]] and [[loads]] on bodies: Drive and RotaryLoad on the body's mobility.
  Drive buildBodyDrive(const SceneTable& t, const std::string& type, int body);
  RotaryLoad buildBodyLoad(const SceneTable& t, const std::string& type, int body);
  SpinTarget resolveSpinTarget(const SceneTable& table) const;
  int findReferenceShaft(const SceneTable& root) const;
  double readNominalSpeed(const SceneTable& root) const;
  void buildDrives(const SceneTable& root);
  void buildLoads(const SceneTable& root);
  void buildWorkMeters(const SceneTable& root);
  Probe makeWorkProbe(const SceneTable& table, int probeIndex) const;
  void checkLateralShaftsDoNotSpin(const SceneTable& root) const;
  void buildMechanism(const SceneTable& root);
  void buildUnbalances(const SceneTable& root);
  void buildGravity(const SceneTable& root);
  // SceneStaticLoads.cpp: [[static_loads]] and [run] initial_deflection.
  void buildStaticLoads(const SceneTable& root);
  void applyInitialDeflection(SimTK::State& state) const;
  void buildProbes(const SceneTable& root);
  void makeInitialState();
  int findShaft(const SceneTable& table, const std::string& key) const;
  int findNode(const SceneTable& table, int shaft, const std::string& key) const;

  ScenePurpose purpose_;
  std::string name_;
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  std::vector<ShaftEntry> shafts_;
  std::vector<Bearing> bearings_;
  std::vector<GearMesh> meshes_;
  std::vector<Unbalance> unbalances_;
  std::vector<UnbalanceLoad> unbalanceLoads_;  ///< [[unbalances]] only (not a modal crank's)
  std::vector<StaticPointLoad> staticLoads_;
  std::vector<BearingSite> bearingSites_;
  /// [run] initial_deflection = "static": the key's place, for messages from the static solve.
  std::optional<SceneError> initialDeflection_;
  Drive drive_;
  int driveShaft_ = -1;
  struct DriveEntry {
    Drive drive;
    int shaft = -1;
    int node = -1;
    int body = -1;  ///< a [[bodies]] index when the drive acts on a body's joint (shaft = -1)
  };
  std::vector<DriveEntry> drives_;  ///< [drive] (when not free), then [[drives]]
  std::vector<RotaryLoad> loads_;
  std::vector<bool> loadOnBody_;  ///< per entry of loads_
  /// The first drive or load on a body, for the modal analyses' refusal (getRotor).
  std::optional<SceneError> bodyDriveOrLoad_;
  std::map<int, PowerMeter> workMeters_;  ///< by index in [[probes]] (kind = "work")
  double speed_ = 0;
  RunSettings run_;
  std::vector<Probe> probes_;
  std::vector<BodyEntry> bodies_;
  std::optional<SceneTable> loops_;  ///< the first [[loops]] entry, for messages about closing them
  std::unique_ptr<RotorModel> rotor_;
  std::unique_ptr<QuickReturnMechanism> mechanism_;
  std::unique_ptr<CoupledModalAnalysis> mechanismModes_;
  std::string file_;
  SimTK::State initial_;
};

}  // namespace flexmech::scene

// Rigid bodies, loop constraints, couplings, housing poses and body probes of a
// scene (SceneModel.h states the format's rules, SceneSchema.cpp its keys).
//
// Modelling choices made here:
// - A body's joint is its mobilizer: the bodies form a tree in file order, each
//   joint naming a parent defined before it. Joints that would close a loop (a
//   slider-crank's rod to its slider) are [[loops]] constraints instead: the
//   tree keeps every body's coordinates explicit and Simbody's constraint
//   machinery closes the loop (chosen over "loop joints decided by the reader":
//   the user sees which coordinates are independent).
// - Joint frames F (in the parent) and M (in the body) are parallel to the
//   parent's frame, so the body frame is parallel to its parent's at zero joint
//   coordinates; `axis` turns both together (the pin's z, the slider's x, the
//   universal's first axis x and second y).
// - Default poses (zero joint coordinates, undeformed shafts at zero spin angle)
//   place housing bearing frames and coupling frames, as the bearing to Ground
//   is placed at the node's undeformed station (Bearing.h).
#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

#include "flexmech/scene/SceneModel.h"
#include "flexmech/scene/SceneSchema.h"

namespace flexmech::scene {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

std::string format(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// [x, y, z]: three finite numbers; lengths within kMaxLength.
SimTK::Vec3 getVec3(const SceneTable& t, const std::string& key, const SimTK::Vec3& fallback, bool isLength) {
  if (!t.has(key)) return fallback;
  const std::vector<double> v = t.getNumbers(key);
  if (v.size() != 3) throw t.makeError(key, "must be [x, y, z] (got " + std::to_string(v.size()) + " numbers)");
  for (const double x : v)
    if (isLength && std::abs(x) > kMaxLength)
      throw t.makeError(key, "must lie within +-" + format(kMaxLength) + " m (got " + format(x) + " m)");
  return SimTK::Vec3(v[0], v[1], v[2]);
}

SimTK::UnitVec3 getDirection(const SceneTable& t, const std::string& key, const SimTK::Vec3& fallback) {
  const SimTK::Vec3 v = getVec3(t, key, fallback, false);
  if (!(v.norm() > 0)) throw t.makeError(key, "must be a non-zero direction [x, y, z]");
  return SimTK::UnitVec3(v);
}

// [a, b, c] of three non-negative numbers (stiffness, damping per axis).
SimTK::Vec3 getNonNegativeVec3(const SceneTable& t, const std::string& key, bool required) {
  if (!required && !t.has(key)) return SimTK::Vec3(0);
  const SimTK::Vec3 v = getVec3(t, key, SimTK::Vec3(0), false);
  for (int i = 0; i < 3; ++i)
    if (v[i] < 0)
      throw t.makeError(key, "entry " + std::to_string(i) + " must be zero or positive (got " + format(v[i]) + ")");
  return v;
}

// Eigenvalues of a symmetric 3x3 matrix (trigonometric closed form), ascending.
SimTK::Vec3 calcSymmetricEigenvalues(const SimTK::Mat33& A) {
  const double p1 = A(0, 1) * A(0, 1) + A(0, 2) * A(0, 2) + A(1, 2) * A(1, 2);
  if (p1 == 0) {
    double e[3] = {A(0, 0), A(1, 1), A(2, 2)};
    std::sort(e, e + 3);
    return SimTK::Vec3(e[0], e[1], e[2]);
  }
  const double q = (A(0, 0) + A(1, 1) + A(2, 2)) / 3;
  const double p2 =
      (A(0, 0) - q) * (A(0, 0) - q) + (A(1, 1) - q) * (A(1, 1) - q) + (A(2, 2) - q) * (A(2, 2) - q) + 2 * p1;
  const double p = std::sqrt(p2 / 6);
  const SimTK::Mat33 B = (A - q * SimTK::Mat33(1)) / p;
  const double r = std::max(-1.0, std::min(1.0, SimTK::det(B) / 2));
  const double phi = std::acos(r) / 3;
  const double e1 = q + 2 * p * std::cos(phi), e3 = q + 2 * p * std::cos(phi + 2 * kPi / 3);
  return SimTK::Vec3(e3, 3 * q - e1 - e3, e1);
}

// inertia = [Ixx, Iyy, Izz] or [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] about the mass
// centre in the body frame: a rigid body's inertia is positive definite and its
// principal moments obey the triangle inequality (each at most the sum of the others).
SimTK::Inertia readInertia(const SceneTable& t) {
  const std::vector<double> v = t.getNumbers("inertia");
  if (v.size() != 3 && v.size() != 6)
    throw t.makeError("inertia", "must be [Ixx, Iyy, Izz] or [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] in kg m^2 (got " +
                                     std::to_string(v.size()) + " numbers)");
  const double xy = v.size() == 6 ? v[3] : 0, xz = v.size() == 6 ? v[4] : 0, yz = v.size() == 6 ? v[5] : 0;
  const SimTK::Mat33 I(v[0], xy, xz, xy, v[1], yz, xz, yz, v[2]);
  const SimTK::Vec3 e = calcSymmetricEigenvalues(I);
  const double scale = std::max(std::abs(e[0]), std::abs(e[2]));
  if (!(e[0] > 1e-12 * scale) || !(scale > 0))
    throw t.makeError("inertia", "must be positive definite (principal moments " + format(e[0]) + ", " + format(e[1]) +
                                     ", " + format(e[2]) + " kg m^2 about the mass centre)");
  if (e[2] > (e[0] + e[1]) * (1 + 1e-12))
    throw t.makeError("inertia", "no rigid body has these principal moments (" + format(e[0]) + ", " + format(e[1]) +
                                     ", " + format(e[2]) + " kg m^2): the largest exceeds the sum of the other two");
  return SimTK::Inertia(I);
}

std::string namesOf(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "'" : ", '") + n + "'";
  return out.empty() ? "none defined" : out;
}

const char* kComponents[] = {"x", "y", "z"};
int componentIndex(const std::string& c) { return c == "x" ? 0 : c == "y" ? 1 : 2; }

}  // namespace

int SceneModel::findBodyIndex(const SceneTable& t, const std::string& key) const {
  const std::string name = t.getString(key);
  if (name == "ground") return -1;
  for (size_t i = 0; i < bodies_.size(); ++i)
    if (bodies_[i].name == name) return static_cast<int>(i);
  std::vector<std::string> names;
  for (const BodyEntry& b : bodies_) names.push_back(b.name);
  throw t.makeError(
      key, "no body named '" + name + "' (\"ground\" or a body of [[bodies]] defined before: " + namesOf(names) + ")");
}

const SimTK::MobilizedBody& SceneModel::findBody(const std::string& name) const {
  if (name == "ground") return matter_.getGround();
  for (const BodyEntry& b : bodies_)
    if (b.name == name) return b.body;
  std::vector<std::string> names;
  for (const BodyEntry& b : bodies_) names.push_back(b.name);
  throw SceneError(file_, 0, "bodies", "no body named '" + name + "' (bodies: " + namesOf(names) + ")");
}

SimTK::MobilizedBody& SceneModel::updBody(const std::string& name) {
  if (name == "ground") return matter_.updGround();
  findBody(name);  // the message for an unknown name
  for (BodyEntry& b : bodies_)
    if (b.name == name) return b.body;
  return matter_.updGround();  // not reached
}

SimTK::MobilizedBody& SceneModel::updBodyOrGround(int index) {
  return index < 0 ? matter_.updGround() : bodies_[index].body;
}

SimTK::Transform SceneModel::calcDefaultPose(int index) const {
  return index < 0 ? SimTK::Transform() : bodies_[index].X_GB0;
}

SimTK::Transform SceneModel::calcDefaultNodePose(int shaft, int node) const {
  const FlexibleShaft& s = *shafts_[shaft].shaft;
  return s.getX_PS() * SimTK::Transform(SimTK::Vec3(s.getStation(node), 0, 0));
}

void SceneModel::buildBodies(const SceneTable& root) {
  const std::vector<std::string>& joints = getSceneSchema().getChoices("bodies[]", "joint");
  for (const SceneTable& t : root.getTableArray("bodies")) {
    const std::string joint = t.getChoice("joint", joints);
    t.requireOnly(getSceneSchema().getVariant("bodies[]", joint).getKeyNames());
    BodyEntry entry;
    entry.name = t.getString("name");
    if (entry.name.empty() || entry.name == "ground")
      throw t.makeError("name", entry.name.empty() ? "must not be empty" : "'ground' is Ground's name; choose another");
    for (const BodyEntry& b : bodies_)
      if (b.name == entry.name) throw t.makeError("name", "a second body named '" + entry.name + "'");
    const double mass = t.getPositive("mass");
    const SimTK::Vec3 p_BC = getVec3(t, "mass_center", SimTK::Vec3(0), true);
    const SimTK::Inertia I_C = readInertia(t);
    const SimTK::Body::Rigid info(SimTK::MassProperties(mass, p_BC, I_C.shiftFromMassCenter(p_BC, mass)));

    // The parent: a shaft node, Ground or an earlier body.
    SimTK::MobilizedBody* parent = nullptr;
    SimTK::Transform X_GP0;
    int parentIndex = -1;  // a body of bodies_ (else Ground or a shaft node)
    if (t.has("shaft")) {
      if (t.getString("parent", "ground") != "ground")
        throw t.makeError("parent", "give either parent or shaft and station, not both");
      const int shaft = findShaft(t, "shaft");
      const int node = findNode(t, shaft, "station");
      if (shafts_[shaft].shaft->isModal())
        throw t.makeError("shaft", "shaft '" + shafts_[shaft].name +
                                       "' is modal: it has no node bodies to join a body to (representation = "
                                       "\"nodes\")");
      parent = &shafts_[shaft].shaft->updNodeBody(node);
      X_GP0 = calcDefaultNodePose(shaft, node);
    } else {
      if (t.has("station")) throw t.makeError("station", "applies with shaft only (the parent is a shaft node)");
      if (t.getString("parent", "ground") == entry.name)
        throw t.makeError("parent", "joins body '" + entry.name + "' to itself");
      parentIndex = t.has("parent") ? findBodyIndex(t, "parent") : -1;
      parent = &updBodyOrGround(parentIndex);
      X_GP0 = calcDefaultPose(parentIndex);
    }
    const SimTK::Vec3 p_PF = getVec3(t, "joint_in_parent", SimTK::Vec3(0), true);
    const SimTK::Vec3 p_BM = getVec3(t, "joint_in_body", SimTK::Vec3(0), true);
    entry.outline = {p_BM, p_BC};
    if (parentIndex >= 0) bodies_[parentIndex].outline.push_back(p_PF);
    SimTK::Rotation R_PF;  // identity: ball, weld, bushing
    if (joint == "pin") R_PF = SimTK::Rotation(getDirection(t, "axis", SimTK::Vec3(0, 0, 1)), SimTK::ZAxis);
    if (joint == "slider") R_PF = SimTK::Rotation(getDirection(t, "axis", SimTK::Vec3(1, 0, 0)), SimTK::XAxis);
    if (joint == "universal") {
      const SimTK::UnitVec3 a1 = getDirection(t, "axis", SimTK::Vec3(1, 0, 0));
      const SimTK::UnitVec3 a2 = getDirection(t, "axis2", SimTK::Vec3(0, 1, 0));
      if (std::abs(~a1 * a2) > 1e-9)
        throw t.makeError("axis2", "must be perpendicular to axis (cosine " + format(~a1 * a2) + ")");
      R_PF = SimTK::Rotation(a1, SimTK::XAxis, a2, SimTK::YAxis);
    }
    const SimTK::Transform X_PF(R_PF, p_PF), X_BM(R_PF, p_BM);
    if (joint == "weld") entry.body = SimTK::MobilizedBody::Weld(*parent, X_PF, info, X_BM);
    if (joint == "pin") entry.body = SimTK::MobilizedBody::Pin(*parent, X_PF, info, X_BM);
    if (joint == "slider") entry.body = SimTK::MobilizedBody::Slider(*parent, X_PF, info, X_BM);
    if (joint == "ball") entry.body = SimTK::MobilizedBody::Ball(*parent, X_PF, info, X_BM);
    if (joint == "universal") entry.body = SimTK::MobilizedBody::Universal(*parent, X_PF, info, X_BM);
    if (joint == "bushing") {
      // x-y-z body-fixed angles: singular at a middle angle of 90 deg; a bushing
      // stays near its zero, so the singular pose is far from any motion it allows.
      entry.body = SimTK::MobilizedBody::Bushing(*parent, X_PF, info, X_BM);
      const SimTK::Vec3 kr = getNonNegativeVec3(t, "rotational_stiffness", true),
                        kt = getNonNegativeVec3(t, "translational_stiffness", true);
      const SimTK::Vec3 cr = getNonNegativeVec3(t, "rotational_damping", false),
                        ct = getNonNegativeVec3(t, "translational_damping", false);
      SimTK::Force::LinearBushing(forces_, *parent, X_PF, entry.body, X_BM,
                                  SimTK::Vec6(kr[0], kr[1], kr[2], kt[0], kt[1], kt[2]),
                                  SimTK::Vec6(cr[0], cr[1], cr[2], ct[0], ct[1], ct[2]));
    }
    if (joint == "pin") {
      entry.hasInitialQ = t.has("angle_deg");
      entry.hasInitialU = t.has("rate");
      entry.q0 = t.getNumber("angle_deg", 0) * kDeg;
      entry.u0 = t.getNumber("rate", 0);
      if (std::abs(entry.u0) > kMaxSpeed)
        throw t.makeError("rate", "must lie within +-" + format(kMaxSpeed) + " rad/s (got " + format(entry.u0) + ")");
    }
    if (joint == "slider") {
      entry.hasInitialQ = t.has("position");
      entry.hasInitialU = t.has("velocity");
      entry.q0 = t.getNumber("position", 0);
      entry.u0 = t.getNumber("velocity", 0);
      if (std::abs(entry.q0) > kMaxLength)
        throw t.makeError("position", "must lie within +-" + format(kMaxLength) + " m (got " + format(entry.q0) + ")");
    }
    entry.joint = joint;
    entry.X_GB0 = X_GP0 * X_PF * ~X_BM;
    bodies_.push_back(std::move(entry));
  }
}

void SceneModel::buildLoops(const SceneTable& root) {
  const std::vector<std::string>& types = getSceneSchema().getChoices("loops[]", "type");
  for (const SceneTable& t : root.getTableArray("loops")) {
    const std::string type = t.getChoice("type", types);
    t.requireOnly(getSceneSchema().getVariant("loops[]", type).getKeyNames());
    const int a = findBodyIndex(t, "body1"), b = findBodyIndex(t, "body2");
    if (a == b)
      throw t.makeError("body2", "a loop of " + (a < 0 ? std::string("Ground") : "body '" + bodies_[a].name + "'") +
                                     " to itself (body1 and body2 must differ)");
    const SimTK::Vec3 p1 = getVec3(t, "point1", SimTK::Vec3(0), true), p2 = getVec3(t, "point2", SimTK::Vec3(0), true);
    if (a >= 0) bodies_[a].outline.push_back(p1);
    if (b >= 0) bodies_[b].outline.push_back(p2);
    SimTK::MobilizedBody& b1 = updBodyOrGround(a);
    SimTK::MobilizedBody& b2 = updBodyOrGround(b);
    if (type == "ball") SimTK::Constraint::Ball(b1, p1, b2, p2);
    if (type == "point-on-line")
      SimTK::Constraint::PointOnLine(b1, getDirection(t, "axis", SimTK::Vec3(0, 0, 1)), p1, b2, p2);
    if (type == "weld") {
      // Frame 2 keeps the bodies' relative orientation of the default pose.
      const SimTK::Rotation R_B2B1 = ~calcDefaultPose(b).R() * calcDefaultPose(a).R();
      SimTK::Constraint::Weld(b1, SimTK::Transform(p1), b2, SimTK::Transform(R_B2B1, p2));
    }
    if (!loops_) loops_ = t;
  }
}

void SceneModel::buildCouplings(const SceneTable& root) {
  for (const SceneTable& t : root.getTableArray("couplings")) {
    t.requireOnly(getSceneSchema().getKeyNames("couplings[]"));
    struct Side {
      SimTK::MobilizedBody* body;
      SimTK::Transform X_GB0;
      bool isNode = false;
      std::string what;
    };
    auto side = [&](const std::string& n) {
      const std::string bodyKey = "body" + n, shaftKey = "shaft" + n, stationKey = "station" + n;
      if (t.has(shaftKey)) {
        if (t.has(bodyKey)) throw t.makeError(bodyKey, "give either " + bodyKey + " or " + shaftKey + ", not both");
        const int shaft = findShaft(t, shaftKey);
        const int node = findNode(t, shaft, stationKey);
        if (shafts_[shaft].shaft->isModal())
          throw t.makeError(shaftKey, "shaft '" + shafts_[shaft].name + "' is modal: it has no node bodies to couple");
        return Side{&shafts_[shaft].shaft->updNodeBody(node), calcDefaultNodePose(shaft, node), true,
                    "shaft '" + shafts_[shaft].name + "' node " + std::to_string(node)};
      }
      if (t.has(stationKey)) throw t.makeError(stationKey, "applies with " + shaftKey + " only");
      if (!t.has(bodyKey))
        throw t.makeError(bodyKey, "missing: give " + bodyKey + " or " + shaftKey + " and " + stationKey);
      const int i = findBodyIndex(t, bodyKey);
      return Side{&updBodyOrGround(i), calcDefaultPose(i), false, i < 0 ? "Ground" : "body '" + bodies_[i].name + "'"};
    };
    const Side s1 = side("1"), s2 = side("2");
    if (s1.body->isSameMobilizedBody(*s2.body)) throw t.makeError("body2", "couples " + s1.what + " to itself");
    // Default: side 2's origin (a node's undeformed station, a body's frame origin).
    const SimTK::Vec3 p_GO = getVec3(t, "location", s2.X_GB0.p(), true);
    // Both frames at the centre, parallel to Ground in the default pose.
    const SimTK::Transform X_GO(p_GO);
    const SimTK::Vec3 kr = getNonNegativeVec3(t, "rotational_stiffness", true),
                      kt = getNonNegativeVec3(t, "translational_stiffness", true);
    const SimTK::Vec3 cr = getNonNegativeVec3(t, "rotational_damping", false),
                      ct = getNonNegativeVec3(t, "translational_damping", false);
    SimTK::Force::LinearBushing(forces_, *s1.body, ~s1.X_GB0 * X_GO, *s2.body, ~s2.X_GB0 * X_GO,
                                SimTK::Vec6(kr[0], kr[1], kr[2], kt[0], kt[1], kt[2]),
                                SimTK::Vec6(cr[0], cr[1], cr[2], ct[0], ct[1], ct[2]));
  }
}

void SceneModel::setBodyInitialConditions(SimTK::State& state) const {
  if (bodies_.empty()) return;
  for (const BodyEntry& b : bodies_) {
    if (b.joint != "pin" && b.joint != "slider") continue;
    b.body.setOneQ(state, SimTK::MobilizerQIndex(0), b.q0);
    b.body.setOneU(state, SimTK::MobilizerUIndex(0), b.u0);
  }
  if (loops_) {
    // Close the loops holding the joint coordinates the scene gives; then the
    // speeds: the given rates held (locked), the others projected onto the
    // velocity constraints (the least change in the mass metric).
    SimTK::Assembler assembler(system_);
    assembler.setAccuracy(1e-12);
    for (const BodyEntry& b : bodies_)
      if (b.hasInitialQ) assembler.lockMobilizer(b.body.getMobilizedBodyIndex());
    try {
      assembler.assemble(state);
    } catch (const std::exception& e) {
      // Simbody's message is long and internal; the user's is about the geometry.
      throw loops_->makeError("type",
                              "the [[loops]] cannot be closed with the joint coordinates the scene gives "
                              "(angle_deg, position): check the bodies' lengths and those coordinates");
    }
    for (const BodyEntry& b : bodies_)
      if (b.hasInitialU) b.body.lock(state, SimTK::Motion::Velocity);
    system_.realize(state, SimTK::Stage::Position);
    bool projected = true;
    try {
      system_.projectU(state, 1e-12);
    } catch (const std::exception&) {
      projected = false;
    }
    for (const BodyEntry& b : bodies_)
      if (b.hasInitialU) b.body.unlock(state);
    // Rates that over-determine a loop (a crank's and its slider's) leave a velocity error.
    system_.realize(state, SimTK::Stage::Velocity);
    if (!projected || !(state.getUErr().normInf() <= 1e-9))
      throw loops_->makeError("type",
                              "the rates the scene gives (rate, velocity) do not fit the [[loops]] (velocity "
                              "error " +
                                  format(state.getUErr().normInf()) +
                                  "): give the rate of one joint per loop and leave the others to the loop");
  }
  system_.realize(state, SimTK::Stage::Velocity);
}

// Rigid links for pictures (VTK, the visualizer): through the body's outline
// points, without repeats; a body whose points all coincide is not drawn.
void SceneModel::appendBodyPolylines(std::vector<VtkSeriesWriter::Polyline>& lines) const {
  for (const BodyEntry& b : bodies_) {
    VtkSeriesWriter::Polyline line{"body_" + b.name, {}, /*deformable=*/false, {}};
    for (const SimTK::Vec3& p : b.outline)
      if (line.points.empty() || (line.points.back().second - p).norm() > 0) line.points.emplace_back(b.body, p);
    if (line.points.size() >= 2) lines.push_back(std::move(line));
  }
}

// A pin body given a rate (a motor's rotor) turns with the rotor: in the reference
// state of modes and Campbell diagrams (RotorModel::addRotatingBody) at the ratio
// rate / drive.speed of the scene's, so that it keeps its gyroscopic terms at
// every speed. With drive.speed = 0 no ratio exists: such a body is at rest in
// the reference, as every other body.
void SceneModel::addRotatingBodies(RotorModel& rotor) const {
  for (const BodyEntry& b : bodies_)
    if (b.joint == "pin" && b.u0 != 0 && speed_ != 0) rotor.addRotatingBody(b.body, 0, b.u0 / speed_);
}

bool SceneModel::buildBodyProbe(const SceneTable& t, const std::string& kind, Probe& probe) const {
  if (kind != "body" && kind != "reaction") return false;
  t.requireOnly(getSceneSchema().getVariant("probes[]", kind).getKeyNames());
  const int i = findBodyIndex(t, "body");
  if (i < 0) throw t.makeError("body", "names Ground, which does not move");
  const BodyEntry& entry = bodies_[i];
  const SimTK::MobilizedBody body = entry.body;
  const std::string q =
      t.getChoice("quantity", getSceneSchema().getVariant("probes[]", kind).findKey("quantity")->choices);
  if (kind == "reaction") {
    // The joint's force and moment on the body at the joint frame's origin M, in
    // Ground (Simbody's mobilizer reaction, from the accelerations).
    const int c = componentIndex(t.getChoice("component", {"x", "y", "z"}, "x"));
    const int part = q == "force" ? 1 : 0;
    probe.name = entry.name + "_reaction_" + (q == "force" ? "f" : "m") + kComponents[c] + (part ? "_N" : "_N_m");
    probe.evaluate = [body, part, c](const SimTK::State& s) {
      return body.findMobilizerReactionOnBodyAtMInGround(s)[part][c];
    };
    return true;
  }
  // Keys of other quantities are refused when set to other than their default
  // (a value says the user expects an effect).
  const bool motion = q == "position" || q == "velocity";
  if (!motion && getVec3(t, "point", SimTK::Vec3(0), true) != SimTK::Vec3(0))
    throw t.makeError("point", "applies to the position and velocity quantities only");
  if (q == "coordinate" || q == "rate") {
    if (t.getChoice("component", {"x", "y", "z"}, "x") != "x")
      throw t.makeError("component",
                        "applies to the position, velocity, orientation and angular_velocity "
                        "quantities only");
    const int n = q == "coordinate" ? body.getNumQ(initial_) : body.getNumU(initial_);
    if (n == 0) throw t.makeError("quantity", "body '" + entry.name + "' is welded: its joint has no coordinates");
    const int index = t.getInteger("index", 0, 0);
    if (index >= n)
      throw t.makeError("index", "body '" + entry.name + "' (" + entry.joint + ") has " + std::to_string(n) + " " +
                                     (q == "coordinate" ? "coordinates" : "speeds") + " (index 0 to " +
                                     std::to_string(n - 1) + ")");
    // Units: angles of pin, universal and the bushing's first three; lengths of
    // the slider and the bushing's last three; a ball's are quaternion entries
    // (coordinate) and angular velocity components (rate).
    const bool length = entry.joint == "slider" || (entry.joint == "bushing" && index >= 3);
    const bool quaternion = entry.joint == "ball" && q == "coordinate";
    const std::string unit = quaternion ? "" : length ? "_m" : "_rad";
    probe.name = entry.name + "_" + q + std::to_string(index) + unit + (q == "rate" ? "_per_s" : "");
    if (quaternion) probe.name = entry.name + "_quaternion" + std::to_string(index);
    probe.evaluate =
        q == "coordinate"
            ? std::function<double(const SimTK::State&)>(
                  [body, index](const SimTK::State& s) { return body.getOneQ(s, SimTK::MobilizerQIndex(index)); })
            : [body, index](const SimTK::State& s) { return body.getOneU(s, SimTK::MobilizerUIndex(index)); };
    return true;
  }
  if (t.getInteger("index", 0, 0) != 0)
    throw t.makeError("index", "applies to the coordinate and rate quantities only");
  const int c = componentIndex(t.getChoice("component", {"x", "y", "z"}, "x"));
  const std::string axis = kComponents[c];
  const SimTK::Vec3 p_BP = getVec3(t, "point", SimTK::Vec3(0), true);
  if (q == "position") {
    probe.name = entry.name + "_" + axis + "_m";
    probe.evaluate = [body, p_BP, c](const SimTK::State& s) { return body.findStationLocationInGround(s, p_BP)[c]; };
  } else if (q == "velocity") {
    probe.name = entry.name + "_v" + axis + "_m_per_s";
    probe.evaluate = [body, p_BP, c](const SimTK::State& s) { return body.findStationVelocityInGround(s, p_BP)[c]; };
  } else if (q == "orientation") {
    // Body-fixed x-y-z angles of R_GB (Simbody's convention; singular at a middle angle of 90 deg).
    probe.name = entry.name + "_angle_" + axis + "_rad";
    probe.evaluate = [body, c](const SimTK::State& s) {
      return body.getBodyRotation(s).convertRotationToBodyFixedXYZ()[c];
    };
  } else {
    probe.name = entry.name + "_w" + axis + "_rad_per_s";
    probe.evaluate = [body, c](const SimTK::State& s) { return body.getBodyAngularVelocity(s)[c]; };
  }
  return true;
}

}  // namespace flexmech::scene

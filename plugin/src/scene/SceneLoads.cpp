// Several drives and loads on shaft stations, and the integrated-work probes
// ([[drives]], [[loads]] and probes of kind "work"). The back-compatible
// [drive] table stays in SceneModel.cpp (buildDrive); it is drive 0 when it is not
// free, and the [[drives]] follow it.
//
// Targets: every drive and load acts on a spin, found by resolveSpinTarget from the
// table's `shaft` and `station` (a node that carries the spin), or from `body`
// instead: a [[bodies]] entry on a pin or a slider, whose joint's one mobility is
// the coordinate (a slider's "torque" is then a force [N], its speed [m/s], a
// damper's c [N s/m]). A body's initial rate is its own (the [[bodies]] rate key),
// not the nominal speed: a prescribed speed on a body sets it when the body gives
// none and must agree with it when it does. Modal analyses refuse scenes with a
// drive or load on a body (SceneModel::getRotor): the rotor's reference state is a
// steady spin of its shafts, and a body's coordinate is not one of the rotor's.
//
// Nominal speed (the initial spin of every shaft, times its gear ratio, and the
// reference speed of modal analyses): [drive].speed when there is a [drive], else
// the first [[drives]] entry's initial speed (its speed, or its profile at t = 0);
// the shaft of that entry turns at ratio 1. Any other drive's initial speed must be
// its shaft's ratio times it: the initial state is a steady spin, and a prescribed
// speed that disagreed would be projected on the first step, silently.
//
// Work probes integrate a power with a PowerMeter (one z state each, PowerMeter.h),
// so that the integrator advances them with the motion's own error control:
//   drives       Int P of the drives (index: one of them)         [J]
//   loads        Int T_L phi. of the load torques (index: one entry of [[loads]];
//                a damper's entry gives what it dissipates)        [J]
//   excitation   Int of the power of the unbalances and the gear meshes'
//                transmission error (inputs that are not drives)   [J]
//   dissipation  Int sum P_d of bearings, gear meshes, dampers, the rod [J]
// and the balance  drives + excitation = (E(t) - E(0)) + dissipation + loads
// holds with E the "energy" probe's total (EnergyAccount.h), up to the
// integrator's error.
#include <cmath>
#include <set>

#include "flexmech/scene/SceneModel.h"
#include "flexmech/scene/SceneSchema.h"
#include "../element/Checks.h"

namespace flexmech::scene {
namespace {

std::string format(double v) { return detail::formatValue(v); }

std::vector<std::string> keysOf(const std::string& path, const std::string& variant) {
  return getSceneSchema().getVariant(path, variant).getKeyNames();
}
const std::vector<std::string>& choicesOf(const std::string& path, const std::string& key) {
  return getSceneSchema().getChoices(path, key);
}

// An array of speeds [rad/s], each within kMaxSpeed.
std::vector<double> getSpeeds(const SceneTable& t, const std::string& key) {
  const std::vector<double> w = t.getNumbers(key);
  for (const double x : w)
    if (std::abs(x) > kMaxSpeed)
      throw t.makeError(key, "speeds must lie within +-" + format(kMaxSpeed) + " rad/s (got " + format(x) + " rad/s)");
  return w;
}

// A table of two arrays, `xKey` strictly increasing; PiecewiseLinear's own
// refusals become errors about the key at fault.
PiecewiseLinear readTable(const SceneTable& t, const std::string& xKey, const std::vector<double>& x,
                          const std::string& yKey, const std::vector<double>& y, const std::string& what) {
  if (x.size() < 2)
    throw t.makeError(xKey, "a " + what + " needs at least two rows (got " + std::to_string(x.size()) +
                                "); a constant needs no table");
  if (y.size() != x.size())
    throw t.makeError(yKey, "needs one value per row of " + xKey + ": " + std::to_string(x.size()) + " (got " +
                                std::to_string(y.size()) + ")");
  for (size_t i = 1; i < x.size(); ++i)
    if (!(x[i] > x[i - 1]))
      throw t.makeError(xKey, "must increase strictly (row " + std::to_string(i) + ": " + format(x[i]) + " after " +
                                  format(x[i - 1]) + ")");
  try {
    return PiecewiseLinear(x, y, what);
  } catch (const std::invalid_argument& e) {
    throw t.makeError(xKey, e.what());
  }
}

// The speed profile of a prescribed-speed entry: `speed` (constant) or `times` and
// `speeds` (a table), exactly one of the two.
PiecewiseLinear readProfile(const SceneTable& t) {
  const bool table = t.has("times") || t.has("speeds");
  if (t.has("speed") == table)
    throw t.makeError(table ? "speed" : "speed",
                      "give either speed (constant) or times and speeds (a profile), not both or neither");
  if (!table) {
    const double w = t.getNumber("speed");
    if (std::abs(w) > kMaxSpeed)
      throw t.makeError("speed", "must lie within +-" + format(kMaxSpeed) + " rad/s (got " + format(w) + " rad/s)");
    return PiecewiseLinear({0, 1}, {w, w}, "speed");
  }
  if (!t.has("times")) throw t.makeError("times", "missing: a profile needs times [s] and speeds [rad/s]");
  if (!t.has("speeds")) throw t.makeError("speeds", "missing: a profile needs times [s] and speeds [rad/s]");
  return readTable(t, "times", t.getNumbers("times"), "speeds", getSpeeds(t, "speeds"), "speed profile");
}

// The initial spin an entry of [[drives]] asks for, and the key that says so
// (none: the entry leaves it to the nominal speed).
struct InitialSpeed {
  bool given = false;
  double value = 0;
  std::string key;
};

InitialSpeed readInitialSpeed(const SceneTable& t) {
  const std::string type = t.getChoice("type", choicesOf("drives[]", "type"));
  if (type == "prescribed-speed") {
    const PiecewiseLinear p = readProfile(t);
    return {true, p.calcValue(0), t.has("speed") ? "speed" : "speeds"};
  }
  if (!t.has("speed")) return {};
  const double w = t.getNumber("speed");
  if (std::abs(w) > kMaxSpeed)
    throw t.makeError("speed", "must lie within +-" + format(kMaxSpeed) + " rad/s (got " + format(w) + " rad/s)");
  return {true, w, "speed"};
}

}  // namespace

SceneModel::SpinTarget SceneModel::resolveSpinTarget(const SceneTable& t) const {
  SpinTarget target;
  if (t.has("body")) {
    for (const char* key : {"shaft", "station"})
      if (t.has(key))
        throw t.makeError(
            key, "give either body or shaft and station, not both (body '" + t.getString("body") + "' is the target)");
    target.body = findBodyIndex(t, "body");
    if (target.body < 0) throw t.makeError("body", "names Ground, which does not move");
    const BodyEntry& b = bodies_[target.body];
    if (b.joint != "pin" && b.joint != "slider")
      throw t.makeError("body", "body '" + b.name + "' has a " + b.joint +
                                    " joint: drives and loads act on the one coordinate of a pin or a slider");
    return target;
  }
  target.shaft = findShaft(t, "shaft");
  target.node = findNode(t, target.shaft, "station");
  if (!shafts_[target.shaft].shaft->carries(target.node, Rx))
    throw t.makeError("station", "node " + std::to_string(target.node) + " of shaft '" + shafts_[target.shaft].name +
                                     "' does not carry the spin (coordinates without torsion)");
  return target;
}

// The first [[drives]] entry on a shaft (a body's drive has its own initial rate).
static const SceneTable* findFirstShaftDrive(const std::vector<SceneTable>& drives) {
  for (const SceneTable& t : drives)
    if (!t.has("body")) return &t;
  return nullptr;
}

int SceneModel::findReferenceShaft(const SceneTable& root) const {
  if (const auto drive = root.findTable("drive")) return drive->has("shaft") ? findShaft(*drive, "shaft") : 0;
  const auto drives = root.getTableArray("drives");
  const SceneTable* first = findFirstShaftDrive(drives);
  return first ? findShaft(*first, "shaft") : 0;
}

double SceneModel::readNominalSpeed(const SceneTable& root) const {
  if (const auto drive = root.findTable("drive")) {
    const double w = drive->getNumber("speed", 0);
    if (std::abs(w) > kMaxSpeed)
      throw drive->makeError("speed",
                             "must lie within +-" + format(kMaxSpeed) + " rad/s (got " + format(w) + " rad/s)");
    return w;
  }
  const auto drives = root.getTableArray("drives");
  const SceneTable* first = findFirstShaftDrive(drives);
  return first ? readInitialSpeed(*first).value : 0;
}

Drive SceneModel::buildBodyDrive(const SceneTable& t, const std::string& type, int index) {
  BodyEntry& b = bodies_[index];
  const InitialSpeed initial = readInitialSpeed(t);
  if (initial.given) {
    if (b.hasInitialU && std::abs(initial.value - b.u0) > 1e-9 * (1 + std::abs(b.u0)))
      throw t.makeError(initial.key, "asks for an initial rate of " + format(initial.value) + ", but body '" + b.name +
                                         "' starts at rate " + format(b.u0) +
                                         " ([[bodies]] rate or velocity): give one of the two, or equal values");
    // The drive's initial speed is the body's initial rate, held while the other
    // speeds are projected onto the loops (setBodyInitialConditions).
    b.hasInitialU = true;
    b.u0 = initial.value;
  }
  const std::string what = "drive on body '" + b.name + "'";
  try {
    if (type == "prescribed-speed") {
      for (const DriveEntry& e : drives_)
        if (e.body == index && e.drive.prescribesSpeed())
          throw t.makeError("body", "a second prescribed speed on body '" + b.name +
                                        "': one coordinate takes one prescribed speed (the other would be redundant "
                                        "or contradict it)");
      return t.has("speed") ? Drive::prescribedSpeed(matter_, b.body, 0, readProfile(t).calcValue(0), what)
                            : Drive::speedProfile(matter_, b.body, 0, readProfile(t), what);
    }
    if (type == "constant-torque") return Drive::constantTorque(forces_, b.body, 0, t.getNumber("torque"), what);
    const std::vector<double> w = getSpeeds(t, "curve_speeds");
    const PiecewiseLinear curve =
        readTable(t, "curve_speeds", w, "curve_torques", t.getNumbers("curve_torques"), "torque-speed curve");
    return Drive::torqueSpeed(forces_, b.body, 0, curve, what);
  } catch (const std::invalid_argument& e) {
    throw t.makeError("body", e.what());
  }
}

RotaryLoad SceneModel::buildBodyLoad(const SceneTable& t, const std::string& type, int index) {
  const BodyEntry& b = bodies_[index];
  const double value = type == "torque" ? t.getNumber("torque") : t.getNonNegative("c");
  const std::string what = "load on body '" + b.name + "'";
  try {
    return type == "torque" ? RotaryLoad::constantTorque(forces_, b.body, 0, value, what)
                            : RotaryLoad::damper(forces_, b.body, 0, value, what);
  } catch (const std::invalid_argument& e) {
    throw t.makeError(type == "torque" ? "torque" : "c", e.what());
  }
}

void SceneModel::buildDrives(const SceneTable& root) {
  if (driveShaft_ >= 0) {
    const auto drive = root.getTable("drive");
    drives_.push_back({drive_, driveShaft_, findNode(drive, driveShaft_, "station")});
  }
  const auto tables = root.getTableArray("drives");
  for (const SceneTable& t : tables) {
    const std::string type = t.getChoice("type", choicesOf("drives[]", "type"));
    t.requireOnly(keysOf("drives[]", type));
    const SpinTarget target = resolveSpinTarget(t);
    if (target.body >= 0) {
      drives_.push_back({buildBodyDrive(t, type, target.body), -1, -1, target.body});
      if (!bodyDriveOrLoad_)
        bodyDriveOrLoad_ = t.makeError("body",
                                       "modal analyses do not take drives or loads on bodies (the rotor's "
                                       "reference is a steady spin of its shafts): use a time run");
      continue;
    }
    const FlexibleShaft& shaft = *shafts_[target.shaft].shaft;
    const InitialSpeed initial = readInitialSpeed(t);
    const double expected = speed_ * shafts_[target.shaft].speedRatio;
    if (initial.given && std::abs(initial.value - expected) > 1e-9 * (1 + std::abs(expected)))
      throw t.makeError(initial.key, "asks for an initial spin of " + format(initial.value) + " rad/s, but shaft '" +
                                         shafts_[target.shaft].name + "' starts at " + format(expected) +
                                         " rad/s (the nominal speed " + format(speed_) +
                                         " rad/s times its gear ratio): the initial state is a steady spin");
    Drive d;
    try {
      if (type == "prescribed-speed") {
        // Two prescribed speeds on one spin over-constrain it; on a modal shaft the
        // torsion basis holds one prescribed node only (FlexibleShaft.h).
        for (const DriveEntry& e : drives_)
          if (e.drive.prescribesSpeed() &&
              ((e.shaft == target.shaft && e.node == target.node) || (e.shaft == target.shaft && shaft.isModal())))
            throw t.makeError(
                "station",
                "a second prescribed speed on " +
                    std::string(shaft.isModal() ? "modal shaft '"
                                                : "the spin of node " + std::to_string(target.node) + " of shaft '") +
                    shafts_[target.shaft].name +
                    "': one spin takes one prescribed speed (the other would be redundant "
                    "or contradict it)");
        d = t.has("speed") ? Drive::prescribedSpeed(matter_, shaft, target.node, readProfile(t).calcValue(0))
                           : Drive::speedProfile(matter_, shaft, target.node, readProfile(t));
      } else if (type == "constant-torque") {
        d = Drive::constantTorque(forces_, shaft, target.node, t.getNumber("torque"));
      } else {
        const std::vector<double> w = getSpeeds(t, "curve_speeds");
        const PiecewiseLinear curve =
            readTable(t, "curve_speeds", w, "curve_torques", t.getNumbers("curve_torques"), "torque-speed curve");
        d = Drive::torqueSpeed(forces_, shaft, target.node, curve);
      }
    } catch (const std::invalid_argument& e) {
      throw t.makeError("station", e.what());
    }
    drives_.push_back({d, target.shaft, target.node});
  }
}

void SceneModel::buildLoads(const SceneTable& root) {
  for (const SceneTable& t : root.getTableArray("loads")) {
    const std::string type = t.getChoice("type", choicesOf("loads[]", "type"));
    t.requireOnly(keysOf("loads[]", type));
    const SpinTarget target = resolveSpinTarget(t);
    if (target.body >= 0) {
      loads_.push_back(buildBodyLoad(t, type, target.body));
      loadOnBody_.push_back(true);
      if (!bodyDriveOrLoad_)
        bodyDriveOrLoad_ = t.makeError("body",
                                       "modal analyses do not take drives or loads on bodies (the rotor's "
                                       "reference is a steady spin of its shafts): use a time run");
      continue;
    }
    loadOnBody_.push_back(false);
    const FlexibleShaft& shaft = *shafts_[target.shaft].shaft;
    const double value = type == "torque" ? t.getNumber("torque") : t.getNonNegative("c");
    try {
      loads_.push_back(type == "torque" ? RotaryLoad::constantTorque(forces_, shaft, target.node, value)
                                        : RotaryLoad::damper(forces_, shaft, target.node, value));
    } catch (const std::invalid_argument& e) {
      throw t.makeError(type == "torque" ? "torque" : "c", e.what());
    }
  }
}

void SceneModel::buildWorkMeters(const SceneTable& root) {
  const auto tables = root.getTableArray("probes");
  for (size_t i = 0; i < tables.size(); ++i) {
    const SceneTable& t = tables[i];
    if (!t.has("kind") || t.getChoice("kind", choicesOf("probes[]", "kind")) != "work") continue;
    t.requireOnly(keysOf("probes[]", "work"));
    const std::string q =
        t.getChoice("quantity", getSceneSchema().getVariant("probes[]", "work").findKey("quantity")->choices);
    const bool one = t.has("index");
    if (one && q != "drives" && q != "loads")
      throw t.makeError("index", "applies to quantity \"drives\" or \"loads\" only (an entry of the list)");
    const int index = one ? t.getInteger("index", 0) : -1;
    std::function<double(const SimTK::State&)> power;
    if (q == "drives") {
      if (drives_.empty()) throw t.makeError("quantity", "the scene has no drive (or a free one)");
      if (index >= getNumDrives())
        throw t.makeError("index", "no drive " + std::to_string(index) + " (the scene has " +
                                       std::to_string(getNumDrives()) + ": [drive] first, then [[drives]])");
      std::vector<Drive> d;
      for (int k = 0; k < getNumDrives(); ++k)
        if (index < 0 || k == index) d.push_back(drives_[k].drive);
      power = [d](const SimTK::State& s) {
        double p = 0;
        for (const Drive& x : d) p += x.calcPower(s);
        return p;
      };
    } else if (q == "loads") {
      if (loads_.empty()) throw t.makeError("quantity", "the scene has no [[loads]]");
      if (index >= getNumLoads())
        throw t.makeError("index", "no load " + std::to_string(index) + " (the scene has " +
                                       std::to_string(getNumLoads()) + " [[loads]])");
      // The sum is the load torques' only: a damper's power is dissipation.
      std::vector<RotaryLoad> l;
      for (int k = 0; k < getNumLoads(); ++k)
        if (k == index || (index < 0 && loads_[k].getKind() == RotaryLoad::Kind::ConstantTorque))
          l.push_back(loads_[k]);
      power = [l](const SimTK::State& s) {
        double p = 0;
        for (const RotaryLoad& x : l) p += x.calcAbsorbedPower(s);
        return p;
      };
    } else if (q == "excitation") {
      std::vector<GearMesh> meshes = meshes_;
      std::vector<Unbalance> unbalances = unbalances_;
      const SimTK::MultibodySystem* sys = &system_;
      power = [meshes, unbalances, sys](const SimTK::State& s) {
        double p = 0;
        for (const GearMesh& m : meshes) p += m.calcInputPower(s);
        // An unbalance's power: its generalized forces (mobility forces plus J^T of
        // its body forces) times the speeds.
        for (const Unbalance& u : unbalances) {
          SimTK::Vector_<SimTK::SpatialVec> bodyForces(sys->getMatterSubsystem().getNumBodies(), SimTK::SpatialVec(0));
          SimTK::Vector_<SimTK::Vec3> particleForces;
          SimTK::Vector mobilityForces(s.getNU(), 0.0), f;
          u.calcForceContribution(s, bodyForces, particleForces, mobilityForces);
          sys->getMatterSubsystem().multiplyBySystemJacobianTranspose(s, bodyForces, f);
          p += ~(f + mobilityForces) * s.getU();
        }
        return p;
      };
    } else {
      EnergyBalance parts;
      for (const Bearing& b : bearings_) parts.add(b);
      for (const GearMesh& m : meshes_) parts.add(m);
      for (const RotaryLoad& l : loads_) parts.add(l);
      // Either representation; the shafts live as long as the scene, and so does this probe.
      for (const ShaftEntry& e : shafts_) parts.addReference(e.shaft->getElasticEnergyAccount());
      const QuickReturnMechanism* mech = mechanism_.get();
      power = [parts, mech](const SimTK::State& s) {
        return parts.calcDissipatedPower(s) + (mech ? mech->getRod().calcDissipatedPower(s) : 0.0);
      };
    }
    workMeters_.emplace(static_cast<int>(i), PowerMeter(forces_, power));
  }
}

Probe SceneModel::makeWorkProbe(const SceneTable& t, int probeIndex) const {
  const std::string q = t.getString("quantity");
  const std::string which = t.has("index") ? std::to_string(t.getInteger("index", 0)) : "";
  Probe probe;
  probe.name = "work_" + q + which + "_J";
  const PowerMeter meter = workMeters_.at(probeIndex);
  probe.evaluate = [meter](const SimTK::State& s) { return meter.getEnergy(s); };
  return probe;
}

}  // namespace flexmech::scene

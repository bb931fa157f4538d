// [[static_loads]] and [run] initial_deflection: constant point loads
// at shaft nodes, and a time run that starts from the static deflection.
// Kept apart from SceneModel.cpp; SceneModel calls buildStaticLoads after
// buildGravity and applyInitialDeflection from makeInitialState.
#include "flexmech/scene/SceneModel.h"

#include <cmath>
#include <string>

#include "flexmech/scene/SceneSchema.h"

namespace flexmech::scene {

namespace {
SimTK::Vec3 readVector(const SceneTable& t, const std::string& key, const std::string& unit) {
  if (!t.has(key)) return SimTK::Vec3(0);
  const std::vector<double> v = t.getNumbers(key);
  if (v.size() != 3)
    throw t.makeError(key, "must be three numbers [x, y, z] in " + unit + " (got " + std::to_string(v.size()) + ")");
  for (const double x : v)
    if (!std::isfinite(x)) throw t.makeError(key, "must be finite numbers");
  return SimTK::Vec3(v[0], v[1], v[2]);
}
}  // namespace

// The load acts at the node body's origin, which is the node (FlexibleShaft.h),
// in a direction fixed in Ground: a dead load such as a weight or a belt pull,
// not a follower force. Force::ConstantForce and ConstantTorque have no
// stiffness, so RotorModel's differencing check passes them and modes and
// response are unchanged by them (they only shift the equilibrium).
void SceneModel::buildStaticLoads(const SceneTable& root) {
  for (const SceneTable& t : root.getTableArray("static_loads")) {
    t.requireOnly(getSceneSchema().getKeyNames("static_loads[]"));
    const int shaft = findShaft(t, "shaft");
    const int node = findNode(t, shaft, "station");
    if (!t.has("force") && !t.has("moment"))
      throw t.makeError("force", "missing: a static load needs a force [Fx, Fy, Fz] or a moment [Mx, My, Mz]");
    StaticPointLoad load;
    load.shaft = shaft;
    load.node = node;
    load.force_G = readVector(t, "force", "N");
    load.moment_G = readVector(t, "moment", "N m");
    const FlexibleShaft& s = *shafts_[shaft].shaft;
    if (s.isModal())
      throw t.makeError("shaft", "shaft '" + shafts_[shaft].name +
                                     "' is modal: it has no node bodies to load (use representation = \"nodes\")");
    const SimTK::MobilizedBody& body = s.getNodeBody(node);
    if (load.force_G != SimTK::Vec3(0)) SimTK::Force::ConstantForce(forces_, body, SimTK::Vec3(0), load.force_G);
    if (load.moment_G != SimTK::Vec3(0)) SimTK::Force::ConstantTorque(forces_, body, load.moment_G);
    staticLoads_.push_back(load);
  }
  const auto run = root.findTable("run");
  if (!run || run->getChoice("initial_deflection", {"none", "static"}, "none") != "static") return;
  if (mechanism_)
    throw run->makeError("initial_deflection",
                         "\"static\" applies to rotor scenes without a [mechanism] (the static solve is the rotor's, "
                         "StaticAnalysis.h)");
  if (shafts_.empty()) throw run->makeError("initial_deflection", "\"static\" needs at least one shaft");
  initialDeflection_ = run->makeError("initial_deflection", "");
}

// The static deflection at rest (StaticAnalysis.h) added to the spinning
// reference state: the run starts deflected, at the nominal spin, with no
// deflection rate. The static solve ignores the spin (no centrifugal or
// gyroscopic load), which is the stated meaning of the option.
void SceneModel::applyInitialDeflection(SimTK::State& state) const {
  StaticDeflection d;
  try {
    d = calcStaticDeflection(*rotor_);
  } catch (const std::invalid_argument& e) {
    const SceneError& at = *initialDeflection_;
    throw SceneError(at.getFile(), at.getLine(), at.getKey(), e.what(), at.getSource());
  }
  addDeflectionToState(d.linearization, d.deflection, system_, state);
  system_.realize(state, SimTK::Stage::Velocity);
}

}  // namespace flexmech::scene

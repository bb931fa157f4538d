#include "flexmech/scene/SceneModel.h"

#include "../element/Checks.h"

#include <cmath>
#include <functional>
#include <map>
#include <sstream>
#include <set>

#include "flexmech/element/BeamProperties.h"
#include "flexmech/scene/SceneMaterials.h"
#include "flexmech/scene/SceneSchema.h"

namespace flexmech::scene {
namespace {

// The keys a table may have, from the scene schema (SceneSchema.cpp).
std::vector<std::string> keysOf(const std::string& path) { return getSceneSchema().getKeyNames(path); }
std::vector<std::string> keysOf(const std::string& path, const std::string& variant) {
  return getSceneSchema().getVariant(path, variant).getKeyNames();
}
// The values a choice key allows, from the schema.
const std::vector<std::string>& choicesOf(const std::string& path, const std::string& key) {
  return getSceneSchema().getChoices(path, key);
}
const std::vector<std::string>& choicesOf(const std::string& path, const std::string& variant, const std::string& key) {
  return getSceneSchema().getVariant(path, variant).findKey(key)->choices;
}

using Eval = std::function<double(const SimTK::State&)>;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

std::string format(double v) { return detail::formatValue(v); }

// A CSV column name must stay one cell of one header line and must not repeat
// the time column, or the header no longer matches the rows.
void checkProbeName(const SceneTable& t, const std::string& name) {
  if (name.empty()) throw t.makeError("name", "must not be empty (it is the CSV column's name)");
  if (name == "time_s") throw t.makeError("name", "'time_s' is the time column's name; choose another");
  for (const char c : name)
    if (c == ',' || c == '"' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      throw t.makeError("name",
                        "must not contain commas, quotes, line breaks or control characters (it is a "
                        "CSV column's name)");
}

// A whole-number key bounded by the limits the scene format states.
int getBoundedInteger(const SceneTable& t, const std::string& key, int minimum, int maximum, const std::string& why) {
  const int n = t.getInteger(key, minimum);
  if (n > maximum)
    throw t.makeError(key,
                      "must be at most " + std::to_string(maximum) + " (got " + std::to_string(n) + "; " + why + ")");
  return n;
}

// A speed [rad/s] within kMaxSpeed in magnitude.
double getSpeed(const SceneTable& t, const std::string& key) {
  const double w = t.getNumber(key);
  if (std::abs(w) > kMaxSpeed)
    throw t.makeError(key, "must lie within +-" + format(kMaxSpeed) + " rad/s (got " + format(w) + " rad/s)");
  return w;
}

// A length [m] within kMaxLength: beyond it the geometry loses every digit that
// the deflections (micrometres) need.
double getLength(const SceneTable& t, const std::string& key) {
  const double x = t.getPositive(key);
  if (x > kMaxLength) throw t.makeError(key, "must be at most " + format(kMaxLength) + " m (got " + format(x) + " m)");
  return x;
}

// Runs a builder step and turns the element layer's and the parts' own
// std::invalid_argument messages into SceneErrors about `key` of `table`.
template <class F>
auto withContext(const SceneTable& table, const std::string& key, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const SceneError&) {
    throw;
  } catch (const ModalOptionError&) {
    throw;  // the caller knows the body's own table
  } catch (const std::invalid_argument& e) {
    throw table.makeError(key, e.what());
  } catch (const std::out_of_range& e) {
    throw table.makeError(key, e.what());
  }
}

// Sizes that would overflow the row count, leave a step unused or never end.
void checkRunSize(const SceneTable& integrator, const SceneTable& run, const RunSettings& r) {
  if (r.duration > kMaxDuration)
    throw run.makeError("duration",
                        "must be at most " + format(kMaxDuration) + " s (got " + format(r.duration) + " s)");
  const double rows = r.duration / r.outputInterval;
  if (!(rows <= kMaxRows))
    throw run.makeError("output_interval", "gives " + format(rows) + " rows over the duration (" + format(r.duration) +
                                               " s); at most " + format(kMaxRows) +
                                               " rows: output_interval >= " + format(r.duration / kMaxRows) + " s");
  const IntegratorSettings& i = r.integrator;
  for (const auto& [key, step] : {std::pair<const char*, double>{"fixed_step", i.fixedStep}, {"max_step", i.maxStep}}) {
    if (step > 0 && r.duration / step > kMaxSteps)
      throw integrator.makeError(key, "gives " + format(r.duration / step) + " steps over the duration; at most " +
                                          format(kMaxSteps) + ": " + key + " >= " + format(r.duration / kMaxSteps) +
                                          " s");
  }
}

}  // namespace

Material readMaterial(const SceneTable& t, const std::string& name) {
  t.requireOnly(keysOf("materials.NAME"));
  const double E = t.getPositive("E");
  const double rho = t.getPositive("density");
  if (t.has("G") == t.has("nu")) throw t.makeError(t.has("G") ? "nu" : "G", "give exactly one of G and nu");
  // An isotropic solid has -1 < nu < 1/2; E and G outside that would otherwise
  // surface later, against a section's key, as a shear factor that cannot be made.
  if (t.has("G")) {
    const double nu = E / (2 * t.getPositive("G")) - 1;
    if (!(nu > -1 && nu < 0.5))
      throw t.makeError("G", "E and G imply a Poisson ratio nu = E/(2G) - 1 = " + format(nu) +
                                 ", outside (-1, 0.5) for an isotropic material");
  }
  return withContext(t, t.has("G") ? "G" : "nu", [&] {
    return t.has("G") ? Material::fromModuli(E, t.getPositive("G"), rho, name)
                      : Material::fromPoisson(E, t.getNumber("nu"), rho, name);
  });
}

CrossSection readSection(const SceneTable& t, const std::string& name, double nu) {
  const std::string shape = t.getChoice("shape", choicesOf("sections.NAME", "shape"));
  CrossSection s;
  if (shape == "solid-circle") {
    t.requireOnly(keysOf("sections.NAME", shape));
    s = withContext(t, "radius", [&] { return CrossSection::solidCircle(t.getPositive("radius"), nu, name); });
  } else if (shape == "hollow-circle") {
    t.requireOnly(keysOf("sections.NAME", shape));
    s = withContext(t, "inner_radius", [&] {
      return CrossSection::hollowCircle(t.getPositive("outer_radius"), t.getPositive("inner_radius"), nu, name);
    });
  } else if (shape == "rectangle") {
    t.requireOnly(keysOf("sections.NAME", shape));
    s = withContext(t, "width",
                    [&] { return CrossSection::rectangle(t.getPositive("width"), t.getPositive("height"), nu, name); });
  } else {
    t.requireOnly(keysOf("sections.NAME", shape));
    if (!t.has("shear_factor")) throw t.makeError("shear_factor", "missing (a general section has no default)");
    s = CrossSection::general(t.getPositive("area"), t.getPositive("Iy"), t.getPositive("Iz"), t.getPositive("J"),
                              t.getPositive("shear_factor"), name);
  }
  if (t.has("shear_factor")) s.setShearFactor(t.getPositive("shear_factor"));
  return s;
}

std::map<std::string, Material> readMaterials(const SceneTable& root) {
  std::map<std::string, Material> materials;
  const SceneTable table = root.getTable("materials");
  for (const auto& entry : table.getValue().as_table())
    materials.emplace(entry.first, readMaterial(table.getTable(entry.first), entry.first));
  return materials;
}

namespace {

std::string namesOf(const std::map<std::string, Material>& m) {
  std::string out;
  for (const auto& [k, v] : m) out += (out.empty() ? "'" : ", '") + k + "'";
  return out.empty() ? "none defined" : out;
}

// The scene key of a modal option that a body refused.
std::string modalKey(const ModalOptionError& e) {
  return e.option == "cutoff" ? "cutoff_hz" : e.option == "static_correction" ? "static_correction_hz" : e.option;
}

void readRepresentation(const SceneTable& t, BeamRepresentation& representation, ModalOptions& modal) {
  const bool isModal = t.getChoice("representation", choicesOf("shafts[]", "representation"), "nodes") == "modal";
  representation = isModal ? BeamRepresentation::Modal : BeamRepresentation::Nodes;
  for (const char* key : {"modes", "cutoff_hz", "basis_elements", "static_corrections", "static_correction_hz"})
    if (!isModal && t.has(key)) throw t.makeError(key, "applies to representation = \"modal\" only");
  if (!isModal) return;
  if (t.has("modes") == t.has("cutoff_hz"))
    throw t.makeError(t.has("modes") ? "cutoff_hz" : "modes",
                      "a modal body needs exactly one of modes (how many) and cutoff_hz (up to which frequency)");
  if (t.has("modes")) modal.modes = t.getInteger("modes", 0, 1);  // 0: rigid modes and static corrections only
  if (t.has("cutoff_hz")) modal.cutoff = 2 * kPi * t.getPositive("cutoff_hz");
  modal.basisElements = t.getInteger("basis_elements", 1, 40);
  modal.staticCorrections = t.getBool("static_corrections", true);
  if (t.has("static_correction_hz")) modal.staticCorrectionFrequency = 2 * kPi * t.getPositive("static_correction_hz");
  try {
    modal.validate("modal body");
  } catch (const ModalOptionError& e) {
    throw t.makeError(modalKey(e), e.what());
  }
}

}  // namespace

int SceneModel::findShaft(const SceneTable& t, const std::string& key) const {
  const std::string name = t.getString(key);
  for (size_t i = 0; i < shafts_.size(); ++i)
    if (shafts_[i].name == name) return static_cast<int>(i);
  std::string known;
  for (const auto& s : shafts_) known += (known.empty() ? "'" : ", '") + s.name + "'";
  throw t.makeError(key, "no shaft named '" + name + "' (shafts: " + known + ")");
}

int SceneModel::findNode(const SceneTable& t, int shaft, const std::string& key) const {
  const double x = t.getNumber(key);
  const FlexibleShaft& s = *shafts_[shaft].shaft;
  std::string stations;
  for (int n = 0; n < s.getNumNodes(); ++n) {
    if (std::abs(s.getStation(n) - x) <= 1e-9 * (1 + std::abs(x))) return n;
    stations += (n ? ", " : "") + format(s.getStation(n));
  }
  const bool outside = x < s.getStation(0) || x > s.getStation(s.getNumNodes() - 1);
  throw t.makeError(key, "station " + format(x) + " m " + (outside ? "lies outside" : "is not a node of") + " shaft '" +
                             shafts_[shaft].name + "' (nodes at " + stations + " m)");
}

SceneModel::SceneModel(const SceneDocument& document, ScenePurpose purpose)
    : purpose_(purpose), matter_(system_), forces_(system_) {
  // Pictures (run --visualize) draw the shafts and the rod through their nodes
  // (PolylineDecorations); Simbody's default frame on every node body hides them.
  matter_.setShowDefaultGeometry(false);
  const SceneTable root = document.getRoot();
  root.requireOnly(keysOf(""));
  file_ = document.getFile();
  if (const auto scene = root.findTable("scene")) {
    scene->requireOnly(keysOf("scene"));
    name_ = scene->getString("name", "");
  }
  buildShafts(root);
  buildBodies(root);  // SceneBodies.cpp: before the bearings, which may name a body as housing
  buildLoops(root);
  buildCouplings(root);
  buildBearings(root);
  buildGearPairs(root);
  buildDrive(root);
  buildDrives(root);  // [[drives]] and [[loads]]: SceneLoads.cpp
  buildLoads(root);
  checkLateralShaftsDoNotSpin(root);  // after the drive's own check of its node
  buildMechanism(root);
  buildUnbalances(root);
  buildGravity(root);
  buildWorkMeters(root);  // z states: before the initial state is made
  buildStaticLoads(root);

  const SceneTable integrator = root.getTable("integrator");
  integrator.requireOnly(keysOf("integrator"));
  IntegratorSettings& integ = run_.integrator;
  integ.type = integrator.getChoice("type", IntegratorSettings::getTypeNames(), "rk-merson");
  integ.accuracy = integrator.getPositive("accuracy", 1e-6);
  integ.constraintTolerance = integrator.getPositive("constraint_tolerance", 1e-8);
  for (const char* key : {"accuracy", "constraint_tolerance"})
    if (integrator.getNumber(key, 0.5) >= 1) throw integrator.makeError(key, "must be below 1 (a relative tolerance)");
  // Tighter than a few ulps of a double cannot be met: the step shrinks without end.
  if (integ.accuracy < kMinAccuracy)
    throw integrator.makeError("accuracy", "must be at least " + format(kMinAccuracy) + " (got " +
                                               format(integ.accuracy) + "; a double holds about 16 digits)");
  if (integ.constraintTolerance < kMinConstraintTolerance)
    throw integrator.makeError("constraint_tolerance", "must be at least " + format(kMinConstraintTolerance) +
                                                           " (got " + format(integ.constraintTolerance) +
                                                           "; a double holds about 16 digits)");
  integ.fixedStep = integrator.getNonNegative("fixed_step", 0);
  integ.maxStep = integrator.getNonNegative("max_step", 0);
  integ.orderLimit = integrator.getInteger("order_limit", 0, 0);
  if (integ.orderLimit > 5)
    throw integrator.makeError("order_limit", "must be 1 to 5 (got " + std::to_string(integ.orderLimit) + ")");
  if (integ.orderLimit > 0 && integ.type != "cpodes")
    throw integrator.makeError("order_limit", "applies to type 'cpodes' only (type is '" + integ.type + "')");
  if (integ.isHandRolledRk4() && integ.fixedStep <= 0)
    throw integrator.makeError("fixed_step", "missing: type 'rk4-fixed' needs a positive fixed_step [s]");
  if (integ.isGeneralizedAlpha() && integ.fixedStep <= 0)
    throw integrator.makeError("fixed_step", "missing: type 'generalized-alpha' needs a positive fixed_step [s]");
  // As order_limit: a value other than the default says the user expects an effect,
  // which only generalized-alpha gives.
  const double rhoDefault = IntegratorSettings().rhoInf;
  integ.rhoInf = integrator.getNumber("rho_inf", rhoDefault);
  if (!(integ.rhoInf >= 0 && integ.rhoInf <= 1))
    throw integrator.makeError(
        "rho_inf", "must be in [0, 1] (the spectral radius at infinite step; got " + format(integ.rhoInf) + ")");
  if (integ.rhoInf != rhoDefault && !integ.isGeneralizedAlpha())
    throw integrator.makeError("rho_inf", "applies to type 'generalized-alpha' only (type is '" + integ.type + "')");
  const int refreshDefault = IntegratorSettings().jacobianRefreshSteps;
  integ.jacobianRefreshSteps = integrator.getInteger("jacobian_refresh_steps", 1, refreshDefault);
  if (integ.jacobianRefreshSteps != refreshDefault && !integ.isGeneralizedAlpha())
    throw integrator.makeError("jacobian_refresh_steps",
                               "applies to type 'generalized-alpha' only (type is '" + integ.type + "')");
  withContext(integrator, "type", [&] { integ.validate(); });
  const SceneTable run = root.getTable("run");
  run.requireOnly(keysOf("run"));
  run_.duration = run.getPositive("duration");
  run_.cpuLimit = run.getNonNegative("cpu_limit", 0);
  run_.outputInterval = run.getPositive("output_interval");
  if (run_.outputInterval > run_.duration)
    throw run.makeError("output_interval", "must not exceed the duration (" + format(run_.duration) + " s)");
  checkRunSize(integrator, run, run_);

  if (!shafts_.empty()) {
    rotor_ = std::make_unique<RotorModel>(system_);
    for (auto& s : shafts_) rotor_->addShaft(*s.shaft, s.speedRatio);
    for (const Bearing& b : bearings_) rotor_->addBearing(b);
    for (const GearMesh& m : meshes_) rotor_->addGearMesh(m);
    if (driveShaft_ >= 0) rotor_->setDrive(drive_, shafts_[driveShaft_].speedRatio);
    // Drives and loads on bodies are left out: getRotor refuses such scenes.
    for (size_t i = driveShaft_ >= 0 ? 1 : 0; i < drives_.size(); ++i)
      if (drives_[i].shaft >= 0) rotor_->addDrive(drives_[i].drive, shafts_[drives_[i].shaft].speedRatio);
    for (size_t i = 0; i < loads_.size(); ++i)
      if (!loadOnBody_[i]) rotor_->addDifferencedForce(loads_[i].getForce());
    addRotatingBodies(*rotor_);  // SceneBodies.cpp
    // A modal crank's unbalance is an excitation about the steady spin, not a stiffness.
    for (const Unbalance& u : unbalances_) rotor_->addExcitation(u);
  }
  makeInitialState();
  if (mechanism_) {
    mechanismModes_ = mechanism_->getCrank().isDriven() ? std::make_unique<CoupledModalAnalysis>(system_, *mechanism_)
                                                        : std::make_unique<CoupledModalAnalysis>(*rotor_, *mechanism_);
  }
  buildProbes(root);
  // Last, so that every table the builders read is checked first, in their order
  // (their messages are the documented ones); this catches the rest, such as a
  // section or a material that no body uses.
  checkSceneKeys(root);
}

void SceneModel::makeInitialState() {
  // Moved, not copied (a conditional expression here would yield a const State and
  // copy it): a copied State's cache entries with prerequisites are out of date.
  if (rotor_) {
    initial_ = rotor_->calcSteadySpinState(speed_);
    if (initialDeflection_) applyInitialDeflection(initial_);
  } else
    initial_ = system_.realizeTopology();
  if (mechanism_) {
    mechanism_->initialize(initial_);
    system_.realize(initial_, SimTK::Stage::Velocity);
  }
  setBodyInitialConditions(initial_);  // SceneBodies.cpp
}

void SceneModel::rebuildInitialState() {
  // Parts added since construction invalidated the topology; realize it again so
  // that the new state has their coordinates.
  system_.realizeTopology();
  makeInitialState();
}

void SceneModel::buildShafts(const SceneTable& root) {
  const auto shafts = root.getTableArray("shafts");
  const bool uncoupledMechanism = root.has("mechanism") && root.getTable("mechanism").has("crank") &&
                                  !root.getTable("mechanism").getTable("crank").has("shaft");
  if (shafts.empty() && !uncoupledMechanism && root.getTableArray("bodies").empty())
    throw root.makeError("shafts",
                         "a scene needs at least one [[shafts]] entry (or an uncoupled mechanism, or [[bodies]])");
  if (shafts.empty()) return;  // materials and sections are then needed by the rod only
  const std::map<std::string, Material> materials = readMaterials(root);
  const SceneTable sections = root.getTable("sections");

  // Read every description first: the gear pairs decide where unplaced shafts go.
  std::vector<ShaftDescription> descriptions;
  std::set<size_t> axisGiven;  // shafts with an axis key
  for (const SceneTable& t : shafts) {
    t.requireOnly(keysOf("shafts[]"));
    ShaftEntry entry;
    entry.name = t.getString("name");
    for (const auto& e : shafts_)
      if (e.name == entry.name) throw t.makeError("name", "a second shaft named '" + entry.name + "'");
    const std::string materialName = t.getString("material");
    if (!materials.count(materialName))
      throw t.makeError("material", "no material named '" + materialName + "' (materials: " + namesOf(materials) + ")");
    const Material& material = materials.at(materialName);
    const std::vector<double> stations = t.getNumbers("stations");
    if (stations.size() < 2) throw t.makeError("stations", "needs at least two stations (one element)");
    if (stations.size() > kMaxElements + 1)
      throw t.makeError("stations", "at most " + std::to_string(kMaxElements + 1) + " stations (" +
                                        std::to_string(kMaxElements) + " elements; got " +
                                        std::to_string(stations.size()) + ")");
    for (const double x : stations)
      if (std::abs(x) > kMaxLength)
        throw t.makeError("stations",
                          "stations must lie within +-" + format(kMaxLength) + " m (got " + format(x) + " m)");
    // Both would leave one of them silently unused.
    if (t.has("section") && t.has("sections"))
      throw t.makeError("section",
                        "give either section (one for every element) or sections (one per element), "
                        "not both");
    std::vector<std::string> sectionNames;
    if (t.has("sections")) {
      const toml::value& list = t.getValue().as_table().at("sections");
      if (!list.is_array()) throw t.makeError("sections", "must be an array of section names");
      for (const auto& v : list.as_array()) {
        if (!v.is_string()) throw t.makeError("sections", "must be an array of section names");
        sectionNames.push_back(v.as_string().str);
      }
      if (sectionNames.size() != stations.size() - 1)
        throw t.makeError("sections", "needs one section per element: " + std::to_string(stations.size() - 1) +
                                          " (got " + std::to_string(sectionNames.size()) + ")");
    } else {
      sectionNames.assign(stations.size() - 1, t.getString("section"));
    }
    const std::string theoryName = t.getChoice("theory", choicesOf("shafts[]", "theory"), "timoshenko");
    const BeamTheory theory = theoryName == "timoshenko" ? BeamTheory::Timoshenko
                              : theoryName == "rayleigh" ? BeamTheory::Rayleigh
                                                         : BeamTheory::EulerBernoulli;
    ShaftDescription d;
    d.name = entry.name;
    d.stations = stations;
    for (const std::string& sn : sectionNames) {
      if (!sections.has(sn))
        throw t.makeError(t.has("sections") ? "sections" : "section", "no section named '" + sn + "'");
      const CrossSection cs = readSection(sections.getTable(sn), sn, material.calcPoissonRatio());
      d.elements.push_back(
          withContext(sections.getTable(sn), "shape", [&] { return BeamProperties::from(material, cs, theory); }));
    }
    const std::string coords = t.getChoice("coordinates", choicesOf("shafts[]", "coordinates"), "lateral-torsion");
    // "paper5", the name the first scenes used, is a synonym (SceneSchema.cpp documents it).
    d.coordinates = coords == "lateral-torsion" || coords == "paper5" ? NodeCoordinates::LateralTorsion
                    : coords == "full6"                               ? NodeCoordinates::Full6
                    : coords == "lateral"                             ? NodeCoordinates::LateralOnly
                                                                      : NodeCoordinates::TorsionOnly;
    d.mass =
        massRepresentationFromString(t.getChoice("mass", choicesOf("shafts[]", "mass"), toString(kDefaultNodeMass)));
    readRepresentation(t, d.representation, d.modal);
    d.modal.scaleStaticCorrections = purpose_ == ScenePurpose::TimeRun;
    withContext(t, "stations", [&] { d.validate(); });
    if (t.has("origin")) {
      const std::vector<double> o = t.getNumbers("origin");
      if (o.size() != 3)
        throw t.makeError("origin", "must be [x, y, z] (got " + std::to_string(o.size()) + " numbers)");
      for (const double x : o)
        if (std::abs(x) > kMaxLength)
          throw t.makeError("origin", "must lie within +-" + format(kMaxLength) + " m (got " + format(x) + " m)");
      entry.origin = SimTK::Vec3(o[0], o[1], o[2]);
      entry.placed = true;
    }
    if (t.has("axis")) {
      const std::vector<double> a = t.getNumbers("axis");
      if (a.size() != 3)
        throw t.makeError("axis", "must be [ax, ay, az] (got " + std::to_string(a.size()) + " numbers)");
      entry.R_GS = withContext(t, "axis", [&] { return calcShaftAxisRotation(SimTK::Vec3(a[0], a[1], a[2])); });
      axisGiven.insert(shafts_.size());
    }
    shafts_.push_back(std::move(entry));
    descriptions.push_back(std::move(d));
  }
  if (!shafts_.front().placed) {
    shafts_.front().origin = SimTK::Vec3(0);
    shafts_.front().placed = true;
  }

  // Disks need node indices: resolve them from a temporary BeamModel of each description.
  for (const SceneTable& t : root.getTableArray("disks")) {
    t.requireOnly(keysOf("disks[]"));
    const std::string name = t.getString("shaft");
    int shaft = -1;
    for (size_t i = 0; i < shafts_.size(); ++i)
      if (shafts_[i].name == name) shaft = static_cast<int>(i);
    if (shaft < 0) throw t.makeError("shaft", "no shaft named '" + name + "'");
    const double x = t.getNumber("station");
    const auto& st = descriptions[shaft].stations;
    int node = -1;
    for (size_t n = 0; n < st.size(); ++n)
      if (std::abs(st[n] - x) <= 1e-9 * (1 + std::abs(x))) node = static_cast<int>(n);
    if (node < 0) throw t.makeError("station", "station " + format(x) + " m is not a node of shaft '" + name + "'");
    RigidDisk disk{t.getNonNegative("mass"), t.getNonNegative("polar_inertia"), t.getNonNegative("diametral_inertia")};
    // A rigid body's polar moment is at most the sum of its two diametral ones (a thin disk: equal).
    if (disk.polarInertia > 2 * disk.diametralInertia * (1 + 1e-12))
      throw t.makeError("polar_inertia", "must be at most twice the diametral inertia (" +
                                             format(2 * disk.diametralInertia) + " kg m^2; got " +
                                             format(disk.polarInertia) + "): no rigid disk has such an inertia");
    descriptions[shaft].disks.push_back({node, disk});
  }

  // Place unplaced shafts from the gear pairs (centre distance (r1 + r2) / cos(phi_p)
  // along the centre line) and check the placed ones fit.
  for (const SceneTable& g : root.getTableArray("gear_pairs")) {
    const SceneTable g1 = g.getTable("gear1"), g2 = g.getTable("gear2");
    auto indexOf = [&](const SceneTable& t) {
      const std::string n = t.getString("shaft");
      for (size_t i = 0; i < shafts_.size(); ++i)
        if (shafts_[i].name == n) return static_cast<int>(i);
      throw t.makeError("shaft", "no shaft named '" + n + "'");
    };
    const int a = indexOf(g1), b = indexOf(g2);
    if (a == b) throw g2.makeError("shaft", "both gears of a pair are on shaft '" + shafts_[a].name + "'");
    const double phiP = g.getNumber("pressure_angle_deg", 0) * kDeg;
    if (!(phiP >= 0 && phiP < kPi / 2)) throw g.makeError("pressure_angle_deg", "must lie in [0, 90) degrees");
    const double theta = g.getNumber("centre_line_angle_deg", 0) * kDeg;
    const double distance = (g1.getPositive("base_radius") + g2.getPositive("base_radius")) / std::cos(phiP);
    if (!shafts_[a].placed)
      throw g1.makeError("shaft", "shaft '" + shafts_[a].name + "' must be placed before its partner");
    // The mesh acts in the shafts' common frame orientation (GearMesh.h), so the
    // axes must be the same direction (not merely parallel: an antiparallel axis
    // flips S_y or S_z); the centre line lies in S's y-z plane at theta from S_y.
    // A partner without an axis key takes gear1's, as an unplaced one takes its place.
    if (!axisGiven.count(b)) shafts_[b].R_GS = shafts_[a].R_GS;
    const SimTK::Vec3 xa = shafts_[a].R_GS.x(), xb = shafts_[b].R_GS.x();
    if ((xa - xb).norm() > 1e-9)
      throw shafts[b].makeError("axis", "shaft '" + shafts_[b].name + "' is geared to '" + shafts_[a].name +
                                            "', so its axis must be the same direction (its axis in ground: [" +
                                            format(xb[0]) + ", " + format(xb[1]) + ", " + format(xb[2]) + "], '" +
                                            shafts_[a].name + "': [" + format(xa[0]) + ", " + format(xa[1]) + ", " +
                                            format(xa[2]) + "])");
    // Equal to 1e-9: the same frame, so that GearMesh's exact check holds.
    shafts_[b].R_GS = shafts_[a].R_GS;
    const SimTK::Vec3 offset = shafts_[a].R_GS * SimTK::Vec3(0, distance * std::cos(theta), distance * std::sin(theta));
    if (!shafts_[b].placed) {
      shafts_[b].origin = shafts_[a].origin + offset;
      shafts_[b].placed = true;
    } else {
      const SimTK::Vec3 actual = ~shafts_[a].R_GS * (shafts_[b].origin - shafts_[a].origin);  // in S
      if ((shafts_[a].R_GS * actual - offset).norm() > 1e-6 * distance)
        throw g.makeError("gear2", "the gears do not fit their centre distance: shaft '" + shafts_[b].name + "' sits " +
                                       format(std::hypot(actual[1], actual[2])) + " m from '" + shafts_[a].name +
                                       "' but the base radii and pressure angle need " + format(distance) +
                                       " m along the centre line");
    }
  }
  markModalInterfaces(root, descriptions);
  for (size_t i = 0; i < shafts_.size(); ++i) {
    if (!shafts_[i].placed) throw shafts[i].makeError("origin", "missing (the shaft is not placed by a gear pair)");
    try {
      // The node bodies' inertias are checked there (e.g. hrz on a short element);
      // the message belongs to the shaft's mass key.
      shafts_[i].shaft = withContext(shafts[i], "mass", [&] {
        return std::make_unique<FlexibleShaft>(matter_, forces_, descriptions[i],
                                               SimTK::Transform(shafts_[i].R_GS, shafts_[i].origin));
      });
    } catch (const ModalOptionError& e) {
      throw shafts[i].makeError(modalKey(e), e.what());
    }
  }
}

void SceneModel::markModalInterfaces(const SceneTable& root, std::vector<ShaftDescription>& descriptions) const {
  // A modal shaft needs to know, before it is built, where forces will act on it
  // (static corrections there), which node the drive prescribes (its torsion
  // basis is held there) and where a body is welded (a station body). Entries
  // that do not resolve are left to the builders below, which report them.
  auto locate = [&](const SceneTable& t, std::vector<ShaftDescription>::iterator& shaft, int& node) {
    if (!t.has("shaft") || !t.has("station")) return false;
    const toml::value& name = t.getValue().as_table().at("shaft");
    const toml::value& x = t.getValue().as_table().at("station");
    if (!name.is_string() || !(x.is_floating() || x.is_integer())) return false;
    const double station = x.is_floating() ? x.as_floating() : static_cast<double>(x.as_integer());
    for (shaft = descriptions.begin(); shaft != descriptions.end(); ++shaft)
      if (shaft->name == name.as_string().str) break;
    if (shaft == descriptions.end()) return false;
    for (node = 0; node < shaft->getNumNodes(); ++node)
      if (std::abs(shaft->stations[node] - station) <= 1e-9 * (1 + std::abs(station))) return true;
    return false;
  };
  std::vector<ShaftDescription>::iterator shaft;
  int node = 0;
  for (const SceneTable& b : root.getTableArray("bearings"))
    if (locate(b, shaft, node)) shaft->modalInterfaceNodes.push_back(node);
  for (const SceneTable& g : root.getTableArray("gear_pairs"))
    for (const char* gear : {"gear1", "gear2"})
      if (g.has(gear) && g.getValue().as_table().at(gear).is_table() && locate(g.getTable(gear), shaft, node))
        shaft->modalInterfaceNodes.push_back(node);
  if (const auto drive = root.findTable("drive"); drive && locate(*drive, shaft, node)) {
    shaft->modalInterfaceNodes.push_back(node);
    if (drive->getString("type", "") == "prescribed-speed") shaft->modalSpinNode = node;
  }
  // [[drives]] and [[loads]] act on their nodes; a prescribed speed holds its node's spin.
  for (const char* array : {"drives", "loads"})
    for (const SceneTable& d : root.getTableArray(array))
      if (locate(d, shaft, node)) {
        shaft->modalInterfaceNodes.push_back(node);
        if (std::string(array) == "drives" && d.getString("type", "") == "prescribed-speed" && shaft->modalSpinNode < 0)
          shaft->modalSpinNode = node;
      }
  // An unbalance is a force on its node: a static correction there.
  for (const SceneTable& u : root.getTableArray("unbalances"))
    if (locate(u, shaft, node)) shaft->modalInterfaceNodes.push_back(node);
  // A crank on a modal shaft has no body: the joint's pin moves with the station
  // (SlidingJoint.h), and the crank's inertia joins the shaft as a disk
  // (polar m l_c^2/3 about the axis; diametral m l_c^2/6, the mean of its 0 and
  // m l_c^2/3 about the two transverse axes: the crank's small departure from
  // axisymmetry is neglected) plus its unbalance (buildMechanism).
  if (const auto m = root.findTable("mechanism");
      m && m->has("crank") && m->getValue().as_table().at("crank").is_table()) {
    const SceneTable crank = m->getTable("crank");
    if (locate(crank, shaft, node) && shaft->representation == BeamRepresentation::Modal) {
      shaft->modalInterfaceNodes.push_back(node);
      shaft->modalMomentNodes.push_back(node);
      const double l = crank.getPositive("length"), mass = crank.getPositive("mass");
      shaft->disks.push_back({node, RigidDisk{mass, mass * l * l / 3, mass * l * l / 6}});
    }
  }
}

// A 'lateral' shaft carries no spin coordinate: its node bodies do not turn, so
// it would have no gyroscopic terms and its modes would be those at rest.
void SceneModel::checkLateralShaftsDoNotSpin(const SceneTable& root) const {
  const auto tables = root.getTableArray("shafts");
  for (size_t i = 0; i < shafts_.size() && i < tables.size(); ++i) {
    const double spin = speed_ * shafts_[i].speedRatio;
    if (shafts_[i].shaft->getDescription().coordinates == NodeCoordinates::LateralOnly && spin != 0)
      throw tables[i].makeError("coordinates", "'lateral' carries no spin, so shaft '" + shafts_[i].name +
                                                   "' would have no gyroscopic terms at its " + format(spin) +
                                                   " rad/s; use 'lateral-torsion' or 'full6' for a spinning shaft, or "
                                                   "drive.speed = 0");
  }
}

void SceneModel::buildBearings(const SceneTable& root) {
  const auto defaults = root.findTable("bearing");
  if (defaults) defaults->requireOnly(keysOf("bearing"));
  for (const SceneTable& t : root.getTableArray("bearings")) {
    t.requireOnly(keysOf("bearings[]"));
    const int shaft = findShaft(t, "shaft");
    const int node = findNode(t, shaft, "station");
    // Each coefficient: the bearing's own key, else its isotropic k/c, else the defaults'.
    auto coefficient = [&](const std::string& key, const std::string& iso, bool diagonal, bool damping) {
      for (const SceneTable* s : {&t, defaults ? &*defaults : nullptr}) {
        if (!s) continue;
        if (s->has(key)) return damping ? s->getNonNegative(key) : s->getNumber(key);
        if (diagonal && s->has(iso)) return damping ? s->getNonNegative(iso) : s->getNonNegative(iso);
      }
      if (diagonal) throw t.makeError(iso, "missing: give " + iso + " or " + key + " here or in [bearing]");
      return 0.0;
    };
    // Read every coefficient before filling the matrices: a refused value throws,
    // and an Eigen comma initializer left half-filled by an exception asserts.
    const double kyy = coefficient("kyy", "k", true, false), kyz = coefficient("kyz", "k", false, false),
                 kzy = coefficient("kzy", "k", false, false), kzz = coefficient("kzz", "k", true, false);
    const double cyy = coefficient("cyy", "c", true, true), cyz = coefficient("cyz", "c", false, false),
                 czy = coefficient("czy", "c", false, false), czz = coefficient("czz", "c", true, true);
    Eigen::Matrix2d K, C;
    K << kyy, kyz, kzy, kzz;
    C << cyy, cyz, czy, czz;
    // A housing body (SceneBodies.cpp) takes the reaction; the bearing frame sits at
    // the node's undeformed station in the default pose, as a bearing to Ground.
    const int housing = t.has("housing") ? findBodyIndex(t, "housing") : -1;
    bearings_.push_back(withContext(t, housing >= 0 ? "housing" : "station", [&] {
      if (housing < 0) return Bearing(forces_, *shafts_[shaft].shaft, node, K, C);
      const SimTK::Transform X_HB = ~calcDefaultPose(housing) * calcDefaultNodePose(shaft, node);
      return Bearing(forces_, *shafts_[shaft].shaft, node, updBodyOrGround(housing), X_HB, K, C);
    }));
    bearingSites_.push_back({shaft, node});
  }
}

void SceneModel::buildGearPairs(const SceneTable& root) {
  const auto pairs = root.getTableArray("gear_pairs");
  for (const SceneTable& g : pairs) g.requireOnly(keysOf("gear_pairs[]"));
  // Speed ratios: the drive's shaft turns at the nominal speed; each mesh maps
  // Omega2 = -(r1/r2) Omega1. Shafts not geared to the drive's start at rest.
  for (auto& s : shafts_) s.speedRatio = 0;
  if (shafts_.empty()) return;
  const int first = findReferenceShaft(root);  // [drive]'s shaft, else the first of [[drives]]
  shafts_[first].speedRatio = 1;
  std::vector<bool> done(shafts_.size(), false);
  done[first] = true;
  for (size_t sweep = 0; sweep < pairs.size(); ++sweep)
    for (const SceneTable& g : pairs) {
      const int a = findShaft(g.getTable("gear1"), "shaft"), b = findShaft(g.getTable("gear2"), "shaft");
      // The ratio the mesh's kinematics hold (r1/r2; N1/N2 within kGearRatioTolerance, GearMesh checks it).
      const double r1 = getLength(g.getTable("gear1"), "base_radius"),
                   r2 = getLength(g.getTable("gear2"), "base_radius");
      if (done[a] && !done[b]) {
        shafts_[b].speedRatio = -shafts_[a].speedRatio * r1 / r2;
        done[b] = true;
      }
      if (done[b] && !done[a]) {
        shafts_[a].speedRatio = -shafts_[b].speedRatio * r2 / r1;
        done[a] = true;
      }
    }
  speed_ = readNominalSpeed(root);
  if (shafts_.empty()) return;

  for (const SceneTable& g : pairs) {
    const SceneTable g1 = g.getTable("gear1"), g2 = g.getTable("gear2");
    g1.requireOnly(keysOf("gear_pairs[].gear1"));
    g2.requireOnly(keysOf("gear_pairs[].gear2"));
    const int a = findShaft(g1, "shaft"), b = findShaft(g2, "shaft");
    GearMeshParameters p;
    p.meshStiffness = g.getPositive("mesh_stiffness");
    p.meshDamping = g.getNonNegative("mesh_damping", 0);
    p.pressureAngle = g.getNumber("pressure_angle_deg", 0) * kDeg;
    p.centreLineAngle = g.getNumber("centre_line_angle_deg", 0) * kDeg;
    p.baseRadius1 = getLength(g1, "base_radius");
    p.baseRadius2 = getLength(g2, "base_radius");
    p.teeth1 = getBoundedInteger(g1, "teeth", 1, kMaxTeeth, "gears have at most a few thousand teeth");
    p.teeth2 = getBoundedInteger(g2, "teeth", 1, kMaxTeeth, "gears have at most a few thousand teeth");
    p.nominalSpeed1 = speed_ * shafts_[a].speedRatio;
    for (const SceneTable& h : g.getTableArray("transmission_error")) {
      h.requireOnly(keysOf("gear_pairs[].transmission_error[]"));
      const double order = h.getPositive("order", 1);
      // Each order multiplies the frequency the integrator must follow.
      if (order > kMaxHarmonicOrder)
        throw h.makeError("order", "must be at most " + format(kMaxHarmonicOrder) + " (got " + format(order) +
                                       "; the tooth-mesh order is the number of teeth)");
      p.transmissionError.push_back({order, h.getNonNegative("amplitude"), h.getNumber("phase_deg", 0) * kDeg});
    }
    const int n1 = findNode(g1, a, "station"), n2 = findNode(g2, b, "station");
    meshes_.push_back(
        withContext(g, "gear2", [&] { return GearMesh(forces_, *shafts_[a].shaft, n1, *shafts_[b].shaft, n2, p); }));
  }
}

void SceneModel::buildDrive(const SceneTable& root) {
  const auto drive = root.findTable("drive");
  if (!drive) return;
  drive->requireOnly(keysOf("drive"));
  const std::string type = drive->getChoice("type", choicesOf("drive", "type"));
  if (type == "free") return;
  driveShaft_ = findShaft(*drive, "shaft");
  const int node = findNode(*drive, driveShaft_, "station");
  const FlexibleShaft& shaft = *shafts_[driveShaft_].shaft;
  if (!shaft.carries(node, Rx))
    throw drive->makeError("station", "the node does not carry the spin (coordinates without torsion)");
  drive_ = withContext(*drive, "type", [&] {
    return type == "prescribed-speed" ? Drive::prescribedSpeed(matter_, shaft, node, drive->getNumber("speed"))
                                      : Drive::constantTorque(forces_, shaft, node, drive->getNumber("torque"));
  });
}

const RotorModel& SceneModel::getRotor() const {
  if (!rotor_) throw SceneError(file_, 0, "shafts", "the scene has no shafts: no rotor to analyse");
  if (mechanism_)
    throw SceneError(file_, 0, "mechanism",
                     "the rotor carries the mechanism: 'modes --crank-angle' gives the coupled modes at a crank "
                     "angle; Campbell diagrams of the coupled system are not available (remove [mechanism] to "
                     "analyse the rotor alone)");
  // The rotor's reference is a steady spin of its shafts; a body's drive or load is
  // not part of that linearization (its rigid coordinate is not a rotor coordinate).
  if (bodyDriveOrLoad_) throw *bodyDriveOrLoad_;
  return *rotor_;
}

const CoupledModalAnalysis& SceneModel::getMechanismModes() const {
  if (!mechanismModes_) throw SceneError(file_, 0, "mechanism", "the scene has no [mechanism]");
  return *mechanismModes_;
}

void SceneModel::buildMechanism(const SceneTable& root) {
  const auto m = root.findTable("mechanism");
  if (!m) return;
  m->requireOnly(keysOf("mechanism"));
  QuickReturnOptions o;
  o.pivotDistance = getLength(*m, "pivot_distance");
  o.formula = m->getChoice("geometry", choicesOf("mechanism", "geometry"), "law-of-sines") == "law-of-sines"
                  ? RodAngleFormula::LawOfSines
                  : RodAngleFormula::PrintedEq28;
  o.rotationalCondition = m->getBool("rotational_condition", true);
  o.smoothing = m->getNonNegative("smoothing", 0.25);
  // Checked here, or the joint's own check would be reported against the crank.
  if (o.smoothing > 0.5)
    throw m->makeError("smoothing", "must lie in [0, 0.5] (a fraction of the shorter element next to a node; got " +
                                        format(o.smoothing) + ")");
  const SceneTable crank = m->getTable("crank");
  const bool coupled = crank.has("shaft");
  crank.requireOnly(getSceneSchema().getVariantByPresence("mechanism.crank", coupled).getKeyNames());
  o.crankLength = getLength(crank, "length");
  o.crankMass = crank.getPositive("mass");
  if (!(o.crankLength < o.pivotDistance))
    throw crank.makeError("length", "the crank (" + format(o.crankLength) +
                                        " m) must be shorter than the pivot "
                                        "distance l_g (" +
                                        format(o.pivotDistance) + " m)");
  const SceneTable rod = m->getTable("rod");
  rod.requireOnly(keysOf("mechanism.rod"));
  const double L = getLength(rod, "length");
  if (!(L > o.pivotDistance + o.crankLength))
    throw rod.makeError("length", "the rod (" + format(L) +
                                      " m) must reach past the joint's farthest station "
                                      "l_g + l_c = " +
                                      format(o.pivotDistance + o.crankLength) + " m");
  const std::map<std::string, Material> materials = readMaterials(root);
  const std::string materialName = rod.getString("material");
  if (!materials.count(materialName))
    throw rod.makeError("material", "no material named '" + materialName + "' (materials: " + namesOf(materials) + ")");
  const Material& material = materials.at(materialName);
  const std::string sectionName = rod.getString("section");
  const SceneTable sections = root.getTable("sections");
  if (!sections.has(sectionName)) throw rod.makeError("section", "no section named '" + sectionName + "'");
  const CrossSection cs = readSection(sections.getTable(sectionName), sectionName, material.calcPoissonRatio());
  const BeamProperties props = BeamProperties::from(material, cs);
  const int elements = getBoundedInteger(rod, "elements", 1, kMaxElements, "a finer rod takes hours to run");
  o.rod = withContext(rod, "elements", [&] { return RodDescription::uniform(L, elements, props); });
  o.rod.mass = massRepresentationFromString(
      rod.getChoice("mass", choicesOf("mechanism.rod", "mass"), toString(kDefaultNodeMass)));
  o.rod.torsion = rod.getBool("torsion", false);
  readRepresentation(rod, o.rod.representation, o.rod.modal);
  o.rod.modal.scaleStaticCorrections = purpose_ == ScenePurpose::TimeRun;
  // Over l_g -+ l_c (QuickReturnMechanism sets the range from the crank; FlexibleRod.h).
  if (rod.has("out_of_plane_corrections")) {
    if (o.rod.representation != BeamRepresentation::Modal)
      throw rod.makeError("out_of_plane_corrections", "applies to representation = \"modal\" only");
    o.rod.outOfPlaneCorrectionStations = rod.getInteger("out_of_plane_corrections", 1);
  }
  if (o.rod.torsion && o.rod.representation == BeamRepresentation::Modal)
    throw rod.makeError("torsion", "a modal rod carries no torsion (torsion = true needs representation = \"nodes\")");
  // Here, not in FlexibleRod: the mechanism's own errors are reported against the crank.
  const std::vector<NodeInertia> nodes =
      o.rod.representation == BeamRepresentation::Nodes ? o.rod.calcNodeInertias() : std::vector<NodeInertia>{};
  for (size_t i = 0; i < nodes.size(); ++i)
    if (const std::string why = describeNonRigidInertia(nodes[i]); !why.empty())
      throw rod.makeError("mass", "rod node " + std::to_string(i) + " with mass '" + toString(o.rod.mass) +
                                      "': " + why +
                                      "; use 'rigid-half-elements' (always a rigid body's inertia) or fewer elements");
  if (coupled) {
    const int shaft = findShaft(crank, "shaft");
    const int node = findNode(crank, shaft, "station");
    const FlexibleShaft& s = *shafts_[shaft].shaft;
    if (!s.carries(node, Rx)) throw crank.makeError("station", "the node does not spin (coordinates without torsion)");
    o.crankSpeed = speed_ * shafts_[shaft].speedRatio;
    // Crank frame C: z along the shaft axis (node x), x along the crank = node y
    // at zero spin angle, so the crank angle is measured from +Y towards +Z.
    const SimTK::Rotation R_BC(SimTK::Mat33(0, 0, 1, 1, 0, 0, 0, 1, 0), true);
    // The mechanism's frame is laid out for a shaft along Ground x (QuickReturnMechanism.h);
    // turning it with a rotated shaft is not modelled, so such scenes are refused.
    if ((s.getX_PS().R().x() - SimTK::Vec3(1, 0, 0)).norm() > 1e-12)
      throw crank.makeError("shaft", "shaft '" + shafts_[shaft].name +
                                         "' has an axis other than [1, 0, 0]; a mechanism couples to a shaft along "
                                         "ground x only");
    const SimTK::Transform X_GO(SimTK::Vec3(shafts_[shaft].origin) + SimTK::Vec3(s.getStation(node), 0, 0));
    try {
      mechanism_ = withContext(crank, "length", [&] {
        if (s.isModal()) {
          unbalances_.push_back(Unbalance(forces_, s, node, o.crankMass, o.crankLength / 2));
          return std::make_unique<QuickReturnMechanism>(matter_, forces_, s, node, R_BC, o, X_GO);
        }
        return std::make_unique<QuickReturnMechanism>(matter_, forces_, s.getNodeBody(node),
                                                      SimTK::Transform(R_BC, SimTK::Vec3(0)), o, X_GO);
      });
    } catch (const ModalOptionError& e) {
      throw rod.makeError(modalKey(e), e.what());
    }
  } else {
    o.crankSpeed = getSpeed(crank, "speed");
    o.initialCrankAngle = crank.getNumber("angle_deg", 0) * kDeg;
    SimTK::Vec3 origin(0);
    if (crank.has("origin")) {
      const std::vector<double> v = crank.getNumbers("origin");
      if (v.size() != 3)
        throw crank.makeError("origin", "must be [x, y, z] (got " + std::to_string(v.size()) + " numbers)");
      for (const double x : v)
        if (std::abs(x) > kMaxLength)
          throw crank.makeError("origin", "must lie within +-" + format(kMaxLength) + " m (got " + format(x) + " m)");
      origin = SimTK::Vec3(v[0], v[1], v[2]);
    }
    try {
      mechanism_ = withContext(crank, "length", [&] {
        return std::make_unique<QuickReturnMechanism>(matter_, forces_, o, SimTK::Transform(origin));
      });
    } catch (const ModalOptionError& e) {
      throw rod.makeError(modalKey(e), e.what());
    }
  }
}

// [[unbalances]]: flexmech::Unbalance at a node that carries V, W and
// the spin. Its force m e phi.^2 follows the node's own spin angle and rate, so it
// holds at a steady speed (the phi.. term and the point mass's inertia are left
// out, Unbalance.h).
void SceneModel::buildUnbalances(const SceneTable& root) {
  for (const SceneTable& t : root.getTableArray("unbalances")) {
    t.requireOnly(keysOf("unbalances[]"));
    const int shaft = findShaft(t, "shaft");
    const int node = findNode(t, shaft, "station");
    const double mass = t.getNonNegative("mass"), eccentricity = t.getNonNegative("eccentricity");
    const double phase = t.getNumber("phase_deg", 0) * kDeg;
    const FlexibleShaft& s = *shafts_[shaft].shaft;
    for (const int dof : {Uy, Uz, Rx})
      if (!s.carries(node, dof))
        throw t.makeError("station",
                          "node " + std::to_string(node) + " of shaft '" + shafts_[shaft].name + "' does not carry " +
                              (dof == Uy   ? "V (uy)"
                               : dof == Uz ? "W (uz)"
                                           : "the spin (rx)") +
                              " (an unbalance needs V, W and the spin: coordinates 'lateral-torsion' or 'full6')");
    unbalances_.push_back(
        withContext(t, "station", [&] { return Unbalance(forces_, s, node, mass, eccentricity, phase); }));
    unbalanceLoads_.push_back({shaft, node, mass * eccentricity, phase});
  }
}

// [gravity]: Simbody's Force::Gravity, which pulls on each body's own
// mass at its mass centre. Node bodies carry the beam's lumped mass (NodeMass.h),
// so a node shaft or rod takes the lumped gravity load; a modal body's carriers
// are unit-mass stand-ins (ModalCarriers.h), on which Force::Gravity would put a
// load that is not Phi^T M g: such scenes are refused.
void SceneModel::buildGravity(const SceneTable& root) {
  const auto t = root.findTable("gravity");
  if (!t) return;
  t->requireOnly(keysOf("gravity"));
  const std::vector<double> g = t->getNumbers("g");
  if (g.size() != 3)
    throw t->makeError("g", "must be [gx, gy, gz] in m/s^2 (got " + std::to_string(g.size()) + " numbers)");
  for (const double x : g)
    if (!std::isfinite(x)) throw t->makeError("g", "must be finite numbers");
  auto refuseModal = [&](const std::string& body) {
    throw t->makeError("g", body +
                                " is modal: its carrier bodies are unit-mass stand-ins (ModalCarriers.h), so "
                                "Simbody's gravity would not load it by its mass distribution; gravity needs "
                                "representation = \"nodes\" on every shaft and the rod");
  };
  for (const ShaftEntry& e : shafts_)
    if (e.shaft->isModal()) refuseModal("shaft '" + e.name + "'");
  if (mechanism_ && mechanism_->getRod().isModal()) refuseModal("the mechanism's rod");
  SimTK::Force::Gravity(forces_, matter_, SimTK::Vec3(g[0], g[1], g[2]));
}

std::vector<VtkSeriesWriter::Polyline> SceneModel::getPolylines() const {
  std::vector<VtkSeriesWriter::Polyline> lines;
  for (const ShaftEntry& e : shafts_) {
    VtkSeriesWriter::Polyline line{e.name, {}};
    const FlexibleShaft* shaft = e.shaft.get();
    if (shaft->isModal()) {
      // Points on the shaft axis in the non-rotating frame S (on Ground), moved by the node deflection.
      for (int n = 0; n < shaft->getNumNodes(); ++n)
        line.points.emplace_back(matter_.getGround(), shaft->getX_PS() * SimTK::Vec3(shaft->getStation(n), 0, 0));
      line.elastic = [shaft](const SimTK::State& s, std::size_t k) {
        const int n = static_cast<int>(k);
        return SimTK::Vec3(shaft->getX_PS().R() *
                           SimTK::Vec3(0, shaft->getNodeDisplacement(s, n, Uy), shaft->getNodeDisplacement(s, n, Uz)));
      };
    } else {
      for (int n = 0; n < shaft->getNumNodes(); ++n) line.points.emplace_back(shaft->getNodeBody(n), SimTK::Vec3(0));
      // The rigid reference: the node's station on the axis of S (the spin leaves the axis in place).
      line.reference = [shaft, &matter = matter_](const SimTK::State& s, std::size_t k) {
        const SimTK::Transform& X_GP = matter.getMobilizedBody(shaft->getParentIndex()).getBodyTransform(s);
        return SimTK::Vec3(X_GP * (shaft->getX_PS() * SimTK::Vec3(shaft->getStation(static_cast<int>(k)), 0, 0)));
      };
    }
    lines.push_back(std::move(line));
  }
  if (mechanism_) {
    const FlexibleRod* rod = &mechanism_->getRod();
    VtkSeriesWriter::Polyline line{"rod", {}};
    if (rod->isModal()) {
      for (int n = 0; n < rod->getNumNodes(); ++n)
        line.points.emplace_back(rod->getRootBody(), SimTK::Vec3(rod->getStation(n), 0, 0));
      line.elastic = [rod](const SimTK::State& s, std::size_t k) {
        const int n = static_cast<int>(k);
        return SimTK::Vec3(0, rod->getNodeDisplacement(s, n, Uy), rod->getNodeDisplacement(s, n, Uz));
      };
    } else {
      for (int n = 0; n < rod->getNumNodes(); ++n) line.points.emplace_back(rod->getNodeBody(n), SimTK::Vec3(0));
      // The rigid reference: the node's station on the x axis of the rod frame F,
      // the root body's frame, which carries the rigid rocking (FlexibleRod.h).
      line.reference = [rod](const SimTK::State& s, std::size_t k) {
        return rod->getRootBody().findStationLocationInGround(s,
                                                              SimTK::Vec3(rod->getStation(static_cast<int>(k)), 0, 0));
      };
    }
    lines.push_back(std::move(line));
    const Crank& crank = mechanism_->getCrank();
    if (crank.hasBody())
      lines.push_back({"crank",
                       {{crank.getBody(), SimTK::Vec3(0)},
                        {crank.getBody(), SimTK::Vec3(mechanism_->getOptions().crankLength, 0, 0)}},
                       /*deformable=*/false});
  }
  appendBodyPolylines(lines);  // SceneBodies.cpp
  return lines;
}

void SceneModel::buildProbes(const SceneTable& root) {
  const auto tables = root.getTableArray("probes");
  for (const SceneTable& t : tables) {
    const std::string kind = t.getChoice("kind", choicesOf("probes[]", "kind"));
    if ((kind == "tip" || kind == "joint") && !mechanism_)
      throw t.makeError("kind", "'" + kind + "' probes need a [mechanism]");
    Probe probe;
    if (buildBodyProbe(t, kind, probe)) {  // SceneBodies.cpp: kinds "body" and "reaction"
    } else if (kind == "node") {
      t.requireOnly(keysOf("probes[]", kind));
      const int shaft = findShaft(t, "shaft");
      const int node = findNode(t, shaft, "station");
      const std::string dof = t.getChoice("dof", choicesOf("probes[]", kind, "dof"));
      const bool rate = t.getBool("rate", false);
      const FlexibleShaft* s = shafts_[shaft].shaft.get();
      const int d = dof == "alpha" ? Rx
                                   : (dof == "ux"   ? Ux
                                      : dof == "uy" ? Uy
                                      : dof == "uz" ? Uz
                                      : dof == "rx" ? Rx
                                      : dof == "ry" ? Ry
                                                    : Rz);
      if (!s->carries(node, d)) throw t.makeError("dof", "the node does not carry '" + dof + "'");
      const double spin = speed_ * shafts_[shaft].speedRatio;
      const double phase0 = s->getNodeDisplacement(initial_, node, Rx);
      const bool translation = d <= Uz;
      probe.name = shafts_[shaft].name + "_n" + std::to_string(node) + "_" + dof + (rate ? "_rate" : "") +
                   (translation ? (rate ? "_m_per_s" : "_m") : (rate ? "_rad_per_s" : "_rad"));
      if (dof == "alpha")  // torsion on top of the nominal spin
        probe.evaluate =
            rate ? Eval([s, node, spin](const SimTK::State& st) { return s->getNodeVelocity(st, node, Rx) - spin; })
                 : [s, node, spin, phase0](const SimTK::State& st) {
                     return s->getNodeDisplacement(st, node, Rx) - phase0 - spin * st.getTime();
                   };
      else
        probe.evaluate =
            rate ? Eval([s, node, d](const SimTK::State& st) { return s->getNodeVelocity(st, node, d); })
                 : Eval([s, node, d](const SimTK::State& st) { return s->getNodeDisplacement(st, node, d); });
    } else if (kind == "energy") {
      t.requireOnly(keysOf("probes[]", kind));
      const std::string q = t.getChoice("quantity", choicesOf("probes[]", kind, "quantity"), "total");
      probe.name = q + "_energy_J";
      const SimTK::MultibodySystem* sys = &system_;
      probe.evaluate = q == "total"     ? Eval([sys](const SimTK::State& st) { return sys->calcEnergy(st); })
                       : q == "kinetic" ? Eval([sys](const SimTK::State& st) { return sys->calcKineticEnergy(st); })
                                        : Eval([sys](const SimTK::State& st) { return sys->calcPotentialEnergy(st); });
    } else if (kind == "drive") {
      t.requireOnly(keysOf("probes[]", kind));
      // The first drive: [drive], else the first of [[drives]] (work probes give each one's work).
      if (drives_.empty()) throw t.makeError("kind", "the scene has no drive (or a free one)");
      const std::string q = t.getChoice("quantity", choicesOf("probes[]", kind, "quantity"));
      probe.name = "drive_" + q + (q == "torque" ? "_N_m" : "_W");
      const Drive d = drives_.front().drive;
      probe.evaluate = q == "torque" ? Eval([d](const SimTK::State& st) { return d.calcTorque(st); })
                                     : Eval([d](const SimTK::State& st) { return d.calcPower(st); });
    } else if (kind == "work") {
      probe = makeWorkProbe(t, static_cast<int>(&t - tables.data()));
    } else if (kind == "tip") {
      t.requireOnly(keysOf("probes[]", kind));
      const std::string q = t.getChoice("quantity", choicesOf("probes[]", kind, "quantity"));
      const bool pin = t.getChoice("frame", choicesOf("probes[]", kind, "frame"), "paper") == "pin";
      probe.name = "tip_" + q + (pin ? "_pin" : "") + (q == "beta" || q == "gamma" ? "_rad" : "_m");
      const QuickReturnMechanism* mech = mechanism_.get();
      const int which = q == "u" ? 0 : q == "v" ? 1 : q == "w" ? 2 : q == "beta" ? 3 : 4;
      probe.evaluate = [mech, pin, which](const SimTK::State& st) {
        const TipDeflection d = pin ? mech->calcTipDeflectionInPinFrame(st) : mech->calcTipDeflection(st);
        const double values[] = {d.u, d.v, d.w, d.beta, d.gamma};
        return values[which];
      };
    } else if (kind == "joint") {
      t.requireOnly(keysOf("probes[]", kind));
      const std::string q = t.getChoice("quantity", choicesOf("probes[]", kind, "quantity"));
      probe.name = "joint_" + q + "_m";
      const QuickReturnMechanism* mech = mechanism_.get();
      probe.evaluate = q == "station"
                           ? Eval([mech](const SimTK::State& st) { return mech->calcJointState(st).station; })
                           : Eval([mech](const SimTK::State& st) { return mech->calcResidual(st); });
    } else {
      t.requireOnly(keysOf("probes[]", kind));
      const int pair = t.getInteger("pair", 0);
      if (pair >= static_cast<int>(meshes_.size()))
        throw t.makeError(
            "pair", "no gear pair " + std::to_string(pair) + " (the scene has " + std::to_string(meshes_.size()) + ")");
      const std::string q = t.getChoice("quantity", choicesOf("probes[]", kind, "quantity"));
      probe.name = "mesh" + std::to_string(pair) + "_" + q + (q == "force" ? "_N" : "_m");
      const GearMesh* m = &meshes_[pair];
      probe.evaluate = q == "force" ? Eval([m](const SimTK::State& st) { return m->calcMeshForce(st); })
                                    : Eval([m](const SimTK::State& st) { return m->calcDeflection(st); });
    }
    if (t.has("name")) probe.name = t.getString("name");
    checkProbeName(t, probe.name);
    for (const Probe& p : probes_)
      if (p.name == probe.name) throw t.makeError("name", "a second probe named '" + probe.name + "'");
    probes_.push_back(std::move(probe));
  }
  if (probes_.empty()) throw root.makeError("probes", "a scene needs at least one [[probes]] entry");
}

}  // namespace flexmech::scene

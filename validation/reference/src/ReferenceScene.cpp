// A scene file mapped onto the reference formulation's parameters (ReferenceScene.h).
#include "flexmech_reference/ReferenceScene.h"

#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "flexmech/scene/SceneMaterials.h"
#include "flexmech/scene/SceneSchema.h"

namespace flexmech_reference {

using flexmech::scene::SceneDocument;
using flexmech::scene::SceneError;
using flexmech::scene::SceneTable;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180;
const std::string kWhy = "the reference is the paper's machine (validation/reference/README.md)";

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

const std::string kUnsupported = "not supported by the reference formulation";

// The values a choice key allows, from the scene schema (shared with the Simbody model).
const std::vector<std::string>& choicesOf(const std::string& path, const std::string& key) {
  return flexmech::scene::getSceneSchema().getChoices(path, key);
}

// Every key of every table must be one the scene schema defines there (the same
// message as the Simbody model's); of those, the keys the reference cannot model
// are refused and those it does not need are reported in `notes`, once per key of
// the schema (getReferenceKeyExceptions).
void checkKeys(const SceneTable& root, std::vector<std::string>& notes) {
  std::set<std::string> noted;
  // Unknown keys first, in every table, so that a table the reference refuses as a
  // whole (unbalances, gravity) does not hide an unknown key inside it.
  flexmech::scene::forEachSceneTable(
      root, [&](const SceneTable& t, const flexmech::scene::TableSpec& spec) { t.requireOnly(spec.getKeyNames()); });
  flexmech::scene::forEachSceneTable(root, [&](const SceneTable& t, const flexmech::scene::TableSpec& spec) {
    for (const flexmech::scene::KeySpec& key : spec.keys) {
      if (!t.has(key.name)) continue;
      for (const ReferenceKeyException& e : getReferenceKeyExceptions()) {
        if (e.table != spec.path || e.key != key.name) continue;
        const std::string where = (spec.path.empty() ? "" : spec.path + ".") + key.name;
        if (e.use == ReferenceKeyUse::Unsupported) throw t.makeError(key.name, kUnsupported + " (" + e.why + ")");
        if (noted.insert(where).second) notes.push_back(where + ": " + e.why);
      }
    }
  });
}

// representation = "modal" is a reduction of the Simbody bodies; the reference's
// bodies are the paper's finite-element models.
void requireNodes(const SceneTable& t, const std::string& schemaPath) {
  if (t.getChoice("representation", choicesOf(schemaPath, "representation"), "nodes") != "nodes")
    throw t.makeError("representation", "\"modal\" is " + kUnsupported +
                                            " (its bodies are the paper's finite-element models: \"nodes\")");
}

bool same(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b)); }

// A station of `stations` within the scene reader's node tolerance, or -1.
int stationIndex(const std::vector<double>& stations, double x) {
  for (size_t i = 0; i < stations.size(); ++i)
    if (std::abs(stations[i] - x) <= 1e-9 * (1 + std::abs(x))) return static_cast<int>(i);
  return -1;
}

struct ShaftData {
  std::string name;
  std::vector<double> stations;
  SceneTable table;
};

// Requires `t[key]` (a station of shaft `s`) to be its station number `want` (0-based).
void requireStation(const SceneTable& t, const std::string& key, const ShaftData& s, int want,
                    const std::string& what) {
  const double x = t.getNumber(key);
  if (stationIndex(s.stations, x) != want)
    throw t.makeError(key, what + " must be at station " + std::to_string(want + 1) + " of shaft '" + s.name +
                               "' (x = " + num(s.stations.at(want)) + " m; got " + num(x) + " m): " + kWhy);
}

struct Beam {
  flexmech::Material material;
  flexmech::CrossSection section;
};

// The material `owner[materialKey]` and the section `sectionName` through the scene
// library's readers (the same messages as the Simbody model's).
Beam readBeam(const SceneTable& root, const SceneTable& owner, const std::string& materialKey,
              const std::string& sectionName) {
  const auto materials = flexmech::scene::readMaterials(root);
  const std::string materialName = owner.getString(materialKey);
  if (!materials.count(materialName)) throw owner.makeError(materialKey, "no material named '" + materialName + "'");
  const flexmech::Material& material = materials.at(materialName);
  const SceneTable sections = root.getTable("sections");
  if (!sections.has(sectionName)) throw owner.makeError("section", "no section named '" + sectionName + "'");
  return {material,
          flexmech::scene::readSection(sections.getTable(sectionName), sectionName, material.calcPoissonRatio())};
}

void readShaftsAndRotor(const SceneTable& root, const SceneTable& crank, ReferenceScene& out) {
  ReferenceParameters& p = out.parameters;
  const auto shafts = root.getTableArray("shafts");
  if (shafts.size() != 2)
    throw root.makeError(
        "shafts", "needs exactly two shafts (driving and driven; got " + std::to_string(shafts.size()) + "): " + kWhy);
  const auto drive = root.findTable("drive");
  if (!drive) throw root.makeError("drive", "missing: the reference drives the driving shaft at its 1st station");
  std::vector<ShaftData> data;
  for (const SceneTable& t : shafts) data.push_back({t.getString("name"), t.getNumbers("stations"), t});
  auto find = [&](const SceneTable& t, const std::string& key) -> int {
    const std::string n = t.getString(key);
    for (int i = 0; i < 2; ++i)
      if (data[i].name == n) return i;
    throw t.makeError(key, "no shaft named '" + n + "'");
  };
  const int driven = find(crank, "shaft");
  const int driving = find(*drive, "shaft");
  if (driving == driven)
    throw drive->makeError("shaft", "the drive must be on the shaft without the crank (the driving shaft): " + kWhy);
  const ShaftData& a = data[driving];
  const ShaftData& b = data[driven];
  if (a.stations.size() != 5)
    throw a.table.makeError("stations", "the driving shaft needs 5 stations (paper stations 1-5; got " +
                                            std::to_string(a.stations.size()) + "): " + kWhy);
  if (b.stations.size() != 6)
    throw b.table.makeError("stations", "the driven shaft needs 6 stations (paper stations 6-11; got " +
                                            std::to_string(b.stations.size()) + "): " + kWhy);
  p.drivingStations = a.stations;
  p.drivenStations = b.stations;
  for (double& x : p.drivingStations) x -= a.stations.front();
  for (double& x : p.drivenStations) x -= b.stations.front();
  requireStation(crank, "station", b, 5, "the crank");
  requireStation(*drive, "station", a, 0, "the drive");

  // Shaft material and section: one of each for both shafts, a solid circle.
  std::vector<Beam> beams;
  for (int k = 0; k < 2; ++k) {
    const ShaftData& s = data[k == 0 ? driving : driven];
    const SceneTable& t = s.table;
    // "paper5" is the schema's synonym of "lateral-torsion".
    if (const std::string c = t.getChoice("coordinates", choicesOf("shafts[]", "coordinates"), "lateral-torsion");
        c != "lateral-torsion" && c != "paper5")
      throw t.makeError("coordinates",
                        "must be \"lateral-torsion\" (or its synonym \"paper5\": the paper's V W B Gamma alpha per "
                        "node): " +
                            kWhy);
    if (t.getChoice("theory", choicesOf("shafts[]", "theory"), "timoshenko") != "timoshenko")
      throw t.makeError("theory", "must be \"timoshenko\" (Eq. (5)): " + kWhy);
    requireNodes(t, "shafts[]");
    std::string section = t.has("section") ? t.getString("section") : "";
    if (t.has("sections")) {
      const toml::value& list = t.getValue().as_table().at("sections");
      if (!list.is_array() || list.as_array().empty())
        throw t.makeError("sections", "must be an array of section names");
      for (const auto& v : list.as_array())
        if (!v.is_string() || (!section.empty() && v.as_string().str != section))
          throw t.makeError("sections", "must name one section for every element (the reference's shafts are uniform)");
        else
          section = v.as_string().str;
    }
    beams.push_back(readBeam(root, t, "material", section));
    if (beams[k].section.shape != flexmech::SectionShape::SolidCircle)
      throw t.makeError("section",
                        "section '" + section + "' must be a solid circle (radius r of the paper's shaft): " + kWhy);
    if (t.has("mass"))
      out.notes.push_back(t.getPath() + ".mass = " + t.getString("mass") +
                          ": Simbody node inertia; the reference uses the consistent shaft mass");
  }
  const flexmech::Material &m0 = beams[0].material, &m1 = beams[1].material;
  const flexmech::CrossSection &s0 = beams[0].section, &s1 = beams[1].section;
  if (!same(m0.youngsModulus, m1.youngsModulus) || !same(m0.shearModulus, m1.shearModulus) ||
      !same(m0.density, m1.density) || !same(s0.outerRadius, s1.outerRadius) || !same(s0.shearFactorY, s1.shearFactorY))
    throw b.table.makeError("material", "both shafts must have the same material and section: " + kWhy);
  p.shaftE = m0.youngsModulus;
  p.shaftG = m0.shearModulus;
  p.shaftDensity = m0.density;
  p.shaftRadius = s0.outerRadius;
  p.shaftShearFactor = s0.shearFactorY;

  // Disks: the two gears, equal.
  const auto disks = root.getTableArray("disks");
  if (disks.size() != 2) throw root.makeError("disks", "needs exactly the two gears (stations 3 and 8): " + kWhy);
  bool onDriving = false;
  for (const SceneTable& d : disks) {
    const int k = find(d, "shaft");
    requireStation(d, "station", data[k], 2, "a disk (gear)");
    onDriving = onDriving || k == driving;
  }
  if (!onDriving || disks[0].getString("shaft") == disks[1].getString("shaft"))
    throw disks[1].makeError("shaft", "one disk on each shaft (the two gears): " + kWhy);
  for (const char* key : {"mass", "polar_inertia", "diametral_inertia"})
    if (!same(disks[0].getNonNegative(key), disks[1].getNonNegative(key)))
      throw disks[1].makeError(key, "must equal the other gear's (the reference has one gear data set): " + kWhy);
  p.gearMass = disks[0].getNonNegative("mass");
  p.gearIp = disks[0].getNonNegative("polar_inertia");
  p.gearId = disks[0].getNonNegative("diametral_inertia");

  // Bearings: four, equal and isotropic, at stations 1, 5, 6, 10.
  const auto defaults = root.findTable("bearing");
  const auto bearings = root.getTableArray("bearings");
  if (bearings.size() != 4)
    throw root.makeError("bearings", "needs exactly four bearings (stations 1, 5, 6 and 10; got " +
                                         std::to_string(bearings.size()) + "): " + kWhy);
  int where[2][2] = {{0, 0}, {0, 0}};
  double k0 = -1, c0 = -1;
  for (const SceneTable& t : bearings) {
    const int s = find(t, "shaft");
    const double x = t.getNumber("station");
    const int i = stationIndex(data[s].stations, x);
    if (i != 0 && i != 4)
      throw t.makeError("station",
                        "bearings must sit at the 1st and 5th station of each shaft (got " + num(x) + " m): " + kWhy);
    ++where[s == driving ? 0 : 1][i == 0 ? 0 : 1];
    auto value = [&](const std::string& key, const std::string& iso) -> std::pair<double, std::string> {
      for (const SceneTable* tab : {&t, defaults ? &*defaults : nullptr}) {
        if (!tab) continue;
        if (tab->has(key)) return {tab->getNumber(key), tab->getPath() + "." + key};
        if (!iso.empty() && tab->has(iso)) return {tab->getNumber(iso), tab->getPath() + "." + iso};
      }
      return {0.0, ""};
    };
    const auto kyy = value("kyy", "k"), kzz = value("kzz", "k"), cyy = value("cyy", "c"), czz = value("czz", "c");
    for (const char* cross : {"kyz", "kzy", "cyz", "czy"})
      if (value(cross, "").first != 0)
        throw t.makeError(cross, "cross-coupled bearings are not in the paper's Eq. (12): " + kWhy);
    if (!same(kyy.first, kzz.first)) throw t.makeError("kzz", "must equal kyy (isotropic bearings, Eq. (12)): " + kWhy);
    if (!same(cyy.first, czz.first)) throw t.makeError("czz", "must equal cyy (isotropic bearings, Eq. (12)): " + kWhy);
    if (k0 < 0) {
      k0 = kyy.first;
      c0 = cyy.first;
    } else if (!same(k0, kyy.first) || !same(c0, cyy.first)) {
      throw t.makeError("k",
                        "every bearing must have the same k and c (the reference has one bearing data set): " + kWhy);
    }
  }
  for (auto& row : where)
    for (int count : row)
      if (count != 1) throw root.makeError("bearings", "one bearing at each of stations 1, 5, 6 and 10: " + kWhy);
  p.bearingK = k0;
  p.bearingC = c0;

  // The gear pair.
  const auto pairs = root.getTableArray("gear_pairs");
  if (pairs.size() != 1) throw root.makeError("gear_pairs", "needs exactly one gear pair: " + kWhy);
  const SceneTable& g = pairs[0];
  const SceneTable g1 = g.getTable("gear1"), g2 = g.getTable("gear2");
  if (find(g1, "shaft") != driving) throw g1.makeError("shaft", "gear1 must be on the driving shaft: " + kWhy);
  if (find(g2, "shaft") != driven) throw g2.makeError("shaft", "gear2 must be on the driven shaft: " + kWhy);
  requireStation(g1, "station", a, 2, "gear1");
  requireStation(g2, "station", b, 2, "gear2");
  p.teeth1 = g1.getInteger("teeth", 1);
  p.teeth2 = g2.getInteger("teeth", 1);
  p.baseRadius1 = g1.getPositive("base_radius");
  p.baseRadius2 = g2.getPositive("base_radius");
  p.meshK = g.getPositive("mesh_stiffness");
  p.meshC = g.getNonNegative("mesh_damping", 0);
  p.pressureAngle = g.getNumber("pressure_angle_deg", 0) * kDeg;
  if (g.getNumber("centre_line_angle_deg", 0) != 0)
    throw g.makeError("centre_line_angle_deg", "must be 0 (the paper's mesh geometry, Eq. (10)): " + kWhy);
  const auto te = g.getTableArray("transmission_error");
  if (te.size() > 1) throw g.makeError("transmission_error", "at most one harmonic (e sin(N1 Omega t)): " + kWhy);
  p.transmissionError = 0;
  if (!te.empty()) {
    if (te[0].getNumber("order", 1) != 1)
      throw te[0].makeError("order", "must be 1 (the paper's e sin(N1 Omega t)): " + kWhy);
    if (te[0].getNumber("phase_deg", 0) != 0) throw te[0].makeError("phase_deg", "must be 0: " + kWhy);
    p.transmissionError = te[0].getNonNegative("amplitude");
  }

  // Drive.
  const std::string type = drive->getChoice("type", choicesOf("drive", "type"));
  if (type == "constant-torque")
    throw drive->makeError("type", "must be \"prescribed-speed\" or \"free\" (no constant-torque drive): " + kWhy);
  p.drive = type == "free" ? DriveModel::Free : DriveModel::PrescribedSpeed;
  p.speed = drive->getNumber("speed");
  p.coupled = true;
}

}  // namespace

ReferenceScene readReferenceScene(const SceneDocument& document, const ReferenceSceneOptions& options) {
  const SceneTable root = document.getRoot();
  ReferenceScene out;
  checkKeys(root, out.notes);
  if (const auto scene = root.findTable("scene")) out.name = scene->getString("name", "");
  ReferenceParameters& p = out.parameters;
  const auto m = root.findTable("mechanism");
  if (!m) throw root.makeError("mechanism", "missing: the reference is the paper's quick-return mechanism");
  const SceneTable crank = m->getTable("crank");
  const SceneTable rod = m->getTable("rod");

  // Mechanism geometry.
  p.lg = m->getPositive("pivot_distance");
  p.angleLaw = m->getChoice("geometry", choicesOf("mechanism", "geometry"), "law-of-sines") == "law-of-sines"
                   ? RodAngleLaw::ExactLawOfSines
                   : RodAngleLaw::PrintedEq28;
  if (!m->getBool("rotational_condition", true))
    throw m->makeError("rotational_condition", "must be true (Eq. (33) is part of the formulation): " + kWhy);
  if (m->has("smoothing"))
    out.notes.push_back(
        "mechanism.smoothing: the Simbody sliding joint's centreline smoothing; the reference's joint is a node");
  p.lc = crank.getPositive("length");
  p.crankMass = crank.getPositive("mass");

  // Rod.
  p.rodLength = rod.getPositive("length");
  requireNodes(rod, "mechanism.rod");
  if (rod.getBool("torsion", false))
    throw rod.makeError("torsion", "must be false (the paper's rod has no torsion): " + kWhy);
  const Beam beam = readBeam(root, rod, "material", rod.getString("section"));
  const flexmech::CrossSection& cs = beam.section;
  if (!same(cs.Iy, cs.Iz))
    throw rod.makeError("section", "the rod section needs Iy = Iz (one I in Eqs. (22)-(23)): " + kWhy);
  if (!same(cs.shearFactorY, cs.shearFactorZ))
    throw rod.makeError("section", "the rod section needs one shear factor for both planes: " + kWhy);
  p.rodE = beam.material.youngsModulus;
  p.rodG = beam.material.shearModulus;
  p.rodShearFactor = cs.shearFactorY;
  p.rodI = cs.Iy;
  p.rodSide = std::sqrt(cs.area);  // the reference's A = side^2
  p.rodRhoA = beam.material.density * cs.area;
  if (rod.has("mass"))
    out.notes.push_back("mechanism.rod.mass = " + rod.getString("mass") +
                        ": Simbody node inertia; the reference uses " +
                        (options.rodMass == RodMass::Consistent ? "the consistent mass" : "rigid half elements"));
  p.rodMass = options.rodMass;
  p.keepRdot = options.keepRdot;
  const int elements = rod.getInteger("elements", 1);
  if (elements < 2)
    throw rod.makeError("elements", "needs at least 2 (one on each side of the joint, Eq. (16)): " + kWhy);

  const bool coupled = crank.has("shaft");
  if (coupled) {
    readShaftsAndRotor(root, crank, out);
    p.initialCrankAngle = 0;  // the crank points along the node's y axis at zero spin angle
  } else {
    for (const char* key : {"shafts", "disks", "bearings", "gear_pairs", "drive"})
      if (root.has(key))
        throw root.makeError(key,
                             "the uncoupled reference (Fig. 7) has no rotor: remove it or attach the crank to a "
                             "shaft (mechanism.crank.shaft)");
    p.coupled = false;
    p.uncoupledCrankSpeed = crank.getNumber("speed");
    p.initialCrankAngle = crank.getNumber("angle_deg", 0) * kDeg;
    if (crank.has("origin")) out.notes.push_back("mechanism.crank.origin: placement only");
  }
  if (!(p.lc < p.lg)) throw crank.makeError("length", "must be shorter than the pivot distance l_g");
  if (!(p.rodLength > p.lg + p.lc)) throw rod.makeError("length", "must exceed l_g + l_c");

  // Rod split at the joint's initial position.
  const double s0 = std::sin(p.initialCrankAngle);
  const double xr1 = std::sqrt(p.lg * p.lg + p.lc * p.lc - 2 * p.lc * p.lg * s0);
  int n = options.regionA > 0 ? options.regionA : static_cast<int>(std::lround(elements * xr1 / p.rodLength));
  if (options.regionA <= 0) n = std::min(std::max(n, 1), elements - 1);
  if (n < 1 || n >= elements)
    throw rod.makeError("elements", "the split " + std::to_string(n) + " + " + std::to_string(elements - n) +
                                        " leaves a region without elements");
  p.regionA = n;
  p.regionB = elements - n;

  // Run and step.
  const SceneTable run = root.getTable("run");
  out.duration = run.getPositive("duration");
  out.outputInterval = run.getPositive("output_interval");
  const SceneTable integrator = root.getTable("integrator");
  const std::string type = integrator.getString("type", "rk-merson");
  if (type == "rk4-fixed") {
    out.step = integrator.getPositive("fixed_step");
  } else {
    out.step = options.step;
    out.notes.push_back("integrator.type = " + type +
                        ": Simbody's; the reference integrates by fixed-step RK4, h = " + num(out.step) + " s");
  }
  const double every = out.outputInterval / out.step;
  out.outputEvery = static_cast<int>(std::lround(every));
  if (out.outputEvery < 1 || std::abs(every - out.outputEvery) > 1e-6 * every)
    throw run.makeError("output_interval", "must be a whole number of RK4 steps (" + num(out.step) + " s; got " +
                                               num(out.outputInterval) + " s)");
  if (std::abs(out.duration / out.outputInterval - std::lround(out.duration / out.outputInterval)) > 1e-6)
    throw run.makeError("duration", "must be a whole number of output intervals for the reference");
  return out;
}

const std::vector<ReferenceKeyException>& getReferenceKeyExceptions() {
  using U = ReferenceKeyUse;
  static const std::string modal = "a modal reduction: the reference's bodies are the paper's finite-element models";
  static const std::string integrator = "Simbody's integrator; the reference integrates by fixed-step RK4";
  static const std::string probe = "the reference writes its own columns (the tip probes, getTipColumnNames)";
  static const std::vector<ReferenceKeyException> keys = [] {
    std::vector<ReferenceKeyException> k;
    for (const char* body : {"shafts[]", "mechanism.rod"})
      for (const char* key : {"modes", "cutoff_hz", "basis_elements", "static_corrections", "static_correction_hz"})
        k.push_back({body, key, U::Unsupported, modal});
    k.push_back({"mechanism.rod", "out_of_plane_corrections", U::Unsupported, modal});
    // Issue 17's loads are not in the paper's formulation.
    k.push_back({"", "unbalances", U::Unsupported, "the paper's formulation has no unbalance"});
    k.push_back({"", "gravity", U::Unsupported, "the paper's formulation has no gravity"});
    k.push_back({"", "drives", U::Unsupported, "the paper's formulation has one prescribed speed ([drive])"});
    k.push_back({"", "loads", U::Unsupported, "the paper's formulation has no load torque or damper"});
    k.push_back({"", "static_loads", U::Unsupported, "the paper's formulation has no static point loads"});
    k.push_back(
        {"run", "initial_deflection", U::Unsupported, "the paper's formulation starts undeformed (no static solve)"});
    for (const char* key : {"bodies", "loops", "couplings"})
      k.push_back({"", key, U::Unsupported, "the paper's formulation has no rigid bodies other than its own"});
    k.push_back({"bearings[]", "housing", U::Unsupported, "the paper's bearings act to ground"});
    // Refused where it matters, at drive.type = "constant-torque" (the drive's model).
    k.push_back({"drive", "torque", U::Noted, "used by a constant-torque drive only, which the reference has not"});
    k.push_back({"shafts[]", "origin", U::Noted, "placement only"});
    // A rotor without gravity has the same dynamics along any axis; the Simbody reader
    // refuses geared shafts along different axes and a mechanism on a turned shaft.
    k.push_back({"shafts[]", "axis", U::Noted, "orientation only (no gravity in the reference)"});
    for (const char* key : {"accuracy", "constraint_tolerance", "max_step", "order_limit", "rho_inf"})
      k.push_back({"integrator", key, U::Noted, integrator});
    k.push_back({"run", "cpu_limit", U::Noted, "the Simbody run's CPU limit; the reference runs to the end"});
    for (const char* key : {"kind", "shaft", "station", "dof", "rate", "name", "quantity", "frame", "pair", "index"})
      for (const char* key : {"kind", "shaft", "station", "dof", "rate", "name", "quantity", "frame", "pair", "body",
                              "component", "point", "index"})
        k.push_back({"probes[]", key, U::Noted, probe});
    return k;
  }();
  return keys;
}

const std::vector<std::string>& getTipColumnNames() {
  static const std::vector<std::string> names{"tip_u_m",      "tip_v_m",          "tip_w_m",
                                              "tip_beta_rad", "tip_gamma_rad",    "tip_v_pin_m",
                                              "tip_w_pin_m",  "tip_beta_pin_rad", "tip_gamma_pin_rad"};
  return names;
}

std::vector<double> calcTipColumns(const ReferenceModel& model, const Sample& s) {
  const int tip = model.tipNode(), joint = model.jointNode();
  const auto Q = [&](int node, int dof) { return s.Q[model.rodIndex(node, dof)]; };
  const double u = Q(tip, 0), v = Q(tip, 1), w = Q(tip, 2), beta = Q(tip, 3), gamma = Q(tip, 4);
  // Frame through A and the displaced pin, turned about the pin axis only (the Simbody
  // probe's definition, QuickReturnMechanism::calcTipDeflectionInPinFrame): remove the
  // in-plane rigid rotation vJ / x_r1 about A that the joint node's deflection (the
  // pin's, Eq. (31)) imposes (small angles); w and beta are unchanged.
  const double vJ = Q(joint, 1);
  const double L = model.getParameters().rodLength, xr1 = s.jointPosition;
  return {u, v, w, beta, gamma, v - vJ * L / xr1, w, beta, gamma - vJ / xr1};
}

}  // namespace flexmech_reference

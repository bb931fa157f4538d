// `flexmech static` and `flexmech response --force`: the static
// deflection with its bearing reactions (StaticAnalysis.h) and frequency
// response functions of the linearized rotor (FrequencyResponse.h).
#include "SceneAnalyses.h"  // first: Simbody's headers under flexmech's NDEBUG rule
#include "Commands.h"

#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

#include "flexmech/analyses/FrequencyResponse.h"
#include "flexmech/analyses/StaticAnalysis.h"
#include "flexmech/scene/SceneModel.h"
#include "flexmech/scene/SceneSchema.h"

namespace flexmech::cli {

namespace fs = std::filesystem;
using scene::SceneDocument;
using scene::SceneError;
using scene::SceneModel;

namespace {
constexpr double kDegPerRad = 180 / 3.14159265358979323846;
constexpr long kMaxFrequencies = 100000;

// A rotor scene: the static solve and the FRF are the rotor's (RotorModel.h).
void requireRotorScene(const SceneModel& model, const SceneDocument& doc, const std::string& command) {
  if (model.getNumShafts() == 0)
    throw SceneError(doc.getFile(), 0, "shafts", "flexmech " + command + " needs a scene with shafts");
  if (model.hasMechanism())
    throw SceneError(doc.getFile(), 0, "mechanism",
                     "flexmech " + command +
                         " works on rotor scenes; a scene with a [mechanism] is linearized at a crank angle "
                         "(flexmech modes --crank-angle)");
}

int findShaftOption(const SceneModel& model, const std::string& option, const std::string& name) {
  std::string names;
  for (int i = 0; i < model.getNumShafts(); ++i) {
    if (model.getShaft(i).getName() == name) return i;
    names += (names.empty() ? "'" : ", '") + model.getShaft(i).getName() + "'";
  }
  throw SceneError("command line", 0, option, "no shaft named '" + name + "' (shafts: " + names + ")");
}

int findNodeOption(const FlexibleShaft& s, const std::string& option, double station) {
  for (int n = 0; n < s.getNumNodes(); ++n)
    if (std::abs(s.getStation(n) - station) <= 1e-9 * (1 + std::abs(station))) return n;
  throw SceneError("command line", 0, option,
                   "station " + formatNumber(station) + " m is not a node of shaft '" + s.getName() + "'");
}

int parseDof(const std::string& option, const std::string& name) {
  for (int d = 0; d < kDofsPerNode; ++d)
    if (dofName(d) == name) return d;
  throw SceneError("command line", 0, option, "'" + name + "' is not a dof (ux, uy, uz, rx, ry, rz)");
}

// "A:B:N" frequencies [rad/s], 0 <= A < B, 2 <= N <= kMaxFrequencies.
std::vector<double> parseFrequencies(const std::string& spec) {
  double a = 0, b = 0;
  long n = 0;
  char c1 = 0, c2 = 0;
  std::istringstream in(spec);
  if (!(in >> a >> c1 >> b >> c2 >> n) || c1 != ':' || c2 != ':' || n < 2 || !(b > a) || !(a >= 0) || !in.eof() ||
      !std::isfinite(b) || n > kMaxFrequencies)
    throw SceneError("command line", 0, "--frequencies",
                     "'" + spec + "' is not A:B:N with 0 <= A < B and 2 <= N <= " + std::to_string(kMaxFrequencies) +
                         " frequencies in rad/s (e.g. 0:2000:401)");
  std::vector<double> out;
  for (long i = 0; i < n; ++i) out.push_back(a + (b - a) * i / (n - 1));
  return out;
}

struct Station {
  int shaft = 0, node = 0, dof = 0;
  std::string text;
};

// SHAFT:STATION:DOF (the force's place, --force) or --shaft/--station/--dof.
Station parseStation(const SceneModel& model, const std::string& option, const std::string& spec) {
  const size_t a = spec.find(':'), b = spec.rfind(':');
  if (a == std::string::npos || a == b)
    throw SceneError("command line", 0, option, "'" + spec + "' is not SHAFT:STATION:DOF (e.g. rotor:0.25:uy)");
  Station s;
  s.shaft = findShaftOption(model, option, spec.substr(0, a));
  s.node = findNodeOption(model.getShaft(s.shaft), option, parseOptionNumber(option, spec.substr(a + 1, b - a - 1)));
  s.dof = parseDof(option, spec.substr(b + 1));
  s.text = spec;
  return s;
}

int coordinateOf(const LinearizedRotor& lin, const SceneModel& model, const Station& s, const std::string& option) {
  const int i = lin.indexOf(s.shaft, s.node, s.dof);
  if (i < 0)
    throw SceneError("command line", 0, option,
                     "'" + s.text + "': node " + std::to_string(s.node) + " of shaft '" +
                         model.getShaft(s.shaft).getName() + "' has no free coordinate " + dofName(s.dof) +
                         " (not carried, held by the drive or a lock, or a modal shaft)");
  return i;
}

const char* unitOf(int dof) { return dof >= Rx ? "rad" : "m"; }
const char* loadUnitOf(int dof) { return dof >= Rx ? "N m" : "N"; }
}  // namespace

int staticCommand(const Common& c) {
  const SceneDocument doc = loadScene(c);
  checkOutputDirectory(c.outDir);
  const SceneModel model(doc, scene::ScenePurpose::Analysis);
  requireRotorScene(model, doc, "static");
  StaticDeflection d;
  try {
    d = calcStaticDeflection(model.getRotor());
  } catch (const std::invalid_argument& e) {
    throw SceneError(doc.getFile(), 0, "static_loads", e.what());
  }
  const LinearizedRotor& lin = d.linearization;
  makeOutputDirectory(c.outDir);
  const fs::path csvPath = fs::path(c.outDir) / "static.csv";
  std::ofstream csv(csvPath);
  csv.precision(10);
  // Physical coordinates (RotorModel.h); empty where the node has no free coordinate.
  csv << "shaft,node,station_m,ux_m,uy_m,uz_m,rx_rad,ry_rad,rz_rad\n";
  double largest = 0;
  std::string largestAt;
  for (int s = 0; s < model.getNumShafts(); ++s) {
    const FlexibleShaft& shaft = model.getShaft(s);
    for (int n = 0; n < shaft.getNumNodes(); ++n) {
      csv << shaft.getName() << ',' << n << ',' << shaft.getStation(n);
      for (int dof = 0; dof < kDofsPerNode; ++dof) {
        const int i = lin.indexOf(s, n, dof);
        csv << ',';
        if (i >= 0) csv << d.deflection(i);
      }
      csv << '\n';
      const int v = lin.indexOf(s, n, Uy), w = lin.indexOf(s, n, Uz);
      const double lateral = std::hypot(v >= 0 ? d.deflection(v) : 0.0, w >= 0 ? d.deflection(w) : 0.0);
      if (lateral > largest) {
        largest = lateral;
        largestAt = shaft.getName() + " at " + formatNumber(shaft.getStation(n)) + " m";
      }
    }
  }
  checkWritten(csv, csvPath);
  // Reactions: the force of each bearing on its shaft, -K d (Bearing.h), in the
  // bearing frame (the shaft frame's y and z).
  const fs::path bearingPath = fs::path(c.outDir) / "bearing_reactions.csv";
  std::ofstream bcsv(bearingPath);
  bcsv.precision(10);
  bcsv << "bearing,shaft,station_m,reaction_y_N,reaction_z_N,deflection_y_m,deflection_z_m\n";
  Eigen::Vector2d total = Eigen::Vector2d::Zero();
  nlohmann::json reactions = nlohmann::json::array();
  for (size_t b = 0; b < model.getBearings().size(); ++b) {
    const Bearing& bearing = model.getBearings()[b];
    const auto& site = model.getBearingSites()[b];
    const Eigen::Vector2d dv = bearing.calcDeflection(d.state);
    const Eigen::Vector2d R = -bearing.getStiffness() * dv;
    total += R;
    const FlexibleShaft& shaft = model.getShaft(site.shaft);
    bcsv << b << ',' << shaft.getName() << ',' << shaft.getStation(site.node) << ',' << R(0) << ',' << R(1) << ','
         << dv(0) << ',' << dv(1) << '\n';
    reactions.push_back(
        {{"shaft", shaft.getName()}, {"station_m", shaft.getStation(site.node)}, {"reaction_N", {R(0), R(1)}}});
  }
  checkWritten(bcsv, bearingPath);
  // The applied loads, independently of the solve: the weight of every body and the static loads.
  Eigen::Vector3d applied = Eigen::Vector3d::Zero();
  const scene::SceneTable root = doc.getRoot();
  if (const auto g = root.findTable("gravity")) {
    const std::vector<double> gv = g->getNumbers("g");
    const double mass = model.getSystem().getMatterSubsystem().calcSystemMass(d.state);
    applied += mass * Eigen::Vector3d(gv[0], gv[1], gv[2]);
  }
  for (const auto& l : model.getStaticLoads()) applied += Eigen::Vector3d(l.force_G[0], l.force_G[1], l.force_G[2]);
  // The reactions are in the shaft frame's y and z, so the lateral balance is the
  // applied load in that frame (a shaft's axis key turns it). Shafts with
  // different orientations have no common lateral plane: no balance is stated.
  const SimTK::Rotation R_GS = model.getShaft(0).getX_PS().R();
  bool commonFrame = true;
  for (int s = 1; s < model.getNumShafts(); ++s)
    commonFrame = commonFrame && (model.getShaft(s).getX_PS().R().asMat33() - R_GS.asMat33()).norm() < 1e-12;
  const SimTK::Vec3 applied_S = ~R_GS * SimTK::Vec3(applied(0), applied(1), applied(2));
  nlohmann::json record = baseRecord("static", c, doc);
  record["assumptions"] =
      "linear statics about the undeformed configuration at rest (StaticAnalysis.h): loads in the undeformed "
      "configuration, no spin";
  record["applied_load_N"] = {applied(0), applied(1), applied(2)};
  record["sum_of_bearing_reactions_N"] = {total(0), total(1)};
  if (commonFrame)
    record["lateral_balance_N"] = {applied_S[1] + total(0), applied_S[2] + total(1)};
  else
    record["lateral_balance_N"] = nullptr;
  record["bearing_reactions"] = reactions;
  record["largest_lateral_deflection_m"] = largest;
  record["largest_lateral_deflection_at"] = largestAt;
  record["equilibrium_residual"] = d.residualNorm;
  writeJson(fs::path(c.outDir) / "static_record.json", record);
  std::cout << "flexmech static: largest lateral deflection " << largest << " m (" << largestAt << "); bearing "
            << "reactions sum to (" << total(0) << ", " << total(1) << ") N in the shaft frame's y, z against "
            << (commonFrame
                    ? "applied lateral load (" + formatNumber(applied_S[1]) + ", " + formatNumber(applied_S[2]) + ") N"
                    : std::string("an applied load in no common lateral plane (shafts along different axes)"))
            << " -> " << csvPath.string() << "\n";
  return 0;
}

int frfCommand(const Common& c, const FrfOptions& o) {
  const std::vector<double> frequencies = parseFrequencies(o.frequencies);
  if (o.speed) checkSpeedOption("--speed", *o.speed);
  const SceneDocument doc = loadScene(c);
  checkOutputDirectory(c.outDir);
  const SceneModel model(doc, scene::ScenePurpose::Analysis);
  requireRotorScene(model, doc, "response --force");
  const Station input = parseStation(model, "--force", o.force);
  Station output;
  output.shaft = findShaftOption(model, "--shaft", o.shaft);
  output.node = findNodeOption(model.getShaft(output.shaft), "--station", o.station);
  output.dof = parseDof("--dof", o.dof);
  output.text = o.shaft + ":" + formatNumber(o.station) + ":" + o.dof;
  const double speed = o.speed ? *o.speed : model.getNominalSpeed();
  // ForceElements, as the unbalance response: the matrices of the elements, the
  // unbalances left out as excitations (RotorModel.h).
  const LinearizedRotor lin = model.getRotor().linearize(speed, LinearizationMethod::ForceElements);
  const int in = coordinateOf(lin, model, input, "--force"), out = coordinateOf(lin, model, output, "--shaft");
  std::vector<FrequencyResponsePoint> h;
  try {
    h = calcFrequencyResponse(lin, in, out, frequencies);
  } catch (const std::invalid_argument& e) {
    throw SceneError("command line", 0, "--frequencies", e.what());
  }
  makeOutputDirectory(c.outDir);
  const fs::path csvPath = fs::path(c.outDir) / "frf.csv";
  std::ofstream csv(csvPath);
  csv.precision(10);
  csv << "frequency_rad_s,frequency_hz,amplitude,phase_deg,real,imag\n";
  size_t peak = 0;
  for (size_t k = 0; k < h.size(); ++k) {
    csv << h[k].frequency << ',' << h[k].frequency / (2 * M_PI) << ',' << std::abs(h[k].H) << ','
        << std::arg(h[k].H) * kDegPerRad << ',' << h[k].H.real() << ',' << h[k].H.imag() << '\n';
    if (std::abs(h[k].H) > std::abs(h[peak].H)) peak = k;
  }
  checkWritten(csv, csvPath);
  nlohmann::json record = baseRecord("response", c, doc);
  record["kind"] = "frequency-response";
  record["frequencies"] = o.frequencies;
  record["speed_rad_s"] = speed;
  record["input"] = {{"shaft", model.getShaft(input.shaft).getName()},
                     {"station_m", model.getShaft(input.shaft).getStation(input.node)},
                     {"dof", dofName(input.dof)},
                     {"unit", loadUnitOf(input.dof)}};
  record["output"] = {
      {"shaft", o.shaft}, {"station_m", o.station}, {"dof", dofName(output.dof)}, {"unit", unitOf(output.dof)}};
  record["amplitude_unit"] = std::string(unitOf(output.dof)) + (input.dof >= Rx ? "/(N m)" : "/N");
  record["phase"] = "of the output relative to the force (negative: lags), FrequencyResponse.h";
  record["linearization"] = "force-elements";
  record["peak"] = {{"frequency_rad_s", h[peak].frequency}, {"amplitude", std::abs(h[peak].H)}};
  writeJson(fs::path(c.outDir) / "frf_record.json", record);
  std::cout << "flexmech response: " << h.size() << " frequencies at " << speed << " rad/s -> " << csvPath.string()
            << "; largest |H| " << std::abs(h[peak].H) << " " << record["amplitude_unit"].get<std::string>() << " at "
            << h[peak].frequency << " rad/s\n";
  return 0;
}

}  // namespace flexmech::cli

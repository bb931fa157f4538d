// The flexmech command's run, modes and campbell subcommands.
#include "Commands.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <sstream>

#include "flexmech/Version.h"
#include "Visualize.h"
#include "flexmech/run/VtkSeriesWriter.h"
#include "flexmech/scene/SceneModel.h"
#include "flexmech/simbody/Campbell.h"

namespace flexmech::cli {

namespace fs = std::filesystem;
using scene::SceneDocument;
using scene::SceneError;
using scene::SceneModel;


// A scene file, or the resolved scene inside an earlier run's record.json.
SceneDocument loadScene(const Common& c) {
  SceneDocument doc = [&] {
    if (fs::path(c.scene).extension() != ".json") return SceneDocument::load(c.scene);
    std::ifstream in(c.scene);
    if (!in) throw SceneError(c.scene, 0, "", "cannot open the record");
    nlohmann::json record;
    try {
      in >> record;
    } catch (const std::exception& e) {
      throw SceneError(c.scene, 0, "", std::string("not a JSON record: ") + e.what());
    }
    if (!record.contains("resolved_scene") || !record["resolved_scene"].is_string())
      throw SceneError(c.scene, 0, "resolved_scene", "missing: not a flexmech run record");
    return SceneDocument::parse(record["resolved_scene"].get<std::string>(), c.scene + "#resolved_scene");
  }();
  for (const std::string& o : c.overrides) doc.applyOverride(o);
  return doc;
}

namespace {
std::string simbodyVersion() {
  int major = 0, minor = 0, build = 0;
  SimTK_version_simbody(&major, &minor, &build);
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(build);
}

}  // namespace

nlohmann::json baseRecord(const std::string& command, const Common& c, const SceneDocument& doc) {
  return {{"command", command},
          {"scene_file", c.scene},
          {"overrides", doc.getOverrides()},
          {"resolved_scene", doc.toToml()},
          {"flexmech_version", FLEXMECH_VERSION_STRING},
          {"simbody_version", simbodyVersion()}};
}

void writeJson(const fs::path& path, const nlohmann::json& j) {
  std::ofstream out(path);
  out << j.dump(2) << '\n';
}

int runCommand(const Common& c) {
  const SceneDocument doc = loadScene(c);
  const RunResult r = runScene(c, doc, c.outDir);
  const fs::path csvPath = fs::path(c.outDir) / "run.csv";
  if (!r.completed) {
    std::cerr << "flexmech run: " << r.failure << "\n  " << r.rowsWritten << " rows kept in " << csvPath.string()
              << "; record marked failed\n";
    return kExitRunFailed;
  }
  std::cout << "flexmech run: " << r.rowsWritten << " rows, " << r.statistics.stepsTaken << " steps, " << r.cpuSeconds
            << " s CPU -> " << csvPath.string() << "\n";
  return 0;
}

RunResult runScene(const Common& c, const SceneDocument& doc, const std::string& outDir) {
  const SceneModel model(doc);
  // The visualizer first: if it cannot be shown, nothing is run or written.
  std::unique_ptr<RunVisualizer> viz;
  if (c.visualize) viz = std::make_unique<RunVisualizer>(model.getSystem(), model.getPolylines(), c.magnification);
  fs::create_directories(outDir);
  const fs::path csvPath = fs::path(outDir) / "run.csv";
  std::ofstream csv(csvPath);
  std::unique_ptr<VtkSeriesWriter> vtk;
  if (c.vtk) {
    vtk = std::make_unique<VtkSeriesWriter>((fs::path(outDir) / "vtk").string());
    for (auto& line : model.getPolylines()) vtk->addPolyline(std::move(line));
  }
  std::function<void(const SimTK::State&)> observer;
  if (vtk || viz)
    observer = [&vtk, &viz](const SimTK::State& s) {
      if (vtk) vtk->writeFrame(s);
      if (viz) viz->report(s);
    };
  const RunResult r = runSimulation(model.getSystem(), model.getInitialState(), model.getProbes(),
                                                        model.getRunSettings(), csv, observer);
  if (vtk) vtk->writeIndex();
  nlohmann::json record = baseRecord("run", c, doc);
  if (viz)
    record["visualizer"] = {{"frames_shown", viz->getNumFramesShown()},
                            {"window_lost", viz->isLost()},
                            {"magnification", c.magnification},
                            {"program", viz->getExecutable().directory + viz->getExecutable().name}};
  const auto& s = r.statistics;
  const auto& integ = model.getRunSettings().integrator;
  record["status"] = r.completed ? "completed" : "failed";
  record["failure"] = r.failure;
  record["end_time_s"] = r.endTime;
  record["rows"] = r.rowsWritten;
  record["integrator"] = {{"type", integ.type},
                          {"accuracy", integ.accuracy},
                          {"constraint_tolerance", integ.constraintTolerance},
                          {"fixed_step_s", integ.fixedStep},
                          {"steps_attempted", s.stepsAttempted},
                          {"steps_taken", s.stepsTaken},
                          {"error_test_failures", s.errorTestFailures},
                          {"convergence_test_failures", s.convergenceTestFailures},
                          {"realizations", s.realizations},
                          {"q_projections", s.qProjections},
                          {"u_projections", s.uProjections},
                          {"projection_failures", s.projectionFailures}};
  record["cpu_time_s"] = r.cpuSeconds;
  record["wall_time_s"] = r.wallSeconds;
  record["csv"] = csvPath.string();
  writeJson(fs::path(outDir) / "record.json", record);
  return r;
}

int modesCommand(const Common& c, double speed, int count, double crankAngleDeg) {
  const SceneDocument doc = loadScene(c);
  const SceneModel model(doc);
  const bool mechanism = model.hasMechanism();
  if (!mechanism && !std::isnan(crankAngleDeg))
    throw SceneError(c.scene, 0, "--crank-angle", "the scene has no [mechanism]: no crank to place");
  // A mechanism: the coupled (or uncoupled) modes at the crank angle (CoupledModes.h);
  // the speed is the rotor's reference speed, or the crank's for an uncoupled scene.
  const double crankAngle = std::isnan(crankAngleDeg) ? 0.0 : crankAngleDeg * M_PI / 180;
  const double nominal = mechanism && model.getMechanism().getCrank().isDriven()
                             ? model.getMechanism().getOptions().crankSpeed
                             : model.getNominalSpeed();
  const double omega = std::isnan(speed) ? nominal : speed;
  std::vector<CoupledMode> modes;
  if (mechanism) {
    modes = model.getMechanismModes().calcModes(crankAngle, omega);
  } else {
    for (const ComplexMode& m : model.getRotor().calcModes(omega)) {
      CoupledMode cm;
      static_cast<ComplexMode&>(cm) = m;
      modes.push_back(cm);
    }
  }
  fs::create_directories(c.outDir);
  std::ofstream csv(fs::path(c.outDir) / "modes.csv");
  csv.precision(10);
  csv << "mode,damped_frequency_rad_s,damped_frequency_hz,damping_ratio,whirl"
      << (mechanism ? ",location,rod_energy_share" : "") << "\n";
  if (mechanism)
    std::printf("modes at %.6g rad/s, crank angle %.6g deg\n  #   frequency [Hz]   damping ratio   whirl     "
                "location  rod energy\n",
                omega, crankAngle * 180 / M_PI);
  else
    std::printf("modes at %.6g rad/s\n  #   frequency [Hz]   damping ratio   whirl\n", omega);
  for (int k = 0; k < count && k < static_cast<int>(modes.size()); ++k) {
    const auto& m = modes[k];
    csv << k + 1 << ',' << m.dampedFrequency << ',' << m.dampedFrequency / (2 * M_PI) << ',' << m.dampingRatio << ','
        << toString(m.whirl);
    if (mechanism) csv << ',' << toString(m.location) << ',' << m.rodEnergyShare;
    csv << '\n';
    std::printf("%3d %16.4f %15.5f   %-9s", k + 1, m.dampedFrequency / (2 * M_PI), m.dampingRatio, toString(m.whirl));
    if (mechanism) std::printf(" %-8s  %10.4f", toString(m.location), m.rodEnergyShare);
    std::printf("\n");
  }
  nlohmann::json record = baseRecord("modes", c, doc);
  record["speed_rad_s"] = omega;
  if (mechanism) {
    const ConstrainedLinearizationOptions& o = model.getMechanismModes().getLinearizationOptions();
    record["crank_angle_deg"] = std::isnan(crankAngleDeg) ? 0.0 : crankAngleDeg;
    record["linearization"] = {{"q_step", o.qStep},
                               {"relative_u_step", o.relativeUStep},
                               {"operating_loads", o.operatingLoads},
                               {"assumptions", "undeformed configuration at the crank angle with nominal spin; "
                                               "time-varying geometry frozen (CoupledModes.h)"}};
  }
  writeJson(fs::path(c.outDir) / "modes_record.json", record);
  return 0;
}

namespace {
std::vector<double> parseSpeeds(const std::string& spec) {
  double a = 0, b = 0;
  long n = 0;
  char c1 = 0, c2 = 0;
  std::istringstream in(spec);
  if (!(in >> a >> c1 >> b >> c2 >> n) || c1 != ':' || c2 != ':' || n < 2 || !(b > a) || !in.eof())
    throw SceneError("command line", 0, "--speeds",
                     "'" + spec + "' is not A:B:N with A < B and N >= 2 speeds (e.g. 0:2000:41)");
  std::vector<double> speeds;
  for (long i = 0; i < n; ++i) speeds.push_back(a + (b - a) * i / (n - 1));
  return speeds;
}

}  // namespace

int campbellCommand(const Common& c, const std::string& spec, int count, const std::string& ordersSpec) {
  const std::vector<double> speeds = parseSpeeds(spec);
  std::vector<double> orders;
  std::istringstream os(ordersSpec);
  for (std::string item; std::getline(os, item, ',');) orders.push_back(std::stod(item));
  const SceneDocument doc = loadScene(c);
  const SceneModel model(doc);
  const auto diagram = calcCampbellDiagram(
      [&](double w) { return model.getRotor().calcModes(w); }, speeds, count);
  fs::create_directories(c.outDir);
  std::ofstream csv(fs::path(c.outDir) / "campbell.csv");
  csv.precision(10);
  csv << "speed_rad_s,mode,damped_frequency_rad_s,damping_ratio,whirl\n";
  for (size_t i = 0; i < speeds.size(); ++i)
    for (int k = 0; k < diagram.getNumModes(); ++k)
      csv << speeds[i] << ',' << k + 1 << ',' << diagram.frequencies(i, k) << ',' << diagram.dampingRatios(i, k) << ','
          << toString(diagram.whirl[i][k]) << '\n';
  std::ofstream crit(fs::path(c.outDir) / "critical_speeds.csv");
  crit << "order,mode,speed_rad_s,frequency_rad_s,whirl\n";
  for (const auto& cs : findCriticalSpeeds(diagram, orders))
    crit << cs.order << ',' << cs.mode + 1 << ',' << cs.speed << ',' << cs.frequency << ','
         << toString(cs.whirl) << '\n';
  nlohmann::json record = baseRecord("campbell", c, doc);
  record["speeds"] = spec;
  record["orders"] = orders;
  writeJson(fs::path(c.outDir) / "campbell_record.json", record);
  std::cout << "flexmech campbell: " << speeds.size() << " speeds x " << diagram.getNumModes() << " modes -> "
            << (fs::path(c.outDir) / "campbell.csv").string() << "\n";
  return 0;
}

}  // namespace flexmech::cli

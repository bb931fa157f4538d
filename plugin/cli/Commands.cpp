// The flexmech command's run, modes and campbell subcommands.
#include "SceneAnalyses.h"  // first: Simbody's headers under flexmech's NDEBUG rule
#include "Commands.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <sstream>

#include "flexmech/Version.h"
#include "Visualize.h"
#include "flexmech/run/VtkSeriesWriter.h"
#include "flexmech/scene/SceneModel.h"
#include "flexmech/scene/SceneSchema.h"
#include "flexmech/analyses/Campbell.h"
#include "flexmech/analyses/StabilityMap.h"

namespace flexmech::cli {

namespace fs = std::filesystem;
using scene::SceneDocument;
using scene::SceneError;
using scene::SceneModel;

namespace {
volatile std::sig_atomic_t gInterruptSignal = 0;

// Only sets the flag (async-signal-safe); the runner looks at it between output
// intervals. The default action comes back, so a second signal ends at once.
extern "C" void onInterrupt(int signal) {
  gInterruptSignal = signal;
  std::signal(signal, SIG_DFL);
}
}  // namespace

std::string formatNumber(double v) {
  std::ostringstream out;
  out.precision(6);
  out << v;
  return out.str();
}

void checkWritten(std::ofstream& out, const fs::path& path) {
  out.flush();
  if (!out) throw OutputError("cannot write " + path.string() + ": " + std::strerror(errno));
}

const volatile std::sig_atomic_t* getInterruptFlag() { return &gInterruptSignal; }
int getInterruptSignal() { return gInterruptSignal; }
void setInterruptSignal(int signal) { gInterruptSignal = signal; }

// A signal the parent set to be ignored (nohup, a background job of a script)
// stays ignored, as POSIX shells expect.
void installInterruptHandlers() {
  for (const int signal : {SIGINT, SIGTERM}) {
    struct sigaction old {};
    if (sigaction(signal, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    std::signal(signal, onInterrupt);
  }
}

double parseOptionNumber(const std::string& option, const std::string& text) {
  size_t used = 0;
  double x = 0;
  try {
    x = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  while (used < text.size() && std::isspace(static_cast<unsigned char>(text[used]))) ++used;
  if (text.empty() || used != text.size() || !std::isfinite(x))
    throw SceneError("command line", 0, option, "'" + text + "' is not a finite number");
  return x;
}

// Permissions alone do not say (root passes every access() test, /proc and /sys
// refuse anyway): the directory is made and a file created in it, then both are
// removed again, so a refused command leaves nothing behind.
void checkOutputDirectory(const std::string& outDir) {
  auto refuse = [&](const std::string& why) {
    throw SceneError("command line", 0, "--out", "'" + outDir + "' " + why);
  };
  if (outDir.empty()) refuse("is empty: give a directory to write into");
  std::error_code ec;
  const fs::path p = fs::absolute(outDir, ec);
  if (ec) refuse("cannot be resolved: " + ec.message());
  if (fs::exists(p, ec) && !fs::is_directory(p, ec)) refuse("is an existing file, not a directory");
  fs::path existing = p;  // the nearest existing ancestor: made directories are removed up to it
  while (!fs::exists(existing, ec) && existing != existing.root_path()) existing = existing.parent_path();
  if (!fs::is_directory(existing, ec)) refuse("cannot be made: '" + existing.string() + "' is a file, not a directory");
  fs::create_directories(p, ec);
  if (ec) refuse("cannot be made: " + ec.message());
  std::string probe = (p / ".flexmech-write-test-XXXXXX").string();
  const int fd = mkstemp(probe.data());
  const std::string why = fd < 0 ? std::strerror(errno) : "";
  if (fd >= 0) {
    close(fd);
    fs::remove(probe, ec);
  }
  for (fs::path made = p; made != existing && made.has_parent_path(); made = made.parent_path()) fs::remove(made, ec);
  if (fd < 0) refuse("is not a place this user can write into: " + why);
}

void makeOutputDirectory(const std::string& outDir) {
  std::error_code ec;
  fs::create_directories(outDir, ec);
  if (ec) throw OutputError("cannot make the output directory '" + outDir + "': " + ec.message());
}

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
  if (out) out << j.dump(2) << '\n';
  if (out) out.flush();
  if (!out) throw OutputError("cannot write " + path.string() + ": " + std::strerror(errno));
}

int keysCommand(const std::string& outFile) {
  const std::string text = scene::getSceneSchema().toMarkdown();
  if (outFile.empty()) {
    std::cout << text;
    return std::cout ? 0 : kExitRunFailed;
  }
  std::ofstream out(outFile);
  if (out) out << text;
  if (out) out.flush();
  if (!out) throw OutputError("cannot write " + outFile + ": " + std::strerror(errno));
  return 0;
}

int runCommand(const Common& c) {
  const SceneDocument doc = loadScene(c);
  checkOutputDirectory(c.outDir);
  const RunResult r = runScene(c, doc, c.outDir);
  const fs::path csvPath = fs::path(c.outDir) / "run.csv";
  if (r.interrupted) {
    std::cerr << "flexmech run: " << r.failure << "\n  " << r.rowsWritten << " rows kept in " << csvPath.string()
              << "; record marked interrupted\n";
    return kExitRunFailed;
  }
  if (!r.completed) {
    std::cerr << "flexmech run: " << r.failure << "\n  " << r.rowsWritten << " rows kept in " << csvPath.string()
              << "; record marked failed\n";
    return kExitRunFailed;
  }
  std::cout << "flexmech run: " << r.rowsWritten << " rows, " << r.statistics.stepsTaken << " steps, " << r.cpuSeconds
            << " s CPU -> " << csvPath.string() << "\n";
  return 0;
}

namespace {
// The record of a run (record.json, or the Python module's run().record): the
// same fields whichever way the rows were written. csvPath "" for a run into a stream.
nlohmann::json runRecord(const Common& c, const SceneDocument& doc, const SceneModel& model, const RunResult& r,
                         const std::string& csvPath) {
  nlohmann::json record = baseRecord("run", c, doc);
  const auto& s = r.statistics;
  const auto& integ = model.getRunSettings().integrator;
  record["status"] = r.completed ? "completed" : r.interrupted ? "interrupted" : "failed";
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
                          {"projection_failures", s.projectionFailures},
                          {"newton_iterations", s.newtonIterations},
                          {"jacobian_evaluations", s.jacobianEvaluations}};
  if (integ.isGeneralizedAlpha()) record["integrator"]["rho_inf"] = integ.rhoInf;
  // Every row's time ends a step, so a fixed step beyond the output interval is
  // cut to it: the record says which step was used, not only which was asked for.
  if (integ.fixedStep > 0) {
    // rk4-fixed and generalized-alpha split each interval into equal steps (SimulationRunner); Simbody's
    // integrators step by fixed_step and shorten the one that meets an output time.
    const double interval = model.getRunSettings().outputInterval;
    const double used = integ.isSteppedByRunner()
                            ? interval / std::max(1.0, std::ceil(interval / integ.fixedStep - 1e-9))
                            : std::min(integ.fixedStep, interval);
    record["integrator"]["fixed_step_used_s"] = used;
    if (integ.fixedStep > interval)
      std::cerr << "flexmech run: note: integrator.fixed_step " << integ.fixedStep << " s exceeds run.output_interval "
                << used << " s; every output time ends a step, so the step used is " << used << " s\n";
  }
  record["cpu_time_s"] = r.cpuSeconds;
  record["wall_time_s"] = r.wallSeconds;
  record["csv"] = csvPath.empty() ? nlohmann::json(nullptr) : nlohmann::json(csvPath);
  return record;
}

// The scene's run settings with the caller's interrupt flag (the CLI's signal flag by default).
RunSettings hookedSettings(const SceneModel& model, const RunHooks& hooks) {
  RunSettings settings = model.getRunSettings();
  settings.interrupt = hooks.interrupt ? hooks.interrupt : getInterruptFlag();
  settings.showProgress = settings.showProgress && hooks.showProgress;
  return settings;
}
}  // namespace

RunResult runScene(const Common& c, const SceneDocument& doc, const std::string& outDir) {
  return runScene(c, doc, outDir, RunHooks{});
}

RunResult runSceneToStream(const Common& c, const SceneDocument& doc, std::ostream& csv, const RunHooks& hooks,
                           nlohmann::json& record) {
  const SceneModel model(doc);
  const RunResult r = runSimulation(model.getSystem(), model.getInitialState(), model.getProbes(),
                                    hookedSettings(model, hooks), csv, hooks.observer);
  record = runRecord(c, doc, model, r, "");
  return r;
}

RunResult runScene(const Common& c, const SceneDocument& doc, const std::string& outDir, const RunHooks& hooks) {
  const SceneModel model(doc);
  // The visualizer first: if it cannot be shown, nothing is run or written.
  std::unique_ptr<RunVisualizer> viz;
  if (c.visualize) viz = std::make_unique<RunVisualizer>(model.getSystem(), model.getPolylines(), c.magnification);
  makeOutputDirectory(outDir);
  const fs::path csvPath = fs::path(outDir) / "run.csv";
  std::ofstream csv(csvPath);
  // Nothing is run into a file that cannot be opened (a folder in its place);
  // the record still says why.
  const std::string cannotOpen = csv ? "" : "cannot write " + csvPath.string() + ": " + std::strerror(errno);
  std::unique_ptr<VtkSeriesWriter> vtk;
  if (c.vtk) {
    vtk = std::make_unique<VtkSeriesWriter>((fs::path(outDir) / "vtk").string());
    for (auto& line : model.getPolylines()) vtk->addPolyline(std::move(line));
  }
  std::function<void(const SimTK::State&)> observer;
  if (vtk || viz || hooks.observer)
    observer = [&vtk, &viz, &hooks](const SimTK::State& s) {
      if (vtk) vtk->writeFrame(s);
      if (viz) viz->report(s);
      if (hooks.observer) hooks.observer(s);
    };
  const RunSettings settings = hookedSettings(model, hooks);
  RunResult r;
  if (cannotOpen.empty()) {
    r = runSimulation(model.getSystem(), model.getInitialState(), model.getProbes(), settings, csv, observer);
    csv.flush();
    if (!csv) {  // the runner stops at the first row that fails; name the file here
      r.completed = false;
      r.interrupted = false;
      r.failure = "cannot write " + csvPath.string() + ": " + std::strerror(errno) + " (" + r.failure + ")";
    }
  } else {
    r.failure = cannotOpen;
  }
  if (vtk) {
    try {  // a frame that failed already ended the run (the runner names the file)
      vtk->writeIndex();
    } catch (const std::exception& e) {
      r.completed = false;
      if (r.failure.empty()) r.failure = e.what();
    }
  }
  nlohmann::json record = runRecord(c, doc, model, r, csvPath.string());
  if (viz)
    record["visualizer"] = {{"frames_shown", viz->getNumFramesShown()},
                            {"window_lost", viz->isLost()},
                            {"magnification", c.magnification},
                            {"program", viz->getExecutable().directory + viz->getExecutable().name}};
  writeJson(fs::path(outDir) / "record.json", record);
  return r;
}

// The options of modes and campbell: finite and within the scene format's limits.
void checkSpeedOption(const std::string& option, double w) {
  if (!std::isfinite(w) || std::abs(w) > scene::kMaxSpeed)
    throw SceneError(
        "command line", 0, option,
        "must be a finite speed within +-" + formatNumber(scene::kMaxSpeed) + " rad/s (got " + formatNumber(w) + ")");
}

namespace {
// What a mode moves most, by kinetic energy (diagonal mass weights) per kind of
// coordinate: "torsional" (spin), "axial", "lateral" (deflections and tilts) or
// "other" (coordinates of no shaft). A torsional mode's whirl label means nothing.
std::string modeType(const LinearizedRotor& lin, const ComplexMode& m) {
  double lateral = 0, torsional = 0, axial = 0, other = 0;
  for (int i = 0; i < static_cast<int>(lin.coordinates.size()) && i < m.shape.size(); ++i) {
    const double e = lin.M(i, i) * std::norm(m.shape(i));
    const int dof = lin.coordinates[i].dof;
    (dof < 0 ? other : dof == Rx ? torsional : dof == Ux ? axial : lateral) += e;
  }
  const double most = std::max({lateral, torsional, axial, other});
  return most == torsional ? "torsional" : most == axial ? "axial" : most == lateral ? "lateral" : "other";
}

// Whirl describes lateral motion: a torsional or axial mode has none.
const char* whirlOf(Whirl whirl, const std::string& type) { return type == "lateral" ? toString(whirl) : "none"; }

}  // namespace

// modes and campbell at a speed of their own: a 'lateral' shaft cannot spin
// (SceneModel refuses it at the scene's speed for the same reason).
void checkShaftsCanSpin(const SceneModel& model, double omega, const std::string& option) {
  if (omega == 0 || model.getNumShafts() == 0 || model.hasMechanism()) return;
  for (int i = 0; i < model.getNumShafts(); ++i)
    if (model.getShaft(i).getDescription().coordinates == NodeCoordinates::LateralOnly &&
        model.getRotor().getSpeedRatio(i) != 0)
      throw SceneError("command line", 0, option,
                       "shaft '" + model.getShaft(i).getName() +
                           "' has coordinates 'lateral' (no spin): its modes at " + formatNumber(omega) +
                           " rad/s would lack the gyroscopic "
                           "terms; use 'lateral-torsion' or 'full6', or speed 0");
}

void checkModesOptions(std::optional<double> speed, std::optional<double> crankAngleDeg) {
  if (speed) checkSpeedOption("--speed", *speed);
  if (crankAngleDeg && !(std::abs(*crankAngleDeg) <= 3600))
    throw SceneError("command line", 0, "--crank-angle",
                     "must be a finite angle within +-3600 degrees (got " + formatNumber(*crankAngleDeg) + ")");
}

SceneModes calcSceneModes(const Common& c, const SceneModel& model, std::optional<double> speed,
                          std::optional<double> crankAngleDeg) {
  checkModesOptions(speed, crankAngleDeg);
  SceneModes out;
  out.mechanism = model.hasMechanism();
  if (!out.mechanism && crankAngleDeg)
    throw SceneError(c.scene, 0, "--crank-angle", "the scene has no [mechanism]: no crank to place");
  // A mechanism: the coupled (or uncoupled) modes at the crank angle (CoupledModes.h);
  // the speed is the rotor's reference speed, or the crank's for an uncoupled scene.
  out.crankAngleDeg = crankAngleDeg ? *crankAngleDeg : 0.0;
  const double crankAngle = out.crankAngleDeg * M_PI / 180;
  const double nominal = out.mechanism && model.getMechanism().getCrank().isDriven()
                             ? model.getMechanism().getOptions().crankSpeed
                             : model.getNominalSpeed();
  out.speed = speed ? *speed : nominal;
  checkShaftsCanSpin(model, out.speed, "--speed");
  if (out.mechanism) {
    out.modes = model.getMechanismModes().calcModes(crankAngle, out.speed);
    for (const CoupledMode& m : out.modes) out.whirl.push_back(toString(m.whirl));
  } else {  // as RotorModel::calcModes, with each mode's type
    const LinearizedRotor lin = model.getRotor().linearize(out.speed);
    out.coordinates = lin.coordinates;
    for (const ComplexMode& m : calcRotorModes(lin)) {
      CoupledMode cm;
      static_cast<ComplexMode&>(cm) = m;
      out.modes.push_back(cm);
      out.types.push_back(modeType(lin, m));
      out.whirl.push_back(whirlOf(m.whirl, out.types.back()));
    }
  }
  return out;
}

void writeModes(const Common& c, const SceneDocument& doc, const SceneModel& model, const SceneModes& r, int count,
                bool print) {
  const bool mechanism = r.mechanism;
  makeOutputDirectory(c.outDir);
  const fs::path csvPath = fs::path(c.outDir) / "modes.csv";
  std::ofstream csv(csvPath);
  csv.precision(10);
  // log_decrement before the last columns, which earlier readers take from the end.
  csv << "mode,damped_frequency_rad_s,damped_frequency_hz,damping_ratio,whirl,log_decrement"
      << (mechanism ? ",location,rod_energy_share" : ",type") << "\n";
  if (print) {
    if (mechanism)
      std::printf(
          "modes at %.6g rad/s, crank angle %.6g deg\n  #   frequency [Hz]   damping ratio   log dec    whirl     "
          "location  rod energy\n",
          r.speed, r.crankAngleDeg);
    else
      std::printf("modes at %.6g rad/s\n  #   frequency [Hz]   damping ratio   log dec    whirl     type\n", r.speed);
  }
  for (int k = 0; k < count && k < static_cast<int>(r.modes.size()); ++k) {
    const auto& m = r.modes[k];
    const char* whirl = r.whirl[k].c_str();
    // The logarithmic decrement (StabilityMap.h): negative for a growing mode.
    const double logDec = calcLogDecrement(m.dampingRatio);
    csv << k + 1 << ',' << m.dampedFrequency << ',' << m.dampedFrequency / (2 * M_PI) << ',' << m.dampingRatio << ','
        << whirl << ',' << logDec;
    if (mechanism)
      csv << ',' << toString(m.location) << ',' << m.rodEnergyShare;
    else
      csv << ',' << r.types[k];
    csv << '\n';
    if (!print) continue;
    std::printf("%3d %16.4f %15.5f %9.4f   %-9s", k + 1, m.dampedFrequency / (2 * M_PI), m.dampingRatio, logDec, whirl);
    if (mechanism)
      std::printf(" %-8s  %10.4f", toString(m.location), m.rodEnergyShare);
    else
      std::printf(" %s", r.types[k].c_str());
    std::printf("\n");
  }
  checkWritten(csv, csvPath);
  // Rotor scenes: each mode's shape on the shafts' node coordinates (complex, the
  // largest entry 1; V = Re(shape e^{i omega t}) per node), for the mode-shape and
  // orbit plots (flexmech_plot.py mode-shape).
  if (!mechanism) {
    const fs::path shapePath = fs::path(c.outDir) / "mode_shapes.csv";
    std::ofstream shapes(shapePath);
    shapes.precision(10);
    shapes << "mode,shaft,node,station_m,dof,real,imag\n";
    for (int k = 0; k < count && k < static_cast<int>(r.modes.size()); ++k)
      for (size_t i = 0; i < r.coordinates.size() && static_cast<Eigen::Index>(i) < r.modes[k].shape.size(); ++i) {
        const RotorCoordinate& rc = r.coordinates[i];
        if (rc.shaft < 0 || rc.node < 0) continue;  // modal carriers and user coordinates: no station
        const FlexibleShaft& shaft = model.getShaft(rc.shaft);
        const std::complex<double> x = r.modes[k].shape(static_cast<Eigen::Index>(i));
        shapes << k + 1 << ',' << shaft.getName() << ',' << rc.node << ',' << shaft.getStation(rc.node) << ','
               << dofName(rc.dof) << ',' << x.real() << ',' << x.imag() << '\n';
      }
    checkWritten(shapes, shapePath);
  }
  nlohmann::json record = baseRecord("modes", c, doc);
  record["speed_rad_s"] = r.speed;
  if (mechanism) {
    const ConstrainedLinearizationOptions& o = model.getMechanismModes().getLinearizationOptions();
    record["crank_angle_deg"] = r.crankAngleDeg;
    record["linearization"] = {{"q_step", o.qStep},
                               {"relative_u_step", o.relativeUStep},
                               {"operating_loads", o.operatingLoads},
                               {"assumptions",
                                "undeformed configuration at the crank angle with nominal spin; "
                                "time-varying geometry frozen (CoupledModes.h)"}};
  }
  writeJson(fs::path(c.outDir) / "modes_record.json", record);
}

int modesCommand(const Common& c, std::optional<double> speed, int count, std::optional<double> crankAngleDeg) {
  checkModesOptions(speed, crankAngleDeg);
  const SceneDocument doc = loadScene(c);
  checkOutputDirectory(c.outDir);
  const SceneModel model(doc, scene::ScenePurpose::Analysis);
  const SceneModes modes = calcSceneModes(c, model, speed, crankAngleDeg);
  writeModes(c, doc, model, modes, count, true);
  return 0;
}

namespace {
// Each speed is one eigenvalue problem: beyond this a diagram takes hours.
constexpr long kMaxCampbellSpeeds = 10000;

std::vector<double> parseSpeeds(const std::string& spec) {
  double a = 0, b = 0;
  long n = 0;
  char c1 = 0, c2 = 0;
  std::istringstream in(spec);
  if (!(in >> a >> c1 >> b >> c2 >> n) || c1 != ':' || c2 != ':' || n < 2 || !(b > a) || !in.eof())
    throw SceneError("command line", 0, "--speeds",
                     "'" + spec + "' is not A:B:N with A < B and N >= 2 speeds (e.g. 0:2000:41)");
  if (n > kMaxCampbellSpeeds)
    throw SceneError(
        "command line", 0, "--speeds",
        "'" + spec + "': at most " + std::to_string(kMaxCampbellSpeeds) + " speeds (got " + std::to_string(n) + ")");
  checkSpeedOption("--speeds", a);
  checkSpeedOption("--speeds", b);
  std::vector<double> speeds;
  for (long i = 0; i < n; ++i) speeds.push_back(a + (b - a) * i / (n - 1));
  return speeds;
}

// --orders 1,28: each a positive excitation order (findCriticalSpeeds' rule).
std::vector<double> parseOrders(const std::string& spec) {
  std::vector<double> orders;
  std::istringstream in(spec);
  for (std::string item; std::getline(in, item, ',');) {
    const double order = parseOptionNumber("--orders", item);
    if (!(order > 0) || order > scene::kMaxHarmonicOrder)
      throw SceneError("command line", 0, "--orders",
                       "each order must be positive and at most " + formatNumber(scene::kMaxHarmonicOrder) + " (got '" +
                           item + "')");
    orders.push_back(order);
  }
  if (orders.empty() || spec.back() == ',')
    throw SceneError("command line", 0, "--orders", "'" + spec + "' is not a list of orders such as 1,28");
  return orders;
}

// The grid speed nearest to `speed`.
size_t nearestSpeed(const std::vector<double>& speeds, double speed) {
  size_t best = 0;
  for (size_t j = 1; j < speeds.size(); ++j)
    if (std::abs(speeds[j] - speed) < std::abs(speeds[best] - speed)) best = j;
  return best;
}

}  // namespace

SceneCampbell calcSceneCampbell(const SceneModel& model, const std::vector<double>& speeds, int count,
                                const std::vector<double>& orders, double maxDampingRatio) {
  if (!(maxDampingRatio >= 0 && maxDampingRatio <= 1))
    throw SceneError("command line", 0, "--max-damping-ratio",
                     "must lie in [0, 1] (got " + formatNumber(maxDampingRatio) + ")");
  if (speeds.size() < 2 || static_cast<long>(speeds.size()) > kMaxCampbellSpeeds)
    throw SceneError(
        "command line", 0, "--speeds",
        "between 2 and " + std::to_string(kMaxCampbellSpeeds) + " speeds (got " + std::to_string(speeds.size()) + ")");
  for (size_t i = 0; i < speeds.size(); ++i) {
    checkSpeedOption("--speeds", speeds[i]);
    if (i > 0 && !(speeds[i] > speeds[i - 1]))
      throw SceneError(
          "command line", 0, "--speeds",
          "speeds must increase (" + formatNumber(speeds[i - 1]) + " then " + formatNumber(speeds[i]) + ")");
  }
  for (const double order : orders)
    if (!(order > 0) || order > scene::kMaxHarmonicOrder)
      throw SceneError("command line", 0, "--orders",
                       "each order must be positive and at most " + formatNumber(scene::kMaxHarmonicOrder) + " (got " +
                           formatNumber(order) + ")");
  if (count < 1)
    throw SceneError("command line", 0, "--count", "must be at least 1 (got " + std::to_string(count) + ")");
  checkShaftsCanSpin(model, std::max(std::abs(speeds.front()), std::abs(speeds.back())), "--speeds");
  SceneCampbell out;
  out.orders = orders;
  // As RotorModel::calcModes, keeping each oscillating mode's type in the order
  // calcCampbellDiagram takes them (damped frequency > 0, the first `count`).
  out.diagram = calcCampbellDiagram(
      [&](double w) {
        const LinearizedRotor lin = model.getRotor().linearize(w);
        std::vector<ComplexMode> modes = calcRotorModes(lin);
        out.types.emplace_back();
        for (const ComplexMode& m : modes)
          if (m.dampedFrequency > 0 && static_cast<int>(out.types.back().size()) < count)
            out.types.back().push_back(modeType(lin, m));
        return modes;
      },
      speeds, count);
  // A crossing of a mode damped above the limit is no resonance (Q = 1/(2 zeta) <= 1
  // at 0.5): listed as skipped, not as a critical speed.
  for (const CriticalSpeed& cs : findCriticalSpeeds(out.diagram, orders)) {
    if (out.diagram.dampingRatios(nearestSpeed(speeds, cs.speed), cs.mode) > maxDampingRatio)
      ++out.skipped;
    else
      out.critical.push_back(cs);
  }
  return out;
}

std::string SceneCampbell::whirlAt(size_t speed, int mode) const {
  return whirlOf(diagram.whirl[speed][mode], types[speed][mode]);
}

size_t SceneCampbell::nearestSpeedIndex(double speed) const { return nearestSpeed(diagram.speeds, speed); }

void writeCampbell(const Common& c, const SceneDocument& doc, const SceneCampbell& r, const std::string& speedsSpec,
                   double maxDampingRatio) {
  const std::vector<double>& speeds = r.diagram.speeds;
  const auto& diagram = r.diagram;
  makeOutputDirectory(c.outDir);
  std::ofstream csv(fs::path(c.outDir) / "campbell.csv");
  csv.precision(10);
  csv << "speed_rad_s,mode,damped_frequency_rad_s,damping_ratio,whirl,log_decrement,type\n";
  const Eigen::MatrixXd logDec = calcLogDecrements(diagram);
  for (size_t i = 0; i < speeds.size(); ++i)
    for (int k = 0; k < diagram.getNumModes(); ++k)
      csv << speeds[i] << ',' << k + 1 << ',' << diagram.frequencies(i, k) << ',' << diagram.dampingRatios(i, k) << ','
          << r.whirlAt(i, k) << ',' << logDec(i, k) << ',' << r.types[i][k] << '\n';
  checkWritten(csv, fs::path(c.outDir) / "campbell.csv");
  // The stability map (StabilityMap.h): one row per speed, the log decrement of
  // each sorted mode; flexmech_plot.py stability draws it.
  const fs::path mapPath = fs::path(c.outDir) / "stability_map.csv";
  std::ofstream map(mapPath);
  map.precision(10);
  map << "speed_rad_s";
  for (int k = 0; k < diagram.getNumModes(); ++k) map << ",log_decrement_" << k + 1;
  for (int k = 0; k < diagram.getNumModes(); ++k) map << ",whirl_" << k + 1;
  map << '\n';
  for (size_t i = 0; i < speeds.size(); ++i) {
    map << speeds[i];
    for (int k = 0; k < diagram.getNumModes(); ++k) map << ',' << logDec(i, k);
    for (int k = 0; k < diagram.getNumModes(); ++k) map << ',' << r.whirlAt(i, k);
    map << '\n';
  }
  checkWritten(map, mapPath);
  std::ofstream crit(fs::path(c.outDir) / "critical_speeds.csv");
  crit << "order,mode,speed_rad_s,frequency_rad_s,whirl,type,damping_ratio\n";
  for (const auto& cs : r.critical) {
    const size_t j = nearestSpeed(speeds, cs.speed);
    crit << cs.order << ',' << cs.mode + 1 << ',' << cs.speed << ',' << cs.frequency << ','
         << whirlOf(cs.whirl, r.types[j][cs.mode]) << ',' << r.types[j][cs.mode] << ','
         << diagram.dampingRatios(j, cs.mode) << '\n';
  }
  checkWritten(crit, fs::path(c.outDir) / "critical_speeds.csv");
  nlohmann::json record = baseRecord("campbell", c, doc);
  record["speeds"] = speedsSpec;
  record["orders"] = r.orders;
  record["max_damping_ratio"] = maxDampingRatio;
  record["crossings_skipped_as_damped"] = r.skipped;
  nlohmann::json thresholds = nlohmann::json::array();
  for (const StabilityThreshold& t : findStabilityThresholds(diagram))
    thresholds.push_back(
        {{"mode", t.mode + 1}, {"speed_rad_s", t.speed}, {"becomes", t.onset ? "unstable" : "stable"}});
  record["stability_thresholds"] = thresholds;
  record["least_log_decrement"] = logDec.size() ? logDec.minCoeff() : 0.0;
  writeJson(fs::path(c.outDir) / "campbell_record.json", record);
}

int campbellCommand(const Common& c, const std::string& spec, int count, const std::string& ordersSpec,
                    double maxDampingRatio) {
  if (!(maxDampingRatio >= 0 && maxDampingRatio <= 1))
    throw SceneError("command line", 0, "--max-damping-ratio",
                     "must lie in [0, 1] (got " + formatNumber(maxDampingRatio) + ")");
  const std::vector<double> speeds = parseSpeeds(spec);
  const std::vector<double> orders = parseOrders(ordersSpec);
  const SceneDocument doc = loadScene(c);
  checkOutputDirectory(c.outDir);
  const SceneModel model(doc, scene::ScenePurpose::Analysis);
  // Everything is computed before the first file is written: a refusal leaves none.
  const SceneCampbell r = calcSceneCampbell(model, speeds, count, orders, maxDampingRatio);
  writeCampbell(c, doc, r, spec, maxDampingRatio);
  std::cout << "flexmech campbell: " << speeds.size() << " speeds x " << r.diagram.getNumModes() << " modes -> "
            << (fs::path(c.outDir) / "campbell.csv").string() << "; " << r.critical.size() << " critical speeds ("
            << r.skipped << " crossings of modes damped above " << maxDampingRatio << " left out)\n";
  return 0;
}

std::vector<double> parseCampbellSpeeds(const std::string& spec) { return parseSpeeds(spec); }

// `flexmech response`: the steady-state unbalance response of the
// scene's [[unbalances]] over a speed range at one station, from the linearized
// rotor (calcUnbalanceResponse, UnbalanceResponse.h).
int responseCommand(const Common& c, const std::string& spec, const std::string& shaftName, double station) {
  const std::vector<double> speeds = parseSpeeds(spec);
  const SceneDocument doc = loadScene(c);
  checkOutputDirectory(c.outDir);
  const SceneModel model(doc, scene::ScenePurpose::Analysis);
  if (model.getUnbalanceLoads().empty())
    throw SceneError(doc.getFile(), 0, "unbalances", "the scene has no [[unbalances]]: nothing excites a response");
  int shaft = -1;
  std::string names;
  for (int i = 0; i < model.getNumShafts(); ++i) {
    if (model.getShaft(i).getName() == shaftName) shaft = i;
    names += (names.empty() ? "'" : ", '") + model.getShaft(i).getName() + "'";
  }
  if (shaft < 0)
    throw SceneError("command line", 0, "--shaft", "no shaft named '" + shaftName + "' (shafts: " + names + ")");
  const FlexibleShaft& s = model.getShaft(shaft);
  int node = -1;
  for (int n = 0; n < s.getNumNodes(); ++n)
    if (std::abs(s.getStation(n) - station) <= 1e-9 * (1 + std::abs(station))) node = n;
  if (node < 0)
    throw SceneError("command line", 0, "--station",
                     "station " + formatNumber(station) + " m is not a node of shaft '" + shaftName + "'");
  std::vector<UnbalanceResponsePoint> r;
  try {
    r = calcUnbalanceResponse(model.getRotor(), model.getUnbalanceLoads(), speeds, shaft, node);
  } catch (const std::invalid_argument& e) {
    throw SceneError(doc.getFile(), 0, "unbalances", e.what());
  }
  makeOutputDirectory(c.outDir);
  const fs::path csvPath = fs::path(c.outDir) / "response.csv";
  std::ofstream csv(csvPath);
  csv.precision(10);
  // V(t) = amplitude cos(Omega_s t + phase): phase from the unbalance reference (the node's spin angle).
  csv << "speed_rad_s,frequency_rad_s,v_amplitude_m,v_phase_deg,w_amplitude_m,w_phase_deg\n";
  constexpr double kDegPerRad = 180 / 3.14159265358979323846;
  size_t peak = 0;
  for (size_t i = 0; i < r.size(); ++i) {
    csv << r[i].speed << ',' << r[i].frequency << ',' << std::abs(r[i].V) << ',' << std::arg(r[i].V) * kDegPerRad << ','
        << std::abs(r[i].W) << ',' << std::arg(r[i].W) * kDegPerRad << '\n';
    if (std::abs(r[i].V) > std::abs(r[peak].V)) peak = i;
  }
  checkWritten(csv, csvPath);
  nlohmann::json record = baseRecord("response", c, doc);
  record["speeds"] = spec;
  record["shaft"] = shaftName;
  record["station_m"] = station;
  record["linearization"] = "force-elements";
  record["peak"] = {{"speed_rad_s", r[peak].speed}, {"v_amplitude_m", std::abs(r[peak].V)}};
  writeJson(fs::path(c.outDir) / "response_record.json", record);
  std::cout << "flexmech response: " << r.size() << " speeds -> " << csvPath.string() << "; largest |V| "
            << std::abs(r[peak].V) << " m at " << r[peak].speed << " rad/s\n";
  return 0;
}

}  // namespace flexmech::cli

// The `_flexmech` extension module: the scene reader, the run layer, modes,
// Campbell diagrams, sweeps and the element layer for Python. The pure-Python
// package around it (flexmech/__init__.py) gives the user-facing API; this file
// only converts. Every computation is the library's or the CLI's own code
// (plugin/cli/SceneAnalyses.h), so Python and `flexmech` give the same numbers.
//
// flexmech's headers come first: they include Simbody's headers with NDEBUG
// undefined, as Debian's libSimTKcommon was built (SimbodyHeaders.h), and this
// module is compiled in Release with NDEBUG.
#include "SceneAnalyses.h"
#include "Sweep.h"
#include "flexmech/element/BeamModel.h"
#include "flexmech/element/ModalSolver.h"
#include "flexmech/Version.h"

#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <thread>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>

namespace py = pybind11;
using namespace flexmech;
using flexmech::scene::SceneDocument;
using flexmech::scene::SceneError;

namespace {

// The rows of a run's CSV as numbers. The runner writes 17 significant digits,
// which read back to the very doubles it computed, so these arrays equal the
// CLI's run.csv bit for bit.
struct Table {
  std::vector<std::string> names;
  std::vector<double> values;  // row-major
  size_t rows = 0;
};

Table parseCsv(std::istream& in) {
  Table t;
  std::string line;
  if (!std::getline(in, line)) return t;
  std::istringstream header(line);
  for (std::string cell; std::getline(header, cell, ',');) t.names.push_back(cell);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const char* p = line.c_str();
    for (size_t k = 0; k < t.names.size(); ++k) {
      char* end = nullptr;
      t.values.push_back(std::strtod(p, &end));
      p = *end == ',' ? end + 1 : end;
    }
    ++t.rows;
  }
  return t;
}

py::array_t<double> toArray(const Table& t) {
  py::array_t<double> a({t.rows, t.names.size()});
  std::copy(t.values.begin(), t.values.end(), a.mutable_data());
  return a;
}

py::dict statisticsDict(const IntegratorStatistics& s) {
  py::dict d;
  d["steps_attempted"] = s.stepsAttempted;
  d["steps_taken"] = s.stepsTaken;
  d["error_test_failures"] = s.errorTestFailures;
  d["convergence_test_failures"] = s.convergenceTestFailures;
  d["realizations"] = s.realizations;
  d["q_projections"] = s.qProjections;
  d["u_projections"] = s.uProjections;
  d["projection_failures"] = s.projectionFailures;
  d["newton_iterations"] = s.newtonIterations;
  d["jacobian_evaluations"] = s.jacobianEvaluations;
  return d;
}

cli::Common commonFor(const std::string& sceneName, const std::optional<std::string>& outDir) {
  cli::Common c;
  c.scene = sceneName;
  if (outDir) c.outDir = *outDir;
  return c;
}

// One run. The GIL is released while Simbody integrates; after every output row
// it is taken back to look for Ctrl-C (PyErr_CheckSignals: Python's own SIGINT
// handler only sets a flag while C++ runs) and to call the progress callback.
// Either stops the run through the runner's interrupt flag, so the rows so far
// are kept and the record says "interrupted". Any other exception of the
// callback also stops the run, and is raised again once the run has ended.
py::dict runBinding(const SceneDocument& doc, const std::string& sceneName, std::optional<std::string> outDir,
                    py::object progress) {
  volatile std::sig_atomic_t flag = 0;
  std::optional<py::error_already_set> pending;
  cli::RunHooks hooks;
  hooks.interrupt = &flag;
  hooks.showProgress = false;  // a terminal bar would mix with the caller's output
  hooks.observer = [&](const SimTK::State& s) {
    if (flag) return;
    py::gil_scoped_acquire gil;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (!progress.is_none()) {
        py::object answer = progress(s.getTime());
        if (!answer.is_none() && !answer.cast<bool>()) flag = kInterruptedByCaller;
      }
    } catch (py::error_already_set& e) {
      flag = e.matches(PyExc_KeyboardInterrupt) ? SIGINT : kInterruptedByCaller;
      if (!e.matches(PyExc_KeyboardInterrupt)) pending.emplace(std::move(e));
    }
  };
  const cli::Common c = commonFor(sceneName, outDir);
  RunResult r;
  Table table;
  std::string recordText;
  {
    py::gil_scoped_release release;
    nlohmann::json record;
    if (outDir) {
      r = cli::runScene(c, doc, *outDir, hooks);
      std::ifstream csv(std::filesystem::path(*outDir) / "run.csv");
      table = parseCsv(csv);
      std::ifstream in(std::filesystem::path(*outDir) / "record.json");
      record = nlohmann::json::parse(in);
    } else {
      std::stringstream csv;
      r = cli::runSceneToStream(c, doc, csv, hooks, record);
      csv.seekg(0);
      table = parseCsv(csv);
    }
    recordText = record.dump();
  }
  if (pending) throw *pending;
  py::dict out;
  out["names"] = table.names;
  out["data"] = toArray(table);
  out["record"] = recordText;
  out["statistics"] = statisticsDict(r.statistics);
  out["status"] = r.completed ? "completed" : r.interrupted ? "interrupted" : "failed";
  out["failure"] = r.failure;
  out["rows"] = r.rowsWritten;
  out["end_time_s"] = r.endTime;
  out["cpu_time_s"] = r.cpuSeconds;
  out["wall_time_s"] = r.wallSeconds;
  return out;
}

py::dict modesBinding(const SceneDocument& doc, const std::string& sceneName, std::optional<double> speed,
                      std::optional<double> crankAngleDeg, int count, std::optional<std::string> outDir) {
  const cli::Common c = commonFor(sceneName, outDir);
  cli::SceneModes m;
  {
    py::gil_scoped_release release;
    if (outDir) cli::checkOutputDirectory(*outDir);
    const scene::SceneModel model(doc, scene::ScenePurpose::Analysis);  // as the CLI: no mass scaling
    m = cli::calcSceneModes(c, model, speed, crankAngleDeg);
    if (outDir) cli::writeModes(c, doc, model, m, count, false);
  }
  const int n = std::min<int>(count, static_cast<int>(m.modes.size()));
  const Eigen::Index dofs = n > 0 ? m.modes[0].shape.size() : 0;
  Eigen::VectorXd fd(n), fn(n), zeta(n), share(n);
  Eigen::MatrixXcd shapes(n, dofs), coordinates(n, n > 0 ? m.modes[0].coordinates.size() : 0);
  std::vector<std::string> whirl, types, location;
  for (int k = 0; k < n; ++k) {
    const CoupledMode& mode = m.modes[k];
    fd(k) = mode.dampedFrequency;
    fn(k) = mode.naturalFrequency;
    zeta(k) = mode.dampingRatio;
    share(k) = mode.rodEnergyShare;
    shapes.row(k) = mode.shape.transpose();
    if (coordinates.cols() == mode.coordinates.size() && coordinates.cols() > 0)
      coordinates.row(k) = mode.coordinates.transpose();
    whirl.push_back(m.whirl[k]);
    types.push_back(m.mechanism ? "" : m.types[k]);
    location.push_back(m.mechanism ? toString(mode.location) : "rotor");
  }
  py::list coords;
  for (const RotorCoordinate& rc : m.coordinates) coords.append(py::make_tuple(rc.shaft, rc.node, rc.dof));
  py::dict out;
  out["speed_rad_s"] = m.speed;
  out["crank_angle_deg"] = m.crankAngleDeg;
  out["mechanism"] = m.mechanism;
  out["damped_frequency_rad_s"] = fd;
  out["natural_frequency_rad_s"] = fn;
  out["damping_ratio"] = zeta;
  out["rod_energy_share"] = share;
  out["whirl"] = whirl;
  out["type"] = types;
  out["location"] = location;
  out["shapes"] = shapes;
  out["mobility_shapes"] = coordinates;
  out["coordinates"] = coords;
  return out;
}

py::dict campbellBinding(const SceneDocument& doc, const std::string& sceneName, const std::vector<double>& speeds,
                         int count, const std::vector<double>& orders, double maxDampingRatio,
                         std::optional<std::string> outDir, const std::string& speedsSpec) {
  const cli::Common c = commonFor(sceneName, outDir);
  cli::SceneCampbell r;
  {
    py::gil_scoped_release release;
    if (outDir) cli::checkOutputDirectory(*outDir);
    const scene::SceneModel model(doc, scene::ScenePurpose::Analysis);
    r = cli::calcSceneCampbell(model, speeds, count, orders, maxDampingRatio);
    if (outDir) cli::writeCampbell(c, doc, r, speedsSpec, maxDampingRatio);
  }
  std::vector<std::vector<std::string>> whirl(r.diagram.speeds.size());
  for (size_t i = 0; i < whirl.size(); ++i)
    for (int k = 0; k < r.diagram.getNumModes(); ++k) whirl[i].push_back(r.whirlAt(i, k));
  py::list critical;
  for (const CriticalSpeed& cs : r.critical) {
    const size_t j = r.nearestSpeedIndex(cs.speed);
    py::dict d;
    d["order"] = cs.order;
    d["mode"] = cs.mode + 1;  // 1-based, as critical_speeds.csv
    d["speed_rad_s"] = cs.speed;
    d["frequency_rad_s"] = cs.frequency;
    d["whirl"] = r.whirlAt(j, cs.mode);
    d["type"] = r.types[j][cs.mode];
    d["damping_ratio"] = r.diagram.dampingRatios(j, cs.mode);
    critical.append(d);
  }
  py::dict out;
  out["speeds_rad_s"] = r.diagram.speeds;
  out["damped_frequency_rad_s"] = r.diagram.frequencies;
  out["damping_ratio"] = r.diagram.dampingRatios;
  out["whirl"] = whirl;
  out["type"] = r.types;
  out["orders"] = r.orders;
  out["critical_speeds"] = critical;
  out["crossings_skipped_as_damped"] = r.skipped;
  return out;
}

// `flexmech sweep` on this process's cores (threads: independent Simbody systems).
// The sweep runs in a thread of its own while this one, the caller's, looks for
// Ctrl-C every 50 ms with the GIL taken back briefly: the CLI's interrupt flag is
// then set as SIGINT would set it (no new point starts, running points end at their
// next row, rows and records kept) and cleared afterwards, so that later runs in
// the process are not interrupted. Returns the command's exit code; the Python side
// reads summary.csv.
int sweepBinding(const SceneDocument& doc, const std::string& sceneName, const std::vector<std::string>& vary, int jobs,
                 bool resume, const std::string& outDir) {
  int code = 0;
  std::exception_ptr error;
  std::atomic<bool> done{false};
  {
    py::gil_scoped_release release;
    // sweepCommand loads the scene from c.scene: hand it the resolved scene as a
    // record so that overrides made in Python reach every point.
    cli::Common c = commonFor(sceneName, outDir);
    cli::checkOutputDirectory(outDir);
    cli::makeOutputDirectory(outDir);
    const std::filesystem::path base = std::filesystem::path(outDir) / "base_record.json";
    cli::writeJson(base, {{"resolved_scene", doc.toToml()}, {"scene_file", sceneName}});
    c.scene = base.string();
    cli::SweepOptions options;
    options.vary = vary;
    options.jobs = jobs;
    options.resume = resume;
    std::thread sweeper([&] {
      try {
        cli::LocalWorkQueue queue;
        code = cli::sweepCommand(c, options, queue);
      } catch (...) {
        error = std::current_exception();
      }
      done = true;
    });
    while (!done) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) {
        py::error_already_set e;  // taken off Python's error indicator: the sweep reports it
        cli::setInterruptSignal(SIGINT);
      }
    }
    sweeper.join();
    cli::setInterruptSignal(0);
  }
  if (error) std::rethrow_exception(error);
  return code;
}

}  // namespace

PYBIND11_MODULE(_flexmech, m) {
  m.doc() = "flexmech's C++ core (use the `flexmech` package, not this module)";
  m.attr("__version__") = FLEXMECH_VERSION_STRING;
  m.attr("MAX_SPEED_RAD_S") = scene::kMaxSpeed;

  // Errors: the same messages as the CLI prints after "flexmech: ".
  static py::exception<SceneError> sceneError(m, "SceneError", PyExc_ValueError);
  static py::exception<cli::OutputError> outputError(m, "OutputError", PyExc_OSError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const SceneError& e) {
      // An instance of the exception type with the parts of the message as attributes.
      py::object err = py::reinterpret_borrow<py::object>(sceneError.ptr())(e.what());
      err.attr("file") = e.getFile();
      err.attr("line") = e.getLine();
      err.attr("key") = e.getKey();
      err.attr("problem") = e.getProblem();
      err.attr("source") = e.getSource();
      PyErr_SetObject(sceneError.ptr(), err.ptr());
    } catch (const cli::OutputError& e) {
      PyErr_SetString(outputError.ptr(), e.what());
    }
  });

  py::class_<SceneDocument>(m, "SceneDocument")
      .def_static("load", &SceneDocument::load, py::arg("path"), py::call_guard<py::gil_scoped_release>())
      .def_static("parse", &SceneDocument::parse, py::arg("text"), py::arg("name"),
                  py::call_guard<py::gil_scoped_release>())
      .def("apply_override", &SceneDocument::applyOverride, py::arg("assignment"), py::arg("option") = "--set")
      .def_property_readonly("overrides", &SceneDocument::getOverrides)
      .def_property_readonly("file", &SceneDocument::getFile)
      .def("to_toml", &SceneDocument::toToml)
      .def("copy", [](const SceneDocument& d) { return SceneDocument(d); })
      .def(
          "check", [](const SceneDocument& d) { const scene::SceneModel model(d); },
          py::call_guard<py::gil_scoped_release>(), "Builds the model once: SceneError if the scene is invalid.");

  m.def(
      "load_scene",
      [](const std::string& path) {
        // The CLI's loadScene: a .toml file, or the resolved scene of a record.json.
        return cli::loadScene(commonFor(path, std::nullopt));
      },
      py::arg("path"), py::call_guard<py::gil_scoped_release>());
  m.def("run", &runBinding, py::arg("doc"), py::arg("scene_name"), py::arg("out_dir") = py::none(),
        py::arg("progress") = py::none(), "flexmech.run's core: a dict of names, data, record (JSON text), ...");
  m.def("modes", &modesBinding, py::arg("doc"), py::arg("scene_name"), py::arg("speed") = py::none(),
        py::arg("crank_angle_deg") = py::none(), py::arg("count") = 10, py::arg("out_dir") = py::none());
  m.def("campbell", &campbellBinding, py::arg("doc"), py::arg("scene_name"), py::arg("speeds"), py::arg("count"),
        py::arg("orders"), py::arg("max_damping_ratio"), py::arg("out_dir") = py::none(), py::arg("speeds_spec") = "");
  m.def("parse_speeds", &cli::parseCampbellSpeeds, py::arg("spec"));
  m.def("sweep", &sweepBinding, py::arg("doc"), py::arg("scene_name"), py::arg("vary"), py::arg("jobs"),
        py::arg("resume"), py::arg("out_dir"));

  // ---- The element layer (pure Eigen): beam models and modal solvers.
  py::module_ e = m.def_submodule("element", "Timoshenko beam models and modal solvers (SI units)");
  e.attr("Ux") = static_cast<int>(Ux);
  e.attr("Uy") = static_cast<int>(Uy);
  e.attr("Uz") = static_cast<int>(Uz);
  e.attr("Rx") = static_cast<int>(Rx);
  e.attr("Ry") = static_cast<int>(Ry);
  e.attr("Rz") = static_cast<int>(Rz);
  py::class_<Material>(e, "Material", "E, G [Pa], density [kg/m^3]")
      .def_static("from_moduli", &Material::fromModuli, py::arg("E"), py::arg("G"), py::arg("density"),
                  py::arg("name") = "material",
                  "E and G [Pa], density [kg/m^3]; ValueError naming the material if one is not positive")
      .def_static("from_poisson", &Material::fromPoisson, py::arg("E"), py::arg("nu"), py::arg("density"),
                  py::arg("name") = "material", "E [Pa], Poisson's ratio nu (-1 < nu < 0.5), density [kg/m^3]")
      .def_readonly("E", &Material::youngsModulus)
      .def_readonly("G", &Material::shearModulus)
      .def_readonly("density", &Material::density)
      .def_readonly("name", &Material::name);
  py::class_<CrossSection>(e, "CrossSection", "A beam's section; lengths in m")
      .def_static("solid_circle", &CrossSection::solidCircle, py::arg("radius"), py::arg("nu") = 0.3,
                  py::arg("name") = "section", "radius [m]; Cowper's shear factor for Poisson's ratio nu")
      .def_static("hollow_circle", &CrossSection::hollowCircle, py::arg("outer_radius"), py::arg("inner_radius"),
                  py::arg("nu") = 0.3, py::arg("name") = "section", "radii [m]; Cowper's shear factor")
      .def_static("rectangle", &CrossSection::rectangle, py::arg("width"), py::arg("height"), py::arg("nu") = 0.3,
                  py::arg("name") = "section", "width along y, height along z [m]; Cowper's shear factor")
      .def_static("general", &CrossSection::general, py::arg("area"), py::arg("Iy"), py::arg("Iz"), py::arg("J"),
                  py::arg("shear_factor"), py::arg("name") = "section",
                  "area [m^2], second moments Iy, Iz and torsion constant J [m^4], shear factor k")
      .def_readonly("area", &CrossSection::area)
      .def_readonly("shear_factor_y", &CrossSection::shearFactorY)
      .def_readonly("shear_factor_z", &CrossSection::shearFactorZ);
  py::enum_<BeamTheory>(e, "BeamTheory")
      .value("Timoshenko", BeamTheory::Timoshenko)
      .value("Rayleigh", BeamTheory::Rayleigh)
      .value("EulerBernoulli", BeamTheory::EulerBernoulli);
  py::class_<BeamProperties>(e, "BeamProperties", "Stiffness and inertia per length of an element")
      .def_static("from_material", &BeamProperties::from, py::arg("material"), py::arg("section"),
                  py::arg("theory") = BeamTheory::Timoshenko,
                  "EA [N], EI [N m^2], GJ [N m^2], kGA [N], rhoA [kg/m], rhoI [kg m] of a material and section")
      .def_readonly("EA", &BeamProperties::EA)
      .def_readonly("EIy", &BeamProperties::EIy)
      .def_readonly("EIz", &BeamProperties::EIz)
      .def_readonly("GJ", &BeamProperties::GJ)
      .def_readonly("rhoA", &BeamProperties::rhoA);
  py::class_<RigidDisk>(e, "RigidDisk", "mass [kg], polar and diametral inertia [kg m^2]")
      .def(py::init([](double mass, double polar, double diametral) {
             RigidDisk d{mass, polar, diametral};
             d.validate();
             return d;
           }),
           py::arg("mass"), py::arg("polar_inertia"), py::arg("diametral_inertia"));
  py::class_<SystemMatrices>(e, "SystemMatrices", "M q.. + (C + Omega G) q. + K q = f on the retained coordinates")
      .def_readonly("M", &SystemMatrices::M)
      .def_readonly("K", &SystemMatrices::K)
      .def_readonly("C", &SystemMatrices::C)
      .def_readonly("G", &SystemMatrices::G)
      .def_property_readonly("coordinates",
                             [](const SystemMatrices& s) {
                               std::vector<std::pair<int, int>> c;
                               for (const NodeDof& nd : s.coordinates) c.emplace_back(nd.node, nd.dof);
                               return c;
                             })
      .def("index_of", &SystemMatrices::indexOf, py::arg("node"), py::arg("dof"));
  py::class_<BeamModel>(e, "BeamModel", "A straight beam along x of Timoshenko elements")
      .def(py::init<std::vector<double>, std::vector<BeamProperties>>(), py::arg("stations"), py::arg("properties"),
           "stations [m] strictly increasing, one BeamProperties per element")
      .def_static("uniform", &BeamModel::uniform, py::arg("length"), py::arg("elements"), py::arg("properties"),
                  "`elements` equal elements over [0, length] [m]")
      .def_property_readonly("num_nodes", &BeamModel::getNumNodes)
      .def_property_readonly("stations", &BeamModel::getStations)
      .def("find_node", &BeamModel::findNode, py::arg("x"), py::arg("tol") = 1e-9)
      .def("add_disk", &BeamModel::addDisk, py::arg("node"), py::arg("disk"), "a rigid disk at a node")
      .def("add_spring", &BeamModel::addSpring, py::arg("node"), py::arg("dof"), py::arg("stiffness"),
           py::arg("damping") = 0.0, "grounded spring [N/m or N m/rad] and damper [N s/m] on one dof")
      .def("add_bearing", &BeamModel::addBearing, py::arg("node"), py::arg("stiffness"), py::arg("damping"),
           "bearing on (Uy, Uz): 2x2 stiffness [N/m] and damping [N s/m], cross terms allowed")
      .def("fix", py::overload_cast<int, const std::vector<int>&>(&BeamModel::fix), py::arg("node"), py::arg("dofs"),
           "removes these dofs (Ux..Rz) of a node")
      .def("set_carried_dofs", &BeamModel::setCarriedDofs, py::arg("dofs"),
           "the dofs every node carries (default all six); the others are eliminated")
      .def(
          "assemble",
          [](const BeamModel& b, const std::string& mass) { return b.assemble(massRepresentationFromString(mass)); },
          py::arg("mass") = "consistent",
          "M [kg], K [N/m], C [N s/m], G (times the spin [rad/s]) on the retained coordinates; mass: "
          "consistent | row-sum | hrz | rigid-half-elements");
  py::class_<ComplexMode>(e, "ComplexMode")
      .def_readonly("eigenvalue", &ComplexMode::eigenvalue)
      .def_readonly("damped_frequency", &ComplexMode::dampedFrequency)
      .def_readonly("natural_frequency", &ComplexMode::naturalFrequency)
      .def_readonly("damping_ratio", &ComplexMode::dampingRatio)
      .def_property_readonly("whirl", [](const ComplexMode& c) { return std::string(toString(c.whirl)); })
      .def_readonly("shape", &ComplexMode::shape);
  e.def(
      "undamped_modes",
      [](const Eigen::MatrixXd& M, const Eigen::MatrixXd& K) {
        // Plain C++ values: the GIL is released here, no Python object may be made.
        UndampedModes u = calcUndampedModes(M, K);
        return std::make_pair(std::move(u.omega), std::move(u.shapes));
      },
      py::arg("M"), py::arg("K"), py::call_guard<py::gil_scoped_release>(),
      "(omega [rad/s] ascending, M-orthonormal shapes as columns) of K phi = omega^2 M phi");
  e.def("state_space_modes", &calcStateSpaceModes, py::arg("M"), py::arg("C"), py::arg("K"),
        py::arg("pairs") = LateralPairs{}, py::call_guard<py::gil_scoped_release>(),
        "damped modes of M q.. + C q. + K q = 0 sorted by damped frequency [rad/s]; pairs: (V, W) "
        "coordinate indices for whirl (lateral_pairs)");
  e.def("spinning_modes", &calcSpinningModes, py::arg("system"), py::arg("spin"),
        py::call_guard<py::gil_scoped_release>(), "damped modes of an assembled beam spinning at `spin` [rad/s]");
  e.def("lateral_pairs", &lateralPairs, py::arg("system"), "(Uy, Uz) coordinate index pairs for whirl labels");
}

// The Simbody model and the reference formulation on one scene (ModelComparison.h).
#include "ModelComparison.h"

#include <time.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "flexmech/scene/SceneModel.h"
#include "flexmech_reference/ParametersJson.h"

namespace flexmech_compare {

namespace fs = std::filesystem;
using flexmech_reference::getTipColumnNames;
using nlohmann::json;

namespace {

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

constexpr double kNegligiblePeak = 1e-15;  // [m] or [rad]

double jsonNumber(double v) { return std::isfinite(v) ? v : 0.0; }

void writeCsv(const fs::path& path, const std::vector<std::string>& names, const std::vector<double>& time,
              const std::vector<std::vector<double>>& columns) {
  std::ofstream out(path);
  out.precision(12);
  out << "time_s";
  for (const auto& n : names) out << ',' << n;
  out << '\n';
  for (size_t r = 0; r < time.size(); ++r) {
    out << time[r];
    for (const auto& c : columns) out << ',' << c[r];
    out << '\n';
  }
}

std::string simbodyVersion() {
  int major = 0, minor = 0, build = 0;
  SimTK_version_simbody(&major, &minor, &build);
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(build);
}

ModelRun runSimbody(const flexmech::scene::SceneDocument& document) {
  const flexmech::scene::SceneModel model(document);
  if (!model.hasMechanism())
    throw flexmech::scene::SceneError(document.getFile(), 0, "mechanism", "missing: nothing to compare");
  const flexmech::QuickReturnMechanism& mech = model.getMechanism();
  // The tip columns of SceneModel's "tip" probes, independent of the scene's [[probes]].
  std::vector<flexmech::Probe> probes;
  const auto& names = getTipColumnNames();
  for (int k = 0; k < 9; ++k) {
    const bool pin = k >= 5;
    const int which = pin ? k - 4 : k;  // u v w beta gamma
    probes.push_back({names[k], [&mech, pin, which](const SimTK::State& s) {
                        const flexmech::TipDeflection d =
                            pin ? mech.calcTipDeflectionInPinFrame(s) : mech.calcTipDeflection(s);
                        const double v[] = {d.u, d.v, d.w, d.beta, d.gamma};
                        return v[which];
                      }});
  }
  ModelRun run;
  run.columns.assign(9, {});
  // The tip node relative to Simbody's rod frame F (clamped to the root section at A,
  // FlexibleRod.h): the paper-frame u above is cos(delta)(L + u_F) - sin(delta) v_F - L,
  // whose second-order part (v_F^2 - v^2) / (2 L) the linear reference does not have.
  run.extraNames = {"simbody_tip_u_F_m", "simbody_tip_v_F_m"};
  run.extraColumns.assign(2, {});
  const flexmech::FlexibleRod& rod = mech.getRod();
  const int tip = rod.getNumNodes() - 1;
  flexmech::RunSettings settings = model.getRunSettings();
  settings.showProgress = false;
  std::ostringstream csv;  // the rows are collected by the observer below
  const flexmech::RunResult r = flexmech::runSimulation(
      model.getSystem(), model.getInitialState(), probes, settings, csv, [&](const SimTK::State& s) {
        run.time.push_back(s.getTime());
        for (int k = 0; k < 9; ++k) run.columns[k].push_back(probes[k].evaluate(s));
        run.extraColumns[0].push_back(rod.getNodeDisplacement(s, tip, flexmech::Ux));
        run.extraColumns[1].push_back(rod.getNodeDisplacement(s, tip, flexmech::Uy));
      });
  run.completed = r.completed;
  run.failure = r.failure;
  run.cpuSeconds = r.cpuSeconds;
  run.wallSeconds = r.wallSeconds;
  const auto& integ = settings.integrator;
  const auto& st = r.statistics;
  const flexmech::RodDescription& rodDescription = mech.getOptions().rod;
  run.record = {{"simbody_version", simbodyVersion()},
                {"status", r.completed ? "completed" : "failed"},
                {"failure", r.failure},
                {"end_time_s", r.endTime},
                {"rod_elements", rodDescription.getNumNodes() - 1},
                {"rod_node_mass", flexmech::toString(rodDescription.mass)},
                {"sliding_joint_smoothing", mech.getOptions().smoothing},
                {"integrator",
                 {{"type", integ.type},
                  {"accuracy", integ.accuracy},
                  {"constraint_tolerance", integ.constraintTolerance},
                  {"fixed_step_s", integ.fixedStep},
                  {"max_step_s", integ.maxStep},
                  {"steps_attempted", st.stepsAttempted},
                  {"steps_taken", st.stepsTaken},
                  {"error_test_failures", st.errorTestFailures},
                  {"convergence_test_failures", st.convergenceTestFailures},
                  {"realizations", st.realizations},
                  {"q_projections", st.qProjections},
                  {"u_projections", st.uProjections},
                  {"projection_failures", st.projectionFailures}}},
                {"cpu_time_s", r.cpuSeconds},
                {"wall_time_s", r.wallSeconds}};
  return run;
}

ModelRun runReference(const flexmech::scene::SceneDocument& document, const ComparisonOptions& options) {
  using namespace flexmech_reference;
  const ReferenceScene scene = readReferenceScene(document, options.reference);
  const ReferenceModel model(scene.parameters);
  ModelRun run;
  run.columns.assign(9, {});
  run.extraNames = {"reference_crank_angle_rad", "reference_joint_x_r1_m", "reference_jacobi_H_J",
                    "reference_energy_residual_J"};
  std::vector<std::vector<double>>& extra = run.extraColumns;
  extra.assign(4, {});
  double H0 = 0, maxResidual = 0;
  const double c0 = threadCpuSeconds();
  const auto w0 = std::chrono::steady_clock::now();
  simulate(model, scene.duration, scene.step, scene.outputEvery, [&](const Sample& s) {
    if (run.time.empty()) H0 = s.energy.jacobi;
    run.time.push_back(s.t);
    const std::vector<double> tip = calcTipColumns(model, s);
    for (int k = 0; k < 9; ++k) run.columns[k].push_back(tip[k]);
    const double residual = s.energy.jacobi - H0 - s.driveWork - s.ncWork;
    maxResidual = std::max(maxResidual, std::abs(residual));
    extra[0].push_back(s.crankAngle);
    extra[1].push_back(s.jointPosition);
    extra[2].push_back(s.energy.jacobi);
    extra[3].push_back(residual);
  });
  run.cpuSeconds = threadCpuSeconds() - c0;
  run.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  run.record = {{"formulation", "validation/reference/README.md"},
                {"parameters", flexmech_reference::calcParametersJson(scene.parameters)},
                {"crank_speed_rad_s", model.getCrankSpeed()},
                {"independent_coordinates", model.getNumIndependent()},
                {"integrator",
                 {{"type", "classical fixed-step RK4 on Eq. (49)"},
                  {"step_s", scene.step},
                  {"steps", std::lround(scene.duration / scene.step)},
                  {"output_every_steps", scene.outputEvery}}},
                {"max_abs_energy_residual_J", maxResidual},
                {"scene_keys_not_used", scene.notes},
                {"cpu_time_s", run.cpuSeconds},
                {"wall_time_s", run.wallSeconds}};
  return run;
}

}  // namespace

const ColumnDifference& ComparisonResult::get(const std::string& column) const {
  for (const auto& d : differences)
    if (d.column == column) return d;
  throw std::out_of_range("no difference column '" + column + "'");
}

ComparisonResult compareModels(const flexmech::scene::SceneDocument& document, const ComparisonOptions& options,
                               const fs::path& outDir) {
  if (!outDir.empty()) fs::create_directories(outDir);
  ComparisonResult result;
  // The reference reads the scene first: a scene it cannot represent fails before the
  // (longer) Simbody run.
  flexmech_reference::readReferenceScene(document, options.reference);
  result.simbody = runSimbody(document);
  const auto& names = getTipColumnNames();
  result.reference = runReference(document, options);
  if (!outDir.empty())
    for (const auto& [file, run] :
         {std::pair{"simbody.csv", &result.simbody}, std::pair{"reference.csv", &result.reference}}) {
      std::vector<std::string> all = names;
      all.insert(all.end(), run->extraNames.begin(), run->extraNames.end());
      auto columns = run->columns;
      columns.insert(columns.end(), run->extraColumns.begin(), run->extraColumns.end());
      writeCsv(outDir / file, all, run->time, columns);
    }
  const ModelRun &a = result.simbody, &b = result.reference;
  const size_t rows = std::min(a.time.size(), b.time.size());
  if (a.completed && a.time.size() != b.time.size())
    throw std::runtime_error("the runs have different numbers of output rows (Simbody " +
                             std::to_string(a.time.size()) + ", reference " + std::to_string(b.time.size()) + ")");
  for (size_t r = 0; r < rows; ++r)
    if (std::abs(a.time[r] - b.time[r]) > 1e-9 * (1 + std::abs(a.time[r])))
      throw std::runtime_error("output times differ at row " + std::to_string(r));
  result.windowStart = options.windowStart;
  result.windowEnd = std::isnan(options.windowEnd) ? (rows ? a.time[rows - 1] : 0) : options.windowEnd;
  std::vector<std::vector<double>> diff(9, std::vector<double>(rows));
  for (int k = 0; k < 9; ++k) {
    ColumnDifference d;
    d.column = names[k];
    double sum = 0;
    long count = 0;
    for (size_t r = 0; r < rows; ++r) {
      diff[k][r] = a.columns[k][r] - b.columns[k][r];
      const double t = a.time[r];
      if (t < result.windowStart - 1e-12 || t > result.windowEnd + 1e-12) continue;
      const double e = std::abs(diff[k][r]);
      if (e > d.maxAbs) {
        d.maxAbs = e;
        d.timeOfMax = t;
      }
      sum += e * e;
      ++count;
      d.peakSimbody = std::max(d.peakSimbody, std::abs(a.columns[k][r]));
      d.peakReference = std::max(d.peakReference, std::abs(b.columns[k][r]));
    }
    d.rms = count ? std::sqrt(sum / count) : 0;
    d.peak = std::max(d.peakSimbody, d.peakReference);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    // A quantity that stays at round-off in both runs (w and beta of the planar
    // uncoupled scene, 1e-20) has no meaningful relative difference.
    const bool negligible = d.peak <= kNegligiblePeak;
    d.relMax = negligible ? nan : d.maxAbs / d.peak;
    d.relRms = negligible ? nan : d.rms / d.peak;
    result.differences.push_back(d);
  }
  if (!outDir.empty()) {
    std::vector<std::string> dnames;
    for (const auto& n : names) dnames.push_back("d_" + n);
    std::vector<double> time(a.time.begin(), a.time.begin() + rows);
    writeCsv(outDir / "difference.csv", dnames, time, diff);
    json d = json::array();
    for (const auto& c : result.differences)
      d.push_back({{"column", c.column},
                   {"max_abs", c.maxAbs},
                   {"time_of_max_s", c.timeOfMax},
                   {"rms", c.rms},
                   {"peak", c.peak},
                   {"peak_simbody", c.peakSimbody},
                   {"peak_reference", c.peakReference},
                   {"rel_max", std::isfinite(c.relMax) ? json(c.relMax) : json(nullptr)},
                   {"rel_rms", std::isfinite(c.relRms) ? json(c.relRms) : json(nullptr)}});
    const json record = {
        {"program", "compare_models"},
        {"scene_file", document.getFile()},
        {"overrides", document.getOverrides()},
        {"resolved_scene", document.toToml()},
        {"window_s", {result.windowStart, jsonNumber(result.windowEnd)}},
        {"rows", rows},
        {"simbody", a.record},
        {"reference", b.record},
        {"differences", d},
        {"definition", "d = Simbody - reference; rel_* = d / max(|Simbody|, |reference|) over the window"}};
    std::ofstream(outDir / "record.json") << record.dump(2) << '\n';
  }
  return result;
}

std::string formatSummary(const ComparisonResult& r, const std::string& command) {
  std::ostringstream s;
  s.precision(4);
  const auto& p = r.reference.record["parameters"];
  s << "# Simbody model against the reference formulation\n\n"
    << "Command: `" << command << "`\n\n"
    << "Rod: " << r.simbody.record["rod_elements"].get<int>() << " elements (Simbody node mass "
    << r.simbody.record["rod_node_mass"].get<std::string>() << "; reference split " << p["regionA_n"].get<int>()
    << " + " << p["regionB_m"].get<int>() << ", " << p["rodMass"].get<std::string>() << " mass, rdot_i "
    << (p["keepRdot"].get<bool>() ? "kept" : "dropped") << "). Simbody integrator "
    << r.simbody.record["integrator"]["type"].get<std::string>() << ", accuracy "
    << r.simbody.record["integrator"]["accuracy"].get<double>()
    << "; reference RK4, h = " << r.reference.record["integrator"]["step_s"].get<double>() << " s.\n\n"
    << "Differences d = Simbody - reference over t = " << r.windowStart << " .. " << r.windowEnd
    << " s, relative to the larger peak of the two runs in the window:\n\n"
    << "| column | peak Simbody | peak reference | max abs(d) | at t [s] | RMS d | max/peak | RMS/peak |\n"
    << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& d : r.differences) {
    auto rel = [](double v) {
      if (!std::isfinite(v)) return std::string("-");
      std::ostringstream o;
      o.precision(3);
      o << 100 * v << " %";
      return o.str();
    };
    s << "| " << d.column << " | " << d.peakSimbody << " | " << d.peakReference << " | " << d.maxAbs << " | "
      << d.timeOfMax << " | " << d.rms << " | " << rel(d.relMax) << " | " << rel(d.relRms) << " |\n";
  }
  s << "\nCPU time (same process, one after the other): Simbody " << r.simbody.cpuSeconds << " s ("
    << r.simbody.record["integrator"]["steps_taken"].get<long>() << " steps), reference " << r.reference.cpuSeconds
    << " s (" << r.reference.record["integrator"]["steps"].get<long>() << " RK4 steps); ratio reference/Simbody "
    << r.reference.cpuSeconds / std::max(1e-9, r.simbody.cpuSeconds)
    << ".\n\nReference energy balance: max abs(H - H0 - W_drive - W_nc) = "
    << r.reference.record["max_abs_energy_residual_J"].get<double>() << " J.\n";
  if (!r.simbody.completed) s << "\n**The Simbody run failed:** " << r.simbody.failure << "\n";
  return s.str();
}

}  // namespace flexmech_compare

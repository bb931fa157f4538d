// flexmech sweep. Every process builds the same list of points from the same
// command line; points are handed out dynamically (they differ in cost) by a
// WorkQueue: an atomic counter on the local cores, an MPI one-sided
// fetch-and-add counter on rank 0 under mpirun (MpiWorkQueue.cpp). Each point
// writes OUTDIR/point_N/{run.csv,record.json}; the summary is built from those
// records, so the output directory must be shared by the ranks (on a cluster: a
// shared filesystem, see validation/cluster/README.md).
#include "Sweep.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include "flexmech/scene/SceneModel.h"

namespace flexmech::cli {
namespace {

namespace fs = std::filesystem;
using scene::SceneDocument;
using scene::SceneError;

struct Axis {
  std::string path;
  std::vector<std::string> values;
};

std::vector<Axis> parseAxes(const std::vector<std::string>& vary) {
  std::vector<Axis> axes;
  for (const std::string& v : vary) {
    const size_t eq = v.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == v.size())
      throw SceneError("command line", 0, "--vary", "'" + v + "' is not path=v1,v2,...");
    Axis a{v.substr(0, eq), {}};
    for (const Axis& other : axes)  // the later one would silently win in every point
      if (other.path == a.path)
        throw SceneError("command line", 0, "--vary",
                         "'" + a.path + "' is varied twice; give its values in one --vary");
    std::istringstream in(v.substr(eq + 1));
    for (std::string item; std::getline(in, item, ',');) {
      if (item.find_first_not_of(" \t") == std::string::npos)
        throw SceneError("command line", 0, "--vary", "'" + v + "' has an empty value");
      a.values.push_back(item);
    }
    if (v.back() == ',') throw SceneError("command line", 0, "--vary", "'" + v + "' has an empty value");
    axes.push_back(a);
  }
  if (axes.empty()) throw SceneError("command line", 0, "--vary", "a sweep needs at least one --vary");
  return axes;
}

// The grid's points, each a list of overrides, in row-major order (last axis fastest).
std::vector<std::vector<std::string>> gridPoints(const std::vector<Axis>& axes) {
  std::vector<std::vector<std::string>> points{{}};
  for (const Axis& a : axes) {
    std::vector<std::vector<std::string>> next;
    for (const auto& p : points)
      for (const auto& value : a.values) {
        auto q = p;
        q.push_back(a.path + "=" + value);
        next.push_back(q);
      }
    points = next;
  }
  return points;
}

// What a value is, in a message's words (integers and floats are both numbers).
const char* kindOf(const toml::value& v) {
  if (v.is_integer() || v.is_floating()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_boolean()) return "true or false";
  return v.is_array() ? "an array" : "a table";
}

// Refuses (exit 2, nothing run) an axis value that no point can use: a path the
// scene lacks, a value that is not TOML, or one of another type than the
// scene's own value there (a string for a number). A value of the right type
// that the scene refuses (bearing.k=-5) fails its points alone, as any point can.
void checkAxisValues(const SceneDocument& base, const Axis& axis) {
  const toml::value* old = base.findValue(axis.path);
  for (const std::string& value : axis.values) {
    const std::string assignment = axis.path + "=" + value;
    SceneDocument d = base;
    d.applyOverride(assignment, "--vary");  // a missing path or a value that is not TOML: SceneError
    if (old) {
      const toml::value* now = d.findValue(axis.path);
      if (now && std::string(kindOf(*now)) != kindOf(*old))
        throw SceneError("command line", 0, "--vary",
                         "'" + assignment + "': the scene's value there is " + kindOf(*old) + ", this is " +
                             kindOf(*now) + "; nothing run");
      continue;
    }
    try {  // a new key: is it one its table allows?
      scene::SceneModel model(d);
    } catch (const SceneError& e) {
      if (e.getKey() == axis.path && e.getProblem().rfind("unknown key", 0) == 0)
        throw SceneError("command line", 0, "--vary", "'" + assignment + "': " + e.getProblem() + "; nothing run");
    }
  }
}

nlohmann::json readRecord(const fs::path& path) {
  std::ifstream in(path);
  if (!in) return nullptr;
  try {
    nlohmann::json j;
    in >> j;
    return j;
  } catch (const std::exception&) {
    return nullptr;  // a record cut short by a killed run is not complete
  }
}

bool isComplete(const fs::path& dir, const std::string& resolvedScene) {
  const nlohmann::json r = readRecord(dir / "record.json");
  return r.is_object() && r.value("status", "") == "completed" && r.value("resolved_scene", "") == resolvedScene;
}

// Peak |value| of each column after the first (time).
std::vector<double> columnPeaks(const fs::path& csvPath, std::vector<std::string>& names) {
  std::ifstream in(csvPath);
  std::string line;
  names.clear();
  if (!std::getline(in, line)) return {};
  std::istringstream header(line);
  for (std::string cell; std::getline(header, cell, ',');) names.push_back(cell);
  std::vector<double> peaks(names.size(), 0.0);
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    size_t i = 0;
    for (std::string cell; std::getline(cells, cell, ',') && i < peaks.size(); ++i) {
      // A row cut short by a killed run (SIGKILL mid-write) is skipped, not a "stod" error.
      char* end = nullptr;
      const double x = std::strtod(cell.c_str(), &end);
      if (end != cell.c_str()) peaks[i] = std::max(peaks[i], std::abs(x));
    }
  }
  return peaks;
}

std::string oneLine(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), ',', ';');
  return s;
}

void writeSummary(const fs::path& out, const std::vector<Axis>& axes,
                  const std::vector<std::vector<std::string>>& points) {
  std::vector<std::string> columns;
  for (size_t i = 0; i < points.size() && columns.empty(); ++i)
    columnPeaks(out / ("point_" + std::to_string(i)) / "run.csv", columns);
  std::ofstream summary(out / "summary.csv");
  summary.precision(10);
  summary << "point";
  for (const Axis& a : axes) summary << ',' << a.path;
  summary << ",status,cpu_time_s";
  for (size_t k = 1; k < columns.size(); ++k) summary << ",peak_abs_" << columns[k];
  summary << ",failure\n";
  for (size_t i = 0; i < points.size(); ++i) {
    const fs::path dir = out / ("point_" + std::to_string(i));
    const nlohmann::json r = readRecord(dir / "record.json");
    summary << i;
    for (const auto& o : points[i]) summary << ',' << o.substr(o.find('=') + 1);
    const std::string status = r.is_object() ? r.value("status", "failed") : "missing";
    summary << ',' << status << ',' << (r.is_object() ? r.value("cpu_time_s", 0.0) : 0.0);
    std::vector<std::string> names;
    const std::vector<double> peaks = columnPeaks(dir / "run.csv", names);
    for (size_t k = 1; k < columns.size(); ++k) summary << ',' << (k < peaks.size() ? peaks[k] : NAN);
    summary << ',' << oneLine(r.is_object() ? r.value("failure", "") : "no record") << '\n';
  }
  summary.flush();
  if (!summary) throw OutputError("cannot write " + (out / "summary.csv").string() + ": " + std::strerror(errno));
}

}  // namespace

int sweepCommand(const Common& c, const SweepOptions& options, WorkQueue& queue) {
  const std::vector<Axis> axes = parseAxes(options.vary);
  const auto points = gridPoints(axes);
  const SceneDocument base = loadScene(c);
  checkOutputDirectory(c.outDir);
  for (const Axis& a : axes) checkAxisValues(base, a);
  const fs::path out = c.outDir;
  makeOutputDirectory(out.string());

  // Every process resolves every point (cheap) so that all agree on the list.
  std::vector<SceneDocument> docs;
  std::vector<std::string> inputErrors(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    SceneDocument d = base;
    try {
      for (const auto& o : points[i]) d.applyOverride(o, "--vary");
    } catch (const SceneError& e) {
      inputErrors[i] = e.what();
    }
    docs.push_back(std::move(d));
  }

  std::mutex printing;
  auto worker = [&] {
    // After SIGINT/SIGTERM no new point starts; the running ones end at their
    // next output interval with a record marked interrupted.
    for (long i = queue.next(); i < static_cast<long>(points.size()) && !*getInterruptFlag(); i = queue.next()) {
      const fs::path dir = out / ("point_" + std::to_string(i));
      std::string status = "done";
      if (options.resume && inputErrors[i].empty() && isComplete(dir, docs[i].toToml())) {
        status = "complete already, skipped";
      } else {
        std::string failure = inputErrors[i];
        if (failure.empty()) {
          try {
            const RunResult r = runScene(c, docs[i], dir.string());
            if (!r.completed) failure = r.failure;
          } catch (const std::exception& e) {
            failure = e.what();  // a point whose scene is invalid fails alone
          }
        }
        if (!failure.empty()) {
          status = "FAILED: " + oneLine(failure).substr(0, 160);
          if (!fs::exists(dir / "record.json")) {  // no run started: leave a record of why
            fs::create_directories(dir);
            nlohmann::json record = baseRecord("sweep", c, docs[i]);
            record["status"] = "failed";
            record["failure"] = failure;
            writeJson(dir / "record.json", record);
          }
        }
      }
      std::lock_guard<std::mutex> lock(printing);
      std::cerr << "sweep: point " << i + 1 << "/" << points.size() << " (rank " << queue.getRank() << ") " << status
                << "\n";
    }
  };
  const int threads = queue.getNumRanks() > 1 ? 1 : std::max(1, options.jobs);
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  queue.waitForAll();

  if (queue.getRank() != 0) return *getInterruptFlag() ? kExitRunFailed : 0;
  writeSummary(out, axes, points);
  if (*getInterruptFlag())
    std::cerr << "flexmech sweep: interrupted by signal " << getInterruptSignal()
              << "; points not started are listed as missing\n";
  int failed = 0;
  for (size_t i = 0; i < points.size(); ++i)
    failed += isComplete(out / ("point_" + std::to_string(i)), docs[i].toToml()) ? 0 : 1;
  std::cout << "flexmech sweep: " << points.size() << " points, " << failed << " failed, " << queue.getNumRanks()
            << " rank(s) -> " << (out / "summary.csv").string() << "\n";
  return failed ? kExitRunFailed : 0;
}

}  // namespace flexmech::cli

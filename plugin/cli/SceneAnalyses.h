#pragma once
// The computations behind `flexmech run`, `modes` and `campbell`, apart from the
// files they write, so that the Python module (plugin/python) gives the same
// numbers from the same code. Defined in Commands.cpp.
#include "flexmech/scene/SceneModel.h"  // first: Simbody's headers under flexmech's NDEBUG rule
#include "flexmech/analyses/Campbell.h"

#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "Commands.h"

namespace flexmech::cli {

/// What a caller adds to a run (the Python module): an observer of every row,
/// its own interrupt flag, and whether the terminal progress bar may draw.
struct RunHooks {
  std::function<void(const SimTK::State&)> observer;      ///< after each row (exceptions end the run as failed)
  const volatile std::sig_atomic_t* interrupt = nullptr;  ///< nullptr: the CLI's signal flag
  bool showProgress = true;
};

/// One run of a resolved scene into outDir (run.csv, record.json, vtk/), as `flexmech run`.
RunResult runScene(const Common& c, const scene::SceneDocument& doc, const std::string& outDir, const RunHooks& hooks);
/// The same run with its rows written to `csv` and no files; `record` receives what
/// record.json would hold ("csv": null).
RunResult runSceneToStream(const Common& c, const scene::SceneDocument& doc, std::ostream& csv, const RunHooks& hooks,
                           nlohmann::json& record);

/// `flexmech modes`: the modes of a scene, sorted by damped frequency.
struct SceneModes {
  double speed = 0;          ///< [rad/s] the operating speed used
  double crankAngleDeg = 0;  ///< mechanism scenes: phi0 [deg]
  bool mechanism = false;
  std::vector<CoupledMode> modes;            ///< rotor scenes: rodEnergyShare 0, location Rotor
  std::vector<std::string> whirl;            ///< as modes.csv writes it ("none" for torsional modes)
  std::vector<std::string> types;            ///< rotor scenes: lateral | torsional | axial | other
  std::vector<RotorCoordinate> coordinates;  ///< rotor scenes: what each entry of a shape is
};
/// Throws SceneError naming the option (--speed, --crank-angle) as the CLI does.
void checkModesOptions(std::optional<double> speed, std::optional<double> crankAngleDeg);
SceneModes calcSceneModes(const Common& c, const scene::SceneModel& model, std::optional<double> speed,
                          std::optional<double> crankAngleDeg);
/// modes.csv and modes_record.json in c.outDir (the first `count` modes); print: the table on stdout.
void writeModes(const Common& c, const scene::SceneDocument& doc, const scene::SceneModel& model,
                const SceneModes& modes, int count, bool print);

/// `flexmech campbell`: the diagram over `speeds` and its critical speeds.
struct SceneCampbell {
  CampbellDiagram diagram;
  std::vector<std::vector<std::string>> types;  ///< [speed][mode]
  std::vector<double> orders;
  std::vector<CriticalSpeed> critical;                ///< crossings of modes damped at most maxDampingRatio
  int skipped = 0;                                    ///< crossings left out as damped above it
  std::string whirlAt(size_t speed, int mode) const;  ///< as campbell.csv writes it
  size_t nearestSpeedIndex(double speed) const;
};
/// speeds increasing, 2..10000 of them; orders in (0, 1000]; SceneError otherwise.
SceneCampbell calcSceneCampbell(const scene::SceneModel& model, const std::vector<double>& speeds, int count,
                                const std::vector<double>& orders, double maxDampingRatio);
void writeCampbell(const Common& c, const scene::SceneDocument& doc, const SceneCampbell& campbell,
                   const std::string& speedsSpec, double maxDampingRatio);
/// "A:B:N" as --speeds reads it.
std::vector<double> parseCampbellSpeeds(const std::string& spec);

}  // namespace flexmech::cli

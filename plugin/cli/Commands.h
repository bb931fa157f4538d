#pragma once
// The flexmech command's subcommands (flexmech_main.cpp parses the command line).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "flexmech/run/SimulationRunner.h"
#include "flexmech/scene/SceneReader.h"

namespace flexmech::cli {

// Exit codes (documented in README.md).
constexpr int kExitRunFailed = 1, kExitBadInput = 2, kExitInternal = 3, kExitNoVisualizer = 4;

struct Common {
  std::string scene;
  std::vector<std::string> overrides;
  std::string outDir = "results";
  bool vtk = false;  ///< run: also write OUTDIR/vtk/frame_*.vtp and frame.pvd
  bool visualize = false;    ///< run: show the model in Simbody's visualizer (needs a display)
  double magnification = 1;  ///< run --visualize: factor on the FE bodies' deflections
};

/// A scene file, or the resolved scene inside an earlier run's record.json, with
/// the command line's overrides applied.
scene::SceneDocument loadScene(const Common& c);
nlohmann::json baseRecord(const std::string& command, const Common& c, const scene::SceneDocument& doc);
void writeJson(const std::filesystem::path& path, const nlohmann::json& j);

/// One run of a resolved scene into outDir (run.csv, record.json, vtk/).
RunResult runScene(const Common& c, const scene::SceneDocument& doc, const std::string& outDir);

int runCommand(const Common& c);
/// speed, crankAngleDeg: NaN for the scene's nominal speed and crank angle 0.
int modesCommand(const Common& c, double speed, int count, double crankAngleDeg);
int campbellCommand(const Common& c, const std::string& speeds, int count, const std::string& orders);

}  // namespace flexmech::cli

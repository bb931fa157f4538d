#pragma once
// The flexmech command's subcommands (flexmech_main.cpp parses the command line).
#include <csignal>
#include <filesystem>
#include <iosfwd>
#include <stdexcept>
#include <nlohmann/json.hpp>
#include <optional>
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
  bool vtk = false;          ///< run: also write OUTDIR/vtk/frame_*.vtp and frame.pvd
  bool visualize = false;    ///< run: show the model in Simbody's visualizer (needs a display)
  double magnification = 1;  ///< run --visualize: factor on the FE bodies' deflections
};

/// An output that could not be written (disk full, a folder in the way): exit 1,
/// the message names the file.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Refuses (SceneError about --out, exit 2) an output directory that cannot be
/// made: '', an existing file, or inside a place that is not a writable
/// directory. Creates nothing: called before any work, so a refused command
/// leaves nothing behind.
void checkOutputDirectory(const std::string& outDir);
/// Makes the checked directory; OutputError if that fails after all.
void makeOutputDirectory(const std::string& outDir);

/// Set by SIGINT/SIGTERM (flexmech_main.cpp): runs stop at the next output
/// interval, keep their rows and write a record with status "interrupted".
const volatile std::sig_atomic_t* getInterruptFlag();
/// The signal that set the flag (0 if none).
int getInterruptSignal();
/// Sets the flag as a signal would, or clears it with 0: the Python module's Ctrl-C
/// during a sweep, which must not leave later runs of the process interrupted.
void setInterruptSignal(int signal);
/// Installs the SIGINT/SIGTERM handlers (a second signal ends the process at once).
void installInterruptHandlers();
/// A number in a message: six significant digits.
std::string formatNumber(double v);
/// A table written in full, or OutputError naming it (flushes first).
void checkWritten(std::ofstream& out, const std::filesystem::path& path);
/// Parses a command-line number of `option` ("--orders"): finite, or SceneError.
double parseOptionNumber(const std::string& option, const std::string& text);

/// A scene file, or the resolved scene inside an earlier run's record.json, with
/// the command line's overrides applied.
scene::SceneDocument loadScene(const Common& c);
nlohmann::json baseRecord(const std::string& command, const Common& c, const scene::SceneDocument& doc);
/// Throws OutputError naming the file if it cannot be written completely.
void writeJson(const std::filesystem::path& path, const nlohmann::json& j);

/// One run of a resolved scene into outDir (run.csv, record.json, vtk/); the
/// variants with hooks and into a stream are in SceneAnalyses.h.
RunResult runScene(const Common& c, const scene::SceneDocument& doc, const std::string& outDir);

int runCommand(const Common& c);
/// The scene format's documentation (SceneSchema.h) in Markdown, to `outFile`
/// (OutputError if it cannot be written) or, when empty, the standard output.
int keysCommand(const std::string& outFile);
/// speed, crankAngleDeg: std::nullopt for the scene's nominal speed and crank angle 0.
int modesCommand(const Common& c, std::optional<double> speed, int count, std::optional<double> crankAngleDeg);
/// Critical speeds of modes whose damping ratio exceeds maxDampingRatio are left out.
int campbellCommand(const Common& c, const std::string& speeds, int count, const std::string& orders,
                    double maxDampingRatio);

/// `flexmech response`: steady-state unbalance response at (shaft, station) over
/// speeds "A:B:N" (response.csv, response_record.json).
int responseCommand(const Common& c, const std::string& speeds, const std::string& shaft, double station);

/// `flexmech static` (AnalysisCommands.cpp): the static deflection under gravity and
/// [[static_loads]] (StaticAnalysis.h): static.csv, bearing_reactions.csv, static_record.json.
int staticCommand(const Common& c);

/// `flexmech response --force SHAFT:STATION:DOF`: the receptance from a unit harmonic
/// force there to (shaft, station, dof) over frequencies "A:B:N" at one spin speed
/// (FrequencyResponse.h): frf.csv, frf_record.json.
struct FrfOptions {
  std::string frequencies, force, shaft, dof = "uy";
  double station = 0;
  std::optional<double> speed;  ///< std::nullopt: the scene's nominal speed
};
int frfCommand(const Common& c, const FrfOptions& options);
/// Throws SceneError naming the option unless w is finite and within the format's speed limit.
void checkSpeedOption(const std::string& option, double w);

}  // namespace flexmech::cli

#include "Visualize.h"

#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <thread>

#include "Commands.h"
#include "flexmech/run/PolylineDecorations.h"

namespace flexmech::cli {

namespace fs = std::filesystem;

namespace {
std::string getEnvironment(const char* name) {
  const char* v = std::getenv(name);
  return v ? std::string(v) : std::string();
}

bool isExecutable(const fs::path& p) { return fs::is_regular_file(p) && ::access(p.c_str(), X_OK) == 0; }

// Ends the process if the visualizer program never answers the handshake
// (Simbody blocks reading its pipe): a clear message instead of a hang.
class HandshakeWatchdog {
 public:
  explicit HandshakeWatchdog(double seconds)
      : thread_([this, seconds] {
          std::unique_lock<std::mutex> lock(mutex_);
          if (!done_.wait_for(lock, std::chrono::duration<double>(seconds), [this] { return finished_; })) {
            std::cerr << "flexmech run --visualize: the Simbody visualizer did not answer within " << seconds
                      << " s (is the display usable? DISPLAY=" << getEnvironment("DISPLAY") << ")\n";
            std::_Exit(kExitNoVisualizer);
          }
        }) {}
  ~HandshakeWatchdog() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      finished_ = true;
    }
    done_.notify_one();
    thread_.join();
  }

 private:
  std::mutex mutex_;
  std::condition_variable done_;
  bool finished_ = false;
  std::thread thread_;
};
}  // namespace

VisualizerExecutable findVisualizerExecutable() {
  std::vector<std::string> names;
  if (!getEnvironment("SIMBODY_VISUALIZER_NAME").empty()) names.push_back(getEnvironment("SIMBODY_VISUALIZER_NAME"));
  names.insert(names.end(), {"simbody-visualizer", "simbody-visualizer_d"});
  std::vector<fs::path> directories;
  if (!getEnvironment("SIMBODY_HOME").empty())
    directories.push_back(fs::path(getEnvironment("SIMBODY_HOME")) / "libexec" / "simbody");
#ifdef FLEXMECH_SIMBODY_VISUALIZER_DIR
  directories.emplace_back(FLEXMECH_SIMBODY_VISUALIZER_DIR);
#endif
  directories.emplace_back("/usr/lib/x86_64-linux-gnu/simbody/libexec");
  directories.emplace_back("/usr/libexec/simbody");
  std::string searched;
  for (const fs::path& d : directories) {
    for (const std::string& n : names)
      if (isExecutable(d / n)) return {d.string() + "/", n};
    searched += "\n  " + d.string();
  }
  throw VisualizerUnavailable("the Simbody visualizer program (simbody-visualizer) was not found in:" + searched +
                              "\n(Debian installs it with libsimbody-dev; or set SIMBODY_HOME)");
}

RunVisualizer::RunVisualizer(const SimTK::MultibodySystem& system, std::vector<BodyPolyline> lines,
                             double magnification, double handshakeSeconds) {
  if (getEnvironment("DISPLAY").empty())
    throw VisualizerUnavailable(
        "--visualize needs a display, and DISPLAY is not set (on a headless machine: xvfb-run -a flexmech run ... "
        "--visualize; or write pictures with --vtk)");
  executable_ = findVisualizerExecutable();
  // Simbody reads the program's name from this variable (see findVisualizerExecutable).
  ::setenv("SIMBODY_VISUALIZER_NAME", executable_.name.c_str(), 1);
  // A closed window must not kill the run: writes to its pipe then fail with an
  // exception (caught in report) instead of SIGPIPE.
  std::signal(SIGPIPE, SIG_IGN);
  auto* decorations = new PolylineDecorations(std::move(lines), magnification);  // the Visualizer owns it
  try {
    HandshakeWatchdog watchdog(handshakeSeconds);
    viz_ = std::make_unique<SimTK::Visualizer>(system, SimTK::Array_<SimTK::String>(1, executable_.directory));
  } catch (const std::exception& e) {
    delete decorations;
    throw VisualizerUnavailable(std::string("the Simbody visualizer could not start: ") + e.what());
  }
  viz_->setMode(SimTK::Visualizer::PassThrough);
  viz_->setShowSimTime(true);
  viz_->setShowFrameNumber(true);
  viz_->setBackgroundType(SimTK::Visualizer::SolidColor);
  viz_->setWindowTitle("flexmech (deflections x" + std::to_string(magnification) + ")");
  viz_->addDecorationGenerator(decorations);
}

RunVisualizer::~RunVisualizer() = default;

void RunVisualizer::report(const SimTK::State& state) {
  if (lost_) return;
  try {
    viz_->report(state);
    if (framesShown_ == 0) viz_->zoomCameraToShowAllGeometry();
    ++framesShown_;
  } catch (const std::exception& e) {
    lost_ = true;
    std::cerr << "flexmech run --visualize: the visualizer window is gone at t = " << state.getTime()
              << " s; the run goes on without it (" << e.what() << ")\n";
  }
}

}  // namespace flexmech::cli

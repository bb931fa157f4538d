#pragma once
// `flexmech run --visualize`: where a display exists, Simbody's visualizer shows
// the model while it runs (PolylineDecorations on the node bodies).
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "flexmech/SimbodyHeaders.h"
#include "flexmech/run/BodyPolyline.h"

namespace flexmech::cli {

/// Why the visualizer cannot be shown (no display, no executable, no handshake).
class VisualizerUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Finds Simbody's visualizer program. Simbody 3.7 looks for
/// "simbody-visualizer_d" when the library was built without NDEBUG, as
/// Debian's is, while the package installs "simbody-visualizer" in
/// .../simbody/libexec; we look for both (SIMBODY_VISUALIZER_NAME and
/// SIMBODY_HOME, Simbody's own variables, are honoured first).
struct VisualizerExecutable {
  std::string directory, name;
};
VisualizerExecutable findVisualizerExecutable();

class RunVisualizer {
 public:
  /// Starts the visualizer program; throws VisualizerUnavailable with a message
  /// that says what is missing. A program that does not answer within
  /// `handshakeSeconds` ends the process with a message (no hang).
  RunVisualizer(const SimTK::MultibodySystem& system, std::vector<BodyPolyline> lines, double magnification,
                double handshakeSeconds = 30);
  ~RunVisualizer();
  /// Draws one frame; if the window was closed the run goes on without it.
  void report(const SimTK::State& state);
  int getNumFramesShown() const { return framesShown_; }
  bool isLost() const { return lost_; }
  const VisualizerExecutable& getExecutable() const { return executable_; }

 private:
  VisualizerExecutable executable_;
  std::unique_ptr<SimTK::Visualizer> viz_;
  int framesShown_ = 0;
  bool lost_ = false;
};

}  // namespace flexmech::cli

// compare_models: the Simbody model and the paper's own formulation (validation/reference)
// on the same scene file; writes both runs' tip probes, their difference, a JSON record
// (parameters, integrator statistics, CPU time of each), a Markdown summary and a plot.
//
//   compare_models SCENE [--set key=value ...] -o DIR [--window T0 T1]
//                  [--reference-step H] [--reference-split N] [--reference-mass consistent|rigid-half-elements]
//                  [--reference-no-rdot] [--no-plot]
//
// Exit codes: 0 done, 1 a run failed, 2 bad input (scene, options).
#include <CLI/CLI.hpp>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

#include "ModelComparison.h"

#ifndef FLEXMECH_PLOT_SCRIPT
#define FLEXMECH_PLOT_SCRIPT "examples/flexmech_plot.py"
#endif

namespace fs = std::filesystem;

namespace {

std::string quote(const std::string& s) { return "'" + s + "'"; }

// Overlay of the two runs per quantity, and the differences, through the project's plot script.
int plot(const fs::path& dir) {
  std::string cmd = "/usr/bin/python3 " + quote(FLEXMECH_PLOT_SCRIPT) + " timeseries " +
                    quote((dir / "comparison.png").string()) + " " +
                    quote((dir / "simbody.csv").string() + ":Simbody") + " " +
                    quote((dir / "reference.csv").string() + ":reference");
  std::string dcmd = "/usr/bin/python3 " + quote(FLEXMECH_PLOT_SCRIPT) + " timeseries " +
                     quote((dir / "difference.png").string()) + " " +
                     quote((dir / "difference.csv").string() + ":Simbody - reference");
  for (const char* c : {"tip_u_m", "tip_v_m", "tip_w_m", "tip_beta_rad", "tip_gamma_rad"}) {
    cmd += std::string(" --y ") + c;
    dcmd += std::string(" --y d_") + c;
  }
  const int a = std::system(cmd.c_str());
  const int b = std::system(dcmd.c_str());
  return a == 0 && b == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Runs the Simbody model and the reference formulation (the paper's) on one scene and compares them"};
  std::string scenePath, outDir = "comparison";
  std::vector<std::string> overrides;
  std::vector<double> window;
  double step = 4e-6;
  int split = 0;
  std::string mass = "consistent";
  bool noRdot = false, noPlot = false;
  app.add_option("scene", scenePath, "scene file (TOML)")->required();
  app.add_option("--set", overrides, "override a scene key, key=value (repeatable)");
  app.add_option("-o,--out", outDir, "output directory");
  app.add_option("--window", window, "T0 T1: time window of the difference metrics [s] (default: the whole run)")
      ->expected(2);
  app.add_option("--reference-step", step,
                 "RK4 step of the reference [s] when the scene's integrator is not rk4-fixed");
  app.add_option("--reference-split", split, "rod elements from A to the joint in the reference (default: by length)");
  app.add_option("--reference-mass", mass, "reference rod kinetic energy")
      ->check(CLI::IsMember({"consistent", "rigid-half-elements"}));
  app.add_flag("--reference-no-rdot", noRdot, "drop the paper's rdot_i terms of Eq. (21) in the reference");
  app.add_flag("--no-plot", noPlot, "do not make the PNGs");
  CLI11_PARSE(app, argc, argv);

  std::ostringstream command;
  for (int i = 0; i < argc; ++i) command << (i ? " " : "") << argv[i];
  flexmech_compare::ComparisonOptions options;
  options.reference.step = step;
  options.reference.regionA = split;
  options.reference.rodMass =
      mass == "consistent" ? flexmech_reference::RodMass::Consistent : flexmech_reference::RodMass::RigidHalfElements;
  options.reference.keepRdot = !noRdot;
  if (window.size() == 2) {
    if (!(window[1] > window[0])) {
      std::cerr << "compare_models: --window needs T0 < T1\n";
      return 2;
    }
    options.windowStart = window[0];
    options.windowEnd = window[1];
  }
  try {
    if (!(step > 0)) throw std::invalid_argument("--reference-step must be positive");
    auto doc = flexmech::scene::SceneDocument::load(scenePath);
    for (const auto& o : overrides) doc.applyOverride(o);
    const auto result = flexmech_compare::compareModels(doc, options, outDir);
    const std::string summary = flexmech_compare::formatSummary(result, command.str());
    std::ofstream(fs::path(outDir) / "summary.md") << summary;
    std::cout << summary;
    if (!noPlot && plot(outDir) != 0) std::cerr << "compare_models: the plot script failed (the CSVs are written)\n";
    return result.simbody.completed ? 0 : 1;
  } catch (const flexmech::scene::SceneError& e) {
    std::cerr << "compare_models: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "compare_models: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "compare_models: " << e.what() << "\n";
    return 1;
  }
}

// The flexmech command: run scenes without writing C++.
//
//   flexmech run SCENE [--set path=value]... [-o DIR] [--vtk] [--visualize [--magnify F]]
//   flexmech modes SCENE [--speed RAD_S] [--crank-angle DEG] [--count N] [-o DIR]
//   flexmech campbell SCENE --speeds A:B:N [--count N] [--orders 1,28] [-o DIR]
//   flexmech response SCENE --speeds A:B:N --shaft NAME --station X [-o DIR]
//   flexmech response SCENE --force SHAFT:X:DOF --frequencies A:B:N --shaft NAME --station X [--dof D] [--speed W]
//   flexmech static SCENE [-o DIR]
//   flexmech sweep SCENE --vary path=v1,v2,... [--vary ...] [--jobs N] [--resume] [-o DIR]
//   mpirun -np 4 flexmech sweep ...      (the same sweep across MPI ranks)
//   flexmech keys [--format md] [-o FILE]  (every scene key, from the scene schema)
//
// SCENE is a TOML scene file (SceneModel.h) or the record.json of an earlier run,
// whose resolved scene is run again unchanged.
//
// Exit codes: 0 success; 1 a run (or a sweep point) failed part way, its rows
// kept and its record marked failed; 2 bad input (scene or command line),
// nothing run; 3 an unexpected internal error; 4 --visualize could not show the
// model (no display, no visualizer program, no answer from it), nothing run.
#include <CLI/CLI.hpp>
#include <atomic>
#include <cmath>
#include <iostream>
#include <memory>
#include <thread>

#include "Commands.h"
#include "Sweep.h"
#include "Visualize.h"
#include "flexmech/Version.h"
#ifdef FLEXMECH_WITH_MPI
#include "MpiWorkQueue.h"
#endif

using namespace flexmech::cli;
using flexmech::scene::SceneError;

int main(int argc, char** argv) {
  CLI::App app{"flexmech: flexible geared rotors and mechanisms on Simbody (" FLEXMECH_VERSION_STRING ")"};
  app.require_subcommand(1);
  Common common;
  auto addCommon = [&](CLI::App* sub) {
    sub->add_option("scene", common.scene, "scene file (.toml) or an earlier run's record.json")->required();
    sub->add_option("--set", common.overrides, "override a scene value: path=value (repeatable)");
    sub->add_option("-o,--out", common.outDir, "output directory")->capture_default_str();
  };
  CLI::App* run = app.add_subcommand("run", "time response: CSV of probes and a JSON record");
  addCommon(run);
  run->add_flag("--vtk", common.vtk, "also write the deformed shafts as a VTK time series (OUTDIR/vtk/frame.pvd)");
  run->add_flag("--visualize", common.visualize, "show the model in Simbody's visualizer (needs a display)");
  run->add_option("--magnify", common.magnification, "--visualize: factor on the shafts' and rod's deflections")
      ->check(CLI::Range(1e-3, 1e6))
      ->capture_default_str();
  CLI::App* modes = app.add_subcommand("modes", "damped natural frequencies, damping ratios and whirl");
  addCommon(modes);
  double speed = std::nan("");
  int count = 10;
  modes->add_option("--speed", speed, "spin speed [rad/s] (default: the drive's)");
  // Ranges with plain bounds: CLI::PositiveNumber's message prints DBL_MAX in 300 digits.
  modes->add_option("--count", count, "number of modes")->check(CLI::Range(1, 100000));
  double crankAngle = std::nan("");
  modes->add_option("--crank-angle", crankAngle,
                    "scenes with a mechanism: crank angle phi0 [deg] of the operating point (default 0)");
  CLI::App* campbell = app.add_subcommand("campbell", "Campbell diagram and critical speeds");
  addCommon(campbell);
  std::string speeds, orders = "1";
  int campbellCount = 8;
  campbell->add_option("--speeds", speeds, "A:B:N speeds [rad/s]")->required();
  campbell->add_option("--count", campbellCount, "number of modes")->check(CLI::Range(1, 1000));
  campbell->add_option("--orders", orders, "excitation orders for critical speeds, e.g. 1,28");
  double maxDampingRatio = 0.5;
  campbell
      ->add_option("--max-damping-ratio", maxDampingRatio,
                   "critical speeds only of modes damped at most this (above 0.5 a mode has no resonance peak)")
      ->capture_default_str();

  CLI::App* response = app.add_subcommand(
      "response", "steady-state unbalance response over speed, or a frequency response function (--force)");
  addCommon(response);
  std::string responseSpeeds, responseShaft;
  double responseStation = 0;
  FrfOptions frf;
  double frfSpeed = std::nan("");
  response->add_option("--speeds", responseSpeeds, "unbalance response: A:B:N speeds [rad/s]");
  response->add_option("--shaft", responseShaft, "the shaft of the station")->required();
  response->add_option("--station", responseStation, "the station [m] (a node of the shaft)")->required();
  response->add_option("--force", frf.force,
                       "FRF: the unit harmonic force's place SHAFT:STATION:DOF (e.g. rotor:0.25:uy; a moment on rx, "
                       "ry, rz)");
  response->add_option("--frequencies", frf.frequencies, "FRF: A:B:N excitation frequencies [rad/s]");
  response->add_option("--dof", frf.dof, "FRF: the output coordinate at the station (ux, uy, uz, rx, ry, rz)")
      ->capture_default_str();
  response->add_option("--speed", frfSpeed, "FRF: spin speed [rad/s] (default: the drive's)");

  CLI::App* statics = app.add_subcommand(
      "static", "static deflection and bearing reactions under gravity and [[static_loads]] (linear, at rest)");
  addCommon(statics);

  CLI::App* sweep = app.add_subcommand("sweep", "a grid of overrides run in parallel; one record per point");
  addCommon(sweep);
  SweepOptions sweepOptions;
  sweepOptions.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  sweep->add_option("--vary", sweepOptions.vary, "path=v1,v2,... (repeatable: a grid)")->required();
  sweep->add_option("--jobs", sweepOptions.jobs, "parallel runs per process (1 per rank under MPI)")
      ->check(CLI::Range(1, 1024));
  sweep->add_flag("--resume", sweepOptions.resume, "skip points whose records are complete");

  CLI::App* keys = app.add_subcommand("keys", "every table and key of the scene format (Markdown, from the schema)");
  std::string keysFormat = "md", keysOut;
  keys->add_option("--format", keysFormat, "output format")->check(CLI::IsMember({"md"}))->capture_default_str();
  keys->add_option("-o,--out", keysOut, "write to this file instead of the standard output");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitBadInput;
  }
  // Only run and sweep look at the flag; modes and campbell keep the default
  // action, so that Ctrl-C ends them at once.
  if (*run || *sweep) installInterruptHandlers();
  try {
    if (*keys) return keysCommand(keysOut);
    if (*run) return runCommand(common);
    // Given or not is the option's count: a NaN given on the command line is an error, not "not given".
    if (*modes)
      return modesCommand(
          common, modes->get_option("--speed")->count() ? std::optional<double>(speed) : std::nullopt, count,
          modes->get_option("--crank-angle")->count() ? std::optional<double>(crankAngle) : std::nullopt);
    if (*campbell) return campbellCommand(common, speeds, campbellCount, orders, maxDampingRatio);
    if (*statics) return staticCommand(common);
    if (*response) {
      const bool isFrf = response->get_option("--force")->count() > 0;
      // One kind per call: the unbalance response's options and the FRF's do not mix.
      if (isFrf && response->get_option("--speeds")->count())
        throw SceneError("command line", 0, "--speeds",
                         "not with --force: an FRF is over --frequencies at one --speed");
      if (!isFrf) {
        for (const char* o : {"--frequencies", "--speed"})
          if (response->get_option(o)->count())
            throw SceneError("command line", 0, o, "applies to a frequency response only (give --force)");
        if (response->get_option("--dof")->count())
          throw SceneError("command line", 0, "--dof", "applies to a frequency response only (give --force)");
        if (responseSpeeds.empty())
          throw SceneError("command line", 0, "--speeds",
                           "missing: the unbalance response needs --speeds A:B:N (or --force for an FRF)");
        return responseCommand(common, responseSpeeds, responseShaft, responseStation);
      }
      if (frf.frequencies.empty())
        throw SceneError("command line", 0, "--frequencies", "missing: an FRF needs --frequencies A:B:N [rad/s]");
      frf.shaft = responseShaft;
      frf.station = responseStation;
      if (response->get_option("--speed")->count()) frf.speed = frfSpeed;
      return frfCommand(common, frf);
    }
    if (*sweep) {
#ifdef FLEXMECH_WITH_MPI
      if (isLaunchedByMpi()) {
        const std::unique_ptr<WorkQueue> queue = makeMpiWorkQueue(&argc, &argv);
        return sweepCommand(common, sweepOptions, *queue);
      }
#endif
      LocalWorkQueue queue;
      return sweepCommand(common, sweepOptions, queue);
    }
  } catch (const VisualizerUnavailable& e) {
    std::cerr << "flexmech run: " << e.what() << "\n";
    return kExitNoVisualizer;
  } catch (const SceneError& e) {
    std::cerr << "flexmech: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const OutputError& e) {
    std::cerr << "flexmech: " << e.what() << "\n";
    return kExitRunFailed;
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "flexmech: cannot write the output: " << e.what() << "\n";
    return kExitRunFailed;
  } catch (const std::invalid_argument& e) {
    std::cerr << "flexmech: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "flexmech: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  return kExitInternal;
}

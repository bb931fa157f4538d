#pragma once
/** @file
Runs a Simbody system for a time response and writes probes as CSV rows while it
goes, so that a run that fails part way keeps every row written before the failure.

A probe is a named column computed from a state realized through
Stage::Acceleration (so reaction forces are available). The runner stops with
a failure, never a silent NaN, when:
  - the integrator throws (tolerance cannot be met, constraints cannot be
    satisfied, a force element reports bad input): the message names the
    time and Simbody's reason;
  - a probe is NaN or infinite: the message names the column and the time;
  - the integrator ends for any reason before the end time;
  - the run's thread CPU time passes RunSettings::cpuLimit (if set): the
    message names the limit, the time reached and the steps taken, so a run
    that would take hours (extreme stiffness, an impossible tolerance) ends
    clearly instead of hanging. The limit is checked every kCpuCheckSteps
    internal steps (Integrator::setInternalStepLimit; the step sequence and
    the results are the same as without a limit). It is also checked after
    every output interval, however few steps each needs;
  - the CSV stream fails (disk full, a closed pipe): the message names the time;
  - RunSettings::interrupt is set (a signal handler's flag): the run ends at
    the next output interval with RunResult::interrupted, its rows kept.
*/
#include <csignal>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "flexmech/run/IntegratorSettings.h"

namespace SimTK {
class MultibodySystem;
class State;
}  // namespace SimTK

namespace flexmech {

struct Probe {
  std::string name;  ///< CSV column, with its unit (e.g. "v_tip_m")
  std::function<double(const SimTK::State&)> evaluate;
};

struct RunSettings {
  double duration = 0;        ///< [s], > 0
  double outputInterval = 0;  ///< [s], > 0
  IntegratorSettings integrator;
  bool showProgress = true;  ///< the bar still draws only on a terminal
  double cpuLimit = 0;       ///< [s] of thread CPU; 0 = no limit (scene key run.cpu_limit)
  /// Non-zero ends the run between output intervals (set by SIGINT/SIGTERM handlers
  /// to the signal's number, or by a caller to kInterruptedByCaller).
  const volatile std::sig_atomic_t* interrupt = nullptr;
  void validate() const;
};

/// RunSettings::interrupt's value when no signal but the caller stopped the run (a
/// progress callback of the Python module): the failure then says so.
constexpr std::sig_atomic_t kInterruptedByCaller = -1;

/// How many internal steps run between two checks of RunSettings::cpuLimit.
constexpr int kCpuCheckSteps = 50;

struct IntegratorStatistics {
  long stepsAttempted = 0, stepsTaken = 0, errorTestFailures = 0, convergenceTestFailures = 0;
  long realizations = 0, qProjections = 0, uProjections = 0, projectionFailures = 0;
  /// generalized-alpha only (0 otherwise): Newton iterations over the run, and
  /// Jacobians formed by finite differences (each costs nY realizations, counted in
  /// realizations). convergenceTestFailures counts its Newton solves that did not
  /// converge with an old Jacobian and were retried with a fresh one.
  long newtonIterations = 0, jacobianEvaluations = 0;
};

struct RunResult {
  bool completed = false;
  bool interrupted = false;  ///< ended by RunSettings::interrupt (failure says when)
  std::string failure;       ///< empty when completed
  double endTime = 0;        ///< simulated time reached [s]
  int rowsWritten = 0;
  IntegratorStatistics statistics;
  double cpuSeconds = 0;  ///< CPU time of the thread that ran it [s]
  double wallSeconds = 0;
};

/// Integrates `initial` (realized or not) from its time for settings.duration,
/// writing a header line and one row per output interval (the first at the start
/// time) to `csv`: time_s followed by the probes.
/// `observer`, if given, sees the state of every row written (e.g. to write VTK frames).
RunResult runSimulation(const SimTK::MultibodySystem& system, const SimTK::State& initial,
                        const std::vector<Probe>& probes, const RunSettings& settings, std::ostream& csv,
                        const std::function<void(const SimTK::State&)>& observer = {});

}  // namespace flexmech

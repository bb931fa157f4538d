#include "flexmech/run/SimulationRunner.h"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <memory>
#include <cmath>
#include <ctime>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "flexmech/SimbodyHeaders.h"
#include "flexmech/run/GeneralizedAlphaStepper.h"
#include "flexmech/run/ProgressBar.h"

namespace flexmech {
namespace {

// CPU time of the calling thread: a run executes in one thread, and sweeps run
// several at once, so process CPU time would mix them.
double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string at(double t) {
  std::ostringstream out;
  out.precision(9);
  out << "at t = " << t << " s";
  return out.str();
}

// Writes one row; returns a failure message if a probe is not finite.
std::string writeRow(const SimTK::MultibodySystem& system, const SimTK::State& s, const std::vector<Probe>& probes,
                     std::ostream& csv) {
  system.realize(s, SimTK::Stage::Acceleration);
  // The shortest text that reads back as the same double (std::to_chars): exact,
  // and a fifth of the cost of a stream at 17 digits, which was 3 % of a modal run.
  std::string row;
  char buffer[32];
  auto append = [&](double v) { row.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, v).ptr); };
  append(s.getTime());
  std::string failure;
  for (const Probe& p : probes) {
    const double v = p.evaluate(s);
    if (!std::isfinite(v) && failure.empty()) failure = "probe '" + p.name + "' is not finite " + at(s.getTime());
    row += ',';
    append(v);
  }
  row += '\n';
  csv << row;
  csv.flush();  // a run that dies later keeps this row
  if (!csv) return "the CSV output failed " + at(s.getTime());
  return failure;
}

// The paper's method (Eq. 49 solved by classical RK4): four derivative evaluations
// per step, prescribed motion applied at every stage, constraints projected after
// the step to the constraint tolerance. A step that starts where a row was just
// written takes its first stage from that row's realization (writeRow realizes
// this very State, its y already prescribed and projected): the same derivative,
// one evaluation fewer, which is a fifth of the cost when rows are every step.
void stepRk4(const SimTK::MultibodySystem& system, SimTK::State& s, double h, double tolerance,
             IntegratorStatistics& stats) {
  const double t0 = s.getTime();
  const SimTK::Vector y0 = s.getY();
  auto derivative = [&](double t, const SimTK::Vector& y) {
    s.setTime(t);
    s.updY() = y;
    system.realize(s, SimTK::Stage::Time);
    system.prescribe(s);
    system.realize(s, SimTK::Stage::Acceleration);
    ++stats.realizations;
    return SimTK::Vector(s.getYDot());
  };
  const bool realized = s.getSystemStage() >= SimTK::Stage::Acceleration;
  const SimTK::Vector k1 = realized ? SimTK::Vector(s.getYDot()) : derivative(t0, y0);
  const SimTK::Vector k2 = derivative(t0 + h / 2, y0 + (h / 2) * k1);
  const SimTK::Vector k3 = derivative(t0 + h / 2, y0 + (h / 2) * k2);
  const SimTK::Vector k4 = derivative(t0 + h, y0 + h * k3);
  s.setTime(t0 + h);
  s.updY() = y0 + (h / 6) * (k1 + 2 * k2 + 2 * k3 + k4);
  system.realize(s, SimTK::Stage::Time);
  system.prescribe(s);
  system.project(s, tolerance);
  ++stats.stepsAttempted;
  ++stats.stepsTaken;
  ++stats.qProjections;
  ++stats.uProjections;
}

// Simbody's integrators catch a failing force evaluation, retry with smaller
// steps and finally report only that time could not advance. Evaluating the last
// good state just past its time usually throws the original reason again.
std::string diagnoseFailure(const SimTK::MultibodySystem& system, const SimTK::State& last) {
  SimTK::State probe = last;
  for (double dt : {0.0, 1e-9 * (1 + std::abs(last.getTime())), 1e-6 * (1 + std::abs(last.getTime()))}) {
    try {
      probe.setTime(last.getTime() + dt);
      system.realize(probe, SimTK::Stage::Acceleration);
    } catch (const std::exception& e) {
      return std::string("\n  underlying cause: ") + e.what();
    }
  }
  return "";
}

void copyStatistics(const SimTK::Integrator& integ, IntegratorStatistics& s) {
  s.stepsAttempted = integ.getNumStepsAttempted();
  s.stepsTaken = integ.getNumStepsTaken();
  s.errorTestFailures = integ.getNumErrorTestFailures();
  s.convergenceTestFailures = integ.getNumConvergenceTestFailures();
  s.realizations = integ.getNumRealizations();
  s.qProjections = integ.getNumQProjections();
  s.uProjections = integ.getNumUProjections();
  s.projectionFailures = integ.getNumProjectionFailures();
}

}  // namespace

void RunSettings::validate() const {
  if (!(duration > 0) || !std::isfinite(duration))
    throw std::invalid_argument("run: duration must be positive (got " + std::to_string(duration) + " s)");
  if (!(outputInterval > 0) || !std::isfinite(outputInterval) || outputInterval > duration)
    throw std::invalid_argument("run: output interval must be positive and at most the duration (got " +
                                std::to_string(outputInterval) + " s)");
  // The row count is a long: beyond this it overflows and the run "completes" with no rows.
  if (!(duration / outputInterval <= 1e12))
    throw std::invalid_argument("run: duration / output interval must be at most 1e12 rows (got " +
                                std::to_string(duration / outputInterval) + ")");
  if (!(cpuLimit >= 0) || !std::isfinite(cpuLimit))
    throw std::invalid_argument("run: cpu_limit must be zero (none) or positive (got " + std::to_string(cpuLimit) +
                                " s)");
  integrator.validate();
}

RunResult runSimulation(const SimTK::MultibodySystem& system, const SimTK::State& initial,
                        const std::vector<Probe>& probes, const RunSettings& settings, std::ostream& csv,
                        const std::function<void(const SimTK::State&)>& observer) {
  settings.validate();
  RunResult result;
  const double cpu0 = threadCpuSeconds();
  const auto wall0 = std::chrono::steady_clock::now();
  const double t0 = initial.getTime(), tEnd = t0 + settings.duration;
  const long outputs = std::lround(settings.duration / settings.outputInterval);
  ProgressBar progress(tEnd, stderr, settings.showProgress && isatty(fileno(stderr)));

  csv << "time_s";
  for (const Probe& p : probes) csv << ',' << p.name;
  csv << '\n';

  auto finish = [&](double t) {
    progress.finish();
    result.endTime = t;
    result.cpuSeconds = threadCpuSeconds() - cpu0;
    result.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return result;
  };

  SimTK::State s = initial;
  std::unique_ptr<SimTK::Integrator> integ;
  std::unique_ptr<SimTK::TimeStepper> stepper;
  std::unique_ptr<GeneralizedAlphaStepper> alpha;
  try {
    if (settings.integrator.isHandRolledRk4()) {
      system.realize(s, SimTK::Stage::Time);
      system.prescribe(s);
      system.project(s, settings.integrator.constraintTolerance);
    } else if (settings.integrator.isGeneralizedAlpha()) {
      GeneralizedAlphaOptions o;
      o.rhoInf = settings.integrator.rhoInf;
      o.accuracy = settings.integrator.accuracy;
      o.constraintTolerance = settings.integrator.constraintTolerance;
      o.newtonIterationLimit = settings.integrator.newtonIterationLimit;
      o.jacobianRefreshSteps = settings.integrator.jacobianRefreshSteps;
      alpha = std::make_unique<GeneralizedAlphaStepper>(system, o);
      alpha->initialize(s, result.statistics);
    } else {
      integ = makeIntegrator(system, settings.integrator);
      stepper = std::make_unique<SimTK::TimeStepper>(system, *integ);
      if (settings.cpuLimit > 0) {
        // Return to us every kCpuCheckSteps steps so the CPU limit can be checked;
        // the TimeStepper then also returns at the start of the interval, which
        // the loop below steps on from.
        integ->setInternalStepLimit(kCpuCheckSteps);
        stepper->setReportAllSignificantStates(true);
      }
      stepper->initialize(s);
    }
  } catch (const std::exception& e) {
    result.failure = std::string("initial state: ") + e.what();
    return finish(t0);
  }

  const SimTK::State* current = integ ? &integ->getState() : &s;
  auto overCpuLimit = [&] {
    if (settings.cpuLimit <= 0 || threadCpuSeconds() - cpu0 <= settings.cpuLimit) return false;
    std::ostringstream out;
    out << "CPU limit of " << settings.cpuLimit << " s reached " << at(current->getTime()) << " after "
        << (integ ? integ->getNumStepsTaken() : result.statistics.stepsTaken)
        << " steps (run.cpu_limit; the step the integrator needs may be far below the output interval)";
    result.failure = out.str();
    return true;
  };
  auto interrupted = [&] {
    if (!settings.interrupt || *settings.interrupt == 0) return false;
    result.interrupted = true;
    // A negative value is no signal: the caller asked (a progress callback, kInterruptedByCaller).
    if (*settings.interrupt < 0)
      result.failure = "interrupted by the caller " + at(current->getTime());
    else
      result.failure = "interrupted by signal " + std::to_string(*settings.interrupt) + " (" +
                       (*settings.interrupt == SIGTERM  ? "SIGTERM"
                        : *settings.interrupt == SIGINT ? "SIGINT"
                                                        : "signal") +
                       ") " + at(current->getTime());
    return true;
  };
  for (long k = 0; k <= outputs; ++k) {
    const double target = k == outputs ? tEnd : t0 + k * settings.outputInterval;
    try {
      if (k > 0) {
        if (integ) {
          do stepper->stepTo(target);
          while (settings.cpuLimit > 0 && integ->getTime() < target && !integ->isSimulationOver() && !overCpuLimit());
          if (result.failure.empty() && integ->isSimulationOver() && integ->getTime() < target * (1 - 1e-12)) {
            result.failure = "integrator ended " + at(integ->getTime()) + ": " +
                             SimTK::Integrator::getTerminationReasonString(integ->getTerminationReason());
          }
        } else {
          const double span = target - s.getTime();
          const long n = std::max(1L, static_cast<long>(std::ceil(span / settings.integrator.fixedStep - 1e-9)));
          for (long i = 0; i < n && !(i % kCpuCheckSteps == 0 && overCpuLimit()); ++i) {
            if (alpha)
              alpha->step(s, span / n, result.statistics);
            else
              stepRk4(system, s, span / n, settings.integrator.constraintTolerance, result.statistics);
          }
        }
      }
      if (result.failure.empty()) {
        const std::string bad = writeRow(system, *current, probes, csv);
        if (csv) ++result.rowsWritten;  // a row the stream refused is not kept
        // The observer writes files (VTK frames): its failure is the output's, not the integration's.
        if (observer) {
          try {
            observer(*current);
          } catch (const std::exception& e) {
            result.failure = std::string(e.what()) + " " + at(current->getTime());
          }
        }
        if (!bad.empty() && result.failure.empty()) result.failure = bad;
      }
    } catch (const std::exception& e) {
      result.failure = "integration failed " + at(current->getTime()) + ": " + e.what() +
                       (integ ? diagnoseFailure(system, *current) : std::string());
    }
    if (integ) copyStatistics(*integ, result.statistics);
    // Between intervals: an interval that needs few steps never reaches the
    // in-interval check above, so the limit is also looked at here.
    if (result.failure.empty() && k < outputs && !interrupted()) overCpuLimit();
    if (!result.failure.empty()) return finish(current->getTime());
    progress.update(current->getTime());
  }
  result.completed = true;
  return finish(current->getTime());
}

}  // namespace flexmech

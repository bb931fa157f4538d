// The simulation runner on a pendulum: rows and energy with Simbody's integrators,
// the hand-rolled RK4's fourth order, and failures that stop the run with a message
// naming the time while keeping the rows written before.
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <sstream>
#include <stdexcept>

#include "flexmech/SimbodyHeaders.h"
#include "flexmech/run/ProgressBar.h"
#include "flexmech/run/SimulationRunner.h"

using namespace flexmech;

namespace {

// Throws from the force evaluation once t passes a limit, as a force element
// does when it meets a value it cannot handle.
class FailingForce : public SimTK::Force::Custom::Implementation {
 public:
  explicit FailingForce(double after) : after_(after) {}
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector&) const override {
    if (s.getTime() > after_) throw std::runtime_error("test force: value out of range");
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  double after_;
};

struct Pendulum {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::MobilizedBody::Pin body;
  SimTK::State state;

  explicit Pendulum(double failAfter = 1e300) {
    SimTK::Force::Gravity(forces, matter, -SimTK::YAxis, 9.81);
    if (failAfter < 1e300) SimTK::Force::Custom(forces, new FailingForce(failAfter));
    body =
        SimTK::MobilizedBody::Pin(matter.Ground(), SimTK::Transform(),
                                  SimTK::Body::Rigid(SimTK::MassProperties(1.0, SimTK::Vec3(0), SimTK::Inertia(1e-3))),
                                  SimTK::Transform(SimTK::Vec3(0, 1, 0)));
    state = system.realizeTopology();
    body.setOneQ(state, 0, 0.5);
  }
  std::vector<Probe> probes() const {
    return {{"angle_rad", [this](const SimTK::State& s) { return body.getOneQ(s, 0); }},
            {"energy_J", [this](const SimTK::State& s) { return system.calcEnergy(s); }}};
  }
};

std::vector<std::vector<double>> parseCsv(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

RunSettings settings(const std::string& type, double accuracy, double fixedStep = 0) {
  RunSettings r;
  r.duration = 2.0;
  r.outputInterval = 0.01;
  r.integrator.type = type;
  r.integrator.accuracy = accuracy;
  r.integrator.fixedStep = fixedStep;
  r.showProgress = false;
  return r;
}

}  // namespace

TEST(SimulationRunner, WritesRowsAndConservesEnergy) {
  for (const char* type : {"rk-merson", "rk-feldberg", "cpodes", "verlet"}) {
    Pendulum p;
    std::ostringstream csv;
    const RunResult r = runSimulation(p.system, p.state, p.probes(), settings(type, 1e-8), csv);
    ASSERT_TRUE(r.completed) << type << ": " << r.failure;
    EXPECT_EQ(csv.str().substr(0, csv.str().find('\n')), "time_s,angle_rad,energy_J");
    const auto rows = parseCsv(csv.str());
    ASSERT_EQ(rows.size(), 201u) << type;
    EXPECT_NEAR(rows.back()[0], 2.0, 1e-12);
    const double e0 = rows.front()[2];
    for (const auto& row : rows) EXPECT_NEAR(row[2], e0, 1e-5 * std::abs(e0)) << type << " t = " << row[0];
    EXPECT_GT(r.statistics.stepsTaken, 0) << type;
    EXPECT_GT(r.statistics.realizations, r.statistics.stepsTaken) << type;
  }
}

TEST(SimulationRunner, HandRolledRk4IsFourthOrder) {
  // Reference: RK-Merson at a very tight tolerance. The error at t = 2 s must fall
  // by 2^4 = 16 when the step is halved.
  Pendulum ref;
  std::ostringstream refCsv;
  ASSERT_TRUE(runSimulation(ref.system, ref.state, ref.probes(), settings("rk-merson", 1e-12), refCsv).completed);
  const double exact = parseCsv(refCsv.str()).back()[1];
  double errors[2];
  const double steps[2] = {0.01, 0.005};
  for (int i = 0; i < 2; ++i) {
    Pendulum p;
    std::ostringstream csv;
    const RunResult r = runSimulation(p.system, p.state, p.probes(), settings("rk4-fixed", 1e-6, steps[i]), csv);
    ASSERT_TRUE(r.completed) << r.failure;
    EXPECT_EQ(r.statistics.stepsTaken, std::lround(2.0 / steps[i]));
    errors[i] = std::abs(parseCsv(csv.str()).back()[1] - exact);
  }
  EXPECT_NEAR(std::log2(errors[0] / errors[1]), 4.0, 0.3) << errors[0] << " " << errors[1];
}

// A step that starts at a row reuses the row's realization as its first stage:
// with a row every step, three evaluations per step instead of four, and the same
// trajectory as rows every ten steps (where nine steps in ten evaluate all four).
TEST(SimulationRunner, HandRolledRk4TakesItsFirstStageFromTheRowJustWritten) {
  const double h = 1e-3;
  auto run = [&](double outputInterval, std::vector<std::vector<double>>& rows) {
    Pendulum p;
    RunSettings s = settings("rk4-fixed", 1e-6, h);
    s.duration = 0.2;
    s.outputInterval = outputInterval;
    std::ostringstream csv;
    const RunResult r = runSimulation(p.system, p.state, p.probes(), s, csv);
    EXPECT_TRUE(r.completed) << r.failure;
    rows = parseCsv(csv.str());
    return r.statistics;
  };
  std::vector<std::vector<double>> everyStep, everyTen;
  const IntegratorStatistics a = run(h, everyStep);
  const IntegratorStatistics b = run(10 * h, everyTen);
  ASSERT_EQ(a.stepsTaken, 200);
  ASSERT_EQ(b.stepsTaken, 200);
  EXPECT_EQ(a.realizations, 3 * 200);
  EXPECT_EQ(b.realizations, 4 * 200 - 20);  // the 20 steps that start at a row
  ASSERT_EQ(everyTen.size(), 21u);
  for (size_t k = 0; k < everyTen.size(); ++k) {
    ASSERT_NEAR(everyTen[k][0], everyStep[10 * k][0], 1e-12);
    // Not bit for bit: the runner splits each output interval into equal steps, so the
    // two runs' step sizes differ in the last bits. A stale first stage would be off by O(h).
    EXPECT_NEAR(everyTen[k][1], everyStep[10 * k][1], 1e-13) << "angle at row " << k;
  }
}

TEST(SimulationRunner, ThrowingForceStopsWithTimeAndKeepsRows) {
  Pendulum p(0.3);
  std::ostringstream csv;
  const RunResult r = runSimulation(p.system, p.state, p.probes(), settings("rk-merson", 1e-6), csv);
  EXPECT_FALSE(r.completed);
  EXPECT_NE(r.failure.find("integration failed at t = "), std::string::npos) << r.failure;
  EXPECT_NE(r.failure.find("value out of range"), std::string::npos) << r.failure;
  const auto rows = parseCsv(csv.str());
  EXPECT_EQ(static_cast<int>(rows.size()), r.rowsWritten);
  EXPECT_GE(rows.size(), 30u);  // every row up to t = 0.29 s was kept
  EXPECT_LE(rows.back()[0], 0.3 + 1e-12);
}

TEST(SimulationRunner, NonFiniteProbeStopsTheRun) {
  Pendulum p;
  auto probes = p.probes();
  probes.push_back({"bad", [](const SimTK::State& s) { return s.getTime() >= 0.5 ? std::nan("") : 1.0; }});
  std::ostringstream csv;
  const RunResult r = runSimulation(p.system, p.state, probes, settings("rk3", 1e-6), csv);
  EXPECT_FALSE(r.completed);
  EXPECT_NE(r.failure.find("probe 'bad' is not finite at t = 0.5"), std::string::npos) << r.failure;
  EXPECT_EQ(parseCsv(csv.str()).size(), 51u);  // rows 0 .. 0.5 s, the last one showing the NaN
}

TEST(SimulationRunner, RejectsBadSettings) {
  Pendulum p;
  std::ostringstream csv;
  RunSettings s = settings("rk-mersen", 1e-6);
  try {
    runSimulation(p.system, p.state, p.probes(), s, csv);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown type 'rk-mersen' (allowed: rk-merson"), std::string::npos);
  }
  EXPECT_THROW(runSimulation(p.system, p.state, p.probes(), settings("rk4-fixed", 1e-6, 0), csv),
               std::invalid_argument);
  s = settings("rk-merson", 1e-6);
  s.duration = -1;
  EXPECT_THROW(runSimulation(p.system, p.state, p.probes(), s, csv), std::invalid_argument);
  s = settings("rk-merson", 1e-6);
  s.integrator.orderLimit = 2;  // only for cpodes
  EXPECT_THROW(runSimulation(p.system, p.state, p.probes(), s, csv), std::invalid_argument);
}

TEST(ProgressBar, FormatsTimeRateAndEta) {
  const ProgressBar bar(0.2, stderr, false);
  EXPECT_FALSE(bar.isEnabled());
  const std::string line = bar.formatLine(0.05, 10.0);  // 0.005 sim-s per wall second: 30 s left
  EXPECT_NE(line.find(" 25%"), std::string::npos) << line;
  EXPECT_NE(line.find("t = 0.05 / 0.2 s"), std::string::npos) << line;
  EXPECT_NE(line.find("ETA 0:30"), std::string::npos) << line;
}

// run.cpu_limit (issue 8): a generous limit changes nothing, bit for bit (the
// integrator only returns to the runner every kCpuCheckSteps steps); a run that
// needs more CPU than its limit stops with a message naming the limit and the
// time reached, keeping its rows.
TEST(SimulationRunner, CpuLimitEndsLongRunsClearlyAndChangesNothingElse) {
  for (const char* type : {"rk-merson", "cpodes", "rk4-fixed"}) {
    SCOPED_TRACE(type);
    Pendulum free, limited;
    RunSettings s = settings(type, 1e-6, std::string(type) == "rk4-fixed" ? 1e-3 : 0);
    std::ostringstream a, b;
    const RunResult ra = runSimulation(free.system, free.state, free.probes(), s, a);
    s.cpuLimit = 1000;
    const RunResult rb = runSimulation(limited.system, limited.state, limited.probes(), s, b);
    ASSERT_TRUE(ra.completed && rb.completed) << rb.failure;
    EXPECT_EQ(a.str(), b.str());
    EXPECT_EQ(ra.statistics.stepsTaken, rb.statistics.stepsTaken);
  }
  Pendulum p;
  RunSettings s = settings("rk-merson", 1e-13);  // tiny steps: far more than 1 ms of CPU for 2 s
  s.duration = 200;
  s.outputInterval = 100;
  s.cpuLimit = 1e-3;
  std::ostringstream csv;
  const RunResult r = runSimulation(p.system, p.state, p.probes(), s, csv);
  EXPECT_FALSE(r.completed);
  EXPECT_NE(r.failure.find("CPU limit of 0.001 s reached at t = "), std::string::npos) << r.failure;
  EXPECT_LT(r.endTime, 100);
  EXPECT_EQ(r.rowsWritten, 1);  // the start row
  EXPECT_LT(r.cpuSeconds, 1.0);
  s.cpuLimit = -1;
  EXPECT_THROW(s.validate(), std::invalid_argument);
}

// Issue 15: the limit also holds when every output interval needs only a few
// steps (the in-interval check never ran), and an interrupt flag (a signal
// handler's) ends the run at the next output interval with its rows.
TEST(SimulationRunner, CpuLimitHoldsWhenEachIntervalNeedsFewSteps) {
  Pendulum p;
  RunSettings s = settings("rk-merson", 1e-6);
  s.duration = 1e5;  // about 2e7 rows of one or two steps each: far more than 0.05 s of CPU
  s.outputInterval = 5e-3;
  s.cpuLimit = 0.05;
  std::ostringstream csv;
  const RunResult r = runSimulation(p.system, p.state, p.probes(), s, csv);
  EXPECT_FALSE(r.completed);
  EXPECT_NE(r.failure.find("CPU limit of 0.05 s reached"), std::string::npos) << r.failure;
  EXPECT_LT(r.cpuSeconds, 2.0);
  EXPECT_EQ(static_cast<size_t>(r.rowsWritten), parseCsv(csv.str()).size());
}

TEST(SimulationRunner, InterruptFlagEndsTheRunBetweenIntervalsKeepingRows) {
  Pendulum p;
  volatile std::sig_atomic_t flag = 0;
  RunSettings s = settings("rk-merson", 1e-6);
  s.interrupt = &flag;
  std::ostringstream csv;
  int rows = 0;
  // The observer sees each row: raise the flag at the fifth, as a signal would.
  const RunResult r = runSimulation(p.system, p.state, p.probes(), s, csv, [&](const SimTK::State&) {
    if (++rows == 5) flag = SIGTERM;
  });
  EXPECT_FALSE(r.completed);
  EXPECT_TRUE(r.interrupted);
  EXPECT_EQ(r.rowsWritten, 5);
  EXPECT_EQ(parseCsv(csv.str()).size(), 5u);
  EXPECT_NEAR(r.endTime, 0.04, 1e-12);
  EXPECT_NE(r.failure.find("SIGTERM"), std::string::npos) << r.failure;
}

TEST(SimulationRunner, FailingCsvStreamEndsTheRun) {
  Pendulum p;
  std::ostringstream csv;
  csv.setstate(std::ios::badbit);  // as a full disk leaves an ofstream
  const RunResult r = runSimulation(p.system, p.state, p.probes(), settings("rk-merson", 1e-6), csv);
  EXPECT_FALSE(r.completed);
  EXPECT_EQ(r.rowsWritten, 0);
  EXPECT_NE(r.failure.find("CSV output failed at t = 0"), std::string::npos) << r.failure;
}

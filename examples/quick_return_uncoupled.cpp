// The paper's uncoupled quick-return scene (Fig. 7): crank driven at constant
// 100 rad/s, every deflection at O held zero, flexible rod of 6 Timoshenko elements
// (the paper's data, validation/paper/PaperQuickReturn.h), started undeformed on the rigid kinematics at crank
// angle 0, run for five crank revolutions. Writes the tip deflections u, v, w, beta,
// gamma at B in the paper's rod frame (Eq. (29) from the crank angle) to CSV, with
// the joint station, the constraint residual and the energy balance.
//
//   quick_return_uncoupled [--elements N] [--crank-ratio r] [--revolutions n]
//                          [--printed-eq28] [--no-eq33] [--smoothing f]
//                          [--convergence] [--out file.csv]
//
// --convergence runs 2, 4, 6, 8 and 16 elements and prints the peak tip v of each and
// its largest difference from the 16-element history.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "flexmech/machines/QuickReturnMechanism.h"
#include "paper/PaperQuickReturn.h"

namespace fm = flexmech;

namespace {

struct Result {
  std::vector<double> t, v;
  double peakV = 0, worstResidual = 0, worstBalance = 0, cpu = 0;
  int steps = 0, failures = 0;
};

Result runScene(const fm::QuickReturnOptions& o, double revolutions, const char* csvPath) {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  fm::QuickReturnMechanism mech(matter, forces, o);
  SimTK::State state = system.realizeTopology();
  mech.initialize(state);
  system.realize(state, SimTK::Stage::Acceleration);
  const fm::MechanismEnergy e0 = mech.calcEnergy(state);

  SimTK::RungeKuttaMersonIntegrator integ(system);
  integ.setAccuracy(1e-6);
  integ.setConstraintTolerance(1e-9);
  SimTK::TimeStepper ts(system, integ);
  ts.initialize(state);
  FILE* csv = csvPath ? std::fopen(csvPath, "w") : nullptr;
  if (csvPath && !csv) {
    std::fprintf(stderr, "cannot write %s\n", csvPath);
    std::exit(1);
  }
  if (csv)
    std::fprintf(csv,
                 "t,crank_angle,u,v,w,beta,gamma,joint_station,residual,kinetic,elastic,drive_work,"
                 "balance_error,joint_force_on_rod_y,joint_force_on_rod_z\n");
  const double T = revolutions * 2 * M_PI / o.crankSpeed, dt = 1e-4;
  const int n = static_cast<int>(std::lround(T / dt));
  Result r;
  const auto start = std::chrono::steady_clock::now();
  for (int k = 1; k <= n; ++k) {
    ts.stepTo(k * dt);
    const SimTK::State& s = integ.getState();
    system.realize(s, SimTK::Stage::Acceleration);
    const fm::TipDeflection tip = mech.calcTipDeflection(s);
    const fm::MechanismEnergy e = mech.calcEnergy(s);
    const double balance = e.kinetic + e.elastic - e0.kinetic - e0.elastic - e.driveWork;
    const double res = mech.calcResidual(s);
    r.t.push_back(s.getTime());
    r.v.push_back(tip.v);
    r.peakV = std::max(r.peakV, std::abs(tip.v));
    r.worstResidual = std::max(r.worstResidual, res);
    r.worstBalance = std::max(r.worstBalance, std::abs(balance));
    if (csv) {
      const SimTK::Vec3 f = mech.calcJointForceOnRod(s);
      std::fprintf(csv, "%.6f,%.6f,%.6e,%.6e,%.6e,%.6e,%.6e,%.8f,%.3e,%.6e,%.6e,%.6e,%.3e,%.6e,%.6e\n", s.getTime(),
                   mech.calcCrankAngle(s), tip.u, tip.v, tip.w, tip.beta, tip.gamma, mech.calcJointState(s).station,
                   res, e.kinetic, e.elastic, e.driveWork, balance, f[1], f[2]);
    }
  }
  if (csv) std::fclose(csv);
  r.cpu = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.steps = integ.getNumStepsTaken();
  r.failures = integ.getNumErrorTestFailures();
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  fm::QuickReturnOptions o = fm::paper::quickReturnOptions();
  int elements = 6;
  double ratio = 0.01, revolutions = 5;
  bool convergence = false;
  std::string out = "quick_return_uncoupled.csv";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--elements")
      elements = std::atoi(next());
    else if (a == "--crank-ratio")
      ratio = std::atof(next());
    else if (a == "--revolutions")
      revolutions = std::atof(next());
    else if (a == "--printed-eq28")
      o.formula = fm::RodAngleFormula::PrintedEq28;
    else if (a == "--no-eq33")
      o.rotationalCondition = false;
    else if (a == "--smoothing")
      o.smoothing = std::atof(next());
    else if (a == "--convergence")
      convergence = true;
    else if (a == "--out")
      out = next();
    else {
      std::fprintf(stderr, "unknown option %s (see the header of quick_return_uncoupled.cpp)\n", a.c_str());
      return 2;
    }
  }
  o.crankLength = ratio * o.pivotDistance;
  try {
    if (!convergence) {
      o.rod = fm::paper::rodDescription(elements);
      const Result r = runScene(o, revolutions, out.c_str());
      std::printf(
          "uncoupled quick-return, %d elements, l_c = %.3g l_g, %.3g revolutions at %.0f rad/s (%s):\n"
          "  peak |tip v| = %.4e m, max residual %.2e, max |dE - W| %.2e J, %d steps, %d error-test "
          "failures, %.1f s\n  wrote %s\n",
          elements, ratio, revolutions, o.crankSpeed, fm::toString(o.formula), r.peakV, r.worstResidual, r.worstBalance,
          r.steps, r.failures, r.cpu, out.c_str());
      return 0;
    }
    const int meshes[5] = {2, 4, 6, 8, 16};
    std::vector<Result> results;
    for (int m : meshes) {
      o.rod = fm::paper::rodDescription(m);
      results.push_back(runScene(o, revolutions, nullptr));
    }
    std::printf(
        "| elements | peak |tip v| [m] | max |v - v16| [m] | of peak16 | steps | cpu [s] "
        "|\n|---|---|---|---|---|---|\n");
    for (size_t i = 0; i < results.size(); ++i) {
      double d = 0;
      for (size_t k = 0; k < results[i].v.size(); ++k) d = std::max(d, std::abs(results[i].v[k] - results.back().v[k]));
      std::printf("| %d | %.4e | %.3e | %.2f %% | %d | %.1f |\n", meshes[i], results[i].peakV, d,
                  100 * d / results.back().peakV, results[i].steps, results[i].cpu);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}

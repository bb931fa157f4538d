// reference_run: runs the paper's own formulation (validation/reference) for the coupled
// and the uncoupled scene and writes, per scene, a CSV of the rod tip deflections at B
// (rod frame of Eq. (29)), the joint position and the energies, and a JSON record of the
// parameters, the step, the CPU time and the peaks.
//
// usage: reference_run [--duration 0.2] [--step 4e-6] [--every 50] [--out DIR]
//                      [--E-shaft 207e9] [--printed-eq28] [--no-rdot] [--scene both|coupled|uncoupled]
//                      [--lc-ratio 0.01] [--regions 4 2] [--free-drive] [--uncoupled-crank-speed -100]
//                      [--kb 1e6] [--cb 3000] [--te 0]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "flexmech_reference/ParametersJson.h"
#include "flexmech_reference/ReferenceModel.h"

using namespace flexmech_reference;

namespace {

nlohmann::json runScene(ReferenceParameters p, bool coupled, double duration, double step, int every,
                        const std::filesystem::path& out) {
  p.coupled = coupled;
  const ReferenceModel model(p);
  const std::string name = coupled ? "coupled" : "uncoupled";
  std::ofstream csv(out / ("reference_" + name + ".csv"));
  csv << "time,tip_u,tip_v,tip_w,tip_beta,tip_gamma,crank_angle,joint_x_r1,rod_angle,"
         "kinetic,potential,jacobi_H,drive_power,drive_work,nc_power,nc_work,energy_residual,"
         "tip_v_pin,tip_w_pin,tip_beta_pin,tip_gamma_pin\n";
  csv.precision(10);
  double peakVpin = 0, peakV = 0, peakVt = 0, peakW = 0, peakU = 0, peakGamma = 0, peakBeta = 0, maxResidual = 0;
  double H0 = 0;
  const int tip = model.tipNode();
  const std::clock_t c0 = std::clock();
  const auto w0 = std::chrono::steady_clock::now();
  simulate(model, duration, step, every, [&](const Sample& s) {
    if (s.t == 0) H0 = s.energy.jacobi;
    const double u = s.Q[model.rodIndex(tip, 0)], v = s.Q[model.rodIndex(tip, 1)], w = s.Q[model.rodIndex(tip, 2)],
                 b = s.Q[model.rodIndex(tip, 3)], g = s.Q[model.rodIndex(tip, 4)];
    const double residual = s.energy.jacobi - H0 - s.driveWork - s.ncWork;
    // Displaced-pin frame (NOTES.md, "Gaps"): remove the rigid rotation about A that the
    // joint-node deflection (the shaft's motion at the crank, Eqs. (31)-(33)) imposes.
    const double vJ = s.Q[model.rodIndex(model.jointNode(), 1)], wJ = s.Q[model.rodIndex(model.jointNode(), 2)];
    const double L = p.rodLength, xr1 = s.jointPosition;
    const double vPin = v - vJ * L / xr1, wPin = w - wJ * L / xr1;
    const double gPin = g - vJ / xr1, bPin = b + wJ / xr1;
    peakVpin = std::max(peakVpin, std::abs(vPin));
    if (std::abs(v) > std::abs(peakV)) {
      peakV = v;
      peakVt = s.t;
    }
    peakW = std::max(peakW, std::abs(w));
    peakU = std::max(peakU, std::abs(u));
    peakGamma = std::max(peakGamma, std::abs(g));
    peakBeta = std::max(peakBeta, std::abs(b));
    maxResidual = std::max(maxResidual, std::abs(residual));
    csv << s.t << ',' << u << ',' << v << ',' << w << ',' << b << ',' << g << ',' << s.crankAngle << ','
        << s.jointPosition << ',' << s.rodAngle << ',' << s.energy.kinetic << ',' << s.energy.potential << ','
        << s.energy.jacobi << ',' << s.energy.drivePower << ',' << s.driveWork << ',' << s.energy.ncPower << ','
        << s.ncWork << ',' << residual << ',' << vPin << ',' << wPin << ',' << bPin << ',' << gPin << '\n';
  });
  const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  std::printf(
      "%-9s peak |v| = %.6e m at t = %.5f s (pin frame %.3e), |w| %.3e, |u| %.3e, |gamma| %.3e, |beta| %.3e; "
      "max |energy residual| %.3e J; CPU %.2f s (%.1f s per simulated s)\n",
      name.c_str(), std::abs(peakV), peakVt, peakVpin, peakW, peakU, peakGamma, peakBeta, maxResidual, cpu,
      cpu / duration);
  return {{"scene", name},
          {"parameters", calcParametersJson(p)},
          {"crank_speed", model.getCrankSpeed()},
          {"duration", duration},
          {"step", step},
          {"output_every", every},
          {"independent_coordinates", model.getNumIndependent()},
          {"cpu_seconds", cpu},
          {"wall_seconds", wall},
          {"cpu_seconds_per_simulated_second", cpu / duration},
          {"peak_tip_v", peakV},
          {"peak_tip_v_time", peakVt},
          {"peak_abs_tip_w", peakW},
          {"peak_abs_tip_u", peakU},
          {"peak_abs_tip_v_displaced_pin_frame", peakVpin},
          {"peak_abs_tip_gamma", peakGamma},
          {"peak_abs_tip_beta", peakBeta},
          {"max_abs_energy_residual_J", maxResidual},
          {"csv", (out / ("reference_" + name + ".csv")).string()}};
}

}  // namespace

int main(int argc, char** argv) {
  double duration = 0.2, step = 4e-6;
  int every = 50;
  std::filesystem::path out = ".";
  std::string scene = "both";
  ReferenceParameters p;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "missing value after " << a << "\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--duration")
      duration = std::stod(next());
    else if (a == "--step")
      step = std::stod(next());
    else if (a == "--every")
      every = std::stoi(next());
    else if (a == "--out")
      out = next();
    else if (a == "--scene")
      scene = next();
    else if (a == "--E-shaft")
      p.shaftE = std::stod(next());
    else if (a == "--lc-ratio")
      p.lc = std::stod(next()) * p.lg;
    else if (a == "--regions") {
      p.regionA = std::stoi(next());
      p.regionB = std::stoi(next());
    } else if (a == "--printed-eq28")
      p.angleLaw = RodAngleLaw::PrintedEq28;
    else if (a == "--no-rdot")
      p.keepRdot = false;
    else if (a == "--free-drive")
      p.drive = DriveModel::Free;
    else if (a == "--uncoupled-crank-speed")
      p.uncoupledCrankSpeed = std::stod(next());
    else if (a == "--kb")
      p.bearingK = std::stod(next());
    else if (a == "--cb")
      p.bearingC = std::stod(next());
    else if (a == "--te")
      p.transmissionError = std::stod(next());
    else if (a == "--help") {
      std::cout
          << "reference_run [--duration s] [--step s] [--every n] [--out dir] [--scene both|coupled|uncoupled]\n"
             "              [--E-shaft Pa] [--lc-ratio r] [--regions n m] [--printed-eq28] [--no-rdot] [--free-drive]\n"
             "              [--uncoupled-crank-speed rad/s] [--kb N/m] [--cb N s/m] [--te m]\n";
      return 0;
    } else {
      std::cerr << "unknown option " << a << "\n";
      return 2;
    }
  }
  std::filesystem::create_directories(out);
  nlohmann::json record;
  record["program"] = "reference_run";
  record["formulation"] = "validation/reference/README.md";
  record["scenes"] = nlohmann::json::array();
  try {
    if (scene == "both" || scene == "coupled")
      record["scenes"].push_back(runScene(p, true, duration, step, every, out));
    if (scene == "both" || scene == "uncoupled")
      record["scenes"].push_back(runScene(p, false, duration, step, every, out));
  } catch (const std::exception& e) {
    std::cerr << "reference_run: " << e.what() << "\n";
    return 1;
  }
  std::ofstream(out / "reference_run.json") << record.dump(2) << "\n";
  return 0;
}

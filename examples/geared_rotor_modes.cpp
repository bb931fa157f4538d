// The paper's geared rotor-bearing system (section 2.1; the data of its section 3,
// validation/paper/PaperGearedRotor.h, with E = 207 GPa for the misprinted 20.7 GPa) built from the flexmech Simbody parts, linearized about steady
// spin: its first ten natural frequencies at 100 rad/s, a Campbell diagram and
// the critical speeds for 1x (unbalance) and 28x (tooth passing).
//
//   geared_rotor_modes OUTPUT_DIR [--speed RAD_S] [--printed-modulus]
//                                 [--campbell-max RAD_S] [--campbell-points N]
//
// Drive: prescribed constant speed at station 1 (node 0 of the driving shaft),
// the default for the paper's scenes (the paper does not say what holds the
// speed: an assumption). --printed-modulus uses the misprinted E = 20.7 GPa.
//
// Two sets of frequencies are written, because the paper's bearings are
// overdamped for the rigid-shaft modes (c = 3000 N s/m against k = 1e6 N/m
// and about 4 kg per shaft gives zeta ~ 1):
//   modes_damped.csv     the system as given, the ten roots of lowest natural
//                        frequency |lambda|: omega_d, |lambda|, damping ratio, whirl
//   modes_undamped.csv   bearing and mesh damping set to zero (gyroscopics
//                        kept): the Campbell-diagram frequencies
//   campbell.csv, critical_speeds.csv   undamped, over the speed range
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "flexmech/analyses/Campbell.h"
#include "paper/PaperGearedRotor.h"

namespace {

// The n modes of lowest natural frequency |lambda| (overdamped roots included:
// with the paper's bearing damping several rigid-shaft modes have zeta ~ 1 and
// a damped frequency near zero, so ordering by omega_d would mislead).
std::vector<flexmech::ComplexMode> firstModes(std::vector<flexmech::ComplexMode> all, int n) {
  std::stable_sort(all.begin(), all.end(),
                   [](const auto& a, const auto& b) { return a.naturalFrequency < b.naturalFrequency; });
  std::vector<flexmech::ComplexMode> out;
  for (const auto& m : all)
    if (m.naturalFrequency > 1e-6 && static_cast<int>(out.size()) < n) out.push_back(m);
  return out;
}

// Oscillating modes by damped frequency, for the Campbell diagram.
std::vector<flexmech::ComplexMode> oscillating(const std::vector<flexmech::ComplexMode>& all, int n) {
  std::vector<flexmech::ComplexMode> out;
  for (const auto& m : all)
    if (m.dampedFrequency > 1e-6 && static_cast<int>(out.size()) < n) out.push_back(m);
  return out;
}

void writeModes(const std::string& path, const std::vector<flexmech::ComplexMode>& modes, const char* title) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write '" + path + "'");
  f.precision(10);
  f << "mode,damped_rad_s,damped_Hz,natural_rad_s,natural_Hz,damping_ratio,whirl\n";
  std::printf("%s\n  mode   omega_d [rad/s]   f_d [Hz]   omega_n [rad/s]   f_n [Hz]     zeta     whirl\n", title);
  for (size_t k = 0; k < modes.size(); ++k) {
    const auto& m = modes[k];
    f << k + 1 << "," << m.dampedFrequency << "," << m.dampedFrequency / (2 * M_PI) << "," << m.naturalFrequency << ","
      << m.naturalFrequency / (2 * M_PI) << "," << m.dampingRatio << "," << toString(m.whirl) << "\n";
    std::printf("  %4zu  %15.4f  %10.4f  %15.4f  %10.4f  %8.5f  %s%s\n", k + 1, m.dampedFrequency,
                m.dampedFrequency / (2 * M_PI), m.naturalFrequency, m.naturalFrequency / (2 * M_PI), m.dampingRatio,
                toString(m.whirl), m.dampingRatio > 0.99 ? " (overdamped)" : "");
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 2) {
      std::fprintf(stderr,
                   "usage: %s OUTPUT_DIR [--speed RAD_S] [--printed-modulus] "
                   "[--campbell-max RAD_S] [--campbell-points N]\n",
                   argv[0]);
      return 2;
    }
    const std::string dir = argv[1];
    flexmech::GearedRotorParameters p;
    double campbellMax = 3000;
    int campbellPoints = 61;
    for (int i = 2; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() {
        if (i + 1 >= argc) throw std::invalid_argument("option " + a + " needs a value");
        return std::string(argv[++i]);
      };
      if (a == "--speed")
        p.speed = std::stod(value());
      else if (a == "--printed-modulus")
        p.youngsModulus = 20.7e9;
      else if (a == "--campbell-max")
        campbellMax = std::stod(value());
      else if (a == "--campbell-points")
        campbellPoints = std::stoi(value());
      else
        throw std::invalid_argument("unknown option '" + a + "'");
    }
    std::printf(
        "Paper's geared rotor: E = %.4g Pa, speed %.6g rad/s at station 1 (prescribed), "
        "%d teeth each, k_h = %.3g N/m, bearings k = %.3g N/m, c = %.4g N s/m\n",
        p.youngsModulus, p.speed, p.mesh.teeth1, p.mesh.meshStiffness, p.bearingStiffness(0, 0),
        p.bearingDamping(0, 0));

    flexmech::PaperGearedRotor damped(p);
    writeModes(dir + "/modes_damped.csv", firstModes(damped.getRotorModel().calcModes(p.speed), 10),
               "First ten modes, damped system:");

    flexmech::GearedRotorParameters u = p;
    u.bearingDamping.setZero();
    u.mesh.meshDamping = 0;
    flexmech::PaperGearedRotor undamped(u);
    const flexmech::RotorModel& model = undamped.getRotorModel();
    writeModes(dir + "/modes_undamped.csv", firstModes(model.calcModes(p.speed), 10),
               "First ten natural frequencies, bearing and mesh damping removed (gyroscopics kept):");

    std::vector<double> speeds;
    for (int j = 0; j < campbellPoints; ++j) speeds.push_back(campbellMax * j / (campbellPoints - 1));
    const auto diagram = flexmech::calcCampbellDiagram(
        [&](double w) { return oscillating(model.calcModes(w, flexmech::LinearizationMethod::ForceElements), 10); },
        speeds, 10);
    flexmech::writeCampbellCsv(diagram, dir + "/campbell.csv");
    const double toothPassing = p.mesh.teeth1;
    const auto critical = flexmech::findCriticalSpeeds(diagram, {1.0, toothPassing});
    std::ofstream f(dir + "/critical_speeds.csv");
    f.precision(10);
    f << "order,mode,speed_rad_s,frequency_rad_s,whirl\n";
    std::printf("Critical speeds up to %.6g rad/s (orders 1 and %.0f):\n", campbellMax, toothPassing);
    for (const auto& c : critical) {
      f << c.order << "," << c.mode + 1 << "," << c.speed << "," << c.frequency << "," << toString(c.whirl) << "\n";
      std::printf("  order %4.0f  mode %2d  speed %10.3f rad/s  frequency %11.3f rad/s  %s\n", c.order, c.mode + 1,
                  c.speed, c.frequency, toString(c.whirl));
    }
    std::printf("CSV files written to %s\n", dir.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "geared_rotor_modes: %s\n", e.what());
    return 1;
  }
}

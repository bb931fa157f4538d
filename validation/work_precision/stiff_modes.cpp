// stiff_modes: the highest natural frequency omega_max retained by the paper's rod
// and shaft meshes, against element count and bearing stiffness (issue 8, item 3).
//
// Explicit integrators are stable only for h * omega_max below a method constant
// (classical RK4: 2.83 on the imaginary axis), whatever accuracy is asked; the
// work-precision study compares the step the integrators settle at with
// these numbers. Element layer only (pure Eigen, no Simbody): the node mass is
// the plugin's default (kDefaultNodeMass, rigid half elements), the same node
// inertia the Simbody bodies carry.
//
//   rod    the paper's rod (L = 1 m, E = 70 GPa, G = 80 GPa, K' = 0.886,
//          I = 0.5208e-6 m^4, rho A = 7.15 kg/m), n equal elements, pinned at A
//          (u = v = w = beta = 0 at node 0; the node carries u v w beta gamma),
//          no joint (the joint removes three coordinates of one node: it lowers
//          omega_max little)
//   shaft  the paper's driven shaft (stations 0, 0.0635, 0.127, 0.1905, 0.254,
//          0.284 m, solid circle r = 0.0185 m, steel E = 207 GPa, G = 79.5 GPa,
//          7800 kg/m^3, K' = 0.886, gear 1.84 kg, I_P 0.0018, I_D 0.0009 kg m^2
//          at 0.127 m), the paper's five coordinates per node (V W B Gamma and
//          torsion), bearings k at 0 and 0.254 m, each element split into `split`
//          equal elements
//
// With a second file, the opt-in approximation the issue asks about is measured
// before it is offered: the shafts' and the rod's rotary (diametral) inertia
// rho*I scaled by s, its omega_max and how far it moves the lowest eight
// frequencies (the approximation's own error).
//
// usage: stiff_modes OUT.csv [SCALING.csv]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "flexmech/element/Element.h"

using namespace flexmech;

namespace {

UndampedModes modesOf(const BeamModel& model) {
  const SystemMatrices s = model.assemble(kDefaultNodeMass);
  return calcUndampedModes(s.M, s.K);
}
double highest(const BeamModel& model) {
  const UndampedModes m = modesOf(model);
  return m.omega(m.omega.size() - 1);
}
// Largest relative shift of the lowest `count` frequencies of `scaled` from `exact`.
double lowestShift(const BeamModel& exact, const BeamModel& scaled, int count) {
  const UndampedModes a = modesOf(exact), b = modesOf(scaled);
  double shift = 0;
  for (int i = 0; i < count; ++i) shift = std::max(shift, std::abs(b.omega(i) / a.omega(i) - 1));
  return shift;
}

BeamModel paperRod(int n, double rotaryScale = 1, bool axial = true) {
  const double d = 0.05, A = d * d, I = 0.5208e-6;
  const Material al = Material::fromModuli(70e9, 80e9, 7.15 / A, "rod");
  const BeamProperties p =
      BeamProperties::from(al, CrossSection::general(A, I, I, 0.1406 * d * d * d * d, 0.886, "rod"));

  BeamProperties scaled = p;
  scaled.rhoIy *= rotaryScale;
  scaled.rhoIz *= rotaryScale;
  BeamModel rod = BeamModel::uniform(1.0, n, scaled);
  if (axial) {
    rod.setCarriedDofs({Ux, Uy, Uz, Ry, Rz});
    rod.fix(0, {Ux, Uy, Uz, Ry});
  } else {  // an inextensible rod: u dropped
    rod.setCarriedDofs({Uy, Uz, Ry, Rz});
    rod.fix(0, {Uy, Uz, Ry});
  }
  return rod;
}

BeamModel paperShaft(int split, double kb, double rotaryScale = 1) {
  const Material steel = Material::fromModuli(207e9, 79.5e9, 7800, "steel");
  CrossSection cs = CrossSection::solidCircle(0.0185);
  cs.setShearFactor(0.886);
  BeamProperties p = BeamProperties::from(steel, cs);
  p.rhoIy *= rotaryScale;
  p.rhoIz *= rotaryScale;
  const std::vector<double> coarse{0.0, 0.0635, 0.127, 0.1905, 0.254, 0.284};
  std::vector<double> stations{0.0};
  for (size_t i = 1; i < coarse.size(); ++i)
    for (int k = 1; k <= split; ++k) stations.push_back(coarse[i - 1] + (coarse[i] - coarse[i - 1]) * k / split);
  BeamModel shaft(stations, std::vector<BeamProperties>(stations.size() - 1, p));
  shaft.setCarriedDofs({Uy, Uz, Rx, Ry, Rz});
  shaft.addDisk(shaft.findNode(0.127), RigidDisk{1.84, 0.0018, 0.0009});
  for (double x : {0.0, 0.254})
    shaft.addBearing(shaft.findNode(x), kb * Eigen::Matrix2d::Identity(), Eigen::Matrix2d::Zero());
  // The drive holds the spin at station 0 (prescribed speed): no rigid torsion mode.
  shaft.fix(0, Rx);
  return shaft;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 && argc != 3) {
    std::cerr << "usage: stiff_modes OUT.csv [SCALING.csv]\n";
    return 2;
  }
  std::ofstream out(argv[1]);
  out.precision(8);
  out << "part,elements,shortest_element_m,bearing_k_N_per_m,omega_max_rad_s,rk4_stable_step_s\n";
  for (int n : {1, 2, 4, 6, 8, 12, 16, 24, 32, 48, 64}) {
    const double w = highest(paperRod(n));
    out << "rod," << n << ',' << 1.0 / n << ",," << w << ',' << 2.83 / w << '\n';
    std::printf("rod    %3d elements        omega_max %.4g rad/s  RK4 h < %.3g s\n", n, w, 2.83 / w);
  }
  for (double kb : {1e4, 1e6, 1e8, 1e9, 1e10, 1e12}) {
    for (int split : {1, 2, 4}) {
      const double w = highest(paperShaft(split, kb));
      out << "shaft," << 5 * split << ',' << 0.03 / split << ',' << kb << ',' << w << ',' << 2.83 / w << '\n';
      std::printf("shaft  %3d elements kb %.0e omega_max %.4g rad/s  RK4 h < %.3g s\n", 5 * split, kb, w, 2.83 / w);
    }
  }
  if (argc == 3) {
    std::ofstream sc(argv[2]);
    sc.precision(6);
    sc << "part,rotary_inertia_scale,axial_u,omega_max_rad_s,lowest8_max_relative_shift\n";
    for (double s : {1.0, 4.0, 16.0, 64.0}) {
      const double w = highest(paperShaft(1, 1e6, s)), e = lowestShift(paperShaft(1, 1e6), paperShaft(1, 1e6, s), 8);
      sc << "shaft," << s << ",," << w << ',' << e << '\n';
      std::printf("shaft  rotary inertia x%-3g omega_max %.4g rad/s  lowest 8 moved by up to %.3g\n", s, w, e);
    }
    for (bool axial : {true, false})
      for (double s : {1.0, 16.0}) {
        const double w = highest(paperRod(6, s, axial)),
                     e = lowestShift(paperRod(6, 1, axial), paperRod(6, s, axial), 8);
        sc << "rod6," << s << ',' << (axial ? "carried" : "dropped") << ',' << w << ',' << e << '\n';
        std::printf("rod 6  rotary inertia x%-3g u %s omega_max %.4g rad/s  lowest 8 moved by up to %.3g\n", s,
                    axial ? "carried" : "dropped", w, e);
      }
  }
  return 0;
}

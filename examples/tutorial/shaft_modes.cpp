// Tutorial chapter 1: one shaft's bending modes against Euler-Bernoulli and
// Timoshenko theory (examples/tutorial/01_shaft_modes.md).
//
//   tutorial_shaft_modes OUTDIR
//
// A simply supported solid steel shaft (the paper's shaft section: r = 18.5 mm,
// E = 207 GPa, G = 79.5 GPa, rho = 7800 kg/m^3, K' = 0.886), bending in the x-y
// plane only (Uy, Rz), at two lengths: the paper's bearing span L = 0.254 m
// (L/D = 6.9, "thick") and L = 1 m (L/D = 27, "slender"). Element layer only:
// pure Eigen, no Simbody.
//
// Writes OUTDIR/frequencies.csv (closed forms and finite elements, modes 1-4,
// 1 to 32 elements, both theories) and prints the 16-element table.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <vector>

#include "flexmech/element/Element.h"

namespace fm = flexmech;

namespace {

constexpr double kPi = 3.14159265358979323846;

// [tutorial:closed-form]
// Simply supported uniform beam, mode n, wave number k = n pi / L.
// Euler-Bernoulli:  omega^2 = EI k^4 / rhoA
double eulerBernoulli(const fm::BeamProperties& p, double L, int n) {
  const double k = n * kPi / L;
  return std::sqrt(p.EIz * k * k * k * k / p.rhoA);
}
// Timoshenko: w = W sin(kx), psi = Psi cos(kx) in
//   kGA (w'' - psi') + rhoA omega^2 w = 0,  EI psi'' + kGA (w' - psi) + rhoI omega^2 psi = 0
// gives  (rhoA rhoI / kGA) omega^4 - (rhoA + rhoI k^2 + rhoA EI k^2 / kGA) omega^2 + EI k^4 = 0;
// the lower root is the bending branch. Its limits: Rayleigh (kGA = inf, rotary
// inertia only) omega^2 = EI k^4 / (rhoA + rhoI k^2); Euler-Bernoulli (also rhoI = 0).
double timoshenko(const fm::BeamProperties& p, double L, int n) {
  const double k = n * kPi / L;
  const double a = p.rhoA * p.rhoIz / p.kGAy;
  const double b = p.rhoA + p.rhoIz * k * k + p.rhoA * p.EIz * k * k / p.kGAy;
  const double c = p.EIz * k * k * k * k;
  const double w2 = 2 * c / (b + std::sqrt(b * b - 4 * a * c));  // small root, no cancellation
  return std::sqrt(w2);
}
// [/tutorial:closed-form]

// [tutorial:fe-model]
// N equal Timoshenko elements, in-plane bending only, Uy = 0 at both ends.
fm::UndampedModes feModes(const fm::BeamProperties& p, double L, int elements) {
  fm::BeamModel model = fm::BeamModel::uniform(L, elements, p);
  model.setCarriedDofs({fm::Uy, fm::Rz});
  model.fix(0, fm::Uy);
  model.fix(elements, fm::Uy);
  const fm::SystemMatrices s = model.assemble(fm::MassRepresentation::Consistent);
  return fm::calcUndampedModes(s.M, s.K);
}
// [/tutorial:fe-model]

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: tutorial_shaft_modes OUTDIR\n";
    return 2;
  }
  const std::filesystem::path out = argv[1];
  std::filesystem::create_directories(out);

  // [tutorial:properties]
  const fm::Material steel = fm::Material::fromModuli(207e9, 79.5e9, 7800, "shaft steel");
  const fm::CrossSection section = fm::CrossSection::solidCircle(0.0185).setShearFactor(0.886);
  const fm::BeamProperties timo = fm::BeamProperties::from(steel, section, fm::BeamTheory::Timoshenko);
  const fm::BeamProperties rayleigh = fm::BeamProperties::from(steel, section, fm::BeamTheory::Rayleigh);
  const fm::BeamProperties eb = fm::BeamProperties::from(steel, section, fm::BeamTheory::EulerBernoulli);
  // [/tutorial:properties]

  std::ofstream csv(out / "frequencies.csv");
  csv.precision(12);
  csv << "length_m,elements,mode,euler_bernoulli_hz,rayleigh_hz,timoshenko_hz,"
         "fe_euler_bernoulli_hz,fe_rayleigh_hz,fe_timoshenko_hz\n";
  const int modes = 4;
  for (double L : {0.254, 1.0}) {
    for (int elements : {1, 2, 4, 8, 16, 32}) {
      const fm::UndampedModes t = feModes(timo, L, elements);
      const fm::UndampedModes r = feModes(rayleigh, L, elements);
      const fm::UndampedModes e = feModes(eb, L, elements);
      const int available = static_cast<int>(t.omega.size());
      for (int n = 1; n <= std::min(modes, available); ++n) {
        csv << L << ',' << elements << ',' << n << ',' << eulerBernoulli(eb, L, n) / (2 * kPi) << ','
            << timoshenko(rayleigh, L, n) / (2 * kPi) << ',' << timoshenko(timo, L, n) / (2 * kPi) << ','
            << e.omega(n - 1) / (2 * kPi) << ',' << r.omega(n - 1) / (2 * kPi) << ',' << t.omega(n - 1) / (2 * kPi)
            << '\n';
      }
    }
    std::printf("L = %.3f m (L/D = %.1f), 16 elements, frequencies in Hz\n", L, L / 0.037);
    std::printf("mode  Euler-Bernoulli  Rayleigh  Timoshenko  FE Timoshenko  FE/exact - 1  Timoshenko/EB\n");
    const fm::UndampedModes t = feModes(timo, L, 16);
    for (int n = 1; n <= modes; ++n) {
      const double fe = eulerBernoulli(eb, L, n) / (2 * kPi), fr = timoshenko(rayleigh, L, n) / (2 * kPi);
      const double ft = timoshenko(timo, L, n) / (2 * kPi), ff = t.omega(n - 1) / (2 * kPi);
      std::printf("%4d  %15.2f  %8.2f  %10.2f  %13.2f  %12.2e  %13.4f\n", n, fe, fr, ft, ff, ff / ft - 1, ft / fe);
    }
  }
  std::cout << "wrote " << (out / "frequencies.csv").string() << "\n";
  return 0;
}

// Tutorial chapter 2: gyroscopic splitting of one overhung disk, finite elements
// against the closed form (examples/tutorial/02_campbell.md).
//
//   tutorial_overhung_rotor OUTDIR
//
// A steel shaft (r = 10 mm, L = 0.3 m, E = 207 GPa, Euler-Bernoulli) clamped at x = 0,
// carrying the paper's gear as a rigid disk at its free end (m = 1.84 kg,
// I_p = 0.0018 kg m^2, I_d = 0.0009 kg m^2). The shaft's density is set to 1/1000 of
// steel's, so that the disk holds (almost) all the inertia and the closed form of a
// disk on a massless cantilever applies. Element layer only: pure Eigen, no Simbody.
//
// Writes OUTDIR/campbell.csv (speed, mode, frequency, whirl) for 0 to 3000 rad/s.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "flexmech/element/Element.h"

namespace fm = flexmech;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: tutorial_overhung_rotor OUTDIR\n";
    return 2;
  }
  const std::filesystem::path out = argv[1];
  std::filesystem::create_directories(out);

  // [tutorial:model]
  const fm::Material steel = fm::Material::fromModuli(207e9, 79.5e9, 7.8, "steel, 1/1000 density");
  const fm::BeamProperties shaft =
      fm::BeamProperties::from(steel, fm::CrossSection::solidCircle(0.01), fm::BeamTheory::EulerBernoulli);
  fm::BeamModel model = fm::BeamModel::uniform(0.3, 4, shaft);
  model.setCarriedDofs({fm::Uy, fm::Uz, fm::Ry, fm::Rz});  // both bending planes, no axial, no torsion
  model.fix(0, {fm::Uy, fm::Uz, fm::Ry, fm::Rz});          // clamped at x = 0
  fm::RigidDisk gear;
  gear.mass = 1.84;
  gear.polarInertia = 0.0018;
  gear.diametralInertia = 0.0009;
  model.addDisk(4, gear);  // at the free end
  const fm::SystemMatrices system = model.assemble(fm::MassRepresentation::Consistent);
  // [/tutorial:model]

  std::ofstream csv(out / "campbell.csv");
  csv.precision(12);
  csv << "speed_rad_s,mode,damped_frequency_rad_s,whirl\n";
  // [tutorial:campbell]
  for (int i = 0; i <= 30; ++i) {
    const double spin = 100.0 * i;  // [rad/s]
    const std::vector<fm::ComplexMode> modes = fm::calcSpinningModes(system, spin);
    for (int k = 0; k < 4; ++k)  // the two lowest whirl pairs: disk translation and tilt
      csv << spin << ',' << k + 1 << ',' << modes[k].dampedFrequency << ',' << fm::toString(modes[k].whirl) << '\n';
  }
  // [/tutorial:campbell]
  std::cout << "wrote " << (out / "campbell.csv").string() << "\n";
  return 0;
}

#pragma once
// Published rotordynamics benchmark: Friswell, Penny, Garvey & Lees, "Dynamics of
// Rotating Machines", Cambridge University Press 2010, Example 5.9.1 (p. 206): a
// 1.5 m steel shaft, 50 mm diameter, 6 Timoshenko elements, disks (70 mm thick;
// 280 and 350 mm diameter, 50 mm bore) keyed at 0.5 m and 1.0 m, isotropic 1 MN/m
// bearings at the ends, no damping; E = 211 GPa, G = 81.2 GPa, rho = 7810 kg/m^3.
// Reference frequencies: as published by ROSS, the Rotordynamic Open-Source
// Software (petrobras/ross, docs/examples/example_05_09_01.rst, also asserted in
// its test suite), rad/s. See validation/published/README.md.
#include <array>
#include <cmath>

namespace flexmech::published {

struct Friswell591 {
  static constexpr double length = 1.5, diameter = 0.05;
  static constexpr double E = 211e9, G = 81.2e9, density = 7810;
  static constexpr double diskThickness = 0.07, diskBore = 0.05;
  static constexpr double diskDiameter[2] = {0.28, 0.35};
  static constexpr double diskStation[2] = {0.5, 1.0};
  static constexpr double bearingStiffness = 1e6;
  static constexpr double speed4000rpm = 4000 * 3.14159265358979323846 / 30;
  /// Natural frequencies [rad/s] at 0 rev/min (each a double root) and at 4000 rev/min.
  static constexpr std::array<double, 3> at0rpm{86.65811435, 274.31285391, 716.78631221};
  static constexpr std::array<double, 6> at4000rpm{85.389467,    87.7958637,   251.78460413,
                                                   294.71333087, 600.17936195, 827.07536193};
  /// Disk mass, polar and diametral inertia from the geometry (thin-walled formulas
  /// of a solid annulus: I_P = m (D^2 + d^2)/8, I_D = I_P/2 + m t^2/12).
  static void diskInertia(int i, double& mass, double& polar, double& diametral) {
    const double D = diskDiameter[i], d = diskBore, t = diskThickness;
    mass = density * 3.14159265358979323846 / 4 * (D * D - d * d) * t;
    polar = mass * (D * D + d * d) / 8;
    diametral = polar / 2 + mass * t * t / 12;
  }
};

}  // namespace flexmech::published

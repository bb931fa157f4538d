#include "flexmech/element/BeamProperties.h"

#include <limits>

namespace flexmech {

BeamProperties BeamProperties::from(const Material& material, const CrossSection& section, BeamTheory theory) {
  material.validate();
  section.validate();
  const double E = material.youngsModulus, G = material.shearModulus, rho = material.density;
  BeamProperties p;
  p.theory = theory;
  p.EA = E * section.area;
  p.EIy = E * section.Iy;
  p.EIz = E * section.Iz;
  p.GJ = G * section.torsionConstant;
  const bool shear = theory == BeamTheory::Timoshenko;
  const double inf = std::numeric_limits<double>::infinity();
  p.kGAy = shear ? section.shearFactorY * G * section.area : inf;
  p.kGAz = shear ? section.shearFactorZ * G * section.area : inf;
  p.rhoA = rho * section.area;
  const bool rotary = theory != BeamTheory::EulerBernoulli;
  p.rhoIy = rotary ? rho * section.Iy : 0.0;
  p.rhoIz = rotary ? rho * section.Iz : 0.0;
  p.rhoIp = rotary ? rho * section.polarMoment : 0.0;
  p.torsionalInertia = rho * section.polarMoment;
  return p;
}

// phi -> 0 as kGA -> infinity (shear-rigid); 12 EI / (kGA l^2) with inf gives 0.
double BeamProperties::calcPhiXY(double l) const { return 12 * EIz / (kGAy * l * l); }
double BeamProperties::calcPhiXZ(double l) const { return 12 * EIy / (kGAz * l * l); }

}  // namespace flexmech

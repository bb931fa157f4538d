// Uses the installed element layer alone (flexmech::element, no Simbody): the first frequency of a pinned-pinned
// Euler-Bernoulli beam must be pi^2 sqrt(EI / (rho A L^4)) to 1e-4 with 16 elements.
#include <cmath>
#include <cstdio>

#include "flexmech/Version.h"
#include "flexmech/element/Element.h"

#if defined(FLEXMECH_CONSUMER_RELEASE) && !defined(NDEBUG)
#error "a Release build of the consumer lost NDEBUG through flexmech's headers or targets"
#endif

int main() {
  using namespace flexmech;
  const Material m = Material::fromModuli(210e9, 80e9, 7850, "steel");
  const CrossSection s = CrossSection::solidCircle(0.01);
  const BeamProperties p = BeamProperties::from(m, s, BeamTheory::EulerBernoulli);
  const double L = 1.0;
  BeamModel beam = BeamModel::uniform(L, 16, p);
  beam.setCarriedDofs({Uy, Rz});
  beam.fix(0, Uy);
  beam.fix(16, Uy);
  const SystemMatrices sys = beam.assemble(MassRepresentation::Consistent);
  const double omega = calcUndampedModes(sys.M, sys.K).omega(0);
  const double exact = 9.869604401089358 * std::sqrt(p.EIz / (p.rhoA * L * L * L * L));
  std::printf("flexmech %s: omega1 = %.6f rad/s, exact %.6f\n", FLEXMECH_VERSION_STRING, omega, exact);
  return std::abs(omega / exact - 1) < 1e-4 ? 0 : 1;
}

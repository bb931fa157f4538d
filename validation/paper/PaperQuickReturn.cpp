#include "paper/PaperQuickReturn.h"

#include "flexmech/element/CrossSection.h"
#include "flexmech/element/Material.h"

namespace flexmech::paper {

BeamProperties rodProperties() {
  const double d = 0.05, A = d * d, I = 0.5208e-6;
  const Material m = Material::fromModuli(70e9, 80e9, 7.15 / A, "rod (paper)");
  const CrossSection c = CrossSection::general(A, I, I, 0.1406 * d * d * d * d, 0.886, "rod (paper)");
  return BeamProperties::from(m, c, BeamTheory::Timoshenko);
}

RodDescription rodDescription(int numElements) {
  return RodDescription::uniform(kRodLength, numElements, rodProperties(), "rod");
}

QuickReturnOptions quickReturnOptions(int rodElements) {
  QuickReturnOptions o;
  o.pivotDistance = kPivotDistance;
  o.crankLength = kCrankRatio * kPivotDistance;
  o.crankMass = kCrankMass;
  o.formula = RodAngleFormula::LawOfSines;
  o.rod = rodDescription(rodElements);
  o.rotationalCondition = true;
  o.crankSpeed = kSpeed;
  o.initialCrankAngle = 0;
  return o;
}

}  // namespace flexmech::paper

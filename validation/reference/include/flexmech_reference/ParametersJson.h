#pragma once
/** @file
Every field of ReferenceParameters as JSON, for the records of reference_run and
compare_models (header only: the reference library itself does not use JSON).
*/
#include <cmath>
#include <nlohmann/json.hpp>

#include "flexmech_reference/ReferenceModel.h"

namespace flexmech_reference {

inline nlohmann::json calcParametersJson(const ReferenceParameters& p) {
  using nlohmann::json;
  return {{"shaftE", p.shaftE},
          {"shaftG", p.shaftG},
          {"shaftDensity", p.shaftDensity},
          {"shaftRadius", p.shaftRadius},
          {"shaftShearFactor", p.shaftShearFactor},
          {"drivingStations", p.drivingStations},
          {"drivenStations", p.drivenStations},
          {"bearingK", p.bearingK},
          {"bearingC", p.bearingC},
          {"gearMass", p.gearMass},
          {"gearIp", p.gearIp},
          {"gearId", p.gearId},
          {"teeth", {p.teeth1, p.teeth2}},
          {"baseRadii", {p.baseRadius1, p.baseRadius2}},
          {"meshK", p.meshK},
          {"meshC", p.meshC},
          {"pressureAngle", p.pressureAngle},
          {"transmissionError", p.transmissionError},
          {"speed", p.speed},
          {"drive", p.drive == DriveModel::PrescribedSpeed ? "prescribed speed at station 1" : "free"},
          {"rodLength", p.rodLength},
          {"lg", p.lg},
          {"lc", p.lc},
          {"rodE", p.rodE},
          {"rodG", p.rodG},
          {"rodShearFactor", p.rodShearFactor},
          {"rodI", p.rodI},
          {"rodRhoA", p.rodRhoA},
          {"rodSide", p.rodSide},
          {"crankMass", p.crankMass},
          {"regionA_n", p.regionA},
          {"regionB_m", p.regionB},
          {"angleLaw", p.angleLaw == RodAngleLaw::ExactLawOfSines ? "exact law of sines" : "printed Eq. (28)"},
          {"keepRdot", p.keepRdot},
          {"rodMass", p.rodMass == RodMass::Consistent ? "consistent" : "rigid-half-elements"},
          {"initialCrankAngle", p.initialCrankAngle},
          {"coupled", p.coupled},
          {"uncoupledCrankSpeed",
           std::isfinite(p.uncoupledCrankSpeed) ? json(p.uncoupledCrankSpeed) : json("driven-shaft nominal")}};
}

}  // namespace flexmech_reference

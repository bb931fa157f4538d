#include "flexmech/forces/EnergyAccount.h"

namespace flexmech {

SimbodyForceAccount::SimbodyForceAccount(const SimTK::Force& force, Power dissipated, Power input)
    : force_(force), dissipated_(std::move(dissipated)), input_(std::move(input)) {}

SimbodyForceAccount SimbodyForceAccount::linearBushing(const SimTK::Force::LinearBushing& bushing) {
  return SimbodyForceAccount(bushing, [bushing](const SimTK::State& s) { return bushing.getPowerDissipation(s); });
}

double SimbodyForceAccount::calcPotentialEnergy(const SimTK::State& s) const {
  return force_.calcPotentialEnergyContribution(s);
}
double SimbodyForceAccount::calcDissipatedPower(const SimTK::State& s) const {
  return dissipated_ ? dissipated_(s) : 0.0;
}
double SimbodyForceAccount::calcInputPower(const SimTK::State& s) const { return input_ ? input_(s) : 0.0; }

namespace {
// A non-owning holder for addReference: shared_ptr with a no-op deleter.
struct NoDelete {
  void operator()(const EnergyAccount*) const {}
};
}  // namespace

void EnergyBalance::addReference(const EnergyAccount& account) {
  accounts_.push_back(std::shared_ptr<const EnergyAccount>(&account, NoDelete{}));
}

double EnergyBalance::calcPotentialEnergy(const SimTK::State& s) const {
  double U = 0;
  for (const auto& a : accounts_) U += a->calcPotentialEnergy(s);
  return U;
}
double EnergyBalance::calcDissipatedPower(const SimTK::State& s) const {
  double P = 0;
  for (const auto& a : accounts_) P += a->calcDissipatedPower(s);
  return P;
}
double EnergyBalance::calcInputPower(const SimTK::State& s) const {
  double P = 0;
  for (const auto& a : accounts_) P += a->calcInputPower(s);
  return P;
}
double EnergyBalance::calcNetPower(const SimTK::State& s) const {
  double P = 0;
  for (const auto& a : accounts_) P += a->calcInputPower(s) - a->calcDissipatedPower(s);
  return P;
}
double EnergyBalance::calcMechanicalEnergy(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& s) const {
  return matter.calcKineticEnergy(s) + calcPotentialEnergy(s);
}

}  // namespace flexmech

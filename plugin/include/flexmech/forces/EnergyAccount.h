#pragma once
/** @file
One energy and power interface for every force element, so that an energy
balance is one loop over the machine's parts.

With T the kinetic energy of the matter subsystem and U_i, P_in,i, P_d,i the
potential energy, input power and dissipated power of part i,

    E = T + sum_i U_i,        dE/dt = sum_i (P_in,i - P_d,i)              [J], [W]

holds exactly when every force of the system is one of the parts (a force that
is not an account, e.g. a user's own Simbody force, breaks the balance by its
power). Integrated with PowerMeter alongside the motion:

    E(t) - E(0) = Int_0^t sum_i (P_in,i - P_d,i) dtau

The terms:
    U     potential energy stored in the part                      Stage::Position
    P_d   power the part removes from E (>= 0 for a passive damper;
          negative for a circulatory stiffness that feeds energy in) Stage::Velocity
    P_in  power delivered to E from outside the mechanical system
          (a drive's motor, a gear mesh's transmission error)       Stage::Velocity;
                                                                     Stage::Acceleration
                                                                     for constraint torques
Every flexmech force element is an account: Bearing, GearMesh,
BeamElasticForce, ModalElasticForce, FlexibleRod (its elastic and damping
forces), Drive. Simbody's own forces join through SimbodyForceAccount.
Unbalance is not one: its force stands for a mass that is not one of the
system's bodies, so its power is not part of E (Unbalance.h).

Force elements are Simbody handles: a copy refers to the same element, so an
EnergyBalance holds copies (EnergyBalance::add) and stays valid however the
originals are stored; parts that are not copyable (FlexibleRod) are held by
reference (EnergyBalance::addReference) and must outlive the balance.
*/
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "flexmech/SimbodyHeaders.h"

namespace flexmech {

class EnergyAccount {
 public:
  virtual ~EnergyAccount() = default;
  /// U [J].
  virtual double calcPotentialEnergy(const SimTK::State& state) const = 0;
  /// P_d [W].
  virtual double calcDissipatedPower(const SimTK::State& state) const = 0;
  /// P_in [W].
  virtual double calcInputPower(const SimTK::State& state) const = 0;

 protected:
  EnergyAccount() = default;
  EnergyAccount(const EnergyAccount&) = default;
  EnergyAccount& operator=(const EnergyAccount&) = default;
};

/// A Simbody force as an account: U from Force::calcPotentialEnergyContribution
/// (Simbody's own potential: gravity, springs, bushings), P_d and P_in from the
/// functions given (0 when empty). For Force::LinearBushing use linearBushing(),
/// whose dissipated power Simbody computes itself.
class SimbodyForceAccount : public EnergyAccount {
 public:
  using Power = std::function<double(const SimTK::State&)>;
  explicit SimbodyForceAccount(const SimTK::Force& force, Power dissipated = {}, Power input = {});
  /// U = Simbody's bushing potential, P_d = Force::LinearBushing::getPowerDissipation.
  static SimbodyForceAccount linearBushing(const SimTK::Force::LinearBushing& bushing);

  double calcPotentialEnergy(const SimTK::State& state) const override;
  double calcDissipatedPower(const SimTK::State& state) const override;
  double calcInputPower(const SimTK::State& state) const override;

 private:
  SimTK::Force force_;
  Power dissipated_, input_;
};

/// The parts of one machine, summed. The sums are the loop of the file comment.
class EnergyBalance {
 public:
  /// Holds a copy of a copyable account (a force element handle, a Drive).
  template <class Account>
  void add(const Account& account) {
    static_assert(std::is_base_of_v<EnergyAccount, Account>, "EnergyBalance::add: not an EnergyAccount");
    accounts_.push_back(std::make_shared<Account>(account));
  }
  /// Holds a reference to a part that must outlive the balance (FlexibleRod).
  void addReference(const EnergyAccount& account);

  const std::vector<std::shared_ptr<const EnergyAccount>>& getAccounts() const { return accounts_; }
  int getNumAccounts() const { return static_cast<int>(accounts_.size()); }

  /// sum U_i [J], sum P_d,i [W], sum P_in,i [W].
  double calcPotentialEnergy(const SimTK::State& state) const;
  double calcDissipatedPower(const SimTK::State& state) const;
  double calcInputPower(const SimTK::State& state) const;
  /// sum (P_in,i - P_d,i) = dE/dt [W].
  double calcNetPower(const SimTK::State& state) const;
  /// E = T + sum U_i [J], T from the matter subsystem (Stage::Velocity).
  double calcMechanicalEnergy(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& state) const;

 private:
  std::vector<std::shared_ptr<const EnergyAccount>> accounts_;
};

}  // namespace flexmech

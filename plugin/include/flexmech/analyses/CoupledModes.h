#pragma once
/** @file
Modes of the quick-return mechanism at a given crank angle, coupled to the
geared rotor that drives it (crank welded to a shaft node) or alone (crank on a
driven Pin): damped natural frequencies, damping ratios, whirl of the rotor's
share of the motion, and whether a mode lives mostly in the rotor or in the rod.

Operating point (calcOperatingPoint). Undeformed configuration at crank angle
phi0 with nominal spin:
 - coupled: every node of shaft s spins at ratio_s * Omega (RotorModel's
   steady-spin state at reference speed Omega), its spin angle set to
   ratio_s * Theta with Theta such that the crank stands at phi0 (the gear
   mesh stays undeflected: r1 phi1 + r2 phi2 = 0); no shaft deflection;
 - uncoupled: the crank at phi0, driven at speed Omega;
 - the rod undeformed on the line from A through the crank pin J (pin angle
   atan2 of J - A), turning at the rate that keeps J on it, rod nodes at rest
   relative to the rod frame F. The joint's position and velocity errors are
   zero there (checked: throws std::logic_error if they exceed 1e-9).

Linearization (ConstrainedLinearization.h): M, C, K of every mobility by
central differences of Simbody's residual, including the operating point's
accelerations and constraint multipliers (the rod is being accelerated by the
joint: its inertia loads and the joint force's geometric stiffness enter K),
Simbody's gyroscopic and Coriolis terms and the bearings' and mesh's damping
(C), and projected on the null space of the constraint Jacobian (sliding
joint, prescribed-speed drive, locked coordinates). Assumptions: small motions
about the operating point; the time-varying geometry is frozen at phi0 (the
joint station, the rod angle and the crank angle do not move while the modes
are computed; valid for modes well above the crank speed, as all rod and rotor
modes of the paper's system are: the first rod mode is about 14 times the
crank's 100 rad/s); the transmission error is an excitation, not part of the
modes.

Modes: ModalSolver.h's state-space solver on (Mr, Cr, Kr). Location by
kinetic-energy share: the mode's velocity shape x = lambda N eta on all
mobilities, T_rod = x_rod^H M x_rod / 2 over the rod's mobilities (pin at A and
rod nodes; the rod and the rotor are separate trees of mobilizers, so M has no
coupling block between them and the shares add up to one). A mode is Rod when
T_rod / T > 1/2, else Rotor (the crank is part of the rotor). Whirl
(ModalSolver.h classifyWhirl) is taken from the shafts' physical (V, W) at each
node, read from x through the node maps (NodeLink.h: one signed mobility for
node bodies, a combination of carriers for modal shafts), pair swapped for a
shaft turning in the negative sense; a mode whose shaft lateral coordinates
hold less than 1e-6 of its kinetic energy has no whirl.

Measured (test_CoupledModes; validation/reports/coupled_modes for the tables):
 - rotor (bearings, mesh, shafts) s times stiffer, s = 1e2, 1e4, 1e6: the largest
   shift of the first six rod frequencies from the rod alone with the crank held
   still falls as 1/s: 27 %, 8.3e-4, 8.3e-6 (paper's rotor: 67 %: the first
   in-plane rod mode, 136 Hz alone, becomes 45 Hz with zeta 0.45, rocking on the
   soft bearings);
 - rod mass and stiffness scaled by 1e-2, 1e-4, 1e-6: the rotor's frequencies
   approach the rotor alone (with the crank) as the scale, 6.7e-3, 6.5e-5,
   9.5e-7, damping ratios to 1e-4 relative, whirl labels equal;
 - q and u steps 1e-5 against 1e-8: frequencies and damping ratios agree to
   1e-6; an independent elimination (coordinate partitioning) to 1e-9;
 - undamped bearings and mesh at rest: |Re lambda| / |lambda| <= 3e-15;
 - the operating loads move the paper system's frequencies by at most 3e-5.
*/
#include <set>
#include <vector>

#include "flexmech/SimbodyHeaders.h"
#include "flexmech/element/ModalSolver.h"
#include "flexmech/analyses/ConstrainedLinearization.h"
#include "flexmech/machines/QuickReturnMechanism.h"
#include "flexmech/analyses/RotorModel.h"

namespace flexmech {

enum class ModeLocation { Rotor, Rod };
const char* toString(ModeLocation location);

struct CoupledMode : ComplexMode {
  double rodEnergyShare = 0;  ///< T_rod / T of the mode, in [0, 1]
  ModeLocation location = ModeLocation::Rotor;
  Eigen::VectorXcd coordinates;  ///< x = N eta on all mobilities (Simbody signs), largest entry 1
};

class CoupledModalAnalysis {
 public:
  /// Coupled: the mechanism's crank is welded to a node of the rotor's shafts;
  /// both live in rotor's system. Both must outlive the analysis.
  CoupledModalAnalysis(const RotorModel& rotor, const QuickReturnMechanism& mechanism);
  /// Uncoupled: the mechanism's crank is driven (QuickReturnMechanism's first
  /// constructor) in `system`.
  CoupledModalAnalysis(const SimTK::MultibodySystem& system, const QuickReturnMechanism& mechanism);

  void setLinearizationOptions(const ConstrainedLinearizationOptions& options) { options_ = options; }
  const ConstrainedLinearizationOptions& getLinearizationOptions() const { return options_; }

  /// Omega: the rotor's reference speed (coupled; the crank turns at its shaft's
  /// ratio times Omega) or the crank speed (uncoupled) [rad/s]; phi0 [rad].
  /// Realized to Stage::Velocity.
  SimTK::State calcOperatingPoint(double crankAngle, double speed) const;
  ConstrainedLinearization linearize(double crankAngle, double speed) const;
  /// Sorted by damped frequency (real roots last), as calcStateSpaceModes.
  std::vector<CoupledMode> calcModes(double crankAngle, double speed) const;
  /// The modes of a linearization made by linearize().
  std::vector<CoupledMode> calcModes(const ConstrainedLinearization& linearization) const;

  /// Mobility (u) indices of the rod: its pin at A and its nodes.
  const std::vector<int>& getRodMobilities() const;

 private:
  void findCoordinates() const;
  const SimTK::MultibodySystem& system_;
  const RotorModel* rotor_ = nullptr;
  const QuickReturnMechanism& mechanism_;
  ConstrainedLinearizationOptions options_;
  mutable bool found_ = false;
  mutable std::vector<int> rod_;
  // Found once from the topology (not State data): each shaft node's V and W
  // as (u index, coefficient) rows, the (V, W) row pairs, and the u indices
  // that carry them.
  mutable std::vector<std::vector<std::pair<int, double>>> physicalRows_;
  mutable LateralPairs physicalPairs_;
  mutable std::set<int> lateralMobilities_;
};

}  // namespace flexmech

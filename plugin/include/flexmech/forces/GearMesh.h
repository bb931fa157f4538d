#pragma once
/** @file
Spur gear mesh between two gear nodes of two parallel shafts (Rao et al., the
paper's Eq. (10); its printed entry (6,3) of S_h reads r1 r, corrected here to
r1 r2, i.e. S_h = h h^T).

Coordinates of the two gear nodes in their shaft frames (FlexibleShaft.h; both
shafts must have the same frame orientation, i.e. parallel axes in the same
direction): q = [V1, W1, phi1, V2, W2, phi2]. With the line of action
n = (n_y, n_z) in the common y-z plane and the base radii r1, r2,

    n   = ( sin(phi_p - theta_c), cos(phi_p - theta_c) )
    h   = [ n_y, n_z, r1, -n_y, -n_z, r2 ]
    delta = h^T q + e_t(t)                          mesh deflection [m]
    F   = -h [ k_h delta + c_h (h^T q. + de_t/dt) ]  generalized forces [N, N m]

phi_p is the pressure angle and theta_c the orientation of the centre line
(from gear 1 towards gear 2) measured from S_y about S_x; theta_c = 0 gives the
paper's h = [s, c, r1, -s, -c, r2]. The torsion coordinate is the spin angle
phi itself: with both shafts spinning about +S_x the driven shaft
counter-rotates, Omega2 = -(N1/N2) Omega1, so that r1 Omega1 + r2 Omega2 = 0 and
r1 phi1 + r2 phi2 = r1 alpha1 + r2 alpha2 (the nominal spins cancel). That needs
r1/r2 = N1/N2 (base radii proportional to tooth numbers): checked.

Transmission error: a sum of harmonics of the tooth-passing frequency
Omega_t = N1 |Omega1| (Omega1 the nominal speed of gear 1 given here),

    e_t(t) = sum_k a_k sin(m_k Omega_t t + psi_k)   (paper: one term, m = 1).

Energy accounting (delta. = h^T q. + de_t/dt):
    potential energy    U   = 1/2 k_h delta^2                  [J]
    dissipated power    P_d = c_h delta.^2                     [W]
    excitation power    P_e = de_t/dt (k_h delta + c_h delta.) [W]
so that the mesh contributes dE/dt = P_e - P_d to E = T + U_total.

Assumptions: constant mesh stiffness and damping (the paper's); planar mesh
(no tilt coupling); contact never lost (linear force for either sign of
delta); small displacements.
*/
#include <Eigen/Core>
#include <vector>

#include "flexmech/SimbodyHeaders.h"
#include "flexmech/bodies/FlexibleShaft.h"
#include "flexmech/forces/EnergyAccount.h"
#include "flexmech/forces/LinearForce.h"

namespace flexmech {

struct TransmissionErrorHarmonic {
  double order = 1;      ///< m_k: multiple of the tooth-passing frequency
  double amplitude = 0;  ///< a_k [m]
  double phase = 0;      ///< psi_k [rad]
};

/// How closely r1/r2 must match N1/N2 (relative). Published data round the base
/// radii (0.5086 m / 0.03567 m at 328:23 teeth is off by 1.7e-4); the mesh's
/// kinematics follow the radii, the tooth numbers give the tooth-passing frequency.
constexpr double kGearRatioTolerance = 1e-3;

struct GearMeshParameters {
  double meshStiffness = 0;    ///< k_h [N/m]
  double meshDamping = 0;      ///< c_h [N s/m]
  double pressureAngle = 0;    ///< phi_p [rad], in [0, pi/2)
  double centreLineAngle = 0;  ///< theta_c [rad]
  double baseRadius1 = 0;      ///< r1 [m]
  double baseRadius2 = 0;      ///< r2 [m]
  int teeth1 = 0;              ///< N1
  int teeth2 = 0;              ///< N2
  double nominalSpeed1 = 0;    ///< Omega1 [rad/s] for the tooth-passing frequency
  std::vector<TransmissionErrorHarmonic> transmissionError;

  /// Throws std::invalid_argument naming the parameter and its value.
  void validate() const;
  /// -r1/r2: driven speed over driving speed, the ratio the mesh's kinematics hold
  /// (-N1/N2 within kGearRatioTolerance).
  double calcSpeedRatio() const { return -baseRadius1 / baseRadius2; }
  double calcToothPassingFrequency() const;   ///< Omega_t = N1 |Omega1| [rad/s]
  Eigen::Vector2d calcLineOfAction() const;   ///< n
  Eigen::Matrix<double, 6, 1> calcH() const;  ///< h
  double calcTransmissionError(double t) const;
  double calcTransmissionErrorRate(double t) const;
};

class GearMesh : public SimTK::Force::Custom, public EnergyAccount {
 public:
  GearMesh() = default;
  /// Throws std::invalid_argument for bad parameters, non-parallel shafts, or
  /// gear nodes that carry none of V, W, phi.
  GearMesh(SimTK::GeneralForceSubsystem& forces, const FlexibleShaft& shaft1, int node1, const FlexibleShaft& shaft2,
           int node2, const GearMeshParameters& parameters);

  const GearMeshParameters& getParameters() const;
  /// q = [V1 W1 phi1 V2 W2 phi2] and its rate.
  Eigen::Matrix<double, 6, 1> getCoordinates(const SimTK::State& state) const;
  Eigen::Matrix<double, 6, 1> getCoordinateRates(const SimTK::State& state) const;
  double calcDeflection(const SimTK::State& state) const;      ///< delta [m]
  double calcDeflectionRate(const SimTK::State& state) const;  ///< delta. [m/s]
  double calcMeshForce(const SimTK::State& state) const;       ///< k_h delta + c_h delta. [N]
  /// U, P_d and P_e of the file comment; as an EnergyAccount (EnergyAccount.h)
  /// the input power is the excitation power P_e.
  double calcPotentialEnergy(const SimTK::State& state) const override;
  double calcDissipatedPower(const SimTK::State& state) const override;
  double calcExcitationPower(const SimTK::State& state) const;
  double calcInputPower(const SimTK::State& state) const override { return calcExcitationPower(state); }
  /// k_h h h^T and c_h h h^T on the six node dofs (carried ones only).
  LinearForceMatrices calcLinearMatrices() const;

 private:
  class Impl;
  const Impl& getImpl() const;
};

}  // namespace flexmech

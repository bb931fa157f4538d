#pragma once
/** @file
The paper's own formulation of the geared-rotor-driven quick-return mechanism,
implemented independently of the Simbody model (it shares only the element
layer of flexmech). See validation/reference/README.md for the derivation and
for every term kept or dropped.

Generalized coordinates Q (size 55 + 5 (Ne+1)):
    shaft node k = 0..10 (paper stations 1..11): Q[5k + 0..4] = V W B Gamma alpha
        (the per-node order of the paper's Eq. (7); node 0-4 driving, 5-10 driven)
    rod node j = 0..Ne (A = 0, joint = n, tip B = Ne):
        Q[55 + 5j + 0..4] = u v w beta gamma (Eq. (25)), in the rod frame of Eq. (29)
Internally every torsion coordinate is used through the absolute spin angle
theta_k = Omega_k t + alpha_k (+ initial angle): the Lagrangian is then free of
explicit time (except the transmission error), so M = d2T/ds2 and
N = (d2T/ds dx) s - dT/dx + dU/dx - F_nc with s = Qdot + Omega (nominal spins).

Coordinate sets:
    prescribed (value and rate zero): the hinge at A (u, v, w, beta of rod node 0);
        the drive alpha_1 = 0 (prescribed speed at station 1, default); in the
        uncoupled scene every shaft coordinate (rigid rotor, crank at constant speed);
    dependent p = [v, w, beta] of the rod's joint node n, Eqs. (31)-(33);
    independent q: all the others, integrated by RK4 on Eq. (49).

Units SI: m, kg, s, rad, N, J.
*/
#include <Eigen/Core>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace flexmech_reference {

using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;

enum class RodAngleLaw { ExactLawOfSines, PrintedEq28 };
enum class DriveModel { PrescribedSpeed, Free };
/// Rod kinetic energy: the paper's consistent interpolation (Eqs. (19)-(22)), or the
/// rigid halves of each element (the Simbody rod's default node inertia, NodeMass.h),
/// for separating the mass representation from the other differences between the models.
enum class RodMass { Consistent, RigidHalfElements };

struct ReferenceParameters {
  // --- shafts (NOTES.md data) ---
  double shaftE = 207e9;        ///< [Pa]; the printed 20.7e9 is selectable (misprint 4)
  double shaftG = 79.5e9;       ///< [Pa]
  double shaftDensity = 7800;   ///< [kg/m^3]
  double shaftRadius = 0.0185;  ///< [m]
  double shaftShearFactor = 0.886;
  std::vector<double> drivingStations{0, 0.0635, 0.127, 0.1905, 0.254};
  std::vector<double> drivenStations{0, 0.0635, 0.127, 0.1905, 0.254, 0.284};
  double bearingK = 1e6, bearingC = 3000;                    ///< stations 1, 5, 6, 10 [N/m], [N s/m]
  double gearMass = 1.84, gearIp = 0.0018, gearId = 0.0009;  ///< stations 3, 8
  int teeth1 = 28, teeth2 = 28;
  double baseRadius1 = 0.0445, baseRadius2 = 0.0445;
  double meshK = 1e8, meshC = 191.8;
  double pressureAngle = 0;      ///< [rad]
  double transmissionError = 0;  ///< amplitude e of e_t = e sin(Omega_t t), Omega_t = N1 |Omega|
  double speed = 100;            ///< Omega of the driving shaft [rad/s]
  /// Driven shaft spin about the same +X axis: Omega2 = -(N1/N2) Omega (the
  /// gears counter-rotate; this is what makes r1 alpha1 + r2 alpha2 of the
  /// paper's h vector the mesh deflection).
  DriveModel drive = DriveModel::PrescribedSpeed;
  // --- quick-return mechanism ---
  double rodLength = 1.0;      ///< L
  double lg = 0.59997;         ///< |OA|
  double lc = 0.01 * 0.59997;  ///< crank length
  double rodE = 70e9, rodG = 80e9, rodShearFactor = 0.886;
  double rodI = 0.5208e-6, rodRhoA = 7.15, rodSide = 0.05;
  double crankMass = 0.0429;  ///< slender bar: I = m lc^2 / 12 about i_s and k_s, 0 about its axis
  int regionA = 4;            ///< n: elements from A to the joint (region 2)
  int regionB = 2;            ///< m: elements from the joint to B (region 1)
  RodAngleLaw angleLaw = RodAngleLaw::ExactLawOfSines;
  bool keepRdot = true;                   ///< keep the rdot_i terms of Eq. (21) (the paper's)
  RodMass rodMass = RodMass::Consistent;  ///< the paper's consistent mass by default
  double initialCrankAngle = 0;           ///< phi0 at t = 0 [rad]
  // --- scene ---
  bool coupled = true;  ///< false: uncoupled (all deflections at O zero)
  /// Crank speed of the uncoupled scene; NaN: the coupled nominal, Omega2 = -(N1/N2) Omega.
  double uncoupledCrankSpeed = std::numeric_limits<double>::quiet_NaN();

  int rodElements() const { return regionA + regionB; }
};

/// Energies and powers at one instant (all parts included in the model).
struct EnergyReport {
  double kinetic = 0;     ///< T [J]
  double potential = 0;   ///< U (shaft, rod strain, bearings, mesh k_h (h^T q)^2/2) [J]
  double jacobi = 0;      ///< H = s . dT/ds - T + U = T + U [J] (T is homogeneous quadratic in s = Qdot + Omega)
  double drivePower = 0;  ///< sum over prescribed coordinates of reaction * rate [W]
  double ncPower = 0;     ///< power of damping and transmission error forces [W]
};

class ReferenceModel {
 public:
  explicit ReferenceModel(const ReferenceParameters& parameters = ReferenceParameters());

  const ReferenceParameters& getParameters() const { return par_; }
  int getNumCoordinates() const { return nQ_; }
  int getNumIndependent() const { return static_cast<int>(indep_.size()); }
  const std::vector<int>& getIndependent() const { return indep_; }
  const std::vector<int>& getDependent() const { return dep_; }
  const std::vector<int>& getPrescribed() const { return presc_; }
  int shaftIndex(int node, int dof) const { return 5 * node + dof; }     ///< dof 0..4 = V W B Gamma alpha
  int rodIndex(int node, int dof) const { return 55 + 5 * node + dof; }  ///< dof 0..4 = u v w beta gamma
  int crankNode() const { return 10; }
  int jointNode() const { return par_.regionA; }
  int tipNode() const { return par_.rodElements(); }
  double getDrivenSpeed() const;  ///< Omega2 = -(N1/N2) Omega
  double getCrankSpeed() const;   ///< nominal crank speed of this scene

  /// Crank angle phi0 = theta_11 at (t, Q).
  double calcCrankAngle(double t, const Vector& Q) const;
  /// Rigid kinematics, Eqs. (27)-(28): x_r1, phi and their derivatives wrt phi0.
  void calcRigidKinematics(double phi0, double& xr1, double& phi, double* dxr1 = nullptr, double* dphi = nullptr) const;

  /// Full M (nQ x nQ) and N (nQ) of Eq. (41) at (t, Q, Qdot), F folded into N
  /// (N here = N - F). Parts whose coordinates are all prescribed are skipped.
  void calcMN(double t, const Vector& Q, const Vector& Qdot, Matrix& M, Vector& N) const;
  /// Constraint data of Eq. (34) in the partitioned form: Phi = p - g(q, t),
  /// Phi_p (3x3), Phi_q (3 x nq), eta (3) of Eq. (37) (including the explicit
  /// time dependence through the nominal crank rotation).
  void calcConstraint(double t, const Vector& Q, const Vector& Qdot, Matrix& Phip, Matrix& Phiq, Vector& eta,
                      Vector* g = nullptr) const;
  /// Reduced Mhat, Nhat of Eqs. (47)-(48).
  void calcReduced(double t, const Vector& Q, const Vector& Qdot, Matrix& Mhat, Vector& Nhat) const;

  /// Full Q, Qdot from the independent q, qdot (dependent p from the constraint).
  void expand(double t, const Vector& q, const Vector& qdot, Vector& Q, Vector& Qdot) const;
  /// Eq. (49): qddot = -Mhat^{-1} Nhat. Also the full Qddot if asked.
  Vector calcAccelerations(double t, const Vector& q, const Vector& qdot, Vector* Qddot = nullptr) const;
  /// Energies at (t, q, qdot); the drive power needs the accelerations.
  EnergyReport calcEnergy(double t, const Vector& q, const Vector& qdot) const;
  /// Accelerations qddot of Eq. (49) and, if asked, the energies, in one evaluation.
  Vector evaluate(double t, const Vector& q, const Vector& qdot, EnergyReport* energy) const;
  /// Kinetic and potential energy at full (t, Q, Qdot) (for finite-difference checks of
  /// M and N against the Lagrangian).
  void calcEnergies(double t, const Vector& Q, const Vector& Qdot, double& T, double& U) const;
  /// Solve the augmented DAE (42) directly (for checking the partitioning).
  Vector calcAccelerationsAugmented(double t, const Vector& Q, const Vector& Qdot) const;

  /// Element lengths l2 (region A..joint) and l1 (joint..B) at crank angle phi0.
  void calcElementLengths(double phi0, double& l2, double& l1) const;

 private:
  ReferenceParameters par_;
  int nQ_ = 0;
  std::vector<int> indep_, dep_, presc_;
  std::vector<char> isPresc_;
  Vector omegaNominal_;              ///< nominal spin per coordinate (torsion dofs only)
  Matrix constM_, constK_, constC_;  ///< shaft elements + disks; stiffness; damping (constant)
  struct GyroPoint {
    double c;
    std::vector<std::pair<int, double>> rt, rb, rg;
  };
  std::vector<GyroPoint> gyro_;
  Eigen::Matrix<double, 6, 1> meshH_;
  std::vector<int> meshIdx_;
  std::vector<int> bearingNodes_;
  bool rotorActive_ = true;  ///< false when every shaft coordinate is prescribed
  struct RodGeometryCache;
  std::shared_ptr<const RodGeometryCache> geo_;
  void calcMNE(double t, const Vector& Q, const Vector& Qdot, Matrix& M, Vector& N, double* T2, double* T3, double* U,
               double* Pnc) const;
  void reduce(const Matrix& M, const Vector& N, const Matrix& Phip, const Matrix& Phiq, const Vector& eta, Matrix& Mhat,
              Vector& Nhat) const;

  Vector thetaState(double t, const Vector& Q) const;
  Vector spinRates(const Vector& Qdot) const;
  void addRodAndCrank(const Vector& x, const Vector& s, Matrix& M, Vector& N, double* T, double* U) const;
  void addRotor(double t, const Vector& Q, const Vector& Qdot, const Vector& s, Matrix& M, Vector& N, double* T2,
                double* T3, double* U, double* Pnc) const;
};

/// One sample of a run.
struct Sample {
  double t = 0;
  Vector Q, Qdot;  ///< full coordinates and rates
  EnergyReport energy;
  double driveWork = 0;  ///< integral of drivePower (RK4-integrated alongside)
  double ncWork = 0;     ///< integral of ncPower
  double crankAngle = 0, jointPosition = 0, rodAngle = 0;
};

/// Classical fixed-step RK4 on Eq. (49), the state X = [q, qdot] augmented by
/// the drive and non-conservative works. Starts from the undeformed state at
/// nominal speed (q = qdot = 0). Calls observer every `every` steps (and at 0).
void simulate(const ReferenceModel& model, double duration, double step, int every,
              const std::function<void(const Sample&)>& observer);

/// Final independent state after a run (for convergence checks).
Vector simulateFinalState(const ReferenceModel& model, double duration, double step);

}  // namespace flexmech_reference

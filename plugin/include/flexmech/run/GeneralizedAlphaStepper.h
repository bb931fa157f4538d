#pragma once
/** @file
An implicit, second-order, A-stable fixed-step integrator of the project's own:
the generalized-alpha method for first-order systems (Jansen, Whiting & Hulbert,
"A generalized-alpha method for integrating the filtered Navier-Stokes equations
with a stabilized finite element method", CMAME 190 (2000) 305-319), applied to
Simbody's full state y = Y = (q, u, z) with f = Simbody's constrained derivative
(realize Time, prescribe, realize Acceleration, getYDot), as rk4-fixed is
(SimulationRunner.cpp). Scene: [integrator] type = "generalized-alpha",
fixed_step (required), rho_inf, accuracy (the Newton tolerance), constraint_tolerance,
jacobian_refresh_steps.

Equations (one step from t_n to t_{n+1} = t_n + h; v = ydot is the method's own
rate variable, carried from step to step, not re-evaluated from f):

    y_{n+1}       = y_n + h v_n + h gamma (v_{n+1} - v_n)
    v_{n+alpha_m} = v_n + alpha_m (v_{n+1} - v_n)
    y_{n+alpha_f} = y_n + alpha_f (y_{n+1} - y_n),   t_{n+alpha_f} = t_n + alpha_f h
    residual      R(v_{n+1}) = v_{n+alpha_m} - f(t_{n+alpha_f}, y_{n+alpha_f}) = 0

    alpha_m = (3 - rho_inf) / (2 (1 + rho_inf)),  alpha_f = 1 / (1 + rho_inf),
    gamma   = 1/2 + alpha_m - alpha_f

rho_inf in [0, 1] is the spectral radius of the amplification matrix as
h*|lambda| -> infinity. gamma = 1/2 + alpha_m - alpha_f gives second order for any
rho_inf; alpha_m >= alpha_f >= 1/2 gives A-stability (unconditional stability on
y' = lambda y, Re lambda <= 0). rho_inf = 1: alpha_m = alpha_f = gamma = 1/2, the
trapezoidal rule (no numerical dissipation: an undamped linear oscillator keeps
its energy, its phase lags by about (h omega)^2 / 12 per radian). rho_inf = 0:
alpha_m = 3/2, alpha_f = gamma = 1, modes with h*omega >> 1 are annihilated.

Newton (modified): the unknown is v_{n+1}. Each iteration solves

    (alpha_m I - alpha_f gamma h J) dv = -R,   J = df/dy

Predictor: the same iteration applied, at no realization's cost, to R with f
replaced by its linearization about the last point where f was evaluated, (y*,
f*) (the previous step's last Newton evaluation, or the base point of a Jacobian
just formed):

    (alpha_m I - alpha_f gamma h J) dv_0 = f* - v_n + J (y_n + alpha_f h v_n - y*),
    v_{n+1}^(0) = v_n + dv_0

so the first real evaluation starts from the linear part of the step already
solved. Why: the modal scenes are nearly linear and J stays good for hundreds of
steps, but their fastest modes turn about 3 rad per step (2.7 kHz at h = 2e-4 s),
so the constant-rate start v_n was 0.2 of the states' scales away and one
evaluation was never enough (a second-order extrapolation of v did worse: those
modes are aliased; a Broyden update of J along each step's secant did worse
still). It changes where Newton starts, not what it converges to. Measured on the
coupled modal scene (rod 8 modes, shafts 0, h = 2e-4 s, 0.2 s, Jacobian kept 1000
steps): accuracy 3e-3, 1,492 -> 1,098 realizations (1.0 Newton evaluation per
step), tip v 8.65e-4 -> 8.60e-4 of the peak from the converged modal model; at
accuracy 1e-2, 1,091 realizations and 8.6e-4 (5.7e-3 without it, where one
evaluation from v_n was accepted). On the coupled node scene (h = 2e-4 s,
accuracy 1e-4, Jacobian refresh 50): 6.2 -> 4.3 Newton iterations per step, 80 ->
46 Jacobians, 12,262 -> 7,917 realizations, tip v 9.56e-4 -> 9.73e-4 of the peak
from the same mesh's rk-merson 1e-9 run. The linearization is only as good as J: with
J refreshed every step the first evaluation's correction was 1e-3 of the
predictor's, with J kept 1000 steps 0.2 of it, which the Newton test then judges.

with J formed by forward differences of f at (t_n, y_n), column j perturbed by
sqrt(eps) * max(|y_j|, scale_j, 1e-6), and LU-factored with partial pivoting (Eigen). A full J
costs nY + 1 realizations; it also records J's pattern (every entry ever seen
non-zero) and colours its columns greedily so that columns sharing no row are
perturbed together: later refreshes cost one realization per colour group (coupled
paper scene: 45-60 groups for nY = 174; uncoupled: 31 for 66). Every
kFullJacobianEvery-th refresh is full again (a coupling that appears later, e.g.
the joint station entering another element, joins the pattern), and so is the
retry after a coloured J failed. J is kept across steps and refreshed (a) at the
first step, (b) every jacobianRefreshSteps steps, (c) after a step whose Newton
contraction rate exceeded kSlowContraction (0.9: convergence nearly stalled), and
(d) when a solve with the kept J does not converge: the step is then retried from
its start with a fresh J. A change of h refactors the iteration matrix from the
kept J. J only steers the iteration: an inexact J slows Newton, it does not change
the solution it converges to.

Convergence: the correction of y_{n+1}, dy = h gamma dv, measured state by state
against the state's own scale, ||dy|| = RMS_i(dy_i / scale_i), where scale_i is the
largest |y_i| seen so far in the run or in the iterate (at least kScaleFloor = 1e-9
in the state's SI unit: m, rad, m/s, rad/s, or a z's own unit; Simbody's unit
weights (State::getUWeights) are 1 for every flexmech body, so they carry no
scale). RMS as in CVODE and Hairer's RADAU: the largest ratio (tried first) jumped
between iterations on states near their floor scale and faked divergence. The
solve has converged when theta / (1 - theta) * ||dy|| <= accuracy, theta being the
observed contraction rate ||dy_k|| / ||dy_{k-1}|| (for the first iteration of a
step, the last rate of the previous step, at least 0.01; 1 at the start, which
forces a second iteration: the predictor's correction is no Newton iterate, so
the ratio to it is no contraction rate). theta >= 1 (divergence) or newtonIterationLimit
iterations without convergence fail the attempt; a failure with a fresh full J
throws std::runtime_error naming the time, the step, the iterations and the last
correction and residual. The state is then given back as it was at t_n; the
runner turns the exception into a failure of the run that keeps the rows written
so far.

After each step: realize(Time), prescribe, then System::projectQ and projectU to
constraintTolerance in the infinity norm (rk4-fixed calls System::project, whose
RMS norm lets the largest of m constraint errors reach sqrt(m) times the
tolerance). The projection moves y_{n+1}; v_{n+1} is kept (the index-1
formulation with projection: the drift that projection removes is of the order of
the step's truncation error).

Cost per step: one realization per Newton iteration (1 for a linear system with a
current J: the predictor solves it, the first evaluation confirms it; 4-8 measured
on the coupled node scene before the predictor, whose
J goes stale within a few steps as the shafts spin and the gear contact changes),
plus, at a refresh, the J above and one LU of an nY x nY matrix (O(nY^3)). The
statistics (IntegratorStatistics) count steps, realizations (all of them,
Jacobians included), Newton iterations, convergence failures (retries with a fresh
J) and Jacobian evaluations. Measured over the paper's 0.2 s scenes:
validation/reports/work_precision/generalized_alpha.md.

The refresh interval (jacobianRefreshSteps) matters where J stays good: on the
paper's coupled modal scene (rod 8 modes, shafts 0, h = 1.6e-4 s, accuracy 1e-3)
400 steps instead of 50 took 4 Jacobians instead of 25 and 2,444 realizations
instead of 3,833, with tip v unchanged (6.3e-4 of the peak from the converged
modal model either way). On the coupled node scene every refresh comes from a
slowing or failed solve (rule c or d), so the interval changes nothing there
(12,186 realizations at 50, 200 and 1000).

Assumptions: f is smooth enough over a step for second order (a kink, e.g. the
sliding joint crossing a node, costs local accuracy, not stability); the step is
fixed by the caller (no error estimate). The stepper holds the method's history
(v_n, J, its LU, the scales) for the one State it steps: one stepper per run.
*/
#include <Eigen/Dense>
#include <vector>

#include "flexmech/SimbodyHeaders.h"
#include "flexmech/run/SimulationRunner.h"

namespace flexmech {

struct GeneralizedAlphaOptions {
  double rhoInf = 0.9;                ///< spectral radius at infinite step, [0, 1]
  double accuracy = 1e-6;             ///< Newton tolerance on ||dy|| (relative to each state's scale)
  double constraintTolerance = 1e-8;  ///< every constraint error after every step
  int newtonIterationLimit = 10;      ///< per attempt
  int jacobianRefreshSteps = 50;      ///< J is refreshed at least this often [steps]
  /// Throws std::invalid_argument naming the option and its value.
  void validate() const;
};

class GeneralizedAlphaStepper {
 public:
  /// Convergence slower than this (theta) refreshes J at the next step. High: on the
  /// coupled scene J goes stale within a few steps (shafts spinning 0.01 rad per
  /// 1e-4 s step, gear mesh stiffness changing with the tooth contact), and a refresh
  /// costs nY + 1 realizations (175 there) against one per extra iteration; measured
  /// over 0.02 s at h = 1e-4 s: 0.5 -> 40 refreshes, 1.41 s CPU; 0.9 -> 18, 0.82 s.
  static constexpr double kSlowContraction = 0.9;
  /// One Jacobian refresh in this many is full (re-learns the pattern).
  static constexpr int kFullJacobianEvery = 8;
  /// The smallest scale of a state in the convergence test (SI units).
  static constexpr double kScaleFloor = 1e-9;

  GeneralizedAlphaStepper(const SimTK::System& system, const GeneralizedAlphaOptions& options);

  /// Makes `state` consistent (realize Time, prescribe, project) and sets v_0 = f(t_0, y_0).
  void initialize(SimTK::State& state, IntegratorStatistics& stats);
  /// Advances `state` (the one given to initialize) by h [s]; throws std::runtime_error
  /// when the Newton solve does not converge even with a fresh Jacobian.
  void step(SimTK::State& state, double h, IntegratorStatistics& stats);

  double getAlphaM() const { return alphaM_; }
  double getAlphaF() const { return alphaF_; }
  double getGamma() const { return gamma_; }
  const GeneralizedAlphaOptions& getOptions() const { return options_; }

 private:
  using Vector = Eigen::VectorXd;  // the method's own arithmetic: no SimTK temporaries
  // f(t, y): the state is set to (t, y), prescribed, realized through Acceleration.
  Vector evaluate(SimTK::State& s, double t, const Vector& y, IntegratorStatistics& stats) const;
  // full: every column perturbed alone (and the pattern and colouring updated);
  // otherwise one evaluation per colour group of the pattern.
  void formJacobian(SimTK::State& s, double t, const Vector& y, IntegratorStatistics& stats, bool full);
  void factor(double h);
  // One Newton solve from (t0, y0, v_) with the current J; returns whether it
  // converged, with v1 the solution and the last norms for a message.
  bool solve(SimTK::State& s, double t0, const Vector& y0, double h, Vector& v1, int& iterations, double& correction,
             double& residual, IntegratorStatistics& stats);
  double calcCorrectionNorm(const Vector& dy, const Vector& y1) const;
  // projectQ then projectU to constraintTolerance in the infinity norm.
  void project(SimTK::State& s) const;

  const SimTK::System& system_;
  GeneralizedAlphaOptions options_;
  double alphaM_, alphaF_, gamma_;
  // The method's history for the State it steps (not a cache of any State).
  Vector v_;  // v_n [units of y per s]
  // The last point where f was evaluated (in the last solve, or at t_0) and f there:
  // the predictor's linearization point.
  Vector yLast_, fLast_;
  Vector scale_;  // largest |y_i| so far, >= kScaleFloor
  Eigen::MatrixXd jacobian_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  double factoredStep_ = 0;  // h of lu_ (0: none)
  bool haveJacobian_ = false, jacobianFresh_ = false, jacobianFull_ = false, refreshNext_ = false;
  std::vector<std::vector<int>> pattern_;  // per column: the rows ever seen non-zero
  std::vector<std::vector<int>> groups_;   // columns perturbed together (no shared row)
  int refreshesSinceFull_ = 0;
  long stepsSinceJacobian_ = 0;
  double lastTheta_ = 1;  // contraction rate used for the first iteration's test
};

}  // namespace flexmech

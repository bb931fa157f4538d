#include "flexmech/run/GeneralizedAlphaStepper.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace flexmech {

void GeneralizedAlphaOptions::validate() const {
  auto bad = [](const std::string& what, double v, const std::string& rule) {
    std::ostringstream out;
    out << "generalized-alpha: " << what << " must be " << rule << " (got " << v << ")";
    throw std::invalid_argument(out.str());
  };
  if (!(rhoInf >= 0 && rhoInf <= 1)) bad("rho_inf", rhoInf, "in [0, 1]");
  if (!(accuracy > 0 && accuracy < 1)) bad("accuracy", accuracy, "in (0, 1)");
  if (!(constraintTolerance > 0 && constraintTolerance < 1))
    bad("constraint_tolerance", constraintTolerance, "in (0, 1)");
  if (newtonIterationLimit < 1) bad("newton_iteration_limit", newtonIterationLimit, "at least 1");
  if (jacobianRefreshSteps < 1) bad("jacobian_refresh_steps", jacobianRefreshSteps, "at least 1");
}

GeneralizedAlphaStepper::GeneralizedAlphaStepper(const SimTK::System& system, const GeneralizedAlphaOptions& options)
    : system_(system), options_(options) {
  options_.validate();
  const double rho = options_.rhoInf;
  alphaM_ = (3 - rho) / (2 * (1 + rho));
  alphaF_ = 1 / (1 + rho);
  gamma_ = 0.5 + alphaM_ - alphaF_;
}

namespace {

Eigen::VectorXd toEigen(const SimTK::Vector& v) {
  Eigen::VectorXd e(v.size());
  for (int i = 0; i < v.size(); ++i) e(i) = v[i];
  return e;
}

void setY(SimTK::State& s, const Eigen::VectorXd& y) {
  SimTK::Vector& Y = s.updY();
  for (int i = 0; i < Y.size(); ++i) Y[i] = y(i);
}

}  // namespace

Eigen::VectorXd GeneralizedAlphaStepper::evaluate(SimTK::State& s, double t, const Vector& y,
                                                  IntegratorStatistics& stats) const {
  s.setTime(t);
  setY(s, y);
  system_.realize(s, SimTK::Stage::Time);
  system_.prescribe(s);
  system_.realize(s, SimTK::Stage::Acceleration);
  ++stats.realizations;
  return toEigen(s.getYDot());
}

void GeneralizedAlphaStepper::project(SimTK::State& s) const {
  // Every constraint error within the tolerance (infinity norm): System::project's
  // RMS norm leaves the largest of a joint's errors up to sqrt(m) times above it.
  SimTK::ProjectOptions o(SimTK::ProjectOptions::UseInfinityNorm);
  o.setRequiredAccuracy(options_.constraintTolerance);
  SimTK::ProjectResults results;
  SimTK::Vector noErrorEstimate;
  system_.realize(s, SimTK::Stage::Position);
  system_.projectQ(s, noErrorEstimate, o, results);
  system_.realize(s, SimTK::Stage::Velocity);
  system_.projectU(s, noErrorEstimate, o, results);
}

void GeneralizedAlphaStepper::initialize(SimTK::State& s, IntegratorStatistics& stats) {
  system_.realize(s, SimTK::Stage::Time);
  system_.prescribe(s);
  project(s);
  ++stats.qProjections;
  ++stats.uProjections;
  const Vector y0 = toEigen(s.getY());
  v_ = evaluate(s, s.getTime(), y0, stats);
  yLast_ = y0;
  fLast_ = v_;
  scale_ = y0.cwiseAbs().cwiseMax(kScaleFloor);
  haveJacobian_ = jacobianFresh_ = jacobianFull_ = false;
  pattern_.clear();
  groups_.clear();
  refreshesSinceFull_ = 0;
  factoredStep_ = 0;
  lastTheta_ = 1;
}

void GeneralizedAlphaStepper::formJacobian(SimTK::State& s, double t, const Vector& y, IntegratorStatistics& stats,
                                           bool full) {
  const int n = static_cast<int>(y.size());
  const Vector f0 = evaluate(s, t, y, stats);
  if (f0.allFinite()) {  // an exact point: the predictor's base from here
    yLast_ = y;
    fLast_ = f0;
  }
  const double root = std::sqrt(std::numeric_limits<double>::epsilon());
  // The state's own scale keeps the perturbation meaningful for a coordinate
  // passing zero; the 1e-6 floor keeps it above roundoff for one that has not moved.
  auto perturbation = [&](int j) { return root * std::max({std::abs(y(j)), scale_(j), 1e-6}); };
  full = full || pattern_.size() != static_cast<size_t>(n) || refreshesSinceFull_ + 1 >= kFullJacobianEvery;
  Vector yp = y;
  if (full) {
    jacobian_.resize(n, n);
    for (int j = 0; j < n; ++j) {
      yp(j) = y(j) + perturbation(j);
      const double d = yp(j) - y(j);  // the perturbation actually represented
      jacobian_.col(j) = (evaluate(s, t, yp, stats) - f0) / d;
      yp(j) = y(j);
    }
    // The pattern: every entry ever seen non-zero (a coupling that vanishes at one
    // state, e.g. a velocity term at rest, is kept once it has shown).
    pattern_.resize(n);
    for (int j = 0; j < n; ++j) {
      std::vector<int>& rows = pattern_[j];
      for (int i = 0; i < n; ++i)
        if (jacobian_(i, j) != 0 && !std::binary_search(rows.begin(), rows.end(), i))
          rows.insert(std::upper_bound(rows.begin(), rows.end(), i), i);
    }
    // Greedy colouring: columns that share no row are perturbed together.
    groups_.clear();
    std::vector<std::vector<char>> used;
    for (int j = 0; j < n; ++j) {
      size_t c = 0;
      for (; c < groups_.size(); ++c) {
        bool free = true;
        for (const int i : pattern_[j])
          if (used[c][i]) {
            free = false;
            break;
          }
        if (free) break;
      }
      if (c == groups_.size()) {
        groups_.emplace_back();
        used.emplace_back(n, 0);
      }
      groups_[c].push_back(j);
      for (const int i : pattern_[j]) used[c][i] = 1;
    }
    refreshesSinceFull_ = 0;
  } else {
    jacobian_.setZero(n, n);
    for (const std::vector<int>& group : groups_) {
      for (const int j : group) yp(j) = y(j) + perturbation(j);
      const Vector fp = evaluate(s, t, yp, stats);
      for (const int j : group) {
        const double d = yp(j) - y(j);
        for (const int i : pattern_[j]) jacobian_(i, j) = (fp(i) - f0(i)) / d;
        yp(j) = y(j);
      }
    }
    ++refreshesSinceFull_;
  }
  ++stats.jacobianEvaluations;
  haveJacobian_ = jacobianFresh_ = true;
  jacobianFull_ = full;
  refreshNext_ = false;
  stepsSinceJacobian_ = 0;
  factoredStep_ = 0;
}

void GeneralizedAlphaStepper::factor(double h) {
  // Eigen's blocked LU, not SimTK::FactorLU: Simbody's goes through the system's
  // reference LAPACK, about 3x slower on these sizes (measured 33 against 11 ms to
  // factor, 0.25 against 0.07 ms to solve, at nY = 624: the 4x refined node scene).
  const Eigen::Index n = jacobian_.rows();
  Eigen::MatrixXd m = (-alphaF_ * gamma_ * h) * jacobian_;
  m.diagonal().array() += alphaM_;
  lu_.compute(m);
  const Eigen::VectorXd pivots = lu_.matrixLU().diagonal().cwiseAbs();
  for (Eigen::Index i = 0; i < n; ++i)
    if (!(pivots(i) > 0) || !std::isfinite(pivots(i))) {
      std::ostringstream out;
      out << "generalized-alpha: the iteration matrix alpha_m I - alpha_f gamma h J is singular (h = " << h
          << " s, first zero pivot at state " << i << ")";
      throw std::runtime_error(out.str());
    }
  factoredStep_ = h;
}

double GeneralizedAlphaStepper::calcCorrectionNorm(const Vector& dy, const Vector& y1) const {
  // RMS (as CVODE's and Hairer's codes): one state near its floor scale does not
  // make the contraction estimate jump between iterations as the largest one did.
  if (dy.size() == 0) return 0;
  return std::sqrt((dy.array() / scale_.array().max(y1.array().abs())).square().mean());
}

bool GeneralizedAlphaStepper::solve(SimTK::State& s, double t0, const Vector& y0, double h, Vector& v1, int& iterations,
                                    double& correction, double& residual, IntegratorStatistics& stats) {
  const double tf = t0 + alphaF_ * h;
  // Predictor (header): one iteration on f linearized about (yLast_, fLast_).
  Vector dv = lu_.solve(fLast_ - v_ + jacobian_ * (y0 + (alphaF_ * h) * v_ - yLast_));
  if (!dv.allFinite()) return false;
  v1 = v_ + dv;
  double previous = 0, theta = lastTheta_, worstTheta = 0;
  for (iterations = 1; iterations <= options_.newtonIterationLimit; ++iterations) {
    ++stats.newtonIterations;
    const Vector y1 = y0 + h * v_ + (h * gamma_) * (v1 - v_);
    const Vector yf = y0 + alphaF_ * (y1 - y0);
    const Vector f = evaluate(s, tf, yf, stats);
    const Vector r = v_ + alphaM_ * (v1 - v_) - f;
    residual = r.cwiseAbs().maxCoeff();
    if (!std::isfinite(residual)) return false;
    yLast_ = yf;
    fLast_ = f;
    dv = lu_.solve(-r);
    v1 += dv;
    correction = calcCorrectionNorm((h * gamma_) * dv, y1);
    // The first iteration's test uses the last step's contraction rate: the
    // predictor's correction is no Newton iterate, so the ratio to it is not one.
    if (iterations > 1) {
      theta = previous > 0 ? correction / previous : 0;
      worstTheta = std::max(worstTheta, theta);
      if (theta >= 1) return false;  // diverging
    }
    previous = correction;
    // The error left after this correction is about theta / (1 - theta) of it.
    if (correction == 0 || (theta < 1 && theta / (1 - theta) * correction <= options_.accuracy)) {
      if (iterations > 1) lastTheta_ = std::max(theta, 1e-2);
      if (worstTheta > kSlowContraction) refreshNext_ = true;
      return true;
    }
  }
  iterations = options_.newtonIterationLimit;
  return false;
}

void GeneralizedAlphaStepper::step(SimTK::State& s, double h, IntegratorStatistics& stats) {
  if (!(h > 0) || !std::isfinite(h)) {
    std::ostringstream out;
    out << "generalized-alpha: the step must be positive (got " << h << " s)";
    throw std::invalid_argument(out.str());
  }
  if (v_.size() != s.getNY()) throw std::logic_error("generalized-alpha: step() before initialize()");
  const double t0 = s.getTime();
  const Vector y0 = toEigen(s.getY());
  ++stats.stepsAttempted;
  try {
    if (!haveJacobian_ || refreshNext_ || stepsSinceJacobian_ >= options_.jacobianRefreshSteps)
      formJacobian(s, t0, y0, stats, false);
    Vector v1;
    int iterations = 0;
    double correction = 0, residual = 0;
    for (;;) {
      // The iteration matrix only steers Newton: steps that differ by rounding (the
      // runner splits each output interval) keep its LU.
      if (!(std::abs(factoredStep_ - h) <= 1e-6 * h)) factor(h);
      if (solve(s, t0, y0, h, v1, iterations, correction, residual, stats)) break;
      ++stats.convergenceTestFailures;
      if (jacobianFresh_ && jacobianFull_) {
        std::ostringstream out;
        out.precision(9);
        out << "generalized-alpha: the Newton solve did not converge at t = " << t0 << " s (step h = " << h << " s, "
            << iterations << " iterations with a fresh Jacobian, limit " << options_.newtonIterationLimit
            << "): last correction " << correction << " (relative to the states' scales; tolerance "
            << options_.accuracy << "), residual " << residual
            << " (largest |v_{n+alpha_m} - f|); a smaller fixed_step may help";
        throw std::runtime_error(out.str());
      }
      // An old Jacobian may be what failed, or a coupling the pattern had not seen:
      // start the step again with a fresh one (a full one after a fresh coloured one).
      formJacobian(s, t0, y0, stats, jacobianFresh_);
      lastTheta_ = 1;
    }
    s.setTime(t0 + h);
    setY(s, y0 + h * v_ + (h * gamma_) * (v1 - v_));
    system_.realize(s, SimTK::Stage::Time);
    system_.prescribe(s);
    project(s);
    v_ = v1;
  } catch (...) {
    // The evaluations leave trial states in `s`: a failure gives back the state the
    // step started from, so the run's failure names that time and keeps that state.
    s.setTime(t0);
    setY(s, y0);
    system_.realize(s, SimTK::Stage::Time);
    throw;
  }
  jacobianFresh_ = false;
  ++stepsSinceJacobian_;
  ++stats.stepsTaken;
  ++stats.qProjections;
  ++stats.uProjections;
  scale_ = scale_.cwiseMax(toEigen(s.getY()).cwiseAbs());
}

}  // namespace flexmech

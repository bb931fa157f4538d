// The generalized-alpha stepper (GeneralizedAlphaStepper.h), run by the simulation
// runner as a scene's integrator: second order against the closed form of a damped
// oscillator, no numerical dissipation at rho_inf = 1 and the published amplification
// at rho_inf < 1 (an independent two-line implementation of the same equations on
// an oscillator pair), the sliding joint held at the constraint tolerance on the
// paper's uncoupled scene, a Newton solve that cannot converge reported as a failure
// of the run with its rows kept, and the node rod stepped stably far above the
// explicit stability limit, agreeing with a tight RK-Merson run.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <filesystem>
#include <sstream>

#include "flexmech/SimbodyHeaders.h"
#include "flexmech/machines/QuickReturnMechanism.h"
#include "flexmech/run/GeneralizedAlphaStepper.h"
#include "flexmech/run/SimulationRunner.h"
#include "flexmech/scene/SceneModel.h"

using namespace flexmech;
namespace fs = std::filesystem;

namespace {

const fs::path kExamples = FLEXMECH_EXAMPLE_SCENES_DIR;

// m x'' + c x' + k x = F(t, x): a Slider on Ground with a spring and a damper; an
// optional cubic spring k3 x^3 switched on after tNonlinear (a nonlinearity the
// Newton solve must work for).
class CubicSpring : public SimTK::Force::Custom::Implementation {
 public:
  CubicSpring(const SimTK::MobilizedBody& body, double k3, double after) : body_(body), k3_(k3), after_(after) {}
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector& mobilityForces) const override {
    if (s.getTime() <= after_) return;
    const double x = body_.getOneQ(s, 0);
    body_.applyOneMobilityForce(s, 0, -k3_ * x * x * x, mobilityForces);
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  const SimTK::MobilizedBody& body_;
  double k3_, after_;
};

struct Oscillator {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  std::vector<SimTK::MobilizedBody::Slider> bodies;
  SimTK::State state;
  // One slider per (mass, stiffness, damping); x(0) = x0, v(0) = v0.
  Oscillator(const std::vector<std::array<double, 3>>& mkc, double x0, double v0, double k3 = 0, double after = 0) {
    for (const auto& [m, k, c] : mkc) {
      SimTK::MobilizedBody::Slider b(matter.Ground(),
                                     SimTK::Body::Rigid(SimTK::MassProperties(m, SimTK::Vec3(0), SimTK::Inertia(1))));
      SimTK::Force::MobilityLinearSpring(forces, b, 0, k, 0);
      if (c > 0) SimTK::Force::MobilityLinearDamper(forces, b, 0, c);
      bodies.push_back(b);
    }
    if (k3 > 0) SimTK::Force::Custom(forces, new CubicSpring(bodies.front(), k3, after));
    state = system.realizeTopology();
    for (auto& b : bodies) {
      b.setOneQ(state, 0, x0);
      b.setOneU(state, 0, v0);
    }
  }
  std::vector<Probe> probes() const {
    std::vector<Probe> p;
    for (size_t i = 0; i < bodies.size(); ++i) {
      const SimTK::MobilizedBody* b = &bodies[i];
      p.push_back({"x" + std::to_string(i), [b](const SimTK::State& s) { return b->getOneQ(s, 0); }});
      p.push_back({"v" + std::to_string(i), [b](const SimTK::State& s) { return b->getOneU(s, 0); }});
    }
    return p;
  }
};

std::vector<std::vector<double>> parseCsv(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

RunSettings alphaSettings(double duration, double interval, double h, double rho, double accuracy = 1e-10) {
  RunSettings r;
  r.duration = duration;
  r.outputInterval = interval;
  r.integrator.type = "generalized-alpha";
  r.integrator.fixedStep = h;
  r.integrator.rhoInf = rho;
  r.integrator.accuracy = accuracy;
  r.showProgress = false;
  return r;
}

// The closed form of m x'' + c x' + k x = 0 (underdamped).
double dampedX(double m, double k, double c, double x0, double v0, double t) {
  const double w = std::sqrt(k / m), zeta = c / (2 * std::sqrt(k * m)), wd = w * std::sqrt(1 - zeta * zeta);
  return std::exp(-zeta * w * t) * (x0 * std::cos(wd * t) + (v0 + zeta * w * x0) / wd * std::sin(wd * t));
}

}  // namespace

TEST(GeneralizedAlphaStepper, ParametersAreThePublishedOnes) {
  // Jansen, Whiting & Hulbert (2000): rho_inf = 1 is the trapezoidal rule, 0 the
  // most dissipative member; gamma = 1/2 + alpha_m - alpha_f for second order.
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  for (const auto& [rho, am, af] : {std::array<double, 3>{1.0, 0.5, 0.5}, {0.0, 1.5, 1.0}, {0.5, 2.5 / 3, 2.0 / 3}}) {
    GeneralizedAlphaOptions o;
    o.rhoInf = rho;
    const GeneralizedAlphaStepper g(system, o);
    EXPECT_DOUBLE_EQ(g.getAlphaM(), am) << rho;
    EXPECT_DOUBLE_EQ(g.getAlphaF(), af) << rho;
    EXPECT_DOUBLE_EQ(g.getGamma(), 0.5 + am - af) << rho;
  }
  GeneralizedAlphaOptions bad;
  bad.rhoInf = 1.5;
  EXPECT_THROW(GeneralizedAlphaStepper(system, bad), std::invalid_argument);
  RunSettings s = alphaSettings(1, 0.1, 0.01, -0.1);
  try {
    s.validate();
    ADD_FAILURE() << "rho_inf -0.1 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rho_inf must be in [0, 1]"), std::string::npos) << e.what();
  }
  s = alphaSettings(1, 0.1, 0, 0.9);
  EXPECT_THROW(s.validate(), std::invalid_argument);  // fixed_step is required
}

TEST(GeneralizedAlphaStepper, DampedOscillatorConvergesAtSecondOrder) {
  // m = 1 kg, k = 100 N/m (omega = 10 rad/s), zeta = 0.1; 2 s (3.2 periods); h from
  // 0.01 s (h omega = 0.1) halved three times. The largest error in x over the rows
  // (every 0.1 s) against the closed form must fall by 4 per halving (observed order
  // in [1.8, 2.2]) for every rho_inf. (The error at one time alone is not a measure:
  // it passes through zero where the phase and amplitude errors cancel.)
  const double m = 1, k = 100, c = 2, x0 = 0.01, v0 = 0.3, T = 2;
  const double omega = std::sqrt(k / m), zeta = c / (2 * std::sqrt(k * m));
  for (const double rho : {0.0, 0.5, 0.9, 1.0}) {
    double errors[4];
    for (int i = 0; i < 4; ++i) {
      const double h = 0.01 / (1 << i);
      Oscillator o({{m, k, c}}, x0, v0);
      std::ostringstream csv;
      const RunResult r = runSimulation(o.system, o.state, o.probes(), alphaSettings(T, 0.1, h, rho), csv);
      ASSERT_TRUE(r.completed) << r.failure;
      EXPECT_EQ(r.statistics.stepsTaken, std::lround(T / h));
      // A linear system: a fresh finite-difference Jacobian is exact to rounding, so
      // the solve converges in two iterations at most (at the tight accuracy here the
      // second confirms the predictor's and the first's; see the next test).
      EXPECT_LE(r.statistics.newtonIterations, 2 * r.statistics.stepsTaken) << rho;
      EXPECT_EQ(r.statistics.convergenceTestFailures, 0);
      errors[i] = 0;
      for (const auto& row : parseCsv(csv.str()))
        errors[i] = std::max(errors[i], std::abs(row[1] - dampedX(m, k, c, x0, v0, row[0])));
    }
    for (int i = 0; i < 3; ++i) {
      const double order = std::log2(errors[i] / errors[i + 1]);
      EXPECT_GE(order, 1.8) << "rho_inf " << rho << " h " << 0.01 / (1 << i) << ": " << errors[i] << " -> "
                            << errors[i + 1];
      EXPECT_LE(order, 2.2) << "rho_inf " << rho << " h " << 0.01 / (1 << i) << ": " << errors[i] << " -> "
                            << errors[i + 1];
    }
    if (rho == 1.0) {
      // The trapezoidal rule's phase error, (h omega)^2 / 12 per radian, on the
      // amplitude A e^(-zeta omega t): at most A max_t(omega t e^(-zeta omega t)) =
      // A / (zeta e) times (h omega)^2 / 12 (the damping's amplitude error is smaller).
      const double A = std::hypot(x0, (v0 + zeta * omega * x0) / (omega * std::sqrt(1 - zeta * zeta)));
      const double hw = omega * 0.01 / 8;
      EXPECT_LT(errors[3], A / (zeta * std::exp(1.0)) * hw * hw / 12);
    }
  }
}

TEST(GeneralizedAlphaStepper, PredictorSolvesALinearSystemInOneEvaluationPerStep) {
  // The predictor (header) solves the step's equations with f linearized about its
  // last evaluation; on a linear system with its exact (finite-difference) Jacobian
  // that is the step's solution, so after the first step (whose test has no
  // contraction rate yet) one evaluation per step confirms it. Three oscillators of
  // different frequencies, 2 s at h = 0.01 s; the rows must equal a run converged to
  // 1e-13 (the same discrete solution, not merely a close one).
  const std::vector<std::array<double, 3>> mkc = {{1, 100, 2}, {0.5, 2e4, 1}, {2, 3e5, 0}};
  auto run = [&](double accuracy, RunResult& r) {
    Oscillator o(mkc, 0.01, 0.3);
    std::ostringstream csv;
    RunSettings settings = alphaSettings(2, 0.1, 0.01, 0.9, accuracy);
    settings.integrator.jacobianRefreshSteps = 1000;
    r = runSimulation(o.system, o.state, o.probes(), settings, csv);
    return parseCsv(csv.str());
  };
  RunResult fast, tight;
  const auto rows = run(1e-6, fast), reference = run(1e-13, tight);
  ASSERT_TRUE(fast.completed) << fast.failure;
  ASSERT_TRUE(tight.completed) << tight.failure;
  EXPECT_EQ(fast.statistics.stepsTaken, 200);
  EXPECT_EQ(fast.statistics.newtonIterations, fast.statistics.stepsTaken + 1);
  EXPECT_EQ(fast.statistics.jacobianEvaluations, 1);
  EXPECT_EQ(fast.statistics.convergenceTestFailures, 0);
  ASSERT_EQ(rows.size(), reference.size());
  double largest = 0, difference = 0;
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t j = 1; j < rows[i].size(); ++j) {
      largest = std::max(largest, std::abs(reference[i][j]));
      difference = std::max(difference, std::abs(rows[i][j] - reference[i][j]));
    }
  EXPECT_LT(difference, 1e-9 * largest) << difference << " of " << largest;
}

TEST(GeneralizedAlphaStepper, UndampedEnergyIsKeptAtRhoOneAndHighModesDampedBelow) {
  // Two undamped oscillators, omega = 10 and 1e4 rad/s, h = 0.01 s: h omega = 0.1 and 100.
  // rho_inf = 1 (the trapezoidal rule) conserves the quadratic energy of a linear
  // system exactly, whatever h omega: over 100 periods of the low mode (6,283 s / 0.01
  // = 6283 steps, 1e6 periods of the high one) the energy of each must stay within
  // 1e-9 of its initial value (Newton tolerance 1e-12 and rounding).
  // rho_inf = 0.5: the high mode's amplitude falls by about rho_inf per step, the
  // low mode's energy changes by only O((h omega)^3) per step.
  const double kLow = 100, kHigh = 1e8, x0 = 1e-3;
  auto energies = [&](const std::vector<double>& row) {
    return std::array<double, 2>{0.5 * (row[2] * row[2] + kLow * row[1] * row[1]),
                                 0.5 * (row[4] * row[4] + kHigh * row[3] * row[3])};
  };
  {
    Oscillator o({{1, kLow, 0}, {1, kHigh, 0}}, x0, 0);
    std::ostringstream csv;
    const RunResult r =
        runSimulation(o.system, o.state, o.probes(), alphaSettings(20 * M_PI, 0.2 * M_PI, 0.01, 1.0, 1e-12), csv);
    ASSERT_TRUE(r.completed) << r.failure;
    const auto rows = parseCsv(csv.str());
    const auto e0 = energies(rows.front());
    double worst[2] = {0, 0};
    for (const auto& row : rows) {
      const auto e = energies(row);
      for (int i = 0; i < 2; ++i) worst[i] = std::max(worst[i], std::abs(e[i] - e0[i]) / e0[i]);
    }
    EXPECT_LT(worst[0], 1e-9);
    EXPECT_LT(worst[1], 1e-9);
    EXPECT_GT(rows.size(), 100u);
  }
  {
    // The same pair at rho_inf = 0.5 against the method's equations written out for
    // y' = A y (A = [0 1; -omega^2 0]) and solved exactly: the runner's stepper must
    // give the same x and v (it forms J by differences, solves by Newton, projects).
    const double rho = 0.5, h = 0.01;
    SimTK::MultibodySystem empty;
    GeneralizedAlphaOptions options;
    options.rhoInf = rho;
    const GeneralizedAlphaStepper stepper(empty, options);
    const double am = stepper.getAlphaM(), af = stepper.getAlphaF(), g = stepper.getGamma();
    // Spectral radius of the amplification matrix of (y, h v) on y' = i (z / h) y.
    auto spectralRadius = [&](double z) {
      using C = std::complex<double>;
      const C Z(0, z), d = am - Z * af * g, a = Z / d, b = (Z * af * (1 - g) - (1 - am)) / d;
      const C m00 = 1.0 + g * a, m01 = (1 - g) + g * b, m10 = a, m11 = b;
      const C tr = m00 + m11, det = m00 * m11 - m01 * m10, root = std::sqrt(tr * tr - 4.0 * det);
      return std::max(std::abs((tr + root) / 2.0), std::abs((tr - root) / 2.0));
    };
    EXPECT_NEAR(spectralRadius(1e9), rho, 1e-3);  // the definition of rho_inf
    EXPECT_GT(spectralRadius(0.1), 1 - 1e-5);     // h omega = 0.1: kept
    const int steps = 40;
    Oscillator o({{1, kLow, 0}, {1, kHigh, 0}}, x0, 0);
    std::ostringstream csv;
    const RunResult r = runSimulation(o.system, o.state, o.probes(), alphaSettings(steps * h, steps * h, h, rho), csv);
    ASSERT_TRUE(r.completed) << r.failure;
    const auto rows = parseCsv(csv.str());
    ASSERT_EQ(rows.size(), 2u);
    for (int mode = 0; mode < 2; ++mode) {
      const double w2 = mode == 0 ? kLow : kHigh;
      const SimTK::Mat22 A(0, 1, -w2, 0);
      SimTK::Vec2 y(x0, 0), v = A * y;
      // (alpha_m I - alpha_f gamma h A) v1 = A y0 + alpha_f h (1 - gamma) A v0 - (1 - alpha_m) v0
      const SimTK::Mat22 M = am * SimTK::Mat22(1) - af * g * h * A;
      const SimTK::Mat22 Minv = M.invert();
      for (int n = 0; n < steps; ++n) {
        const SimTK::Vec2 v1 = Minv * (A * y + af * h * (1 - g) * (A * v) - (1 - am) * v);
        y = y + h * (1 - g) * v + h * g * v1;
        v = v1;
      }
      const double x = rows.back()[1 + 2 * mode], u = rows.back()[2 + 2 * mode];
      EXPECT_NEAR(x, y[0], 1e-9 * x0) << "mode " << mode;
      EXPECT_NEAR(u, y[1], 1e-9 * x0 * std::sqrt(w2)) << "mode " << mode;
      const double e = 0.5 * (u * u + w2 * x * x), e0 = 0.5 * w2 * x0 * x0;
      if (mode == 0) {
        EXPECT_GT(e / e0, 0.99);  // kept
        EXPECT_LT(e / e0, 1 + 1e-12);
      } else {
        // Damped: two distinct eigenvalues of modulus at most rho(100) = 0.57 (rho_inf
        // = 0.5 as h omega -> infinity), so after n steps the amplitude is within a
        // small multiple (their eigenvectors' condition, below n) of rho(100)^n.
        EXPECT_LT(std::sqrt(e / e0), steps * std::pow(spectralRadius(h * std::sqrt(w2)), steps));
        EXPECT_LT(std::sqrt(e / e0), 1e-8);
      }
    }
  }
}

TEST(GeneralizedAlphaStepper, NewtonThatCannotConvergeFailsTheRunKeepingItsRows) {
  // m = 1, k = 100 N/m with a cubic spring k3 x^3 (k3 = 1e6 N/m^3: at x = 0.01 m it
  // doubles the stiffness) switched on after t = 0.5 s. Before, the system is linear:
  // two iterations per step. The Jacobian formed at t = 0.5 s does not contain the
  // spring (it is off there), so modified Newton gains only a factor of about
  // alpha_f gamma h^2 k3 x^2 / alpha_m ~ 5e-3 per iteration: with at most 2
  // iterations the 1e-12 tolerance is out of reach, a fresh Jacobian (formed at
  // 0.5 s again) does no better, and the run must end at t = 0.5 s with a message
  // naming the time and the iterations, keeping the 51 rows up to 0.5 s. With the
  // default limit (10) the same run converges (5e-3^10 is far below 1e-12) and completes.
  for (const int limit : {2, 10}) {
    Oscillator o({{1, 100, 0}}, 0.01, 0, 1e6, 0.5);
    RunSettings s = alphaSettings(1.0, 0.01, 0.01, 0.9, 1e-12);
    s.integrator.newtonIterationLimit = limit;
    std::ostringstream csv;
    const RunResult r = runSimulation(o.system, o.state, o.probes(), s, csv);
    const auto rows = parseCsv(csv.str());
    if (limit == 10) {
      EXPECT_TRUE(r.completed) << r.failure;
      EXPECT_EQ(rows.size(), 101u);
      continue;
    }
    ASSERT_FALSE(r.completed);
    EXPECT_NE(r.failure.find("the Newton solve did not converge at t = 0.5"), std::string::npos) << r.failure;
    EXPECT_NE(r.failure.find("2 iterations with a fresh Jacobian, limit 2"), std::string::npos) << r.failure;
    EXPECT_NE(r.failure.find("integration failed at t = 0.5"), std::string::npos) << r.failure;
    EXPECT_EQ(r.rowsWritten, 51);
    EXPECT_EQ(rows.size(), 51u);
    EXPECT_NEAR(rows.back()[0], 0.5, 1e-12);
    EXPECT_NEAR(r.endTime, 0.5, 1e-12);
    EXPECT_GE(r.statistics.convergenceTestFailures, 1);
  }
}

namespace {

// Tip v (and the joint residual) of the paper's uncoupled scene (node model, 6
// elements) run for `duration` with `integrator`, rows every 1e-4 s.
struct SceneRun {
  RunResult result;
  std::vector<double> t, v, residual;
};
SceneRun runUncoupled(const IntegratorSettings& integrator, double duration, int elements = 6, double interval = 1e-4) {
  scene::SceneDocument doc = scene::SceneDocument::load((kExamples / "paper_uncoupled.toml").string());
  doc.applyOverride("mechanism.rod.elements=" + std::to_string(elements));
  const scene::SceneModel scene(doc);
  RunSettings settings = scene.getRunSettings();
  settings.integrator = integrator;
  settings.duration = duration;
  settings.outputInterval = interval;
  settings.showProgress = false;
  const QuickReturnMechanism* m = &scene.getMechanism();
  std::ostringstream csv;
  SceneRun out;
  out.result = runSimulation(scene.getSystem(), scene.getInitialState(),
                             {{"v", [m](const SimTK::State& s) { return m->calcTipDeflection(s).v; }},
                              {"residual", [m](const SimTK::State& s) { return m->calcResidual(s); }}},
                             settings, csv);
  for (const auto& row : parseCsv(csv.str())) {
    out.t.push_back(row[0]);
    out.v.push_back(row[1]);
    out.residual.push_back(row[2]);
  }
  return out;
}

IntegratorSettings alphaIntegrator(double h, double rho = 0.9) {
  IntegratorSettings i;
  i.type = "generalized-alpha";
  i.fixedStep = h;
  i.rhoInf = rho;
  return i;
}

}  // namespace

TEST(GeneralizedAlphaStepper, HoldsTheSlidingJointOnTheUncoupledScene) {
  // 0.01 s at h = 1e-4 s (100 steps): after every step the joint residual is
  // projected to the constraint tolerance; every row must show it.
  const IntegratorSettings integ = alphaIntegrator(1e-4);
  const SceneRun r = runUncoupled(integ, 0.01);
  ASSERT_TRUE(r.result.completed) << r.result.failure;
  ASSERT_EQ(r.t.size(), 101u);
  EXPECT_EQ(r.result.statistics.stepsTaken, 100);
  for (size_t i = 0; i < r.t.size(); ++i) EXPECT_LE(r.residual[i], integ.constraintTolerance) << "t = " << r.t[i];
  // The rod is moving (not a trivially held constraint): the tip deflects.
  double peak = 0;
  for (const double v : r.v) peak = std::max(peak, std::abs(v));
  EXPECT_GT(peak, 1e-5);
}

TEST(GeneralizedAlphaStepper, StiffNodeRodRunsTenTimesAboveTheExplicitLimit) {
  // The uncoupled scene with a 24-element node rod: its top modes are at 2.4e5 rad/s
  // (validation/reports/work_precision/stiff_modes.csv), so classical RK4 is stable
  // only below h = 2.83 / 2.4e5 = 1.2e-5 s. Shown here: rk4-fixed at 1.25e-5 s blows
  // up within the window (the run fails, keeping its rows). Generalized-alpha at
  // 1.2e-4 s (h omega_max = 28, ten times RK4's limit) runs stably, holds the joint,
  // and its tip v agrees with RK-Merson at accuracy 1e-7 within 1e-2 of the peak over
  // 5 ms: its error is the second-order phase error of the rod's first mode
  // (omega_1 ~ 1e3 rad/s, h omega_1 = 0.12), (h omega_1)^2 / 12 = 1.2e-3 per radian
  // over omega_1 t = 5 rad, i.e. at most 6e-3 of the free vibration's amplitude.
  const double window = 0.005;
  IntegratorSettings rk4;
  rk4.type = "rk4-fixed";
  rk4.fixedStep = 1.25e-5;
  const SceneRun unstable = runUncoupled(rk4, window, 24);
  EXPECT_FALSE(unstable.result.completed);
  EXPECT_LT(unstable.result.endTime, window);
  EXPECT_GT(unstable.result.rowsWritten, 1);
  EXPECT_EQ(unstable.t.size(), static_cast<size_t>(unstable.result.rowsWritten));  // rows kept
  // The growing rod leaves the sliding joint's station solve without a solution: the
  // joint reports its Newton solve's non-convergence and the run fails on it (issue 14:
  // never a station that did not converge).
  EXPECT_NE(unstable.result.failure.find("sliding joint: the station where the pin meets the rod did not converge"),
            std::string::npos)
      << unstable.result.failure;

  IntegratorSettings merson;
  merson.accuracy = 1e-7;
  const SceneRun ref = runUncoupled(merson, window, 24, 1.2e-4);
  ASSERT_TRUE(ref.result.completed) << ref.result.failure;
  const SceneRun alpha = runUncoupled(alphaIntegrator(1.2e-4), window, 24, 1.2e-4);
  ASSERT_TRUE(alpha.result.completed) << alpha.result.failure;
  ASSERT_EQ(alpha.t.size(), ref.t.size());
  EXPECT_LT(alpha.result.statistics.stepsTaken * 5, ref.result.statistics.stepsTaken);
  double peak = 0, error = 0;
  for (size_t i = 0; i < ref.t.size(); ++i) {
    ASSERT_NEAR(alpha.t[i], ref.t[i], 1e-12);
    peak = std::max(peak, std::abs(ref.v[i]));
    error = std::max(error, std::abs(alpha.v[i] - ref.v[i]));
    EXPECT_LE(alpha.residual[i], alphaIntegrator(1.2e-4).constraintTolerance) << "t = " << alpha.t[i];
  }
  EXPECT_GT(peak, 1e-5);
  EXPECT_LT(error, 1e-2 * peak) << "peak " << peak;
}

TEST(GeneralizedAlphaStepper, AJacobianKeptLongerChangesTheCostNotTheSolution) {
  // J only steers Newton (GeneralizedAlphaStepper.h): a Jacobian refreshed every step
  // and one kept up to 1000 steps converge to the same solution, to the Newton
  // tolerance, on the uncoupled scene with its moving joint (0.01 s, 100 steps);
  // the kept one costs fewer Jacobians and realizations.
  IntegratorSettings everyStep = alphaIntegrator(1e-4);
  everyStep.accuracy = 1e-9;
  everyStep.jacobianRefreshSteps = 1;
  IntegratorSettings kept = everyStep;
  kept.jacobianRefreshSteps = 1000;
  const SceneRun a = runUncoupled(everyStep, 0.01);
  const SceneRun b = runUncoupled(kept, 0.01);
  ASSERT_TRUE(a.result.completed) << a.result.failure;
  ASSERT_TRUE(b.result.completed) << b.result.failure;
  ASSERT_EQ(a.t.size(), b.t.size());
  EXPECT_GE(a.result.statistics.jacobianEvaluations, 100);
  EXPECT_LT(b.result.statistics.jacobianEvaluations * 4, a.result.statistics.jacobianEvaluations);
  EXPECT_LT(b.result.statistics.realizations, a.result.statistics.realizations);
  double peak = 0, difference = 0;
  for (size_t i = 0; i < a.t.size(); ++i) {
    peak = std::max(peak, std::abs(a.v[i]));
    difference = std::max(difference, std::abs(a.v[i] - b.v[i]));
  }
  EXPECT_GT(peak, 1e-5);
  EXPECT_LT(difference, 1e-6 * peak) << "peak " << peak;
}

TEST(GeneralizedAlphaStepper, AJacobianRefreshIntervalBelowOneStepIsRefused) {
  IntegratorSettings i = alphaIntegrator(1e-4);
  i.jacobianRefreshSteps = 0;
  try {
    i.validate();
    ADD_FAILURE() << "jacobian_refresh_steps 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("jacobian_refresh_steps must be at least 1"), std::string::npos) << e.what();
  }
}

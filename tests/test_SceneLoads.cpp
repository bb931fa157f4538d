// Several drives and loads on shaft stations, speed profiles and the work probes
// (issue 17; SceneLoads.cpp, Drive.h, RotaryLoad.h, SpeedProfile.h). Each test
// checks a closed form or a conservation law:
//   - a rotary damper on a free spinning shaft: spin decays as exp(-c t / J);
//   - a constant torque against a load torque: angular momentum grows at T - T_L;
//   - a torque-speed curve against a damper: the first-order approach to the speed
//     where T(Omega) = c Omega, with time constant J / (c + k), k = -dT/dOmega;
//   - the modal linearization: damper and curve slope on the spin's damping, a
//     profile's spin removed;
//   - a run-up of a Jeffcott rotor through its critical speed: lower and later
//     peaks than the steady-state response, lower with a faster run-up (passage
//     through resonance), and the energy balance of the run from the work probes.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "flexmech/scene/SceneModel.h"

namespace {

using flexmech::scene::SceneDocument;
using flexmech::scene::SceneError;
using flexmech::scene::SceneModel;

constexpr double kPi = 3.14159265358979323846;
// The torsion shaft of the first tests: one steel element (r = 10 mm, L = 0.5 m,
// torsional stiffness k = G (pi r^4 / 2) / L = 2497 N m/rad) with a disk of polar
// inertia 0.01 kg m^2 at each end, so that its torsional mode (about 700 rad/s)
// does not hold the explicit step to microseconds.
constexpr double kRadius = 0.01, kLength = 0.5, kDensity = 7800, kShear = 79.5e9, kDisk = 0.01;
const double kPolarArea = kPi * std::pow(kRadius, 4) / 2;
// Each node's polar inertia: its disk and half the element's rho Ip L
// (rigid-half-elements, the default); the whole shaft's is their sum.
const double kNodeJ = kDisk + kDensity * kPolarArea * kLength / 2;
const double kJ = 2 * kNodeJ;
const double kTorsion = kShear * kPolarArea / kLength;

// The text of tests/scenes/jeffcott_unbalance.toml (20 kg disk at mid-span of an
// eight-element shaft on two stiff bearings, a damper at the disk, prescribed speed
// at station 0).
std::string jeffcottScene() {
  std::ifstream in(std::string(FLEXMECH_TEST_SCENES_DIR) + "/jeffcott_unbalance.toml");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string torsionShaft(const std::string& rest) {
  return R"(
[materials.steel]
E = 207e9
G = 79.5e9
density = 7800
[sections.round]
shape = "solid-circle"
radius = 0.01
[[shafts]]
name = "s"
stations = [0.0, 0.5]
material = "steel"
section = "round"
coordinates = "torsion"
[[disks]]
shaft = "s"
station = 0.0
mass = 1.0
polar_inertia = 0.01
diametral_inertia = 0.005
[[disks]]
shaft = "s"
station = 0.5
mass = 1.0
polar_inertia = 0.01
diametral_inertia = 0.005
[integrator]
type = "rk-merson"
accuracy = 1e-9
[run]
duration = 0.1
output_interval = 0.01
[[probes]]
kind = "energy"
)" + rest;
}

// Integrates the scene's system from its initial state to time t.
SimTK::State runTo(const SceneModel& scene, double t, double accuracy = 1e-9) {
  SimTK::RungeKuttaMersonIntegrator integ(scene.getSystem());
  integ.setAccuracy(accuracy);
  integ.setConstraintTolerance(1e-10);
  SimTK::TimeStepper ts(scene.getSystem(), integ);
  ts.initialize(scene.getInitialState());
  ts.stepTo(t);
  SimTK::State s = integ.getState();
  scene.getSystem().realize(s, SimTK::Stage::Acceleration);
  return s;
}

// Angular momentum about the shaft axis (x) [kg m^2/s].
double axialMomentum(const SceneModel& scene, const SimTK::State& s) {
  return scene.getSystem().getMatterSubsystem().calcSystemCentralMomentum(s)[0][0];
}

double probe(const SceneModel& scene, const SimTK::State& s, const std::string& name) {
  for (const auto& p : scene.getProbes())
    if (p.name == name) return p.evaluate(s);
  ADD_FAILURE() << "no probe " << name;
  return NAN;
}

TEST(SceneLoads, RotaryDamperOnAFreeSpinningShaftDecaysAsExpMinusCtOverJ) {
  const double c = 2e-2, w0 = 100, t = 0.5;
  const SceneModel scene(SceneDocument::parse(torsionShaft(R"(
[drive]
type = "free"
speed = 100.0
[[loads]]
type = "damper"
shaft = "s"
station = 0.5
c = 2e-2
[[probes]]
kind = "work"
quantity = "dissipation"
)"),
                                              "damper.toml"));
  EXPECT_NEAR(axialMomentum(scene, scene.getInitialState()), kJ * w0, 1e-12 * kJ * w0);
  const SimTK::State s = runTo(scene, t);
  // The mean spin H / J follows the rigid mode; the torsional mode that the damper
  // at one end excites is of relative size c / (J omega_t) ~ 1e-3 and is itself damped.
  const double expected = w0 * std::exp(-c * t / kJ);
  EXPECT_NEAR(axialMomentum(scene, s) / kJ, expected, 1e-4 * w0);
  EXPECT_NEAR(scene.getShaft(0).getNodeVelocity(s, 1, flexmech::Rx), expected, 2e-3 * w0);
  // What the damper dissipated is the kinetic energy lost.
  const double lost = 0.5 * kJ * (w0 * w0 - expected * expected);
  EXPECT_NEAR(probe(scene, s, "work_dissipation_J"), lost, 1e-5 * lost);
  EXPECT_NEAR(scene.getSystem().calcEnergy(scene.getInitialState()) - scene.getSystem().calcEnergy(s),
              probe(scene, s, "work_dissipation_J"), 1e-6 * lost);
}

TEST(SceneLoads, ConstantTorqueAgainstALoadTorqueAcceleratesAtTheirDifferenceOverJ) {
  const double T = 0.2, TL = 0.05, w0 = 50, t = 0.2;
  const SceneModel scene(SceneDocument::parse(torsionShaft(R"(
[[drives]]
type = "constant-torque"
shaft = "s"
station = 0.0
torque = 0.2
speed = 50.0
[[loads]]
type = "torque"
shaft = "s"
station = 0.5
torque = 0.05
[[probes]]
kind = "work"
quantity = "drives"
[[probes]]
kind = "work"
quantity = "loads"
)"),
                                              "torques.toml"));
  EXPECT_DOUBLE_EQ(scene.getNominalSpeed(), w0);
  const SimTK::State s = runTo(scene, t);
  // Angular impulse: J (Omega(t) - Omega_0) = (T - T_L) t, so dOmega/dt = (T - T_L) / J.
  const double mean = axialMomentum(scene, s) / kJ;
  EXPECT_NEAR((mean - w0) / t, (T - TL) / kJ, 1e-6 * (T - TL) / kJ);
  // The work of each: T and T_L times the angle turned by their node; the energy
  // balance: drive work - load work = kinetic energy gained (the twist's share is
  // its potential energy, in E as well).
  const double W = probe(scene, s, "work_drives_J"), WL = probe(scene, s, "work_loads_J");
  // (each node turns by the mean angle plus its share of the twist, (T + T_L) / 2k at
  // most: 4e-5 rad against 10 rad)
  const double angle = w0 * t + 0.5 * (T - TL) / kJ * t * t;
  EXPECT_NEAR(W, T * angle, 1e-5 * T * angle);
  EXPECT_NEAR(WL, TL * angle, 1e-5 * TL * angle);
  const double dE = scene.getSystem().calcEnergy(s) - scene.getSystem().calcEnergy(scene.getInitialState());
  EXPECT_NEAR(W - WL, dE, 1e-7 * W);
}

TEST(SceneLoads, TorqueSpeedCurveReachesTheSpeedWhereItsTorqueEqualsTheDamper) {
  // T(Omega) = 20 N m (1 - Omega / 200 rad/s): k = -dT/dOmega = 0.1 N m s; a damper
  // c = 0.2 N m s: steady Omega = 20 / (c + k) = 66.7 rad/s, reached from rest as
  // Omega_ss (1 - exp(-t (c + k) / J)).
  const double c = 0.2, k = 0.1, wss = 20 / (c + k), tau = kJ / (c + k);
  const SceneModel scene(SceneDocument::parse(torsionShaft(R"(
[[drives]]
type = "torque-speed"
shaft = "s"
station = 0.0
curve_speeds = [0.0, 200.0]
curve_torques = [20.0, 0.0]
[[loads]]
type = "damper"
shaft = "s"
station = 0.5
c = 0.2
)"),
                                              "curve.toml"));
  EXPECT_DOUBLE_EQ(scene.getNominalSpeed(), 0);
  for (const double t : {tau, 15 * tau}) {
    const SimTK::State s = runTo(scene, t);
    // The torsional mode (about 500 rad/s, damping ratio 0.02), excited by the torque
    // starting at one end, perturbs the rigid mode by about (c + k) times its rate
    // amplitude (T / J1 / w = 4 rad/s) over w: 1e-3 of the steady speed bounds it.
    EXPECT_NEAR(axialMomentum(scene, s) / kJ, wss * (1 - std::exp(-t / tau)), 1e-3 * wss) << "t = " << t;
  }
  // At the steady speed the curve's torque is the damper's (the torsional mode has
  // decayed to exp(-10) of its start by then).
  const SimTK::State s = runTo(scene, 15 * tau);
  EXPECT_NEAR(scene.getDrive(0).calcTorque(s), -scene.getLoad(0).calcTorque(s), 1e-5 * 20);
}

TEST(SceneLoads, ModalAnalysisTakesTheDamperAndTheCurveSlopeAsDampingAndRemovesAProfilesSpin) {
  const std::string curve = R"(
[[drives]]
type = "torque-speed"
shaft = "s"
station = 0.0
curve_speeds = [0.0, 200.0]
curve_torques = [20.0, 0.0]
speed = 50.0
[[loads]]
type = "damper"
shaft = "s"
station = 0.5
c = 0.2
)";
  const SceneModel scene(SceneDocument::parse(torsionShaft(curve), "curve.toml"),
                         flexmech::scene::ScenePurpose::Analysis);
  for (const auto method :
       {flexmech::LinearizationMethod::ForceElements, flexmech::LinearizationMethod::FiniteDifference}) {
    const flexmech::LinearizedRotor lin = scene.getRotor().linearize(50, method);
    const int first = lin.indexOf(0, 0, flexmech::Rx), last = lin.indexOf(0, 1, flexmech::Rx);
    ASSERT_GE(first, 0);
    ASSERT_GE(last, 0);
    EXPECT_NEAR(lin.C(first, first), 0.1, 1e-7);  // -dT/dOmega
    EXPECT_NEAR(lin.C(last, last), 0.2, 1e-7);    // c
    EXPECT_NEAR(lin.C.sum(), 0.3, 1e-7);
    // Nothing else damps the spin; the stiffness is the element's k.
    EXPECT_NEAR(lin.C(first, last), 0, 1e-7);
    EXPECT_NEAR(lin.K(first, last), -kTorsion, 1e-6 * kTorsion);
  }
  // A prescribed profile holds its spin: that coordinate is not free.
  const SceneModel profile(SceneDocument::parse(torsionShaft(R"(
[[drives]]
type = "prescribed-speed"
shaft = "s"
station = 0.0
times = [0.0, 1.0]
speeds = [10.0, 110.0]
)"),
                                                "profile.toml"),
                           flexmech::scene::ScenePurpose::Analysis);
  const flexmech::LinearizedRotor lin = profile.getRotor().linearize(10, flexmech::LinearizationMethod::ForceElements);
  EXPECT_EQ(lin.indexOf(0, 0, flexmech::Rx), -1);
  EXPECT_GE(lin.indexOf(0, 1, flexmech::Rx), 0);
  EXPECT_EQ(static_cast<int>(lin.coordinates.size()), 1);
}

TEST(SceneLoads, SpeedProfileHoldsItsNodeAndItsTorqueIsTheTwoInertiaClosedForm) {
  // A ramp 10 -> 110 rad/s over 1 s at node 0, then held. Node 1 (inertia J1) follows
  // through the torsion spring k: the twist theta = phi_0 - phi_1 obeys
  // J1 theta.. + k theta = J1 alpha from rest, so theta = (alpha / w^2)(1 - cos w t),
  // w^2 = k / J1, and the drive's torque is J0 alpha + k theta.
  const double alpha = 100;
  const SceneModel scene(SceneDocument::parse(torsionShaft(R"(
[[drives]]
type = "prescribed-speed"
shaft = "s"
station = 0.0
times = [0.0, 1.0]
speeds = [10.0, 110.0]
[[probes]]
kind = "work"
quantity = "drives"
[[probes]]
kind = "drive"
quantity = "torque"
)"),
                                              "ramp.toml"));
  EXPECT_DOUBLE_EQ(scene.getNominalSpeed(), 10);
  const double w = std::sqrt(kTorsion / kNodeJ);
  // Early times: over many periods the integrator's phase error (1e-6 of w) would show.
  for (const double t : {0.0123, 0.05}) {
    const SimTK::State s = runTo(scene, t);
    EXPECT_NEAR(scene.getShaft(0).getNodeVelocity(s, 0, flexmech::Rx), 10 + alpha * t, 1e-8);
    const double torque = kNodeJ * alpha + kNodeJ * alpha * (1 - std::cos(w * t));
    EXPECT_NEAR(scene.getDrive(0).calcTorque(s), torque, 1e-4 * kNodeJ * alpha) << "t = " << t;
    EXPECT_NEAR(probe(scene, s, "drive_torque_N_m"), torque, 1e-4 * kNodeJ * alpha);
  }
  // Past the ramp the speed is held, and the drive's work is the energy it gave (no
  // dissipation: kinetic energy of the spin and the twist's).
  const SimTK::State end = runTo(scene, 1.05);
  EXPECT_NEAR(scene.getShaft(0).getNodeVelocity(end, 0, flexmech::Rx), 110, 1e-8);
  const double gained = scene.getSystem().calcEnergy(end) - scene.getSystem().calcEnergy(scene.getInitialState());
  const flexmech::FlexibleShaft& shaft = scene.getShaft(0);
  const double w0 = shaft.getNodeVelocity(end, 0, flexmech::Rx), w1 = shaft.getNodeVelocity(end, 1, flexmech::Rx);
  const double twist =
      shaft.getNodeDisplacement(end, 0, flexmech::Rx) - shaft.getNodeDisplacement(end, 1, flexmech::Rx);
  const double energy = 0.5 * kNodeJ * (w0 * w0 + w1 * w1) + 0.5 * kTorsion * twist * twist;
  EXPECT_NEAR(gained, energy - 0.5 * kJ * 10 * 10, 1e-9 * gained);
  EXPECT_NEAR(probe(scene, end, "work_drives_J"), gained, 1e-7 * gained);
}

// The Jeffcott scene text (with its additions) made modal: four modes, and the
// disk's polar inertia lowered to 1e-3 kg m^2 so that the torsional transients
// die out within a short run.
SceneDocument parseModalJeffcott(const std::string& scene, const std::string& name) {
  SceneDocument doc = SceneDocument::parse(scene, name);
  doc.applyOverride("shafts[0].representation=\"modal\"");
  doc.applyOverride("shafts[0].modes=4");
  doc.applyOverride("disks[0].polar_inertia=1e-3");
  return doc;
}

TEST(SceneLoads, OnAModalShaftTheCurveAndTheDamperActThroughTheNodesModalSpin) {
  // The Jeffcott shaft of tests/scenes/jeffcott_unbalance.toml made modal (four
  // modes), started at rest with no prescribed speed, the torque-speed curve and the
  // damper at station 0.5, whose spin is a combination of modal coordinates
  // (NodeLink). The disk's polar inertia 1e-3 kg m^2 makes the approach fast
  // (J / (c + k) about 4 ms); the steady speed is T0 / (c + k) whatever J.
  std::stringstream text;
  text << jeffcottScene();
  std::string scene = text.str();
  const std::string drive = "[drive]\ntype = \"prescribed-speed\"\nshaft = \"rotor\"\nstation = 0.0\nspeed = 120.0\n";
  ASSERT_NE(scene.find(drive), std::string::npos);
  scene.replace(scene.find(drive), drive.size(), "[drive]\ntype = \"free\"\n");
  scene += R"(
[[drives]]
type = "torque-speed"
shaft = "rotor"
station = 0.5
curve_speeds = [0.0, 200.0]
curve_torques = [20.0, 0.0]
[[loads]]
type = "damper"
shaft = "rotor"
station = 0.5
c = 0.2
)";
  const SceneModel model(parseModalJeffcott(scene, "modal_curve.toml"));
  ASSERT_TRUE(model.getShaft(0).isModal());
  const SimTK::State s = runTo(model, 0.08, 1e-8);
  const double wss = 20 / (0.2 + 0.1);
  EXPECT_NEAR(model.getShaft(0).getNodeVelocity(s, 8, flexmech::Rx), wss, 1e-4 * wss);
  EXPECT_NEAR(model.getDrive(0).calcTorque(s), -model.getLoad(0).calcTorque(s), 1e-4 * 20);
}

TEST(SceneLoads, APrescribedSpeedOnAModalShaftIsAMotionWhoseTorqueCarriesTheLoads) {
  // The Jeffcott shaft made modal: its [drive] (120 rad/s at station 0) holds the
  // reference Pin's spin with a Motion, not a constraint (Drive.h), and a load
  // torque T_L and a damper c at the disk (station 0.5) load it. Once the
  // torsional transient of the sudden load has died out in the damper
  // (J / c = 5 ms with the disk's polar inertia 1e-3 kg m^2), the motor torque
  // equals T_L + c Omega, and the disk turns at Omega.
  std::stringstream text;
  text << jeffcottScene();
  const std::string scene = text.str() + R"(
[[loads]]
type = "torque"
shaft = "rotor"
station = 0.5
torque = 5.0
[[loads]]
type = "damper"
shaft = "rotor"
station = 0.5
c = 0.2
)";
  const SceneModel model(parseModalJeffcott(scene, "modal_motion_drive.toml"));
  ASSERT_TRUE(model.getShaft(0).isModal());
  EXPECT_EQ(model.getSystem().getMatterSubsystem().getNumConstraints(), 0);
  EXPECT_TRUE(model.getShaft(0).getReferenceBody().hasMotion());
  const SimTK::State s = runTo(model, 0.08, 1e-8);
  const double omega = 120, expected = 5 + 0.2 * omega;
  EXPECT_NEAR(model.getShaft(0).getNodeVelocity(s, 0, flexmech::Rx), omega, 1e-12 * omega);
  EXPECT_NEAR(model.getShaft(0).getNodeVelocity(s, 8, flexmech::Rx), omega, 1e-4 * omega);
  EXPECT_NEAR(model.getDrive(0).calcTorque(s), expected, 1e-4 * expected);
  EXPECT_NEAR(model.getDrive(0).calcPower(s), expected * omega, 1e-4 * expected * omega);
}

// The work probes of the drives' input, the excitation and the dissipation.
constexpr const char* kWorkProbes = R"(
[[probes]]
kind = "work"
quantity = "drives"
[[probes]]
kind = "work"
quantity = "excitation"
[[probes]]
kind = "work"
quantity = "dissipation"
)";

// The work probes' balance on a modal shaft: the Jeffcott rotor made modal, spun
// at 120 rad/s by its [drive] (a Motion), its unbalance whirling the disk against
// the bearings' damping and a rotary damper at the disk. The dissipation sums the
// bearings, the damper and the modal force's own account (zero here: the scene sets
// no modal damping), so drives + excitation = (E - E0) + dissipation + loads must
// hold as an identity of the integrated powers, to the integrator's accuracy.
TEST(SceneLoads, WorkProbesOnAModalShaftCloseTheEnergyBalance) {
  const std::string scene = jeffcottScene() + R"(
[[loads]]
type = "damper"
shaft = "rotor"
station = 0.5
c = 0.2
[[probes]]
kind = "work"
quantity = "loads"
[[probes]]
kind = "energy"
quantity = "total"
)" + std::string(kWorkProbes);
  const SceneModel model(parseModalJeffcott(scene, "modal_balance.toml"));
  ASSERT_TRUE(model.getShaft(0).isModal());
  EXPECT_EQ(model.getShaft(0).getElasticEnergyAccount().calcDissipatedPower(model.getInitialState()), 0.0);
  const SimTK::State s0 = model.getInitialState();
  model.getSystem().realize(s0, SimTK::Stage::Acceleration);
  const double E0 = probe(model, s0, "total_energy_J");
  const SimTK::State s = runTo(model, 0.08, 1e-8);
  const double drives = probe(model, s, "work_drives_J"), excitation = probe(model, s, "work_excitation_J");
  const double dissipation = probe(model, s, "work_dissipation_J"), loads = probe(model, s, "work_loads_J");
  const double dE = probe(model, s, "total_energy_J") - E0;
  std::printf(
      "modal Jeffcott over 0.08 s: drives %.6e J, excitation %.6e J, dissipation %.6e J, loads %.3e J, "
      "E - E0 %.6e J\n",
      drives, excitation, dissipation, loads, dE);
  // The damper alone dissipates c Omega^2 t (the disk turns at the drive's speed).
  EXPECT_GT(dissipation, 0.2 * 120 * 120 * 0.08 * 0.99);
  EXPECT_NEAR(drives + excitation, dE + dissipation + loads, 1e-5 * (drives + std::abs(excitation)));
}

// The Jeffcott rotor of tests/scenes/jeffcott_unbalance.toml (20 kg disk at
// mid-span, w_n about 173.5 rad/s), run up from 60 to 400 rad/s at a constant rate
// alpha by a prescribed speed profile at the disk's node, with three changes that
// keep the test short and the balance telling:
//   - a lighter damper at the disk (c = 300 N s/m instead of 1400: damping ratio
//     about 0.05, so that the passage is marked);
//   - four shaft elements instead of eight (the first, cylindrical mode moves by
//     well under 1 %; the steady reference is computed from the same model), which
//     lets the explicit step grow about fourfold;
//   - a disk polar inertia of 1e-3 kg m^2 instead of 0.1: at mid-span the disk does
//     not tilt in the first mode, so this leaves it unchanged, but the spin energy
//     (80 J instead of 8,000 J at 400 rad/s) no longer dwarfs the lateral energy in
//     the balance.
// The unbalance force leaves out its m e phi.. term (Unbalance.h): at these rates
// it is at most alpha / Omega^2 = 8000 / 173^2 = 0.27 of the radial force at the
// critical speed, at right angles to it. The classic analyses of passage through
// resonance (Lewis 1932) keep only the radial term as well.
std::string jeffcottRunUp(double alpha) {
  std::stringstream text;
  text << jeffcottScene();
  std::string scene = text.str();
  const std::string drive = "[drive]\ntype = \"prescribed-speed\"\nshaft = \"rotor\"\nstation = 0.0\nspeed = 120.0\n";
  const size_t at = scene.find(drive);
  if (at == std::string::npos) throw std::logic_error("jeffcott_unbalance.toml: no [drive] block as expected");
  std::ostringstream runUp;
  runUp.precision(17);
  runUp << "[[drives]]\ntype = \"prescribed-speed\"\nshaft = \"rotor\"\nstation = 0.25\ntimes = [0.0, "
        << (400.0 - 60.0) / alpha << "]\nspeeds = [60.0, 400.0]\n";
  scene.replace(at, drive.size(), runUp.str());
  return scene + kWorkProbes;
}

void reduce(SceneDocument& doc) {
  doc.applyOverride("bearings[2].c=300");
  doc.applyOverride("shafts[0].stations=[0.0, 0.125, 0.25, 0.375, 0.5]");
  doc.applyOverride("disks[0].polar_inertia=1e-3");
}

struct Passage {
  double peak = 0;       // the largest whirl radius at the disk [m]
  double speedAt = 0;    // the profile's speed when it occurred [rad/s]
  double residual = 0;   // drives + excitation - dissipation - (E - E0) [J]
  double driveWork = 0;  // [J]
  double dissipation = 0;
  double excitation = 0;
};

Passage runUp(double alpha) {
  SceneDocument doc = SceneDocument::parse(jeffcottRunUp(alpha), "jeffcott_run_up.toml");
  reduce(doc);
  const SceneModel scene(doc);
  const double duration = (400.0 - 60.0) / alpha;
  SimTK::RungeKuttaMersonIntegrator integ(scene.getSystem());
  integ.setAccuracy(1e-8);
  integ.setConstraintTolerance(1e-12);
  SimTK::TimeStepper ts(scene.getSystem(), integ);
  ts.initialize(scene.getInitialState());
  const flexmech::FlexibleShaft& shaft = scene.getShaft(0);
  Passage p;
  const int steps = static_cast<int>(std::ceil(duration / 1e-4));
  for (int i = 1; i <= steps; ++i) {
    ts.stepTo(duration * i / steps);
    const SimTK::State& s = integ.getState();
    const double r =
        std::hypot(shaft.getNodeDisplacement(s, 2, flexmech::Uy), shaft.getNodeDisplacement(s, 2, flexmech::Uz));
    if (r > p.peak) {
      p.peak = r;
      p.speedAt = 60 + alpha * s.getTime();
    }
  }
  SimTK::State end = integ.getState();
  scene.getSystem().realize(end, SimTK::Stage::Acceleration);
  p.driveWork = probe(scene, end, "work_drives_J");
  p.dissipation = probe(scene, end, "work_dissipation_J");
  const double dE = scene.getSystem().calcEnergy(end) - scene.getSystem().calcEnergy(scene.getInitialState());
  p.excitation = probe(scene, end, "work_excitation_J");
  p.residual = p.driveWork + p.excitation - p.dissipation - dE;
  return p;
}

TEST(SceneLoads, RunUpThroughTheCriticalSpeedPeaksLowerAndLaterThanSteadyStateAndLessWhenFaster) {
  // The steady-state peak of the same rotor (UnbalanceResponse, the spin held by the
  // profile's drive as in any prescribed speed).
  SceneDocument doc = SceneDocument::parse(jeffcottRunUp(1000), "jeffcott_run_up.toml");
  reduce(doc);
  const SceneModel steady(doc, flexmech::scene::ScenePurpose::Analysis);
  std::vector<double> speeds;
  for (double w = 120; w <= 240; w += 0.25) speeds.push_back(w);
  const auto response = flexmech::calcUnbalanceResponse(steady.getRotor(), steady.getUnbalanceLoads(), speeds, 0, 2);
  double steadyPeak = 0, steadySpeed = 0;
  for (const auto& point : response)
    if (std::abs(point.V) > steadyPeak) {
      steadyPeak = std::abs(point.V);
      steadySpeed = point.speed;
    }
  // About m e / (2 zeta M) at about w_n: a sanity check of the rotor, not of the run-up.
  EXPECT_GT(steadySpeed, 165);
  EXPECT_LT(steadySpeed, 185);

  std::vector<Passage> runs;
  for (const double alpha : {2000.0, 4000.0, 8000.0}) {
    runs.push_back(runUp(alpha));
    const Passage& p = runs.back();
    std::printf(
        "alpha %6.0f rad/s^2: peak %.4e m at %.1f rad/s (steady %.4e m at %.1f rad/s); drive work %.4f J, "
        "excitation %.4e J, dissipation %.4e J, balance residual %.3e J\n",
        alpha, p.peak, p.speedAt, steadyPeak, steadySpeed, p.driveWork, p.excitation, p.dissipation, p.residual);
    // Passage through resonance: lower than the steady peak, and later (above the
    // steady peak's speed).
    EXPECT_LT(p.peak, steadyPeak) << "alpha " << alpha;
    EXPECT_GT(p.speedAt, steadySpeed) << "alpha " << alpha;
    // The energy balance of the run, from the work probes alone: to 1e-8 of the drive's
    // work (the integrator's accuracy; projections held to 1e-12) and to 1e-2 of the
    // lateral energy flows, excitation plus dissipation (measured: 1e-9 to 5e-9 of the
    // drive's work, 3e-4 to 1e-3 of the lateral flows).
    EXPECT_LT(std::abs(p.residual), 1e-8 * p.driveWork) << "alpha " << alpha;
    EXPECT_LT(std::abs(p.residual), 1e-2 * (p.excitation + p.dissipation)) << "alpha " << alpha;
  }
  // Faster: lower and later still.
  for (size_t i = 1; i < runs.size(); ++i) {
    EXPECT_LT(runs[i].peak, runs[i - 1].peak);
    EXPECT_GT(runs[i].speedAt, runs[i - 1].speedAt);
  }
}

}  // namespace

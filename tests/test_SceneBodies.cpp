// Rigid bodies, joints, loops, couplings, housing bearings and body probes in scene
// files (issue 17; SceneBodies.cpp), each against a closed form or a conservation
// law: the slider-crank's exact kinematics, the compound pendulum's energy, period
// and pin reaction, the coupling's and the shaft's twist under a torque, and the
// momentum a housing bearing exchanges with its housing; and drives and loads on
// bodies: the slider-crank driven by a scene drive on its crank, a motor body's
// and a slider body's first-order approach to their balance speed, the work balance.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "flexmech/run/SimulationRunner.h"
#include "flexmech/scene/SceneModel.h"

using namespace flexmech;
using namespace flexmech::scene;
namespace fs = std::filesystem;

namespace {

const fs::path kExamples = FLEXMECH_EXAMPLE_SCENES_DIR;
constexpr double kPi = 3.14159265358979323846;

// Runs the scene as it stands, calling `observe` at every output row.
void run(const SceneModel& scene, double duration, double interval,
         const std::function<void(const SimTK::State&)>& observe) {
  RunSettings settings = scene.getRunSettings();
  settings.duration = duration;
  settings.outputInterval = interval;
  settings.showProgress = false;
  std::ostringstream csv;
  const RunResult r = runSimulation(scene.getSystem(), scene.getInitialState(), scene.getProbes(), settings, csv,
                                    [&](const SimTK::State& s) {
                                      scene.getSystem().realize(s, SimTK::Stage::Acceleration);
                                      observe(s);
                                    });
  ASSERT_TRUE(r.completed) << r.failure;
}

double probe(const SceneModel& scene, const std::string& name, const SimTK::State& s) {
  for (const Probe& p : scene.getProbes())
    if (p.name == name) return p.evaluate(s);
  ADD_FAILURE() << "no probe " << name;
  return NAN;
}

}  // namespace

TEST(SceneBodies, SliderCrankFollowsTheExactKinematicsAtConstantCrankSpeed) {
  // examples/scenes/slider_crank.toml: crank r = 0.1 m from 30 degrees at 10 rad/s,
  // rod l = 0.3 m, the loop closed at the start by the assembler. Held at constant
  // speed here (Constraint::ConstantSpeed on the scene's crank), the slider follows
  //   x = r cos(theta) + sqrt(l^2 - r^2 sin^2 theta),
  //   v = -r w sin(theta) (1 + r cos(theta) / sqrt(l^2 - r^2 sin^2 theta)),
  // theta = 30 deg + w t, to the integrator's constraint tolerance.
  SceneModel scene(SceneDocument::load((kExamples / "slider_crank.toml").string()));
  const double r = 0.1, l = 0.3, w = 10, theta0 = 30 * kPi / 180;
  SimTK::Constraint::ConstantSpeed(scene.updBody("crank"), w);
  scene.rebuildInitialState();
  const SimTK::State& s0 = scene.getInitialState();
  EXPECT_NEAR(scene.findBody("crank").getOneQ(s0, SimTK::MobilizerQIndex(0)), theta0, 1e-14);  // held
  EXPECT_NEAR(scene.findBody("crank").getOneU(s0, SimTK::MobilizerUIndex(0)), w, 1e-12);       // held
  int rows = 0;
  double worstX = 0, worstV = 0;
  run(scene, 1.0, 1e-2, [&](const SimTK::State& s) {
    const double theta = theta0 + w * s.getTime();
    const double root = std::sqrt(l * l - r * r * std::sin(theta) * std::sin(theta));
    const double x = r * std::cos(theta) + root;
    const double v = -r * w * std::sin(theta) * (1 + r * std::cos(theta) / root);
    worstX = std::max(worstX, std::abs(probe(scene, "slider_x_m", s) - x));
    worstV = std::max(worstV, std::abs(probe(scene, "slider_vx_m_per_s", s) - v));
    // The angle is integrated (its rate held by the constraint): within the accuracy, 1e-8 of about 10 rad.
    EXPECT_NEAR(probe(scene, "crank_coordinate0_rad", s), theta, 1e-7);
    ++rows;
  });
  std::cout << "  slider-crank: worst |x - x(theta)| " << worstX << " m, |v - v(theta)| " << worstV << " m/s over "
            << rows << " rows\n";
  EXPECT_EQ(rows, 101);
  EXPECT_LT(worstX, 1e-8 * (r + l));
  EXPECT_LT(worstV, 1e-6 * r * w);
}

TEST(SceneBodies, PendulumKeepsItsEnergyAndHasTheCompoundPeriodAndPinReaction) {
  // examples/scenes/pendulum.toml: m = 2 kg, Izz = 0.02 kg m^2 about the mass centre,
  // d = 0.25 m below the pin, g = 9.81 m/s^2. I_O = Izz + m d^2.
  const double m = 2, Izz = 0.02, d = 0.25, g = 9.81, IO = Izz + m * d * d;
  {
    // Released at 60 degrees: the total energy (kinetic + gravity) stays within
    // 1e-7 of the swing's energy m g d (1 - cos 60) over three periods, and the
    // pin's reaction on the body is m a_C - m g with a_C from the angle alone:
    // alpha = -(m g d / I_O) sin(theta), w^2 = 2 m g d (cos theta - cos theta0) / I_O.
    const SceneModel scene(SceneDocument::load((kExamples / "pendulum.toml").string()));
    const double theta0 = 60 * kPi / 180, swing = m * g * d * (1 - std::cos(theta0));
    const double E0 = scene.getSystem().calcEnergy(scene.getInitialState());
    double worstE = 0, worstR = 0;
    run(scene, 3.0, 1e-2, [&](const SimTK::State& s) {
      worstE = std::max(worstE, std::abs(probe(scene, "total_energy_J", s) - E0));
      const double theta = probe(scene, "bob_coordinate0_rad", s);
      const double w2 = 2 * m * g * d * (std::cos(theta) - std::cos(theta0)) / IO;
      const double alpha = -m * g * d * std::sin(theta) / IO;
      const double Ry = m * (alpha * d * std::sin(theta) + w2 * d * std::cos(theta)) + m * g;
      worstR = std::max(worstR, std::abs(probe(scene, "bob_reaction_fy_N", s) - Ry));
    });
    std::cout << "  pendulum at 60 deg: energy drift " << worstE / swing << " of m g d (1 - cos), pin reaction "
              << worstR / (m * g) << " of m g\n";
    EXPECT_LT(worstE, 1e-7 * swing);
    EXPECT_LT(worstR, 1e-6 * m * g);
  }
  {
    // At 2 degrees: the period from the zero crossings of the angle against
    // 2 pi sqrt(I_O/(m g d)) (1 + theta0^2/16), the first amplitude correction
    // (the next, 11 theta0^4/3072, is 5e-9).
    SceneDocument doc = SceneDocument::load((kExamples / "pendulum.toml").string());
    doc.applyOverride("bodies[0].angle_deg=2.0");
    const SceneModel scene(doc);
    const double theta0 = 2 * kPi / 180;
    const double T = 2 * kPi * std::sqrt(IO / (m * g * d)) * (1 + theta0 * theta0 / 16);
    std::vector<double> crossings;
    double lastT = 0, lastTheta = theta0;
    run(scene, 3.3, 1e-3, [&](const SimTK::State& s) {
      const double theta = probe(scene, "bob_coordinate0_rad", s);
      // Linear interpolation: the angle is nearly linear near a zero (error ~ dt^2 theta''' ~ 1e-12 s).
      if (s.getTime() > 0 && (theta < 0) != (lastTheta < 0))
        crossings.push_back(lastT + (s.getTime() - lastT) * lastTheta / (lastTheta - theta));
      lastT = s.getTime();
      lastTheta = theta;
    });
    ASSERT_GE(crossings.size(), 6u);
    const double period = 2 * (crossings.back() - crossings.front()) / (crossings.size() - 1);
    std::cout << "  pendulum at 2 deg: period " << period << " s, closed form " << T << " s (" << (period / T - 1)
              << ")\n";
    EXPECT_NEAR(period / T, 1, 1e-6);
  }
}

TEST(SceneBodies, CouplingTransmitsTorqueByItsStiffness) {
  // examples/scenes/motor_line.toml at rest (drive speed 0, motor rate 0), a torque
  // T about x on the motor (C++: the scene's [[loads]] are another issue). The
  // coupling's damper brings the line to rest; then the coupling twists T/k_c, the
  // shaft T L/(G J) at its end, and the drive holds -T (the whole line's balance).
  SceneDocument doc = SceneDocument::load((kExamples / "motor_line.toml").string());
  doc.applyOverride("drive.speed=0.0");
  doc.applyOverride("bodies[0].rate=0.0");
  // One element (the end node carries the flywheel) and more damping: the same
  // statics, reached in fewer and longer steps.
  doc.applyOverride("shafts[0].stations=[0.0, 0.5]");
  doc.applyOverride("couplings[0].rotational_damping=[5.0, 0.0, 0.0]");
  SceneModel scene(doc);
  const double T = 10, kc = 500, L = 0.5, r = 0.01, G = 79.5e9, J = kPi * std::pow(r, 4) / 2;
  SimTK::Force::ConstantTorque(scene.updForceSubsystem(), scene.updBody("motor"), SimTK::Vec3(T, 0, 0));
  scene.rebuildInitialState();
  SimTK::State last;
  run(scene, 1.5, 0.1, [&](const SimTK::State& s) { last = s; });
  scene.getSystem().realize(last, SimTK::Stage::Acceleration);
  const double motor = scene.findBody("motor").getOneQ(last, SimTK::MobilizerQIndex(0));
  const double end = scene.getShaft(0).getNodeDisplacement(last, 1, Rx);
  std::cout << "  coupling: twist " << motor - end << " rad (T/k " << T / kc << "), shaft end " << end
            << " rad (T L/(G J) " << T * L / (G * J) << "), drive torque " << probe(scene, "drive_torque_N_m", last)
            << " N m\n";
  EXPECT_NEAR((motor - end) / (T / kc), 1, 1e-6);
  EXPECT_NEAR(end / (T * L / (G * J)), 1, 1e-6);
  EXPECT_NEAR(probe(scene, "drive_torque_N_m", last) / T, -1, 1e-6);
  EXPECT_LT(std::abs(probe(scene, "motor_rate0_rad_per_s", last)), 1e-6 * T / kc);  // at rest
}

TEST(SceneBodies, HousingBearingReactionActsOnTheHousing) {
  // A lateral shaft (no spin) on two bearings whose housing is a frame body on a
  // slider along ground y, set moving at v0 = 0.1 m/s while the shaft rests. Only
  // the bearings act between them, and no node is held in y (lateral node bodies
  // translate freely), so the system's y momentum m_f v0 stays, while the bearings
  // drag the shaft along: a bearing that put its reaction on Ground instead would
  // leave the shaft at rest (its momentum 0).
  std::ostringstream text;
  text << "[materials.steel]\nE = 207e9\nG = 79.5e9\ndensity = 7800\n"
       << "[sections.round]\nshape = \"solid-circle\"\nradius = 0.02\n"
       << "[[shafts]]\nname = \"s\"\nstations = [0.0, 0.25, 0.5]\nmaterial = \"steel\"\nsection = \"round\"\n"
       << "coordinates = \"lateral\"\n"
       << "[[bodies]]\nname = \"frame\"\njoint = \"slider\"\naxis = [0.0, 1.0, 0.0]\nmass = 5.0\n"
       << "inertia = [0.1, 0.1, 0.1]\nvelocity = 0.1\n"
       << "[bearing]\nk = 1e5\nc = 20.0\n"
       << "[[bearings]]\nshaft = \"s\"\nstation = 0.0\nhousing = \"frame\"\n"
       << "[[bearings]]\nshaft = \"s\"\nstation = 0.5\nhousing = \"frame\"\n"
       << "[integrator]\ntype = \"rk-merson\"\naccuracy = 1e-9\n[run]\nduration = 0.2\noutput_interval = 1e-3\n"
       << "[[probes]]\nkind = \"body\"\nbody = \"frame\"\nquantity = \"velocity\"\ncomponent = \"y\"\n";
  const SceneModel scene(SceneDocument::parse(text.str(), "housing.toml"));
  const double mf = 5, v0 = 0.1;
  const SimTK::SimbodyMatterSubsystem& matter = scene.getSystem().getMatterSubsystem();
  double worst = 0, shaftShare = 0;
  run(scene, 0.2, 1e-3, [&](const SimTK::State& s) {
    const double p = matter.calcSystemMomentumAboutGroundOrigin(s)[1][1];
    worst = std::max(worst, std::abs(p - mf * v0));
    const double frame = mf * probe(scene, "frame_vy_m_per_s", s);
    shaftShare = std::max(shaftShare, std::abs(p - frame) / (mf * v0));
  });
  std::cout << "  housing: y momentum drift " << worst / (mf * v0) << " of m_f v0; the shaft's share up to "
            << shaftShare << "\n";
  EXPECT_LT(worst, 1e-9 * mf * v0);
  EXPECT_GT(shaftShare, 0.1);  // the shaft was dragged along by the housing
}

namespace {

// The period of a swing from the zero crossings of `x` (an interpolated mean over
// every half period in the run).
double calcPeriod(const SceneModel& scene, const std::string& column, double duration) {
  std::vector<double> crossings;
  double lastT = 0, lastX = NAN;
  run(scene, duration, 1e-3, [&](const SimTK::State& s) {
    const double x = probe(scene, column, s);
    if (s.getTime() > 0 && (x < 0) != (lastX < 0))
      crossings.push_back(lastT + (s.getTime() - lastT) * lastX / (lastX - x));
    lastT = s.getTime();
    lastX = x;
  });
  if (crossings.size() < 4) return NAN;
  return 2 * (crossings.back() - crossings.front()) / (crossings.size() - 1);
}

}  // namespace

TEST(SceneBodies, BallUniversalAndWeldedBodiesSwingWithTheCompoundPeriod) {
  // The same compound pendulum three ways, each started 2 degrees from hanging by
  // its mass centre's offset (no initial joint coordinates needed): a ball joint;
  // a universal joint whose first axis is ground z (the swing) and second ground x;
  // and a pin carrying a second body welded at the mass centre (m2, I2 about its
  // own centre), whose composite I_O = Izz + I2 + (m + m2) d^2 about the pivot.
  // Period 2 pi sqrt(I_O/(M g d)) (1 + theta0^2/16), M the swinging mass; the
  // x of the mass centre (a body probe at that point) crosses zero at each half period.
  const double m = 2, Izz = 0.02, d = 0.25, g = 9.81, theta0 = 2 * kPi / 180, m2 = 1, I2 = 0.005;
  const double cx = d * std::sin(theta0), cy = -d * std::cos(theta0);
  for (const std::string joint : {"ball", "universal", "pin+weld"}) {
    SCOPED_TRACE(joint);
    std::ostringstream text;
    text.precision(17);
    text << "[[bodies]]\nname = \"bob\"\njoint = \"" << (joint == "pin+weld" ? "pin" : joint) << "\"\n"
         << "mass = " << m << "\nmass_center = [" << cx << ", " << cy << ", 0.0]\ninertia = [0.01, 0.01, " << Izz
         << "]\n";
    if (joint == "universal") text << "axis = [0.0, 0.0, 1.0]\naxis2 = [1.0, 0.0, 0.0]\n";
    if (joint == "pin+weld")
      text << "[[bodies]]\nname = \"extra\"\njoint = \"weld\"\nparent = \"bob\"\njoint_in_parent = [" << cx << ", "
           << cy << ", 0.0]\nmass = " << m2 << "\ninertia = [" << I2 << ", " << I2 << ", " << I2 << "]\n";
    text << "[gravity]\ng = [0.0, " << -g << ", 0.0]\n[integrator]\ntype = \"rk-merson\"\naccuracy = 1e-10\n"
         << "[run]\nduration = 3.3\noutput_interval = 1e-3\n"
         << "[[probes]]\nkind = \"body\"\nbody = \"bob\"\nquantity = \"position\"\npoint = [" << cx << ", " << cy
         << ", 0.0]\nname = \"cx\"\n";
    const SceneModel scene(SceneDocument::parse(text.str(), joint + ".toml"));
    const double M = joint == "pin+weld" ? m + m2 : m;
    const double IO = Izz + (joint == "pin+weld" ? I2 : 0) + M * d * d;
    const double T = 2 * kPi * std::sqrt(IO / (M * g * d)) * (1 + theta0 * theta0 / 16);
    const double period = calcPeriod(scene, "cx", 3.3);
    std::cout << "  " << joint << ": period " << period << " s, closed form " << T << " s (" << period / T - 1 << ")\n";
    EXPECT_NEAR(period / T, 1, 1e-6);
  }
}

TEST(SceneBodies, BushingBodyOscillatesAboutItsStaticSag) {
  // A body on a bushing joint to Ground (translational stiffness k along every
  // axis, its joint frame at the mass centre, no damping) released at the
  // joint's zero under gravity: y(t) = -(m g / k) (1 - cos(sqrt(k/m) t)) exactly,
  // and the joint's reaction is zero: the bushing's spring is a force element on
  // a six-coordinate mobilizer, which carries no reaction. The integrator's error
  // scales with its accuracy (1.5e-7 m at 1e-8, 5.6e-9 m at 1e-10, 1.5e-10 m at
  // 1e-12, measured), hence 1e-12 here.
  const double m = 3, k = 1200, g = 9.81, w = std::sqrt(k / m);
  std::ostringstream text;
  text << "[[bodies]]\nname = \"mount\"\njoint = \"bushing\"\nmass = 3.0\ninertia = [0.01, 0.02, 0.03]\n"
       << "rotational_stiffness = [10.0, 10.0, 10.0]\ntranslational_stiffness = [1200.0, 1200.0, 1200.0]\n"
       << "[gravity]\ng = [0.0, -9.81, 0.0]\n[integrator]\ntype = \"rk-merson\"\naccuracy = 1e-12\n"
       << "[run]\nduration = 1.0\noutput_interval = 1e-2\n"
       << "[[probes]]\nkind = \"body\"\nbody = \"mount\"\nquantity = \"position\"\ncomponent = \"y\"\n"
       << "[[probes]]\nkind = \"body\"\nbody = \"mount\"\nquantity = \"coordinate\"\nindex = 4\n"
       << "[[probes]]\nkind = \"reaction\"\nbody = \"mount\"\nquantity = \"force\"\ncomponent = \"y\"\n";
  const SceneModel scene(SceneDocument::parse(text.str(), "bushing.toml"));
  double worst = 0, worstQ = 0, worstR = 0;
  run(scene, 1.0, 1e-2, [&](const SimTK::State& s) {
    const double y = -(m * g / k) * (1 - std::cos(w * s.getTime()));
    worst = std::max(worst, std::abs(probe(scene, "mount_y_m", s) - y));
    worstQ = std::max(worstQ, std::abs(probe(scene, "mount_coordinate4_m", s) - y));
    worstR = std::max(worstR, std::abs(probe(scene, "mount_reaction_fy_N", s)));
  });
  std::cout << "  bushing: worst |y - y(t)| " << worst << " m of a sag " << m * g / k << " m\n";
  EXPECT_LT(worst, 1e-7 * m * g / k);
  EXPECT_LT(worstQ, 1e-7 * m * g / k);
  EXPECT_LT(worstR, 1e-9 * m * g);
}

TEST(SceneBodies, BodyWeldedToAShaftNodeActsAsTheSameDisk) {
  // A rigid body welded to a shaft node (parent: the node) against the same mass
  // and inertia as a [[disks]] entry (RigidDisk on the node body, an independent
  // path): a lateral shaft on two bearings sagging under gravity from rest has the
  // same mid-span deflection at every output time. Polar inertia about the shaft
  // axis (body x), diametral about y and z.
  std::string common =
      "[materials.steel]\nE = 207e9\nG = 79.5e9\ndensity = 7800\n"
      "[sections.round]\nshape = \"solid-circle\"\nradius = 0.02\n"
      "[[shafts]]\nname = \"s\"\nstations = [0.0, 0.125, 0.25, 0.375, 0.5]\nmaterial = \"steel\"\n"
      "section = \"round\"\ncoordinates = \"lateral\"\n"
      "[bearing]\nk = 1e6\nc = 100.0\n[[bearings]]\nshaft = \"s\"\nstation = 0.0\n"
      "[[bearings]]\nshaft = \"s\"\nstation = 0.5\n[gravity]\ng = [0.0, -9.81, 0.0]\n"
      "[integrator]\ntype = \"rk-merson\"\naccuracy = 1e-9\n[run]\nduration = 0.05\noutput_interval = 1e-3\n"
      "[[probes]]\nkind = \"node\"\nshaft = \"s\"\nstation = 0.25\ndof = \"uy\"\nname = \"v\"\n"
      "[[probes]]\nkind = \"node\"\nshaft = \"s\"\nstation = 0.25\ndof = \"rz\"\nname = \"tilt\"\n";
  const SceneModel disk(SceneDocument::parse(
      common +
          "[[disks]]\nshaft = \"s\"\nstation = 0.25\nmass = 2.0\npolar_inertia = 0.01\ndiametral_inertia = 0.005\n",
      "disk.toml"));
  const SceneModel body(
      SceneDocument::parse(common + "[[bodies]]\nname = \"wheel\"\njoint = \"weld\"\nshaft = \"s\"\nstation = 0.25\n"
                                    "mass = 2.0\ninertia = [0.01, 0.005, 0.005]\n",
                           "body.toml"));
  std::vector<double> a, b;
  run(disk, 0.05, 1e-3, [&](const SimTK::State& s) { a.push_back(probe(disk, "v", s)); });
  run(body, 0.05, 1e-3, [&](const SimTK::State& s) { b.push_back(probe(body, "v", s)); });
  ASSERT_EQ(a.size(), b.size());
  double peak = 0, worst = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    peak = std::max(peak, std::abs(a[i]));
    worst = std::max(worst, std::abs(a[i] - b[i]));
  }
  std::cout << "  welded body vs disk: worst difference " << worst << " m of a peak " << peak << " m\n";
  EXPECT_GT(peak, 1e-6);
  EXPECT_LT(worst, 1e-6 * peak);
}

TEST(SceneBodies, InitialStateClosesTheLoopAtTheGivenCrankAngleAndRate) {
  // slider_crank.toml as written (no added constraint): the assembler holds the
  // crank at 30 degrees and the projection holds its 10 rad/s, so the slider
  // starts at x(theta0) with v(theta0) of the exact kinematics.
  const SceneModel scene(SceneDocument::load((kExamples / "slider_crank.toml").string()));
  const SimTK::State& s = scene.getInitialState();
  const double r = 0.1, l = 0.3, w = 10, theta = 30 * kPi / 180;
  const double root = std::sqrt(l * l - r * r * std::sin(theta) * std::sin(theta));
  EXPECT_NEAR(scene.findBody("crank").getOneQ(s, SimTK::MobilizerQIndex(0)), theta, 1e-15);
  EXPECT_NEAR(scene.findBody("crank").getOneU(s, SimTK::MobilizerUIndex(0)), w, 1e-15);
  EXPECT_NEAR(probe(scene, "slider_x_m", s), r * std::cos(theta) + root, 1e-12);
  EXPECT_NEAR(probe(scene, "slider_vx_m_per_s", s), -r * w * std::sin(theta) * (1 + r * std::cos(theta) / root), 1e-10);
}

TEST(SceneBodies, MotorRotorTurnsWithTheRotorInTheModalReference) {
  // motor_line.toml: the motor's rate 100 rad/s at drive.speed 100 makes it a
  // rotating body of ratio 1 (RotorModel::addRotatingBody): in the reference state
  // at 40 rad/s it turns at 40 rad/s with the shaft; with rate = 50 at ratio 0.5.
  for (const double rate : {100.0, 50.0}) {
    SceneDocument doc = SceneDocument::load((kExamples / "motor_line.toml").string());
    doc.applyOverride("bodies[0].rate=" + std::to_string(rate));
    const SceneModel scene(doc);
    const SimTK::State s = scene.getRotor().calcSteadySpinState(40);
    EXPECT_NEAR(scene.findBody("motor").getOneU(s, SimTK::MobilizerUIndex(0)), 40 * rate / 100, 1e-12);
    EXPECT_NEAR(scene.getShaft(0).getNodeVelocity(s, 2, Rx), 40, 1e-12);
  }
}

TEST(SceneBodies, PolylinesDrawTheLinksThroughTheirJoints) {
  // Pictures of slider_crank.toml: the crank from its pin through its mass centre
  // to the rod's pin, the rod from there to its loop point; at the start the rod's
  // last point is the slider's origin (the loop closed), the crank's last the rod's first.
  const SceneModel scene(SceneDocument::load((kExamples / "slider_crank.toml").string()));
  const SimTK::State& s = scene.getInitialState();
  std::map<std::string, VtkSeriesWriter::Polyline> lines;
  for (const auto& line : scene.getPolylines()) lines.emplace(line.name, line);
  ASSERT_EQ(lines.count("body_crank"), 1u);
  ASSERT_EQ(lines.count("body_rod"), 1u);
  EXPECT_EQ(lines.count("body_slider"), 0u);  // joint and mass centre coincide: nothing to draw
  auto at = [&](const VtkSeriesWriter::Polyline& l, size_t k) {
    return l.points[k].first.findStationLocationInGround(s, l.points[k].second);
  };
  const auto& crank = lines.at("body_crank");
  const auto& rod = lines.at("body_rod");
  ASSERT_EQ(crank.points.size(), 3u);
  ASSERT_EQ(rod.points.size(), 3u);
  EXPECT_LT((at(crank, 2) - at(rod, 0)).norm(), 1e-15);
  EXPECT_LT((at(rod, 2) - scene.findBody("slider").getBodyOriginLocation(s)).norm(), 1e-10);
  EXPECT_NEAR(at(crank, 2)[0], 0.1 * std::cos(30 * kPi / 180), 1e-15);
}

TEST(SceneBodies, FindBodyNamesTheSceneBodiesAndRefusesOthers) {
  const SceneModel scene(SceneDocument::load((kExamples / "slider_crank.toml").string()));
  EXPECT_EQ(scene.getNumBodies(), 3);
  EXPECT_TRUE(scene.findBody("ground").isGround());
  EXPECT_EQ(scene.findBody("rod").getMobilizedBodyIndex(), scene.findBody("crank").getMobilizedBodyIndex() + 1);
  try {
    scene.findBody("flywheel");
    ADD_FAILURE() << "accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("no body named 'flywheel' (bodies: 'crank', 'rod', 'slider')"),
              std::string::npos)
        << e.what();
  }
}

// Drives and loads on bodies ([[drives]] and [[loads]] with `body`, SceneLoads.cpp).

namespace {

std::string readFile(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

TEST(SceneBodies, SliderCrankDrivenByAScenePrescribedSpeedFollowsTheExactKinematicsAndItsWorkIsTheKineticEnergy) {
  // As SliderCrankFollowsTheExactKinematicsAtConstantCrankSpeed, with the crank held
  // by the scene's own prescribed-speed drive on the crank body instead of a C++
  // constraint; no other force acts, so the drive's work is the kinetic energy's change.
  const std::string text = readFile(kExamples / "slider_crank.toml") + R"(
[[drives]]
type = "prescribed-speed"
body = "crank"
speed = 10.0
[[probes]]
kind = "work"
quantity = "drives"
)";
  SceneModel scene(SceneDocument::parse(text, "slider_crank_driven.toml"));
  const double r = 0.1, l = 0.3, w = 10, theta0 = 30 * kPi / 180;
  ASSERT_EQ(scene.getNumDrives(), 1);
  EXPECT_EQ(scene.getDriveShaft(0), -1);
  const SimTK::State& s0 = scene.getInitialState();
  EXPECT_NEAR(scene.findBody("crank").getOneU(s0, SimTK::MobilizerUIndex(0)), w, 1e-12);
  const double KE0 = scene.getSystem().calcKineticEnergy(s0);
  int rows = 0;
  double worstX = 0, worstW = 0, workScale = 0;
  run(scene, 1.0, 1e-2, [&](const SimTK::State& s) {
    const double theta = theta0 + w * s.getTime();
    const double root = std::sqrt(l * l - r * r * std::sin(theta) * std::sin(theta));
    worstX = std::max(worstX, std::abs(probe(scene, "slider_x_m", s) - (r * std::cos(theta) + root)));
    EXPECT_NEAR(scene.findBody("crank").getOneU(s, SimTK::MobilizerUIndex(0)), w, 1e-8);
    const double dKE = scene.getSystem().calcKineticEnergy(s) - KE0;
    worstW = std::max(worstW, std::abs(probe(scene, "work_drives_J", s) - dKE));
    workScale = std::max(workScale, std::abs(dKE));
    ++rows;
  });
  std::cout << "  scene-driven slider-crank: worst |x - x(theta)| " << worstX << " m, |W_drive - dKE| " << worstW
            << " J (|dKE| up to " << workScale << " J)\n";
  EXPECT_EQ(rows, 101);
  EXPECT_LT(worstX, 1e-8 * (r + l));
  EXPECT_GT(workScale, 0.1);  // the kinetic energy does change: the balance is not 0 = 0
  EXPECT_LT(worstW, 1e-6 * workScale);
}

TEST(SceneBodies, MotorBodyWithATorqueAgainstALoadAndADamperApproachesTheirBalanceSpeed) {
  // A rotor body on a pin (J = Izz = 0.02 kg m^2 about its axis) from rest, a motor
  // torque T = 2 N m, a load torque T_L = 0.5 N m and a damper c = 0.1 N m s/rad:
  //   J w. = T - T_L - c w  =>  w = w_inf (1 - exp(-t / tau)), w_inf = (T - T_L)/c, tau = J/c,
  // and the work probes close the balance W_drive = KE + W_load + W_damper, with
  // W_drive = T theta, W_load = T_L theta, theta = w_inf (t - tau (1 - exp(-t / tau))).
  const std::string text = R"(
[[bodies]]
name = "motor"
joint = "pin"
mass = 3.0
inertia = [0.01, 0.01, 0.02]
[[drives]]
type = "constant-torque"
body = "motor"
torque = 2.0
[[loads]]
type = "torque"
body = "motor"
torque = 0.5
[[loads]]
type = "damper"
body = "motor"
c = 0.1
[integrator]
type = "rk-merson"
accuracy = 1e-10
[run]
duration = 1.0
output_interval = 0.05
[[probes]]
kind = "work"
quantity = "drives"
[[probes]]
kind = "work"
quantity = "loads"
[[probes]]
kind = "work"
quantity = "loads"
index = 1
[[probes]]
kind = "work"
quantity = "dissipation"
)";
  const SceneModel scene(SceneDocument::parse(text, "motor.toml"));
  const double J = 0.02, T = 2, TL = 0.5, c = 0.1, wInf = (T - TL) / c, tau = J / c;
  const SimTK::MobilizedBody& motor = scene.findBody("motor");
  double worstW = 0, worstBalance = 0, worstWork = 0;
  run(scene, 1.0, 0.05, [&](const SimTK::State& s) {
    const double t = s.getTime(), e = std::exp(-t / tau);
    const double theta = wInf * (t - tau * (1 - e));
    worstW = std::max(worstW, std::abs(motor.getOneU(s, SimTK::MobilizerUIndex(0)) - wInf * (1 - e)));
    worstWork = std::max(worstWork, std::abs(probe(scene, "work_drives_J", s) - T * theta));
    worstWork = std::max(worstWork, std::abs(probe(scene, "work_loads_J", s) - TL * theta));
    const double KE = scene.getSystem().calcKineticEnergy(s);
    worstBalance = std::max(worstBalance, std::abs(probe(scene, "work_drives_J", s) - KE -
                                                   probe(scene, "work_loads_J", s) - probe(scene, "work_loads1_J", s)));
    // The damper's work is the scene's whole dissipation.
    EXPECT_NEAR(probe(scene, "work_loads1_J", s), probe(scene, "work_dissipation_J", s), 1e-9);
  });
  std::cout << "  motor body: worst |w - w(t)| " << worstW << " rad/s, |W - T theta| " << worstWork
            << " J, balance residual " << worstBalance << " J\n";
  EXPECT_LT(worstW, 1e-6 * wInf);
  EXPECT_LT(worstWork, 1e-6 * T * wInf);
  EXPECT_LT(worstBalance, 1e-6 * T * wInf);
}

TEST(SceneBodies, ModalAnalysesRefuseADriveOnABody) {
  // A shaft scene (it has a rotor) whose motor body is driven: the rotor's steady-spin
  // reference does not hold the body's coordinate, so getRotor says so, naming the key.
  const std::string text = R"(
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
[[bodies]]
name = "motor"
joint = "pin"
mass = 1.0
inertia = [0.01, 0.01, 0.01]
[[loads]]
type = "damper"
body = "motor"
c = 0.1
[integrator]
type = "rk-merson"
[run]
duration = 0.1
output_interval = 0.01
[[probes]]
kind = "energy"
)";
  const SceneModel scene(SceneDocument::parse(text, "motor_modes.toml"));
  try {
    scene.getRotor();
    ADD_FAILURE() << "accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.getKey(), "loads[0].body") << e.what();
    EXPECT_NE(std::string(e.what()).find("modal analyses do not take drives or loads on bodies"), std::string::npos)
        << e.what();
  }
}

TEST(SceneBodies, SliderBodyDrivenByAForceAgainstADamperApproachesFOverC) {
  // On a slider the drive's "torque" is a force along the slide and the damper's c is
  // in N s/m: m v. = F - c v from rest gives v = (F/c) (1 - exp(-c t / m)).
  const std::string text = R"(
[[bodies]]
name = "carriage"
joint = "slider"
mass = 2.0
inertia = [0.01, 0.01, 0.01]
[[drives]]
type = "constant-torque"
body = "carriage"
torque = 3.0
[[loads]]
type = "damper"
body = "carriage"
c = 4.0
[integrator]
type = "rk-merson"
accuracy = 1e-10
[run]
duration = 1.0
output_interval = 0.05
[[probes]]
kind = "energy"
)";
  const SceneModel scene(SceneDocument::parse(text, "carriage.toml"));
  const double m = 2, F = 3, c = 4;
  const SimTK::MobilizedBody& carriage = scene.findBody("carriage");
  double worst = 0;
  run(scene, 1.0, 0.05, [&](const SimTK::State& s) {
    const double v = F / c * (1 - std::exp(-c * s.getTime() / m));
    worst = std::max(worst, std::abs(carriage.getOneU(s, SimTK::MobilizerUIndex(0)) - v));
  });
  std::cout << "  slider body: worst |v - v(t)| " << worst << " m/s\n";
  EXPECT_LT(worst, 1e-6 * F / c);
}

// Scene files become Simbody systems: the malformed corpus under tests/scenes is
// rejected with the message each file expects, and the paper's geared rotor built
// from its scene file has the same modes as the same rotor built in C++
// (PaperGearedRotor), an independent assembly of the same parts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "flexmech/scene/SceneModel.h"
#include "paper/PaperGearedRotor.h"
#include "flexmech/machines/QuickReturnMechanism.h"
#include "flexmech/run/SimulationRunner.h"
#include "paper/PaperQuickReturn.h"

#include <complex>
#include <iostream>
#include <sstream>

using namespace flexmech;
using namespace flexmech::scene;
namespace fs = std::filesystem;

namespace {

const fs::path kScenes = FLEXMECH_TEST_SCENES_DIR;
const fs::path kExamples = FLEXMECH_EXAMPLE_SCENES_DIR;

std::string expectation(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("# expect: ", 0) == 0) return line.substr(10);
  return "";
}

}  // namespace

TEST(SceneModel, MalformedCorpusIsRejectedWithTheExpectedMessage) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(kScenes / "malformed"))
    if (entry.path().extension() == ".toml") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 40u);
  for (const fs::path& f : files) {
    const std::string expected = expectation(f);
    ASSERT_FALSE(expected.empty()) << f << " has no '# expect:' line";
    try {
      SceneModel model(SceneDocument::load(f.string()));
      ADD_FAILURE() << f.filename() << " was accepted; expected: " << expected;
    } catch (const SceneError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(expected), std::string::npos)
          << f.filename() << "\n  got:      " << what << "\n  expected: " << expected;
      EXPECT_EQ(what.rfind(f.string() + ":", 0), 0u) << "message does not start with the file: " << what;
      EXPECT_GT(e.getLine(), 0) << f.filename() << ": no line in " << what;
    }
  }
}

TEST(SceneModel, PaperRotorSceneMatchesTheCppBuild) {
  const SceneModel scene(SceneDocument::load((kExamples / "paper_geared_rotor.toml").string()));
  ASSERT_EQ(scene.getNumShafts(), 2);
  EXPECT_DOUBLE_EQ(scene.getNominalSpeed(), 100.0);
  // The driven shaft counter-rotates (28:28 teeth).
  EXPECT_NEAR(scene.getShaft(1).getNodeVelocity(scene.getInitialState(), 5, Rx), -100.0, 1e-12);
  PaperGearedRotor cpp;
  const auto fromScene = scene.getRotor().calcModes(100.0);
  const auto fromCpp = cpp.getRotorModel().calcModes(100.0);
  ASSERT_EQ(fromScene.size(), fromCpp.size());
  for (size_t k = 0; k < 12; ++k) {
    EXPECT_NEAR(fromScene[k].dampedFrequency, fromCpp[k].dampedFrequency, 1e-6 * (1 + fromCpp[k].dampedFrequency))
        << "mode " << k + 1;
    EXPECT_NEAR(fromScene[k].dampingRatio, fromCpp[k].dampingRatio, 1e-6) << "mode " << k + 1;
  }
}

TEST(SceneModel, OverridesReachThePhysics) {
  // bearing.k changes the stiffness on the bearing node's V by exactly the difference;
  // the pressure angle moves the driven shaft to the new centre distance (r1 + r2)/cos(phi_p).
  SceneDocument soft = SceneDocument::load((kExamples / "paper_geared_rotor.toml").string());
  SceneDocument stiff = soft;
  stiff.applyOverride("bearing.k=1e8");
  stiff.applyOverride("gear_pairs[0].pressure_angle_deg=22.5");
  const SceneModel a(soft), b(stiff);
  const LinearizedRotor la = a.getRotor().linearize(100.0, LinearizationMethod::ForceElements);
  const LinearizedRotor lb = b.getRotor().linearize(100.0, LinearizationMethod::ForceElements);
  const int i = la.indexOf(0, 0, Uy);
  ASSERT_GE(i, 0);
  EXPECT_NEAR(lb.K(i, i) - la.K(i, i), 1e8 - 1e6, 1e-6 * 1e8);
  const double distance = 2 * 0.0445 / std::cos(22.5 * 3.14159265358979323846 / 180);
  EXPECT_NEAR(b.getShaft(1).getX_PS().p()[1], distance, 1e-12);
  EXPECT_NEAR(a.getShaft(1).getX_PS().p()[1], 2 * 0.0445, 1e-12);
}

TEST(SceneModel, UncoupledMechanismSceneMatchesTheCppBuild) {
  // The scene file against the same mechanism built directly in C++ (the paper's rod
  // from paper::rodDescription): the same tip deflection at every output time, to
  // rounding (the scene derives rhoA from density x area, the C++ build takes 7.15).
  const SceneModel scene(SceneDocument::load((kExamples / "paper_uncoupled.toml").string()));
  ASSERT_TRUE(scene.hasMechanism());
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  QuickReturnOptions o = paper::quickReturnOptions();
  o.crankLength = 0.0059997;
  o.crankSpeed = -100;
  o.rod = paper::rodDescription(6);
  const QuickReturnMechanism mech(matter, forces, o);
  SimTK::State state = system.realizeTopology();
  mech.initialize(state);

  RunSettings settings = scene.getRunSettings();
  settings.duration = 0.004;
  settings.outputInterval = 0.001;
  settings.showProgress = false;
  auto tipV = [](const QuickReturnMechanism* m) {
    return std::vector<Probe>{{"v", [m](const SimTK::State& s) { return m->calcTipDeflection(s).v; }}};
  };
  std::ostringstream a, b;
  ASSERT_TRUE(
      runSimulation(scene.getSystem(), scene.getInitialState(), tipV(&scene.getMechanism()), settings, a).completed);
  ASSERT_TRUE(runSimulation(system, state, tipV(&mech), settings, b).completed);
  std::istringstream ra(a.str()), rb(b.str());
  std::string la, lb;
  int rows = 0;
  while (std::getline(ra, la) && std::getline(rb, lb)) {
    if (rows++ == 0) continue;  // header
    const double va = std::stod(la.substr(la.find(',') + 1)), vb = std::stod(lb.substr(lb.find(',') + 1));
    EXPECT_NEAR(va, vb, 1e-9 * 3e-4) << la << " vs " << lb;
  }
  EXPECT_EQ(rows, 6);
}

TEST(SceneModel, CoupledSceneHoldsTheJointAndGivesCoupledModes) {
  const SceneModel scene(SceneDocument::load((kExamples / "paper_coupled.toml").string()));
  ASSERT_TRUE(scene.hasMechanism());
  RunSettings settings = scene.getRunSettings();
  settings.duration = 0.002;
  settings.outputInterval = 0.001;
  settings.showProgress = false;
  const QuickReturnMechanism* m = &scene.getMechanism();
  std::vector<Probe> probes{{"residual", [m](const SimTK::State& s) { return m->calcResidual(s); }},
                            {"crank", [m](const SimTK::State& s) { return m->calcCrankAngle(s); }}};
  std::ostringstream csv;
  const RunResult r = runSimulation(scene.getSystem(), scene.getInitialState(), probes, settings, csv);
  ASSERT_TRUE(r.completed) << r.failure;
  std::istringstream in(csv.str());
  std::string line;
  std::getline(in, line);
  double lastAngle = 0;
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    std::string t, residual, angle;
    std::getline(cells, t, ',');
    std::getline(cells, residual, ',');
    std::getline(cells, angle, ',');
    EXPECT_LE(std::stod(residual), settings.integrator.constraintTolerance) << line;
    lastAngle = std::stod(angle);
  }
  // The driven shaft counter-rotates: the crank on station 11 turns at -100 rad/s.
  EXPECT_NEAR(lastAngle, -100 * 0.002, 2e-3);
  // The rotor's own linearization (Campbell diagrams) does not take the joint; the
  // coupled modes at a crank angle do (CoupledModes.h; the scene against the same
  // system assembled in C++: test_CoupledModes).
  EXPECT_THROW(scene.getRotor(), SceneError);
  int rod = 0, rotor = 0;
  for (const flexmech::CoupledMode& m : scene.getMechanismModes().calcModes(0.3, scene.getNominalSpeed()))
    if (m.dampedFrequency > 0) ++(m.location == flexmech::ModeLocation::Rod ? rod : rotor);
  EXPECT_GE(rod, 6);
  EXPECT_GE(rotor, 6);
}

TEST(SceneModel, RigidShaftSceneReproducesTheUncoupledMechanism) {
  // The coordinate choice "laterally rigid shafts" (torsion only, no bearings): the
  // crank centre cannot move, so tip v must follow the uncoupled mechanism (crank at
  // constant speed) up to the drive train's torsional wind-up. Over 0.02 s that is
  // 0.8 % of the peak (measured); the coupled scene with flexible shafts differs by
  // 100 % of its peak, so the check separates the two.
  auto tipV = [](const SceneModel& scene) {
    RunSettings settings = scene.getRunSettings();
    settings.duration = 0.02;
    settings.outputInterval = 1e-4;
    settings.showProgress = false;
    const QuickReturnMechanism* m = &scene.getMechanism();
    std::ostringstream csv;
    const RunResult r =
        runSimulation(scene.getSystem(), scene.getInitialState(),
                      {{"v", [m](const SimTK::State& s) { return m->calcTipDeflection(s).v; }}}, settings, csv);
    EXPECT_TRUE(r.completed) << r.failure;
    std::vector<double> v;
    std::istringstream rows(csv.str());
    std::string line;
    std::getline(rows, line);  // header
    while (std::getline(rows, line)) v.push_back(std::stod(line.substr(line.find(',') + 1)));
    return v;
  };
  const SceneModel rigid(SceneDocument::load((kExamples / "paper_coupled_rigid_shafts.toml").string()));
  const SceneModel uncoupled(SceneDocument::load((kExamples / "paper_uncoupled.toml").string()));
  const std::vector<double> a = tipV(rigid), b = tipV(uncoupled);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), 201u);
  double peak = 0, difference = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    peak = std::max(peak, std::abs(b[i]));
    difference = std::max(difference, std::abs(a[i] - b[i]));
  }
  EXPECT_GT(peak, 1e-4);
  EXPECT_LT(difference, 0.02 * peak);
}

// A scene extended from C++ (issue 16): a slider of the user's own on a spring, beside
// the geared rotor read from its file, runs with the project's runner; the slider
// oscillates as x0 cos(omega t), and the scene's probes still write their columns.
TEST(SceneModel, SceneExtendedWithUserBodyAndForceRunsWithTheRunner) {
  SceneModel scene(SceneDocument::load((kExamples / "paper_geared_rotor.toml").string()));
  const double mass = 2.0, k = 2e4, x0 = 1e-3;  // omega = 100 rad/s
  SimTK::MobilizedBody::Slider slider(
      scene.updMatterSubsystem().Ground(), SimTK::Transform(SimTK::Vec3(0, 1, 0)),
      SimTK::Body::Rigid(SimTK::MassProperties(mass, SimTK::Vec3(0), SimTK::Inertia(1))), SimTK::Transform());
  SimTK::Force::MobilityLinearSpring spring(scene.updForceSubsystem(), slider, SimTK::MobilizerQIndex(0), k, 0);
  scene.addProbe(
      {"slider_x_m", [slider](const SimTK::State& s) { return slider.getOneQ(s, SimTK::MobilizerQIndex(0)); }});
  const int sceneProbes = static_cast<int>(scene.getProbes().size()) - 1;
  scene.rebuildInitialState();
  slider.setOneQ(scene.updInitialState(), SimTK::MobilizerQIndex(0), x0);
  EXPECT_EQ(scene.getInitialState().getNQ(), scene.getSystem().getDefaultState().getNQ());

  RunSettings settings = scene.getRunSettings();
  settings.duration = 0.005;
  settings.outputInterval = 0.001;
  settings.showProgress = false;
  std::ostringstream csv;
  const RunResult r = runSimulation(scene.getSystem(), scene.getInitialState(), scene.getProbes(), settings, csv);
  ASSERT_TRUE(r.completed) << r.failure;
  ASSERT_EQ(r.rowsWritten, 6);
  std::istringstream in(csv.str());
  std::string header, line, last;
  std::getline(in, header);
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), sceneProbes + 1) << header;
  EXPECT_EQ(header.substr(header.rfind(',') + 1), "slider_x_m");
  while (std::getline(in, line)) last = line;
  const double x = std::stod(last.substr(last.rfind(',') + 1));
  const double omega = std::sqrt(k / mass);
  EXPECT_NEAR(x, x0 * std::cos(omega * 0.005), 1e-3 * x0) << last;
}

// Issue 13: a time run raises the modal mass of static corrections stiffer than
// the body's limit (so none holds the explicit step); an analysis keeps every
// coordinate at unit modal mass, so modes and Campbell diagrams see the basis
// exactly. The same document gives both, and a shaft's Ground carriers hold
// three coordinates per body over both of its blocks.
TEST(SceneModel, AnalysisKeepsStaticCorrectionsAtTheirTrueMass) {
  const SceneDocument doc = SceneDocument::load((kExamples / "paper_coupled_modal.toml").string());
  const SceneModel run(doc), analysis(doc, ScenePurpose::Analysis);
  for (int i = 0; i < run.getNumShafts(); ++i) {
    const std::vector<ModalCarriers>& scaled = run.getShaft(i).getModalBlocks();
    const std::vector<ModalCarriers>& exact = analysis.getShaft(i).getModalBlocks();
    ASSERT_EQ(scaled.size(), exact.size());
    double largest = 0;
    std::set<int> carriers;
    int coordinates = 0;
    for (size_t b = 0; b < scaled.size(); ++b) {
      ASSERT_EQ(scaled[b].getNumCoordinates(), exact[b].getNumCoordinates());
      largest = std::max(largest, scaled[b].getModalMass().maxCoeff());
      for (int k = 0; k < exact[b].getNumCoordinates(); ++k) EXPECT_EQ(exact[b].getModalMass()(k), 1.0);
      // Frequencies the carriers vibrate at: the basis's own in an analysis, none
      // above the limit in a run (the kept mode's frequency, scene modes = 1).
      EXPECT_NEAR(exact[b].calcCarrierFrequencies().maxCoeff(), exact[b].getBasis().getFrequencies().maxCoeff(), 1e-6);
      coordinates += scaled[b].getNumCoordinates();
      for (const SimTK::MobilizedBody& body : scaled[b].getCarrierBodies())
        carriers.insert(int(body.getMobilizedBodyIndex()));
    }
    EXPECT_EQ(int(carriers.size()), coordinates / 3 + coordinates % 3)
        << "shaft " << i << ": three coordinates per Translation, shared by the blocks";
    EXPECT_GT(largest, 10.0) << "shaft " << i << ": the scene's stiff static corrections are scaled in a run";
  }
}

// ---------------------------------------------------------------------------
// Issue 17: unbalance and gravity in scenes.
namespace {

constexpr double kPi17 = 3.14159265358979323846;

// Steel and the Timoshenko shear factor the references below use.
constexpr double kE = 207e9, kG = 79.5e9, kRho = 7800, kKappa = 0.886;

std::string steelAndSection(double radius) {
  std::ostringstream s;
  s.precision(17);
  s << "[materials.steel]\nE = " << kE << "\nG = " << kG << "\ndensity = " << kRho << "\n"
    << "[sections.round]\nshape = \"solid-circle\"\nradius = " << radius << "\nshear_factor = " << kKappa << "\n";
  return s.str();
}

std::string runTables(double duration, double interval, double accuracy) {
  std::ostringstream s;
  s.precision(17);
  s << "[integrator]\ntype = \"rk-merson\"\naccuracy = " << accuracy << "\n[run]\nduration = " << duration
    << "\noutput_interval = " << interval << "\n[[probes]]\nkind = \"energy\"\n";
  return s.str();
}

// Least-squares fit of y = a cos(phi) + b sin(phi) to samples.
std::pair<double, double> fitHarmonic(const std::vector<double>& phi, const std::vector<double>& y) {
  double cc = 0, ss = 0, cs = 0, yc = 0, ys = 0;
  for (size_t i = 0; i < phi.size(); ++i) {
    const double c = std::cos(phi[i]), s = std::sin(phi[i]);
    cc += c * c, ss += s * s, cs += c * s, yc += y[i] * c, ys += y[i] * s;
  }
  const double det = cc * ss - cs * cs;
  return {(yc * ss - ys * cs) / det, (ys * cc - yc * cs) / det};
}

}  // namespace

TEST(SceneModel, UnbalancedJeffcottRotorMatchesTheDampedClosedForm) {
  // A Jeffcott rotor as a scene: a uniform steel shaft (L = 0.5 m, r = 10 mm, eight
  // Timoshenko elements) on two stiff, lightly damped bearings (k_b = 1e8 N/m,
  // c_b = 800 N s/m), a 20 kg disk at mid-span with an unbalance m e = 1e-4 kg m at
  // 30 deg, an external viscous damper c_d = 1400 N s/m (zeta = 0.19) at the disk (a [[bearings]]
  // entry with k = 0), the speed held by the prescribed-speed drive at x = 0.
  // Reference, derived here independently of the FE model (one degree of freedom,
  // complex amplitude X of V + iW = X e^{i phi}):
  //   X = m e w^2 e^{i theta0} / (k(w) - M w^2 + i w c_d),
  //   1/k(w) = L^3/(48 E I) + L/(4 kappa G A) + 1/(2 (k_b + i w c_b)),
  // the mid-span stiffness of a simply supported Timoshenko beam in series with the
  // two bearings (each carries half the load; with c_b = 0 this is the brief's
  // 48 E I / L^3 in series with the bearings, plus the shear term), and
  //   M = m_disk + (17/35) m_shaft,
  // the shaft's equivalent mass in its static deflection shape (Rayleigh).
  // Assumptions: the symmetric whirl leaves the disk untilted, so its diametral and
  // polar inertia (and the shaft's gyroscopic terms, small) do not enter; the
  // higher symmetric modes (> 10x the speeds here) contribute through the static
  // stiffness only, which the series k holds exactly for a load at the node.
  // Mesh: the node bodies' rigid-half-element inertia (NodeMass.h) gives each node a
  // diametral inertia m_node l^2/12, which the tilting shaft carries and a continuous
  // shaft does not (rho I int y'^2 holds r^2/4 only): an equivalent mass of about
  // rho A l^2/12 int y'^2 dx, 0.031 kg (+0.15 % of M) with four elements, measured
  // there as +0.13 % amplitude below and -0.28 % above the critical (both = +0.14 %
  // of M). It falls as l^2: with eight elements about 0.04 % of M.
  const double L = 0.5, r = 0.01, mDisk = 20, kb = 1e8, cb = 800, cd = 1400, me = 1e-4, theta0 = 30 * kPi17 / 180;
  const double A = kPi17 * r * r, I = kPi17 * std::pow(r, 4) / 4, mShaft = kRho * A * L;
  const double M = mDisk + 17.0 / 35.0 * mShaft;
  const double flexShaft = L * L * L / (48 * kE * I) + L / (4 * kKappa * kG * A);
  const double kStatic = 1 / (flexShaft + 1 / (2 * kb));
  const double critical = std::sqrt(kStatic / M);  // about 173 rad/s
  for (const double w : {120.0, 250.0}) {
    SCOPED_TRACE("speed " + std::to_string(w) + " rad/s (critical " + std::to_string(critical) + ")");
    std::ostringstream text;
    text.precision(17);
    text << steelAndSection(r)
         << "[[shafts]]\nname = \"rotor\"\nstations = [0.0, 0.0625, 0.125, 0.1875, 0.25, 0.3125, 0.375, 0.4375, 0.5]\n"
         << "material = \"steel\"\nsection = \"round\"\ncoordinates = \"paper5\"\n"
         << "[[disks]]\nshaft = \"rotor\"\nstation = 0.25\nmass = " << mDisk
         << "\npolar_inertia = 0.1\ndiametral_inertia = 0.05\n"
         << "[[bearings]]\nshaft = \"rotor\"\nstation = 0.0\nk = " << kb << "\nc = " << cb << "\n"
         << "[[bearings]]\nshaft = \"rotor\"\nstation = 0.5\nk = " << kb << "\nc = " << cb << "\n"
         << "[[bearings]]\nshaft = \"rotor\"\nstation = 0.25\nk = 0.0\nc = " << cd << "\n"
         << "[[unbalances]]\nshaft = \"rotor\"\nstation = 0.25\nmass = 0.01\neccentricity = 0.01\nphase_deg = 30.0\n"
         << "[drive]\ntype = \"prescribed-speed\"\nshaft = \"rotor\"\nstation = 0.0\nspeed = " << w << "\n"
         << runTables(0.45, 1e-4, 1e-8);
    const SceneModel scene(SceneDocument::parse(text.str(), "jeffcott.toml"));
    const FlexibleShaft& shaft = scene.getShaft(0);
    const int disk = 4;
    ASSERT_NEAR(shaft.getStation(disk), 0.25, 1e-15);
    // Steady state after the transient: it decays as exp(-zeta w_n t), zeta w_n = c_d/(2M)
    // = 34 1/s, to below 4e-5 by t = 0.3 s; fitted over the last 0.15 s (>= 2.9 turns).
    std::vector<double> phi, V, W;
    RunSettings settings = scene.getRunSettings();
    settings.showProgress = false;
    std::ostringstream csv;
    const RunResult result =
        runSimulation(scene.getSystem(), scene.getInitialState(), {}, settings, csv, [&](const SimTK::State& s) {
          if (s.getTime() < 0.3) return;
          phi.push_back(shaft.getNodeDisplacement(s, disk, Rx));
          V.push_back(shaft.getNodeDisplacement(s, disk, Uy));
          W.push_back(shaft.getNodeDisplacement(s, disk, Uz));
        });
    ASSERT_TRUE(result.completed) << result.failure;
    ASSERT_GT(phi.size(), 1000u);
    const auto [aV, bV] = fitHarmonic(phi, V);
    const auto [aW, bW] = fitHarmonic(phi, W);
    const std::complex<double> i(0, 1);
    const std::complex<double> k = 1.0 / (flexShaft + 1.0 / (2.0 * (kb + i * w * cb)));
    const std::complex<double> X = me * w * w * std::exp(i * theta0) / (k - M * w * w + i * w * cd);
    // V = Re(X e^{i phi}) = |X| cos(phi + arg X): a = |X| cos(arg X), b = -|X| sin(arg X);
    // W = Im(X e^{i phi}): a = |X| sin(arg X), b = |X| cos(arg X).
    const double ampV = std::hypot(aV, bV), ampW = std::hypot(aW, bW);
    const double phaseV = std::atan2(-bV, aV), phaseW = std::atan2(aW, bW);
    const double lagDeg = [&] {
      double d = (phaseV - std::arg(X)) * 180 / kPi17;
      while (d > 180) d -= 360;
      while (d < -180) d += 360;
      return d;
    }();
    std::cout << "  Jeffcott w = " << w << " rad/s (w_n = " << critical << "): |X| ref " << std::abs(X) << " m, V "
              << ampV << " (" << (ampV / std::abs(X) - 1) * 100 << " %), W " << ampW << " ("
              << (ampW / std::abs(X) - 1) * 100 << " %); phase ref " << std::arg(X) * 180 / kPi17 << " deg, V "
              << phaseV * 180 / kPi17 << ", W " << phaseW * 180 / kPi17 << " deg\n";
    // Tolerances: 0.2 % and 0.2 deg, against a one-dof reference whose Rayleigh mass
    // and neglected gyroscopic terms are good to about 1e-4 here, and the mesh's
    // rotary inertia above (about 0.04 % / 0.07 % in amplitude).
    EXPECT_NEAR(ampV / std::abs(X), 1, 2e-3);
    EXPECT_NEAR(ampW / std::abs(X), 1, 2e-3);  // circular forward whirl
    EXPECT_NEAR(lagDeg, 0, 0.2);
    EXPECT_NEAR(std::remainder(phaseW - std::arg(X), 2 * kPi17) * 180 / kPi17, 0, 0.2);
    // The same model's frequency-domain response (UnbalanceResponse.h), an independent
    // path through the linearized matrices: the time run's steady state to 1e-4
    // (transient remnant 4e-5; the linearization drops only terms of second order).
    const auto linear = calcUnbalanceResponse(scene.getRotor(), scene.getUnbalanceLoads(), {w}, 0, disk);
    std::cout << "  linearized response: |V| " << std::abs(linear[0].V) << " m ("
              << (ampV / std::abs(linear[0].V) - 1) * 100 << " % time run vs linear), phase "
              << std::arg(linear[0].V) * 180 / kPi17 << " deg\n";
    EXPECT_NEAR(ampV / std::abs(linear[0].V), 1, 1e-4);
    EXPECT_NEAR(std::remainder(phaseV - std::arg(linear[0].V), 2 * kPi17) * 180 / kPi17, 0, 0.01);
  }
}

TEST(SceneModel, GravitySagOfASimplySupportedShaftMatchesTheClosedForm) {
  // A uniform steel shaft (L = 1 m, r = 20 mm, 40 Timoshenko elements, lateral
  // coordinates, no spin) on two stiff bearings (k_b = 1e9 N/m) under [gravity]
  // g = -9.81 m/s^2 along y, brought to rest by mass-proportional dampers at every
  // node ([[bearings]] with k = 0, c = 2 sigma m_node: every mode decays at sigma,
  // the first critically; no static force). Reference at mid-span:
  //   delta = 5 w L^4/(384 E I) + w L^2/(8 kappa G A) + (w L/2)/k_b,  w = rho A g,
  // bending, Timoshenko shear (0.28 % of it) and the bearings' own deflection.
  // The model's gravity acts on lumped node masses (rigid half elements): for
  // loads lumped at the nodes the mid-span deflection differs from the distributed
  // load's by O(1/N^2), -0.05 % (all at nodes) to +0.025 % (end masses at their
  // half-element's centre) at N = 40; the tolerance is the 0.1 %.
  const double L = 1, r = 0.02, kb = 1e9, g = 9.81;
  const int N = 40;
  const double A = kPi17 * r * r, I = kPi17 * std::pow(r, 4) / 4, w = kRho * A * g;
  const double delta = 5 * w * std::pow(L, 4) / (384 * kE * I) + w * L * L / (8 * kKappa * kG * A) + w * L / 2 / kb;
  const double omega1 = kPi17 * kPi17 * std::sqrt(kE * I / (kRho * A)) / (L * L);
  const double sigma = omega1, mNode = kRho * A * L / N;
  std::ostringstream text;
  text.precision(17);
  text << steelAndSection(r) << "[[shafts]]\nname = \"beam\"\nstations = [";
  for (int n = 0; n <= N; ++n) text << (n ? ", " : "") << L * n / N;
  text << "]\nmaterial = \"steel\"\nsection = \"round\"\ncoordinates = \"lateral\"\n";
  for (const double x : {0.0, L})
    text << "[[bearings]]\nshaft = \"beam\"\nstation = " << x << "\nk = " << kb << "\nc = 5000.0\n";
  for (int n = 0; n <= N; ++n)
    text << "[[bearings]]\nshaft = \"beam\"\nstation = " << L * n / N
         << "\nk = 0.0\nc = " << 2 * sigma * mNode * (n == 0 || n == N ? 0.5 : 1) << "\n";
  text << "[gravity]\ng = [0.0, " << -g << ", 0.0]\n" << runTables(30 / sigma, 1 / sigma, 1e-8);
  const SceneModel scene(SceneDocument::parse(text.str(), "sag.toml"));
  RunSettings settings = scene.getRunSettings();
  settings.showProgress = false;
  SimTK::State last;
  std::ostringstream csv;
  const RunResult result = runSimulation(scene.getSystem(), scene.getInitialState(), {}, settings, csv,
                                         [&](const SimTK::State& s) { last = s; });
  ASSERT_TRUE(result.completed) << result.failure;
  const FlexibleShaft& shaft = scene.getShaft(0);
  const double sag = -shaft.getNodeDisplacement(last, N / 2, Uy);
  std::cout << "  gravity sag: " << sag << " m, reference " << delta << " m (" << (sag / delta - 1) * 100
            << " %; Euler-Bernoulli alone " << (5 * w * std::pow(L, 4) / (384 * kE * I) + w * L / 2 / kb) << " m)\n";
  EXPECT_NEAR(sag / delta, 1, 1e-3);
  EXPECT_LT(std::abs(shaft.getNodeVelocity(last, N / 2, Uy)), 1e-6 * sigma * delta);  // at rest
  EXPECT_NEAR(shaft.getNodeDisplacement(last, N / 2, Uz), 0, 1e-12);                  // in the plane of g
}

TEST(SceneModel, GravityIsRefusedForModalBodies) {
  // A modal body's carriers are unit-mass stand-ins: Force::Gravity on them is not
  // the body's weight, so the scene is refused, naming the key and the body.
  SceneDocument doc = SceneDocument::load((kExamples / "paper_coupled_modal.toml").string());
  const SceneDocument withGravity =
      SceneDocument::parse(doc.toToml() + "\n[gravity]\ng = [0.0, -9.81, 0.0]\n", "g.toml");
  try {
    SceneModel model(withGravity);
    FAIL() << "accepted gravity on a modal scene";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.getKey(), "gravity.g") << e.what();
    EXPECT_NE(std::string(e.what()).find("is modal"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("unit-mass stand-ins"), std::string::npos) << e.what();
  }
}

TEST(SceneModel, UnbalanceResponseFromTheLinearizedRotorMatchesTheJeffcottClosedForm) {
  // The Jeffcott scene of UnbalancedJeffcottRotorMatchesTheDampedClosedForm, its
  // steady-state response from the linearized rotor (UnbalanceResponse.h) over
  // 60..400 rad/s against the same one-dof closed form, and the peak of |X| against
  // the closed form's peak, w_n / sqrt(1 - 2 zeta^2) with w_n = sqrt(k/M) the
  // critical speed (the unbalance response of a damped rotor peaks slightly above it).
  const double L = 0.5, r = 0.01, mDisk = 20, kb = 1e8, cb = 800, cd = 1400, me = 1e-4, theta0 = 30 * kPi17 / 180;
  const double A = kPi17 * r * r, I = kPi17 * std::pow(r, 4) / 4, M = mDisk + 17.0 / 35.0 * kRho * A * L;
  const double flexShaft = L * L * L / (48 * kE * I) + L / (4 * kKappa * kG * A);
  std::ostringstream text;
  text.precision(17);
  text << steelAndSection(r) << "[[shafts]]\nname = \"rotor\"\n"
       << "stations = [0.0, 0.0625, 0.125, 0.1875, 0.25, 0.3125, 0.375, 0.4375, 0.5]\n"
       << "material = \"steel\"\nsection = \"round\"\ncoordinates = \"paper5\"\n"
       << "[[disks]]\nshaft = \"rotor\"\nstation = 0.25\nmass = " << mDisk
       << "\npolar_inertia = 0.1\ndiametral_inertia = 0.05\n"
       << "[[bearings]]\nshaft = \"rotor\"\nstation = 0.0\nk = " << kb << "\nc = " << cb << "\n"
       << "[[bearings]]\nshaft = \"rotor\"\nstation = 0.5\nk = " << kb << "\nc = " << cb << "\n"
       << "[[bearings]]\nshaft = \"rotor\"\nstation = 0.25\nk = 0.0\nc = " << cd << "\n"
       << "[[unbalances]]\nshaft = \"rotor\"\nstation = 0.25\nmass = 0.01\neccentricity = 0.01\nphase_deg = 30.0\n"
       << "[drive]\ntype = \"prescribed-speed\"\nshaft = \"rotor\"\nstation = 0.0\nspeed = 100.0\n"
       << runTables(0.1, 1e-3, 1e-6);
  const SceneModel scene(SceneDocument::parse(text.str(), "jeffcott_response.toml"), ScenePurpose::Analysis);
  ASSERT_EQ(scene.getUnbalanceLoads().size(), 1u);
  std::vector<double> speeds;
  for (double w = 60; w <= 400 + 1e-9; w += 0.5) speeds.push_back(w);
  const auto response = calcUnbalanceResponse(scene.getRotor(), scene.getUnbalanceLoads(), speeds, 0, 4);
  ASSERT_EQ(response.size(), speeds.size());
  const std::complex<double> i(0, 1);
  auto reference = [&](double w) {
    const std::complex<double> k = 1.0 / (flexShaft + 1.0 / (2.0 * (kb + i * w * cb)));
    return me * w * w * std::exp(i * theta0) / (k - M * w * w + i * w * cd);
  };
  double worstAmp = 0, worstPhaseDeg = 0;
  size_t peak = 0;
  for (size_t n = 0; n < response.size(); ++n) {
    const auto& p = response[n];
    const std::complex<double> X = reference(p.speed);
    worstAmp = std::max(worstAmp, std::abs(std::abs(p.V) / std::abs(X) - 1));
    worstPhaseDeg =
        std::max(worstPhaseDeg, std::abs(std::remainder(std::arg(p.V) - std::arg(X), 2 * kPi17)) * 180 / kPi17);
    EXPECT_NEAR(std::abs(p.W) / std::abs(p.V), 1, 1e-6) << p.speed;  // circular forward whirl: W = -i V
    if (std::abs(response[n].V) > std::abs(response[peak].V)) peak = n;
  }
  // The peak refined by a parabola through the three samples around it.
  ASSERT_GT(peak, 0u);
  ASSERT_LT(peak + 1, response.size());
  const double y0 = std::abs(response[peak - 1].V), y1 = std::abs(response[peak].V),
               y2 = std::abs(response[peak + 1].V);
  const double peakSpeed = speeds[peak] + 0.5 * 0.5 * (y0 - y2) / (y0 - 2 * y1 + y2);
  const double kStatic = 1 / (flexShaft + 1 / (2 * kb));
  const double wn = std::sqrt(kStatic / M), zeta = cd / (2 * std::sqrt(kStatic * M));
  const double peakReference = wn / std::sqrt(1 - 2 * zeta * zeta);
  std::cout << "  response: worst amplitude error " << worstAmp * 100 << " %, worst phase error " << worstPhaseDeg
            << " deg over " << speeds.size() << " speeds; peak at " << peakSpeed << " rad/s, closed form "
            << peakReference << " rad/s (critical w_n " << wn << ", zeta " << zeta << ")\n";
  // Tolerances as in the time-run test (Rayleigh mass and the mesh's rotary inertia,
  // at most about 0.1 % near the peak at this damping).
  EXPECT_LT(worstAmp, 2e-3);
  EXPECT_LT(worstPhaseDeg, 0.2);
  EXPECT_NEAR(peakSpeed / peakReference, 1, 1e-3);
}

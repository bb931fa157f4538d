// Scene files become Simbody systems: the malformed corpus under tests/scenes is
// rejected with the message each file expects, and the paper's geared rotor built
// from its scene file has the same modes as the same rotor built in C++
// (PaperGearedRotor), an independent assembly of the same parts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "flexmech/scene/SceneModel.h"
#include "paper/PaperGearedRotor.h"
#include "flexmech/machines/QuickReturnMechanism.h"
#include "flexmech/run/SimulationRunner.h"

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
      EXPECT_NE(what.find(expected), std::string::npos) << f.filename() << "\n  got:      " << what
                                                        << "\n  expected: " << expected;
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
  // from RodDescription::paper): the same tip deflection at every output time, to
  // rounding (the scene derives rhoA from density x area, the C++ build takes 7.15).
  const SceneModel scene(SceneDocument::load((kExamples / "paper_uncoupled.toml").string()));
  ASSERT_TRUE(scene.hasMechanism());
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  QuickReturnOptions o;
  o.crankLength = 0.0059997;
  o.crankSpeed = -100;
  o.rod = RodDescription::paper(6);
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
  ASSERT_TRUE(runSimulation(scene.getSystem(), scene.getInitialState(), tipV(&scene.getMechanism()), settings, a).completed);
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
    const RunResult r = runSimulation(
        scene.getSystem(), scene.getInitialState(),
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
  SimTK::MobilizedBody::Slider slider(scene.updMatterSubsystem().Ground(), SimTK::Transform(SimTK::Vec3(0, 1, 0)),
                                      SimTK::Body::Rigid(SimTK::MassProperties(mass, SimTK::Vec3(0), SimTK::Inertia(1))),
                                      SimTK::Transform());
  SimTK::Force::MobilityLinearSpring spring(scene.updForceSubsystem(), slider, SimTK::MobilizerQIndex(0), k, 0);
  scene.addProbe({"slider_x_m", [slider](const SimTK::State& s) { return slider.getOneQ(s, SimTK::MobilizerQIndex(0)); }});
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
// exactly. The same document gives both, and the Ground carriers hold three
// coordinates per body.
TEST(SceneModel, AnalysisKeepsStaticCorrectionsAtTheirTrueMass) {
  const SceneDocument doc = SceneDocument::load((kExamples / "paper_coupled_modal.toml").string());
  const SceneModel run(doc), analysis(doc, ScenePurpose::Analysis);
  for (int i = 0; i < run.getNumShafts(); ++i) {
    const std::vector<ModalCarriers>& scaled = run.getShaft(i).getModalBlocks();
    const std::vector<ModalCarriers>& exact = analysis.getShaft(i).getModalBlocks();
    ASSERT_EQ(scaled.size(), exact.size());
    double largest = 0;
    for (size_t b = 0; b < scaled.size(); ++b) {
      ASSERT_EQ(scaled[b].getNumCoordinates(), exact[b].getNumCoordinates());
      largest = std::max(largest, scaled[b].getModalMass().maxCoeff());
      for (int k = 0; k < exact[b].getNumCoordinates(); ++k) EXPECT_EQ(exact[b].getModalMass()(k), 1.0);
      // Frequencies the carriers vibrate at: the basis's own in an analysis, none
      // above the limit in a run (the kept mode's frequency, scene modes = 1).
      EXPECT_NEAR(exact[b].calcCarrierFrequencies().maxCoeff(), exact[b].getBasis().getFrequencies().maxCoeff(), 1e-6);
      const int n = scaled[b].getNumCoordinates();
      EXPECT_EQ(int(scaled[b].getCarrierBodies().size()), n / 3 + n % 3) << "three coordinates per Translation";
    }
    EXPECT_GT(largest, 10.0) << "shaft " << i << ": the scene's stiff static corrections are scaled in a run";
  }
}

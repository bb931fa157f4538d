// The reference formulation reads the Simbody model's scene files (ReferenceScene.h): the
// paper's scenes map onto the paper's data, features the reference cannot represent are
// rejected naming the key, and in the rigid limit the two models' kinematics coincide.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "flexmech/machines/QuickReturnGeometry.h"
#include "flexmech/run/SimulationRunner.h"
#include "flexmech/scene/SceneModel.h"
#include "flexmech_reference/ReferenceScene.h"

using namespace flexmech_reference;
using flexmech::scene::SceneDocument;
using flexmech::scene::SceneError;

namespace {

const std::string kExamples = FLEXMECH_EXAMPLE_SCENES_DIR;

SceneDocument scene(const std::string& name, const std::vector<std::string>& overrides = {}) {
  SceneDocument doc = SceneDocument::load(kExamples + "/" + name);
  for (const auto& o : overrides) doc.applyOverride(o);
  return doc;
}

// The key of the SceneError that reading `overrides` on top of `name` throws ("" if none).
std::string rejectedKey(const std::string& name, const std::vector<std::string>& overrides) {
  try {
    readReferenceScene(scene(name, overrides));
  } catch (const SceneError& e) {
    return e.getKey();
  }
  return "";
}

}  // namespace

TEST(ReferenceScene, PaperScenesMapOntoThePaperData) {
  // The defaults of ReferenceParameters are the paper's data (NOTES.md, README section 2),
  // written independently of the scene files.
  const ReferenceParameters paper;
  const ReferenceScene c = readReferenceScene(scene("paper_coupled.toml"));
  const ReferenceParameters& p = c.parameters;
  EXPECT_TRUE(p.coupled);
  EXPECT_DOUBLE_EQ(p.shaftE, paper.shaftE);
  EXPECT_DOUBLE_EQ(p.shaftG, paper.shaftG);
  EXPECT_DOUBLE_EQ(p.shaftDensity, paper.shaftDensity);
  EXPECT_DOUBLE_EQ(p.shaftRadius, paper.shaftRadius);
  EXPECT_DOUBLE_EQ(p.shaftShearFactor, paper.shaftShearFactor);
  EXPECT_EQ(p.drivingStations, paper.drivingStations);
  EXPECT_EQ(p.drivenStations, paper.drivenStations);
  EXPECT_DOUBLE_EQ(p.bearingK, paper.bearingK);
  EXPECT_DOUBLE_EQ(p.bearingC, paper.bearingC);
  EXPECT_DOUBLE_EQ(p.gearMass, paper.gearMass);
  EXPECT_DOUBLE_EQ(p.gearIp, paper.gearIp);
  EXPECT_DOUBLE_EQ(p.gearId, paper.gearId);
  EXPECT_EQ(p.teeth1, paper.teeth1);
  EXPECT_EQ(p.teeth2, paper.teeth2);
  EXPECT_DOUBLE_EQ(p.baseRadius1, paper.baseRadius1);
  EXPECT_DOUBLE_EQ(p.meshK, paper.meshK);
  EXPECT_DOUBLE_EQ(p.meshC, paper.meshC);
  EXPECT_DOUBLE_EQ(p.pressureAngle, 0);
  EXPECT_DOUBLE_EQ(p.transmissionError, 0);
  EXPECT_DOUBLE_EQ(p.speed, 100);
  EXPECT_EQ(p.drive, DriveModel::PrescribedSpeed);
  EXPECT_DOUBLE_EQ(p.lg, paper.lg);
  EXPECT_NEAR(p.lc, paper.lc, 1e-15);
  EXPECT_DOUBLE_EQ(p.rodLength, paper.rodLength);
  EXPECT_DOUBLE_EQ(p.rodE, paper.rodE);
  EXPECT_DOUBLE_EQ(p.rodG, paper.rodG);
  EXPECT_DOUBLE_EQ(p.rodI, paper.rodI);
  EXPECT_NEAR(p.rodRhoA, paper.rodRhoA, 1e-12);
  EXPECT_NEAR(p.rodSide, paper.rodSide, 1e-15);
  EXPECT_DOUBLE_EQ(p.crankMass, paper.crankMass);
  EXPECT_EQ(p.regionA, 4);  // 6 elements split at x_r1 = 0.594 m: round(3.56) = 4
  EXPECT_EQ(p.regionB, 2);
  EXPECT_EQ(p.angleLaw, RodAngleLaw::ExactLawOfSines);
  EXPECT_DOUBLE_EQ(c.duration, 0.2);
  EXPECT_DOUBLE_EQ(c.step, 4e-6);
  EXPECT_EQ(c.outputEvery, 25);  // 1e-4 s / 4e-6 s
  // The driven shaft counter-rotates: the coupled crank turns at -100 rad/s, the
  // uncoupled scene's crank speed.
  EXPECT_DOUBLE_EQ(ReferenceModel(p).getCrankSpeed(), -100);

  const ReferenceScene u = readReferenceScene(scene("paper_uncoupled.toml"));
  EXPECT_FALSE(u.parameters.coupled);
  EXPECT_DOUBLE_EQ(u.parameters.uncoupledCrankSpeed, -100);
  EXPECT_DOUBLE_EQ(ReferenceModel(u.parameters).getCrankSpeed(), -100);
  EXPECT_DOUBLE_EQ(u.parameters.rodE, paper.rodE);

  // Overrides reach the reference: mesh, split by length, geometry, step of rk4-fixed.
  const ReferenceScene o = readReferenceScene(
      scene("paper_uncoupled.toml",
            {"mechanism.rod.elements=16", "mechanism.geometry=\"printed-eq28\"", "mechanism.crank.speed=50.0",
             "integrator.type=\"rk4-fixed\"", "integrator.fixed_step=2e-6"}));
  EXPECT_EQ(o.parameters.regionA, 10);  // round(16 x 0.59397) = 10
  EXPECT_EQ(o.parameters.regionB, 6);
  EXPECT_EQ(o.parameters.angleLaw, RodAngleLaw::PrintedEq28);
  EXPECT_DOUBLE_EQ(o.parameters.uncoupledCrankSpeed, 50);
  EXPECT_DOUBLE_EQ(o.step, 2e-6);
  EXPECT_EQ(o.outputEvery, 50);
}

TEST(ReferenceScene, RejectsWhatTheReferenceCannotRepresentNamingTheKey) {
  const std::string c = "paper_coupled.toml", u = "paper_uncoupled.toml";
  EXPECT_EQ(rejectedKey(c, {}), "");
  EXPECT_EQ(rejectedKey(u, {}), "");
  EXPECT_EQ(rejectedKey(c, {"mechanism.rotational_condition=false"}), "mechanism.rotational_condition");
  EXPECT_EQ(rejectedKey(u, {"mechanism.rod.torsion=true"}), "mechanism.rod.torsion");
  EXPECT_EQ(rejectedKey(u, {"mechanism.rod.elements=1"}), "mechanism.rod.elements");
  EXPECT_EQ(rejectedKey(u, {"sections.rod.Iz=1e-6"}), "mechanism.rod.section");
  EXPECT_EQ(rejectedKey(u, {"run.output_interval=1.5e-5"}), "run.output_interval");
  EXPECT_EQ(rejectedKey(c, {"drive.type=\"constant-torque\"", "drive.torque=1.0"}), "drive.type");
  EXPECT_EQ(rejectedKey(c, {"drive.station=0.254"}), "drive.station");
  EXPECT_EQ(rejectedKey(c, {"bearings[2].kzz=2e6"}), "bearings[2].kzz");
  EXPECT_EQ(rejectedKey(c, {"bearings[1].kyz=1e5"}), "bearings[1].kyz");
  EXPECT_EQ(rejectedKey(c, {"bearings[3].k=2e6"}), "bearings[3].k");
  EXPECT_EQ(rejectedKey(c, {"bearings[0].station=0.127"}), "bearings[0].station");
  EXPECT_EQ(rejectedKey(c, {"disks[1].mass=2.0"}), "disks[1].mass");
  EXPECT_EQ(rejectedKey(c, {"gear_pairs[0].centre_line_angle_deg=30.0"}), "gear_pairs[0].centre_line_angle_deg");
  EXPECT_EQ(rejectedKey(c, {"gear_pairs[0].transmission_error[0].order=2.0"}),
            "gear_pairs[0].transmission_error[0].order");
  EXPECT_EQ(rejectedKey(c, {"shafts[1].coordinates=\"full6\""}), "shafts[1].coordinates");
  EXPECT_EQ(rejectedKey(c, {"shafts[0].theory=\"rayleigh\""}), "shafts[0].theory");
  EXPECT_EQ(rejectedKey(c, {"shafts[0].stations=[0.0, 0.1, 0.2, 0.3]"}), "shafts[0].stations");
  EXPECT_EQ(rejectedKey(c, {"mechanism.crank.station=0.254"}), "mechanism.crank.station");
  // A message says what the reference can represent.
  try {
    readReferenceScene(scene(c, {"bearings[2].kzz=2e6"}));
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("isotropic"), std::string::npos) << e.what();
  }
}

TEST(ReferenceScene, RigidLimitKinematicsIdenticalToSimbodyModel) {
  // (1) The rigid kinematics, Eqs. (27)-(28), against the Simbody model's geometry
  // (QuickReturnGeometry, which places the sliding joint's pin and starts the rod).
  for (const bool exact : {true, false}) {
    ReferenceParameters p;
    p.lc = 0.1 * p.lg;  // large crank: the two laws differ by 10 %
    p.angleLaw = exact ? RodAngleLaw::ExactLawOfSines : RodAngleLaw::PrintedEq28;
    const ReferenceModel ref(p);
    const flexmech::QuickReturnGeometry geo(
        p.lg, p.lc, exact ? flexmech::RodAngleFormula::LawOfSines : flexmech::RodAngleFormula::PrintedEq28);
    for (int k = 0; k < 64; ++k) {
      const double phi0 = 2 * M_PI * k / 64;
      double xr1, phi, dxr1, dphi;
      ref.calcRigidKinematics(phi0, xr1, phi, &dxr1, &dphi);
      const flexmech::QuickReturnKinematics s = geo.calc(phi0);
      EXPECT_NEAR(xr1, s.station, 1e-15);
      EXPECT_NEAR(phi, s.angle, 1e-15);
      EXPECT_NEAR(dxr1, s.dStation, 1e-15);
      EXPECT_NEAR(dphi, s.dAngle, 1e-14);
    }
  }

  // (2) Both models with the rod 100x stiffer (E, G), uncoupled scene, 2 ms: the tip
  // deflection from the rigid frame of Eq. (29) (rod angle phi(phi0), joint at x_r1)
  // falls to a few percent of the nominal rod's in both, and the two models' tips agree
  // to a small fraction of the nominal peak: both follow the same rigid kinematics.
  // Measured: nominal peak tip v 1.55e-4 m; stiff 2.80e-6 (Simbody), 2.85e-6 m
  // (reference), difference 1.2e-7 m (nominal rods: 2.7e-6 m); Simbody's joint station
  // within 1e-10 m of x_r1(phi0(t)).
  const std::vector<std::string> window{"run.duration=2e-3", "run.output_interval=2e-5", "integrator.accuracy=1e-7"};
  std::vector<std::string> stiff = window;
  stiff.insert(stiff.end(), {"materials.rod_aluminium.E=7e12", "materials.rod_aluminium.G=8e12"});
  struct Run {
    std::vector<double> v, station, crank;
  };
  auto runSimbody = [](const SceneDocument& doc) {
    const flexmech::scene::SceneModel model(doc);
    const flexmech::QuickReturnMechanism& mech = model.getMechanism();
    Run out;
    flexmech::RunSettings settings = model.getRunSettings();
    settings.showProgress = false;
    std::ostringstream csv;
    const std::vector<flexmech::Probe> probes{
        {"tip_v_m", [&mech](const SimTK::State& s) { return mech.calcTipDeflection(s).v; }}};
    const flexmech::RunResult r = flexmech::runSimulation(model.getSystem(), model.getInitialState(), probes, settings,
                                                          csv, [&](const SimTK::State& s) {
                                                            out.v.push_back(mech.calcTipDeflection(s).v);
                                                            out.station.push_back(mech.calcJointState(s).station);
                                                            out.crank.push_back(mech.calcCrankAngle(s));
                                                          });
    EXPECT_TRUE(r.completed) << r.failure;
    return out;
  };
  auto peak = [](const std::vector<double>& v) {
    double m = 0;
    for (double x : v) m = std::max(m, std::abs(x));
    return m;
  };
  const double nominalPeak = peak(runSimbody(scene("paper_uncoupled.toml", window)).v);
  const SceneDocument doc = scene("paper_uncoupled.toml", stiff);
  const Run sim = runSimbody(doc);

  ReferenceSceneOptions options;
  options.step = 1e-6;  // the stiff rod's modes are 10x faster: h omega_max = 1.35e6 h < 2.8
  const ReferenceScene rs = readReferenceScene(doc, options);
  const ReferenceModel ref(rs.parameters);
  std::vector<double> vR;
  simulate(ref, rs.duration, rs.step, rs.outputEvery,
           [&](const Sample& s) { vR.push_back(calcTipColumns(ref, s)[1]); });
  ASSERT_EQ(sim.v.size(), vR.size());
  double diff = 0, station = 0;
  for (size_t i = 0; i < vR.size(); ++i) {
    diff = std::max(diff, std::abs(sim.v[i] - vR[i]));
    double xr1, phi;
    ref.calcRigidKinematics(sim.crank[i], xr1, phi);
    station = std::max(station, std::abs(sim.station[i] - xr1));
    EXPECT_NEAR(sim.crank[i], std::remainder(-100.0 * 2e-5 * i, 2 * M_PI), 1e-9);  // driven at -100 rad/s
  }
  const double peakS = peak(sim.v), peakR = peak(vR);
  EXPECT_GT(nominalPeak, 1e-4);
  EXPECT_LT(peakS, 0.03 * nominalPeak);
  EXPECT_LT(peakR, 0.03 * nominalPeak);
  EXPECT_GT(peakS, 0.005 * nominalPeak);  // still elastic: the comparison is not of zeros
  EXPECT_LT(diff, 2e-3 * nominalPeak);
  EXPECT_LT(station, 1e-9);
}

// Google Benchmark (issue 8): the cost of one dynamics evaluation and of one
// integrator step against element count, for the paper's rod and shaft as
// Simbody node bodies. validation/work_precision/fit_bench.py fits the growth
// exponent p of cost ~ n^p (Simbody's order-n articulated-body dynamics: p ~ 1).
//
//   Eval   one realize(Stage::Acceleration) after a change of q (everything from
//          Stage::Position on is recomputed: the integrator's unit of work)
//   Step   one RK-Merson step at a fixed step 1e-7 s (Integrator::setFixedStepSize;
//          small enough to be stable for 64 elements; error control off, so one
//          step is 5 evaluations plus the bookkeeping), including the
//          interpolation-free return of stepTo
//
//   Rod    the paper's rod (paper::rodDescription(n): 1 m, 5 coordinates per
//          node, FunctionBased mobilizers) on a Pin to Ground, swinging at 100 rad/s
//   Shaft  a steel shaft, 0.284 m, r = 18.5 mm, lateral-torsion nodes (FunctionBased),
//          bearings 1e6 N/m at both ends, spinning at 100 rad/s
//   ModalRod, ModalShaft (issue 13)  the same rod and shaft as modal bodies
//          (BeamRepresentation.h) on a 40-element basis, against the number of
//          modes carried (static corrections at the bearings for the shaft)
//   Scene  the paper's coupled scene from examples/scenes, node bodies
//          (paper_coupled.toml) and modal bodies (paper_coupled_modal.toml):
//          the whole machine, joint and all
//
// usage: bench_step [--benchmark_format=json --benchmark_out=FILE]
#include <benchmark/benchmark.h>

#include <memory>

#include "flexmech/bodies/FlexibleRod.h"
#include "flexmech/scene/SceneModel.h"
#include "flexmech/forces/Bearing.h"
#include "flexmech/bodies/FlexibleShaft.h"
#include "paper/PaperQuickReturn.h"

namespace {

struct Model {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  std::unique_ptr<flexmech::FlexibleRod> rod;
  std::unique_ptr<flexmech::FlexibleShaft> shaft;
  SimTK::State state;
};

std::unique_ptr<Model> makeRod(int n) {
  auto m = std::make_unique<Model>();
  m->rod = std::make_unique<flexmech::FlexibleRod>(m->matter, m->forces, flexmech::paper::rodDescription(n),
                                                   m->matter.Ground(), SimTK::Transform());
  m->state = m->system.realizeTopology();
  m->rod->setRootRate(m->state, 100);
  m->rod->setNodeDisplacement(m->state, n, flexmech::Uy, 1e-4);
  m->system.realize(m->state, SimTK::Stage::Velocity);
  return m;
}

std::unique_ptr<Model> makeModalRod(int modes) {
  auto m = std::make_unique<Model>();
  flexmech::RodDescription d = flexmech::paper::rodDescription(6);
  d.representation = flexmech::BeamRepresentation::Modal;
  d.modal.modes = modes;
  m->rod = std::make_unique<flexmech::FlexibleRod>(m->matter, m->forces, d, m->matter.Ground(), SimTK::Transform());
  m->state = m->system.realizeTopology();
  m->rod->setRootRate(m->state, 100);
  m->rod->getModalBlocks().front().setQ(
      m->state, Eigen::VectorXd::Constant(m->rod->getModalBlocks().front().getNumCoordinates(), 1e-5));
  m->system.realize(m->state, SimTK::Stage::Velocity);
  return m;
}

std::unique_ptr<Model> makeShaft(int n, int modes = 0) {
  auto m = std::make_unique<Model>();
  const auto props = flexmech::BeamProperties::from(flexmech::Material::fromModuli(207e9, 79.5e9, 7800),
                                                    flexmech::CrossSection::solidCircle(0.0185, 0.3));
  flexmech::ShaftDescription d = flexmech::ShaftDescription::uniform(0.284, n, props);
  if (modes > 0) {
    d.representation = flexmech::BeamRepresentation::Modal;
    d.modal.modes = modes;
    d.modalInterfaceNodes = {0, n};
  }
  m->shaft = std::make_unique<flexmech::FlexibleShaft>(m->matter, m->forces, d);
  flexmech::Bearing::isotropic(m->forces, *m->shaft, 0, 1e6, 0);
  flexmech::Bearing::isotropic(m->forces, *m->shaft, n, 1e6, 0);
  m->state = m->system.realizeTopology();
  m->shaft->setSpinRate(m->state, 100);
  if (modes > 0) {
    const flexmech::ModalCarriers& lateral = m->shaft->getModalBlocks().front();
    lateral.setQ(m->state, Eigen::VectorXd::Constant(lateral.getNumCoordinates(), 1e-6));
  } else {
    m->shaft->setNodeDisplacement(m->state, n / 2, flexmech::Uy, 1e-5);
  }
  m->system.realize(m->state, SimTK::Stage::Velocity);
  return m;
}

// A scene's system and initial state, for the whole machine's costs.
struct SceneBench {
  std::unique_ptr<flexmech::scene::SceneModel> scene;
  explicit SceneBench(const std::string& file, const std::vector<std::string>& overrides = {}) {
    auto doc = flexmech::scene::SceneDocument::load(std::string(FLEXMECH_EXAMPLE_SCENES_DIR) + "/" + file);
    for (const std::string& o : overrides) doc.applyOverride(o);
    scene = std::make_unique<flexmech::scene::SceneModel>(doc);
  }
};

void eval(benchmark::State& bs, Model& m) {
  SimTK::State s = m.state;
  for (auto _ : bs) {
    s.updQ()[0] += 1e-15;  // invalidates Position and every later stage
    m.system.realize(s, SimTK::Stage::Acceleration);
    benchmark::DoNotOptimize(s.getUDot()[0]);
  }
  bs.counters["nu"] = s.getNU();
}

void step(benchmark::State& bs, Model& m) {
  SimTK::RungeKuttaMersonIntegrator integ(m.system);
  integ.setFixedStepSize(1e-7);
  integ.setAccuracy(1e-6);
  integ.initialize(m.state);
  for (auto _ : bs) {
    integ.stepTo(integ.getTime() + 1e-7);
    benchmark::DoNotOptimize(integ.getState().getQ()[0]);
  }
  bs.counters["nu"] = m.state.getNU();
}

// The whole machine: one evaluation and one constrained RK-Merson step of 1e-7 s.
void sceneEval(benchmark::State& bs, const std::string& file, const std::vector<std::string>& overrides = {}) {
  SceneBench b(file, overrides);
  SimTK::State s = b.scene->getInitialState();
  for (auto _ : bs) {
    s.updQ()[0] += 1e-15;
    b.scene->getSystem().realize(s, SimTK::Stage::Acceleration);
    benchmark::DoNotOptimize(s.getUDot()[0]);
  }
  const SimTK::SimbodyMatterSubsystem& matter = b.scene->getSystem().getMatterSubsystem();
  bs.counters["nu"] = s.getNU();
  bs.counters["bodies"] = matter.getNumBodies();
  bs.counters["m"] = s.getNMultipliers();
}
void sceneStep(benchmark::State& bs, const std::string& file) {
  SceneBench b(file);
  SimTK::RungeKuttaMersonIntegrator integ(b.scene->getSystem());
  integ.setFixedStepSize(1e-7);
  integ.setConstraintTolerance(1e-8);
  integ.initialize(b.scene->getInitialState());
  for (auto _ : bs) {
    integ.stepTo(integ.getTime() + 1e-7);
    benchmark::DoNotOptimize(integ.getState().getQ()[0]);
  }
  bs.counters["nu"] = b.scene->getInitialState().getNU();
}

void BM_RodEval(benchmark::State& bs) { eval(bs, *makeRod(static_cast<int>(bs.range(0)))); }
void BM_ModalRodEval(benchmark::State& bs) { eval(bs, *makeModalRod(static_cast<int>(bs.range(0)))); }
void BM_ModalRodStep(benchmark::State& bs) { step(bs, *makeModalRod(static_cast<int>(bs.range(0)))); }
void BM_ModalShaftEval(benchmark::State& bs) { eval(bs, *makeShaft(40, static_cast<int>(bs.range(0)))); }
void BM_ModalShaftStep(benchmark::State& bs) { step(bs, *makeShaft(40, static_cast<int>(bs.range(0)))); }
void BM_SceneNodesEval(benchmark::State& bs) { sceneEval(bs, "paper_coupled.toml"); }
void BM_SceneModalEval(benchmark::State& bs) { sceneEval(bs, "paper_coupled_modal.toml"); }
// The speed goal's cheapest modal candidate (goal_harness.py): rod 8 modes, shafts 0.
void BM_SceneModalLeanEval(benchmark::State& bs) {
  sceneEval(bs, "paper_coupled_modal.toml", {"mechanism.rod.modes=8", "shafts[0].modes=0", "shafts[1].modes=0"});
}
void BM_SceneNodesStep(benchmark::State& bs) { sceneStep(bs, "paper_coupled.toml"); }
void BM_SceneModalStep(benchmark::State& bs) { sceneStep(bs, "paper_coupled_modal.toml"); }
void BM_RodStep(benchmark::State& bs) { step(bs, *makeRod(static_cast<int>(bs.range(0)))); }
void BM_ShaftEval(benchmark::State& bs) { eval(bs, *makeShaft(static_cast<int>(bs.range(0)))); }
void BM_ShaftStep(benchmark::State& bs) { step(bs, *makeShaft(static_cast<int>(bs.range(0)))); }

}  // namespace

BENCHMARK(BM_RodEval)->RangeMultiplier(2)->Range(2, 64)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RodStep)->RangeMultiplier(2)->Range(2, 64)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ShaftEval)->RangeMultiplier(2)->Range(2, 64)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ShaftStep)->RangeMultiplier(2)->Range(2, 64)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ModalRodEval)->RangeMultiplier(2)->Range(2, 16)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ModalRodStep)->RangeMultiplier(2)->Range(2, 16)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ModalShaftEval)->RangeMultiplier(2)->Range(2, 16)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ModalShaftStep)->RangeMultiplier(2)->Range(2, 16)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SceneNodesEval)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SceneModalEval)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SceneModalLeanEval)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SceneNodesStep)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SceneModalStep)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();

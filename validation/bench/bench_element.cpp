// Cost of the element layer: one element's matrices, assembly and modal analysis
// against the number of elements (Google Benchmark fits the growth exponent).
//
//   build/validation/bench_element [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include "flexmech/element/Element.h"

namespace fm = flexmech;

namespace {

const fm::BeamProperties& shaft() {
  static const fm::BeamProperties p =
      fm::BeamProperties::from(fm::Material::fromModuli(207e9, 79.5e9, 7800), fm::CrossSection::solidCircle(0.0185));
  return p;
}

void ElementStiffness(benchmark::State& state) {
  const fm::TimoshenkoElement e(0.0635, shaft());
  for (auto _ : state) benchmark::DoNotOptimize(e.calcStiffness());
}
BENCHMARK(ElementStiffness);

void ElementConsistentMass(benchmark::State& state) {
  const fm::TimoshenkoElement e(0.0635, shaft());
  for (auto _ : state) benchmark::DoNotOptimize(e.calcConsistentMass());
}
BENCHMARK(ElementConsistentMass);

void AssembleBeam(benchmark::State& state) {
  const fm::BeamModel model = fm::BeamModel::uniform(1.0, static_cast<int>(state.range(0)), shaft());
  for (auto _ : state) benchmark::DoNotOptimize(model.assemble(fm::kDefaultNodeMass));
  state.SetComplexityN(state.range(0));
}
BENCHMARK(AssembleBeam)->RangeMultiplier(2)->Range(4, 128)->Complexity();

void UndampedModesPlanar(benchmark::State& state) {
  fm::BeamModel model = fm::BeamModel::uniform(1.0, static_cast<int>(state.range(0)), shaft());
  model.setCarriedDofs({fm::Uy, fm::Rz});
  model.fix(0, fm::Uy);
  model.fix(model.getNumNodes() - 1, fm::Uy);
  const fm::SystemMatrices s = model.assemble(fm::MassRepresentation::Consistent);
  for (auto _ : state) benchmark::DoNotOptimize(fm::calcUndampedModes(s.M, s.K));
  state.SetComplexityN(state.range(0));
}
BENCHMARK(UndampedModesPlanar)->RangeMultiplier(2)->Range(4, 128)->Complexity();

void SpinningModes(benchmark::State& state) {
  fm::BeamModel model = fm::BeamModel::uniform(1.0, static_cast<int>(state.range(0)), shaft());
  model.setCarriedDofs({fm::Uy, fm::Uz, fm::Ry, fm::Rz});
  model.fix(0, {fm::Uy, fm::Uz});
  model.fix(model.getNumNodes() - 1, {fm::Uy, fm::Uz});
  const fm::SystemMatrices s = model.assemble(fm::MassRepresentation::Consistent);
  for (auto _ : state) benchmark::DoNotOptimize(fm::calcSpinningModes(s, 1000.0));
  state.SetComplexityN(state.range(0));
}
BENCHMARK(SpinningModes)->RangeMultiplier(2)->Range(4, 32)->Complexity();

}  // namespace

BENCHMARK_MAIN();

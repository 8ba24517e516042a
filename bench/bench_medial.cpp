// Benchmarks of stage 2, per model at the default density: the whole medial stage, the medial
// stage without re-meshing its sheets, and the bare CGAL Delaunay triangulation (the one its
// Voronoi analysis starts from) of the boundary samples at the spacing the stage settles on,
// with the number of those samples.
#include <benchmark/benchmark.h>

#include "bench_models.h"

#include <memory>

#include "geometry/geometry.h"
#include "medial/medial.h"
#include "medial/medial_internal.h"

using namespace mhx;

namespace {

struct Fixture : bench::LoadedModel {
  std::vector<medial::detail::Sample> samples;  ///< at the spacing the medial stage settles on
};

const Fixture& fixture(const std::string& input) {
  static std::map<std::string, Fixture> cache;
  auto it = cache.find(input);
  if (it != cache.end()) return it->second;
  Fixture& f = cache[input];
  f.load(input);
  const auto mo = medial::compute_medial_object(f.model, *f.exact, {});
  const auto gens = medial::detail::make_generators(f.model);
  f.samples = medial::detail::sample_boundary(f.model, *f.exact, gens, mo.spacing, 1);
  return f;
}

using bench::input_of;

void BM_Delaunay(benchmark::State& state) {
  const Fixture& f = fixture(input_of(static_cast<int>(state.range(0))));
  for (auto _ : state) benchmark::DoNotOptimize(medial::detail::delaunay_cells(f.samples));
  state.SetLabel(input_of(static_cast<int>(state.range(0))));
  state.counters["samples"] = static_cast<double>(f.samples.size());
}

void BM_MedialStage(benchmark::State& state) {
  const Fixture& f = fixture(input_of(static_cast<int>(state.range(0))));
  for (auto _ : state) benchmark::DoNotOptimize(medial::compute_medial_object(f.model, *f.exact, {}));
  state.SetLabel(input_of(static_cast<int>(state.range(0))));
  state.counters["samples"] = static_cast<double>(f.samples.size());
}

/// The medial stage without re-meshing the sheets (the Voronoi analysis and exact refinement).
void BM_MedialNoRemesh(benchmark::State& state) {
  const Fixture& f = fixture(input_of(static_cast<int>(state.range(0))));
  medial::MedialParams p;
  p.remesh = false;
  for (auto _ : state) benchmark::DoNotOptimize(medial::compute_medial_object(f.model, *f.exact, p));
  state.SetLabel(input_of(static_cast<int>(state.range(0))));
}

}  // namespace

BENCHMARK(BM_MedialNoRemesh)->DenseRange(0, 5)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Delaunay)->DenseRange(0, 5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MedialStage)->DenseRange(0, 5)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_MAIN();

// Benchmarks of stages 3–4 (frames, cross fields, singularity lines) beside the medial stage on
// the same model, and the scaling of one surface's cross-field solve with its number of vertices
// (three sample spacings).
#include <benchmark/benchmark.h>

#include "bench_models.h"

#include "crossfield/cross_field.h"
#include "frames/medial_frames.h"
#include "geometry/geometry.h"
#include "medial/medial.h"
#include "network/singularities.h"

using namespace mhx;

namespace {

using Fixture = bench::MedialFixture;
const Fixture& fixture(const std::string& input, double spacing = 0.02) { return bench::medial_fixture(input, spacing); }

using bench::input_of;

void BM_MedialStage(benchmark::State& state) {
  const Fixture& f = fixture(input_of(static_cast<int>(state.range(0))));
  for (auto _ : state) benchmark::DoNotOptimize(medial::compute_medial_object(f.model, *f.exact, {}));
  state.SetLabel(input_of(static_cast<int>(state.range(0))));
}

/// Stages 3–4 on the medial object of the same model.
void BM_Fields(benchmark::State& state) {
  const Fixture& f = fixture(input_of(static_cast<int>(state.range(0))));
  for (auto _ : state) {
    const auto frames = frames::fit_medial_frames(f.medial, f.model, *f.exact);
    const auto cross = crossfield::compute_cross_fields(f.medial, frames);
    benchmark::DoNotOptimize(network::find_singularities(f.medial, cross, f.model, *f.exact));
  }
  state.SetLabel(input_of(static_cast<int>(state.range(0))));
}

/// The cross field of the box's mid-surface (its largest sheet) at spacing
/// 0.04 / 0.02 / 0.01 of the diagonal: the solve should grow about linearly with the vertices.
void BM_CrossFieldScaling(benchmark::State& state) {
  const double spacing = 0.04 / static_cast<double>(1 << state.range(0));
  const Fixture& f = fixture("builtin:box", spacing);
  const auto frames = frames::fit_medial_frames(f.medial, f.model, *f.exact);
  std::size_t largest = 0;
  for (std::size_t s = 1; s < f.medial.surfaces.size(); ++s)
    if (f.medial.surfaces[s].points.size() > f.medial.surfaces[largest].points.size()) largest = s;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        crossfield::compute_surface_cross_field(f.medial, MedialSurfaceId(static_cast<int>(largest)), frames));
  state.counters["vertices"] = static_cast<double>(f.medial.surfaces[largest].points.size());
  state.counters["us_per_vertex"] = benchmark::Counter(
      static_cast<double>(f.medial.surfaces[largest].points.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetLabel("spacing " + std::to_string(spacing));
}

}  // namespace

BENCHMARK(BM_MedialStage)->DenseRange(0, 5)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_Fields)->DenseRange(0, 5)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_CrossFieldScaling)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();

// Benchmarks of stages 5–6 (streamlines, boundary lines, partition surfaces) beside the medial
// stage on the same model, with the number of traced pieces.
#include <benchmark/benchmark.h>

#include "bench_models.h"

#include "crossfield/cross_field.h"
#include "frames/medial_frames.h"
#include "network/singularities.h"
#include "network/streamlines.h"
#include "partition/partition.h"

using namespace mhx;

namespace {

/// Models with singularities, so that there is a network to trace.
std::string network_input(int i) {
  static const std::vector<std::string> inputs = {
      "builtin:half_disc", "builtin:plate_holes", "builtin:long_prism:n=5",
      std::string(MEDIALHEX_MODELS_DIR) + "/hexme/s07o_notch.step",
      std::string(MEDIALHEX_MODELS_DIR) + "/hexme/s09o_bridge.step",
      std::string(MEDIALHEX_MODELS_DIR) + "/hexme/i10o_simp.step"};
  return inputs[i];
}

struct Fields {
  frames::FrameSet frames;
  crossfield::CrossField cross;
  network::Singularities sing;
};

const Fields& fields(const bench::MedialFixture& f) {
  static std::map<const bench::MedialFixture*, Fields> cache;
  auto it = cache.find(&f);
  if (it != cache.end()) return it->second;
  Fields& out = cache[&f];
  out.frames = frames::fit_medial_frames(f.medial, f.model, *f.exact);
  out.cross = crossfield::compute_cross_fields(f.medial, out.frames);
  out.sing = network::find_singularities(f.medial, out.cross, f.model, *f.exact);
  return out;
}

void BM_MedialStage(benchmark::State& state) {
  const auto& f = bench::medial_fixture(network_input(static_cast<int>(state.range(0))));
  for (auto _ : state) benchmark::DoNotOptimize(medial::compute_medial_object(f.model, *f.exact, {}));
  state.SetLabel(network_input(static_cast<int>(state.range(0))));
}

/// Stages 5–6 on the fields of the same model, as the pipeline runs them (with the closer).
void BM_NetworkAndPartition(benchmark::State& state) {
  const auto& f = bench::medial_fixture(network_input(static_cast<int>(state.range(0))));
  const Fields& fl = fields(f);
  const network::Closer closer = [&](const network::LineNetwork& net) {
    return partition::closing_generators(f.medial, fl.sing, net, f.model, *f.exact);
  };
  std::size_t pieces = 0;
  for (auto _ : state) {
    const auto net = network::trace_network(f.medial, fl.cross, fl.sing, f.model, *f.exact, {}, closer);
    benchmark::DoNotOptimize(partition::build_partition(f.medial, fl.sing, net, f.model, *f.exact));
    pieces = net.streamlines.size();
  }
  state.counters["pieces"] = static_cast<double>(pieces);
  state.SetLabel(network_input(static_cast<int>(state.range(0))));
}

}  // namespace

BENCHMARK(BM_MedialStage)->DenseRange(0, 5)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_NetworkAndPartition)->DenseRange(0, 5)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_MAIN();

#include "pipeline_cache.h"

#include <map>
#include <memory>

namespace mhx::test {

namespace {

app::Options cached_options() {
  app::Options opt;
  opt.check_stride = 1;
  opt.keep_degenerate = true;
  return opt;
}

/// One cache per stage; each entry lives as long as the process.
template <class Make>
const app::Run& cached(std::map<std::string, std::unique_ptr<app::Run>>& cache, const std::string& key, Make make) {
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, std::make_unique<app::Run>(make())).first;
  return *it->second;
}

}  // namespace

const app::Run& medial_run(const std::string& input) {
  static std::map<std::string, std::unique_ptr<app::Run>> cache;
  return cached(cache, input, [&] { return app::run_medial(input, cached_options(), {}); });
}

const app::Run& fields_run(const std::string& input) {
  static std::map<std::string, std::unique_ptr<app::Run>> cache;
  return cached(cache, input, [&] {
    app::Run run = medial_run(input);
    app::add_fields(run, cached_options(), {});
    return run;
  });
}

const app::Run& network_run(const std::string& input) {
  static std::map<std::string, std::unique_ptr<app::Run>> cache;
  return cached(cache, input, [&] {
    app::Run run = fields_run(input);
    app::add_network(run, cached_options(), {});
    return run;
  });
}

const app::Run& pipeline_run(const std::string& input, bool fallbacks) {
  static std::map<std::string, std::unique_ptr<app::Run>> cache;
  return cached(cache, input + (fallbacks ? "" : " (first route only)"), [&] {
    app::Options opt = cached_options();
    opt.sweep_fallback = opt.corner_fallback = fallbacks;
    app::Run run = medial_run(input).medial.degeneracies.empty() ? network_run(input) : medial_run(input);
    app::add_blocks(run, opt, {});
    return run;
  });
}

const geometry::ExactGeometry& exact_of(const std::string& input) {
  static std::map<std::string, std::unique_ptr<geometry::ExactGeometry>> cache;
  auto it = cache.find(input);
  if (it == cache.end()) {
    const app::Run& run = medial_run(input);
    it = cache.emplace(input, std::make_unique<geometry::ExactGeometry>(run.solid, run.boundary)).first;
  }
  return *it->second;
}

}  // namespace mhx::test

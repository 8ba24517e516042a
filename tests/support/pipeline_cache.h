// The pipeline's stages on a model, run once per test binary and kept for all its tests.
#pragma once
#include <string>

#include "app/pipeline.h"

namespace mhx::test {

/// \brief Stages 1–2 on `input`, every medial point checked against the exact boundary; a medial
/// object degenerate somewhere is kept, not thrown.
const app::Run& medial_run(const std::string& input);
/// \brief Stages 1–4, from the cached stages 1–2.
const app::Run& fields_run(const std::string& input);
/// \brief Stages 1–6, from the cached stages 1–4.
const app::Run& network_run(const std::string& input);
/// \brief Stages 1–7 (from the cached stages 1–6, or 1–2 where the medial object is degenerate
/// at cylinders); `fallbacks` false: the first route only.
const app::Run& pipeline_run(const std::string& input, bool fallbacks = true);
/// \brief A run's point, or length (`dimension` 1), area (2) or volume (3), in the model's own
/// units: the stages work on the normalised solid, the tests state the built-ins' dimensions.
inline geometry::Vec3 in_model(const app::Run& run, const geometry::Vec3& p) {
  return run.solid.normalisation.to_model(p);
}
inline double in_model(const app::Run& run, double value, int dimension = 1) {
  return run.solid.normalisation.to_model(value, dimension);
}

/// \brief The exact geometry of a cached run's solid.
const geometry::ExactGeometry& exact_of(const std::string& input);

}  // namespace mhx::test

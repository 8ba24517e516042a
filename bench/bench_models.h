// The models every benchmark measures, by index (the same six in each, for side-by-side tables).
#pragma once
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "geometry/geometry.h"
#include "medial/medial.h"

namespace mhx::bench {

/// Input i of the benchmark set: three built-ins and three HexMe models.
inline std::string input_of(int i) {
  static const std::vector<std::string> inputs = {
      "builtin:box", "builtin:l_bracket", "builtin:plate_holes",
      std::string(MEDIALHEX_MODELS_DIR) + "/hexme/s01o_cube.step",
      std::string(MEDIALHEX_MODELS_DIR) + "/hexme/s07o_notch.step",
      std::string(MEDIALHEX_MODELS_DIR) + "/hexme/i10o_simp.step"};
  return inputs[i];
}

/// A loaded solid with its boundary model and exact geometry. Fill it in place and do not
/// move it afterwards: ExactGeometry keeps a pointer to the model.
struct LoadedModel {
  geometry::Solid solid;
  geometry::BoundaryModel model;
  std::unique_ptr<geometry::ExactGeometry> exact;
  void load(const std::string& input) {
    solid = geometry::load_solid(input);
    model = geometry::build_boundary_model(solid);
    exact = std::make_unique<geometry::ExactGeometry>(solid, model);
  }
};

/// A loaded model with its medial object at the given spacing, computed once per process.
struct MedialFixture : LoadedModel {
  medial::MedialObject medial;
};
inline const MedialFixture& medial_fixture(const std::string& input, double spacing = 0.02) {
  static std::map<std::pair<std::string, double>, MedialFixture> cache;
  const auto key = std::make_pair(input, spacing);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  MedialFixture& f = cache[key];
  f.load(input);
  medial::MedialParams p;
  p.spacing = spacing;
  f.medial = medial::compute_medial_object(f.model, *f.exact, p);
  return f;
}

}  // namespace mhx::bench

// Shared helpers for the tests: where the models are, and a cached medial run per model.
#pragma once
#include <unistd.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "app/pipeline.h"

namespace mhx::test {

inline std::string model_path(const std::string& file) { return std::string(MEDIALHEX_MODELS_DIR) + "/" + file; }

/// A path in the temporary directory that is this process's own (CTest runs tests in parallel,
/// and two checkouts' test runs may share the directory): `name` prefixed with the process id.
inline std::filesystem::path temp_path(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("medialhex_" + std::to_string(::getpid()) + "_" + name);
}

/// Built-in model specs every stage is tested on.
inline std::vector<std::string> builtin_specs() {
  return {"builtin:box",        "builtin:long_prism", "builtin:short_prism", "builtin:plate_holes",
          "builtin:half_disc",  "builtin:disc",       "builtin:block_hole",  "builtin:l_bracket",
          "builtin:plate_boss", "builtin:long_prism:n=5", "builtin:short_prism:n=5", "builtin:flip_prism",
          "builtin:disc_boss",  "builtin:plate_cyl_boss", "builtin:short_prism:n=6",
          "builtin:long_prism:n=6"};
}

/// HexMe models whose medial object is generic (no finite contact), as files in models/hexme.
inline std::vector<std::string> hexme_generic() {
  return {"s01o_cube.step",   "s02o_prism.step",         "s03o_pentagon.step",  "s04o_tetrahedron.step",
          "s05o_cube_sphere.step", "s06o_dodecahedron.step", "s07o_notch.step", "s09o_bridge.step",
          "s10o_cyl_cutsphere.step", "s14o_cube_corner_sub_sphere.step", "i10o_simp.step"};
}

/// HexMe models whose medial object is degenerate (axis, centre, circle, blended edges).
inline std::vector<std::string> hexme_degenerate() {
  return {"s08o_cross_cyls_dr.step", "s11o_cube_cyl.step", "s12o_cube_rounded_1.step", "s13o_cube_rounded_2.step",
          "s15o_cylinder.step",      "s16o_torus.step",    "s17o_sphere.step"};
}

/// Runs stages 1–2 once per input and keeps the result for the other tests of the binary.
inline const app::MedialRun& medial_run(const std::string& input) {
  static std::map<std::string, app::MedialRun> cache;
  auto it = cache.find(input);
  if (it == cache.end()) {
    app::MedialOptions opt;
    opt.check_stride = 1;
    it = cache.emplace(input, app::run_medial(input, opt, {})).first;
  }
  return it->second;
}

}  // namespace mhx::test

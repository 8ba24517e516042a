// Shared helpers for the tests: where the models are, the model sets, per-process temporary paths.
#pragma once
#include <unistd.h>

#include <cctype>
#include <filesystem>
#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

namespace mhx::test {

inline std::string model_path(const std::string& file) { return std::string(MEDIALHEX_MODELS_DIR) + "/" + file; }

/// A path in the temporary directory that is this process's own (CTest runs tests in parallel,
/// and two checkouts' test runs may share the directory): `name` prefixed with the process id.
inline std::filesystem::path temp_path(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("medialhex_" + std::to_string(::getpid()) + "_" + name);
}

/// Lines of a run's stderr that are errors (progress lines start with "[medialhex]").
inline std::vector<std::string> error_lines(const std::string& err) {
  std::vector<std::string> lines;
  std::istringstream is(err);
  for (std::string l; std::getline(is, l);)
    if (l.rfind("[medialhex]", 0) != 0 && !l.empty()) lines.push_back(l);
  return lines;
}

/// Built-in model specs every stage is tested on.
inline std::vector<std::string> builtin_specs() {
  return {"builtin:box",        "builtin:long_prism", "builtin:short_prism", "builtin:plate_holes",
          "builtin:half_disc",  "builtin:disc",       "builtin:block_hole",  "builtin:l_bracket",
          "builtin:plate_boss", "builtin:long_prism:n=5", "builtin:short_prism:n=5", "builtin:flip_prism",
          "builtin:disc_boss",  "builtin:plate_cyl_boss", "builtin:short_prism:n=6",
          "builtin:long_prism:n=6"};
}

/// HexMe models whose medial object is generic (no finite contact), as paths.
inline std::vector<std::string> hexme_generic() {
  std::vector<std::string> out;
  for (const char* m : {"s01o_cube.step", "s02o_prism.step", "s03o_pentagon.step", "s04o_tetrahedron.step",
                        "s05o_cube_sphere.step", "s06o_dodecahedron.step", "s07o_notch.step", "s09o_bridge.step",
                        "s10o_cyl_cutsphere.step", "s14o_cube_corner_sub_sphere.step", "i10o_simp.step"})
    out.push_back(model_path(std::string("hexme/") + m));
  return out;
}

/// HexMe models whose medial object is degenerate (axis, centre, circle, blended edges), as paths.
inline std::vector<std::string> hexme_degenerate() {
  std::vector<std::string> out;
  for (const char* m : {"s08o_cross_cyls_dr.step", "s11o_cube_cyl.step", "s12o_cube_rounded_1.step",
                        "s13o_cube_rounded_2.step", "s15o_cylinder.step", "s16o_torus.step", "s17o_sphere.step"})
    out.push_back(model_path(std::string("hexme/") + m));
  return out;
}

/// The models this test binary runs its every-model tests on: the built-in models in the
/// `model` binary, the generic HexMe models in the `hexme` binary (support/model_set_*.cpp).
std::vector<std::string> models();

/// models() without those whose name contains one of `left_out`.
std::vector<std::string> models_except(std::initializer_list<const char*> left_out);

/// A short test-name suffix for a model spec or path ("s01o_cube", "long_prism_n_5").
inline std::string model_name(const std::string& input) {
  std::string name = input.rfind("builtin:", 0) == 0 ? input.substr(8) : std::filesystem::path(input).stem().string();
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

}  // namespace mhx::test

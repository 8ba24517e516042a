// The models every benchmark measures, by index (the same six in each, for side-by-side tables).
#pragma once
#include <string>
#include <vector>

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

}  // namespace mhx::bench

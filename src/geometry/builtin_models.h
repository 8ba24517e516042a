// Built-in parametric solids (`builtin:NAME[:key=value,...]`), so that users and tests have
// models without files. Built with OpenCASCADE in builtin_models.cpp.
#pragma once
#include <string>
#include <vector>

namespace mhx::geometry {

struct BuiltinParam {
  std::string key;
  double default_value;
  std::string help;
};

struct BuiltinModel {
  std::string name;
  std::string description;
  std::vector<BuiltinParam> params;
};

/// \brief Every built-in model with its parameters and defaults, in a fixed order.
const std::vector<BuiltinModel>& builtin_models();

}  // namespace mhx::geometry

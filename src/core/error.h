// Typed errors: every failure says which stage failed and why; the CLI maps them to exit codes.
#pragma once
#include <stdexcept>
#include <string>

namespace mhx {

/// \brief The input cannot be used (missing/garbage file, no solid, bad parameter). Exit code 3.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// \brief A pipeline stage could not produce its result on a valid input. Exit code 4.
struct StageError : std::runtime_error {
  StageError(std::string stage_name, const std::string& what)
      : std::runtime_error(stage_name + ": " + what), stage(std::move(stage_name)) {}
  std::string stage;
};

}  // namespace mhx

// Per-run context handed to every stage: progress reporting and logging, no global state.
#pragma once
#include <functional>
#include <string>
#include <string_view>

namespace mhx {

/// \brief Callbacks a stage uses to tell the caller what it is doing. All may be empty.
struct Context {
  /// Called with a stage/step name and a fraction in [0,1] during long steps.
  std::function<void(std::string_view step, double fraction)> progress;
  /// Called with one informational line (no trailing newline).
  std::function<void(std::string_view line)> log;

  void report(std::string_view step, double fraction) const {
    if (progress) progress(step, fraction);
  }
  void info(std::string_view line) const {
    if (log) log(line);
  }
};

}  // namespace mhx

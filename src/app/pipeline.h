// The pipeline as a library: each command runs its stages in order, gathers per-stage
// statistics into one JSON report, and writes its outputs into a folder atomically.
#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/context.h"
#include "geometry/geometry.h"
#include "medial/medial.h"

namespace mhx::app {

struct MedialOptions {
  geometry::BoundaryParams boundary;
  medial::MedialParams medial;
  /// Check every n-th medial point against BRepExtrema for medial.max_radius_error (1 = all).
  int check_stride = 1;
};

/// Everything stage 1–2 produced, for callers (tests, later stages) that want the data.
struct MedialRun {
  geometry::Solid solid;
  geometry::BoundaryModel boundary;
  medial::MedialObject medial;
  nlohmann::json report;
};

/// \brief Stages 1–2 on `input`. Throws InputError / StageError.
MedialRun run_medial(const std::string& input, const MedialOptions& options, const Context& ctx);

/// \brief Stages 1–2, then writes the VTK files and report.json into `outdir` (whole or not at all).
nlohmann::json medial_command(const std::string& input, const std::string& outdir, const MedialOptions& options,
                              const Context& ctx);

}  // namespace mhx::app

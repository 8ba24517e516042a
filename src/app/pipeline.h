// The pipeline as a library: each command runs its stages in order, gathers per-stage
// statistics into one JSON report, and writes its outputs into a folder atomically.
#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/context.h"
#include "geometry/geometry.h"
#include "medial/medial.h"
#include "crossfield/cross_field.h"
#include "frames/medial_frames.h"
#include "network/singularities.h"
#include "network/streamlines.h"
#include "partition/partition.h"
#include "geometry/ruled_faces.h"
#include "decompose/decompose.h"
#include "hexmesh/gmsh_mesher.h"

namespace mhx::app {

struct MedialOptions {
  geometry::BoundaryParams boundary;
  medial::MedialParams medial;
  /// Check every n-th medial point against BRepExtrema for medial.max_radius_error (1 = all).
  int check_stride = 1;
  /// Return a medial object that is degenerate somewhere (`medial.degeneracies` set) instead of
  /// throwing: for `run`, which meshes such solids another way.
  bool keep_degenerate = false;
};

/// Everything stage 1–2 produced, for callers (tests, later stages) that want the data.
struct MedialRun {
  geometry::Solid solid;
  geometry::BoundaryModel boundary;
  medial::MedialObject medial;
  nlohmann::json report;
};

/// \brief Stages 1–2 on `input`. Throws InputError / StageError (also for a degenerate medial
/// object, unless `options.keep_degenerate`).
MedialRun run_medial(const std::string& input, const MedialOptions& options, const Context& ctx);

/// \brief Stages 1–2, then writes the VTK files and report.json into `outdir` (whole or not at all).
nlohmann::json medial_command(const std::string& input, const std::string& outdir, const MedialOptions& options,
                              const Context& ctx);

/// Everything stages 1–4 produced.
struct FieldsRun {
  MedialRun medial;
  frames::FrameSet frames;
  crossfield::CrossField crossfield;
  network::Singularities singularities;
  nlohmann::json& report() { return medial.report; }
};

struct FieldsOptions {
  MedialOptions medial;
  crossfield::CrossFieldParams crossfield;
  network::SingularityParams singularities;
};

/// \brief Stages 1–4 on `input`: medial object, frames, cross fields, singularity lines.
FieldsRun run_fields(const std::string& input, const FieldsOptions& options, const Context& ctx);
/// \brief Stages 3–4 on the result of stages 1–2.
FieldsRun run_fields(MedialRun medial, const FieldsOptions& options, const Context& ctx);

/// \brief Stages 1–4, then writes the stage 1–2 files, the field files and report.json.
nlohmann::json fields_command(const std::string& input, const std::string& outdir, const FieldsOptions& options,
                              const Context& ctx);

/// Everything stages 1–6 produced.
struct NetworkRun {
  FieldsRun fields;
  network::LineNetwork network;
  partition::Partition partition;
  geometry::FaceSet partition_faces;   ///< the partition surfaces' strips as OpenCASCADE ruled faces
  nlohmann::json& report() { return fields.report(); }
};

struct NetworkOptions {
  FieldsOptions fields;
  network::NetworkParams network;
  /// The OpenCASCADE partition faces follow their strips to this fraction of the diagonal
  /// (fewer spans: the splitter's cost grows with them).
  double face_tolerance = 1e-3;
};

/// \brief Stages 1–6: up to the line network, boundary lines and partition surfaces.
NetworkRun run_network(const std::string& input, const NetworkOptions& options, const Context& ctx);
/// \brief Stages 5–6 on the result of stages 1–4.
NetworkRun run_network(FieldsRun fields, const NetworkOptions& options, const Context& ctx);

/// \brief Stages 1–6, then writes every stage's files and report.json.
nlohmann::json network_command(const std::string& input, const std::string& outdir, const NetworkOptions& options,
                               const Context& ctx);

/// Everything the whole pipeline (stages 1–7) produced.
struct PipelineRun {
  NetworkRun network;
  decompose::Decomposition blocks;
  std::optional<hexmesh::BlockMesh> mesh;  ///< empty when stage 7 stopped
  hexmesh::MeshQuality quality;
  std::string failure;  ///< why stage 7 stopped ("stage: message"); empty when it did not
  /// False when the medial object was degenerate at cylinders: stages 3–6 were skipped and the
  /// solid cut by an O-grid around their axes (decompose/axis_cuts.h); `network` then holds
  /// only stages 1–2.
  bool medial_route = true;
  nlohmann::json& report() { return network.report(); }
};

struct RunOptions {
  NetworkOptions network;
  decompose::DecomposeParams decompose;
  hexmesh::HexMeshParams mesh;
  /// When the decomposition fails on a 2.5D part, mesh it by the sweep route instead
  /// (hexmesh/sweep_mesher.h).
  bool sweep_fallback = true;
  /// When the sweep route does not apply either, split a convex polyhedron with three faces at
  /// every corner into one block per corner (decompose/corner_cuts.h).
  bool corner_fallback = true;
  /// Split only partition surfaces that can close regions: when some end inside the solid
  /// (`partition.open_border`) or two cross without sharing a line (`partition.crossings`),
  /// the split cannot give blocks, and is skipped (it can take minutes on curved parts) with a
  /// decompose error naming the surfaces.
  bool skip_open_partitions = true;
};

/// \brief Stages 1–7. A failure in stage 7 (a region that is not a block, a block Gmsh cannot
/// mesh) does not throw: it is kept in `failure` with the earlier stages' results.
PipelineRun run_pipeline(const std::string& input, const RunOptions& options, const Context& ctx);

/// \brief Stages 1–7, then writes every stage's files, blocks.step/.vtu, mesh.msh/.vtu and
/// report.json. When stage 7 stopped, writes what the earlier stages made and then throws its
/// StageError.
nlohmann::json run_command(const std::string& input, const std::string& outdir, const RunOptions& options,
                           const Context& ctx);

}  // namespace mhx::app

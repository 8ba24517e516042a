// The pipeline's data model: every stage's parameters in one Options, and every stage's result
// side by side in one Run, filled in stage order (docs/architecture.md).
#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "crossfield/cross_field.h"
#include "decompose/decompose.h"
#include "frames/medial_frames.h"
#include "geometry/geometry.h"
#include "geometry/ruled_faces.h"
#include "hexmesh/export.h"
#include "hexmesh/gmsh_mesher.h"
#include "hexmesh/groups.h"
#include "medial/medial.h"
#include "network/singularities.h"
#include "network/streamlines.h"
#include "partition/partition.h"

namespace mhx::app {

/// \brief Every stage's parameters; each Params struct documents its own defaults.
struct Options {
  geometry::BoundaryParams boundary;  ///< stage 1
  medial::MedialParams medial;        ///< stage 2
  /// Check every n-th medial point against the exact boundary for medial.max_radius_error (1 = all).
  int check_stride = 1;
  /// Keep a medial object that is degenerate somewhere (`medial.degeneracies` set) instead of
  /// throwing: `run` meshes solids degenerate only at cylinders by the axis O-grid route.
  bool keep_degenerate = false;
  crossfield::CrossFieldParams crossfield;   ///< stages 3–4
  network::SingularityParams singularities;  ///< stage 4
  network::NetworkParams network;            ///< stage 5
  /// Stage 6: the OpenCASCADE partition faces follow their strips to this fraction of the
  /// diagonal (fewer spans: the splitter's cost grows with them).
  double face_tolerance = 1e-3;
  decompose::DecomposeParams decompose;  ///< stage 7
  hexmesh::HexMeshParams mesh;           ///< stage 7
  /// Formats the mesh is written in besides mesh.vtu (hexmesh/export.h).
  std::vector<hexmesh::MeshFormat> formats{hexmesh::MeshFormat::Msh41};
  /// Stage 7's fallback routes (app/routes.h) where the first route gives no mesh: the solid
  /// as one block and the sweep route (2.5D parts)...
  bool sweep_fallback = true;
  /// ... and the corner route (a convex polyhedron with three faces at every corner).
  bool corner_fallback = true;
  /// Split only partition surfaces that can close regions: when some end inside the solid
  /// (`partition.open_border`) or two cross without sharing a line (`partition.crossings`),
  /// the split cannot give blocks, and the medial route stops without it (it can take minutes
  /// on curved parts).
  bool skip_open_partitions = true;
};

/// What came of one stage-7 route (app/routes.h).
enum class RouteOutcome {
  Meshed,         ///< its mesh is the run's
  Outranked,      ///< it meshed, but another route's mesh is better
  Failed,         ///< it was tried and stopped
  NotApplicable,  ///< the solid is not of its kind
};
std::string to_string(RouteOutcome outcome);

/// One stage-7 route tried: report key `routes`, in the order tried.
struct RouteAttempt {
  std::string name;
  RouteOutcome outcome = RouteOutcome::Failed;
  std::string reason;  ///< why it failed, did not apply or was outranked; empty when meshed
  double seconds = 0;
};

/// \brief What the pipeline made, one group of members per stage. A command fills the stages it
/// runs; later members stay empty.
struct Run {
  nlohmann::json report;  ///< report.json: per-stage counts, measures and times

  // Stage 1: the solid and its boundary model.
  geometry::Solid solid;
  geometry::BoundaryModel boundary;
  // Stage 2: the medial object.
  medial::MedialObject medial;
  // Stages 3–4: frames on medial edges and vertices, cross fields, singularity lines.
  frames::FrameSet frames;
  crossfield::CrossField crossfield;
  network::Singularities singularities;
  // Stage 5: the line network.
  network::LineNetwork network;
  // Stage 6: boundary lines and partition surfaces, and the surfaces' strips as OpenCASCADE faces.
  partition::Partition partition;
  geometry::FaceSet partition_faces;
  // Stage 7: the routes tried, the blocks and their hex mesh.
  /// False when the medial object was degenerate at cylinders: stages 3–6 were skipped and the
  /// first route is the axis O-grid (decompose/axis_cuts.h).
  bool medial_route = true;
  std::vector<RouteAttempt> routes;
  decompose::Decomposition blocks;
  std::optional<hexmesh::BlockMesh> mesh;  ///< empty when stage 7 stopped (kept when only its checks failed)
  hexmesh::MeshQuality quality;
  hexmesh::MeshGroups groups;         ///< the mesh's physical groups (per CAD face and edge, per block)
  std::optional<StageError> failure;  ///< why stage 7 stopped; none when it did not
};

}  // namespace mhx::app

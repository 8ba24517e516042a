// Stage 7's routes: the ways of cutting the solid into blocks and meshing them (the medial split,
// the axis O-grid, the solid as one block, the sweep, the corner blocks), each returning its mesh
// or the reason it has none. The pipeline tries them in order (docs/method.md, stage 7).
#pragma once
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/run.h"
#include "core/context.h"
#include "core/error.h"

namespace mhx::app {

/// What the routes cut and mesh: stages 1–2's solid, and the first route's cut faces.
struct RouteInput {
  const Run& run;
  const geometry::FaceSet& cuts;          ///< the partition surfaces' faces, or the axis O-grid's
  const partition::Partition* partition;  ///< stage 6's result on the medial route, else null
};

/// A route's blocks and conformal mesh of the whole solid.
struct RouteMesh {
  decompose::Decomposition blocks;
  hexmesh::BlockMesh mesh;
  hexmesh::MeshQuality quality;
  nlohmann::json details = nlohmann::json::object();  ///< the route's own report entries (e.g. sweep axis)
};

/// What trying one route gave: a mesh (`outcome` Meshed), or the reason there is none.
struct RouteResult {
  RouteOutcome outcome = RouteOutcome::Failed;
  std::string reason;               ///< why there is no mesh, as the report says it
  std::optional<StageError> error;  ///< the failure (outcome Failed), with its stage
  std::optional<RouteMesh> mesh;
  /// A mesh with inverted hexes or non-conformal faces: no mesh, the route's failure (kept to be
  /// looked at when no route meshes).
  std::optional<RouteMesh> rejected;
  /// The regions of a split that gave no blocks, to be looked at (the first route's are written).
  std::optional<decompose::Decomposition> regions;
  double split_s = 0;               ///< wall time cutting and classifying regions
  double mesh_s = 0;                ///< wall time meshing them
};

/// One stage-7 route.
struct Route {
  std::string name;        ///< as in the report: "medial", "axis O-grid", "one block", "sweep", "corner blocks"
  std::string report_key;  ///< its report object ("sweep", …); empty for the first route
  /// Report entry naming why it did not mesh when it failed, and when it did not apply or was
  /// outranked ("why_not"); empty: no entry unless it is chosen.
  std::string failed_key;
  /// Tried even when an earlier route's mesh is kept, if that mesh is one uncut block (the
  /// sweep: a better mesh of the same single block).
  bool rivals_one_block = false;
  std::function<RouteResult(const RouteInput&, const Options&, const Context&)> attempt;
};

/// \brief The routes `run` tries, in order: the first (the medial split, or the axis O-grid
/// when `medial_route` is false), then the fallbacks the options allow.
std::vector<Route> stage7_routes(bool medial_route, const Options& options);

/// \brief Why a mesh is not one: its inverted hexes (naming their blocks) and non-conformal
/// faces; empty when it has neither.
std::string invalid_mesh_reason(const hexmesh::HexMesh& mesh, const hexmesh::MeshQuality& q);

/// \brief A route's mesh that invalid_mesh_reason rejects becomes its failure (stage "hexmesh"),
/// the mesh moved to `rejected`, so that the next route is tried.
void reject_invalid_mesh(RouteResult& result);

/// \brief Whether mesh quality a beats b: a better worst hex (by more than 0.01), else a better mean.
bool better(const hexmesh::MeshQuality& a, const hexmesh::MeshQuality& b);

/// \brief The report entry `blocks` of a decomposition (counts, reasons, cut statistics).
nlohmann::json blocks_report(const decompose::Decomposition& d);

}  // namespace mhx::app

#include "app/routes.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <set>
#include <sstream>

#include "core/error.h"
#include "decompose/corner_cuts.h"
#include "hexmesh/sweep_mesher.h"

namespace mhx::app {

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

hexmesh::MeshQuality quality_of(const Run& medial, const hexmesh::BlockMesh& mesh) {
  geometry::ExactGeometry exact(medial.solid, medial.boundary);
  return hexmesh::assess_quality(
      mesh.mesh, [&](const geometry::Vec3& p) { return exact.distance_to_boundary_fast(p); }, 0.25 * mesh.size);
}

/// A decompose or hexmesh stage error as the route's failure; other errors are not the route's.
RouteResult failed(const StageError& e, RouteResult partial) {
  if (e.stage != "decompose" && e.stage != "hexmesh") throw e;
  partial.outcome = RouteOutcome::Failed;
  partial.reason = e.what();
  partial.error = e;
  return partial;
}

/// Splits the solid by `cuts`, classifies the regions and meshes the blocks. A failed split, a
/// region that is neither mappable nor swept, or a block the mesher cannot mesh is the route's
/// failure; `regions` then holds the regions, to be looked at.
RouteResult split_and_mesh(const Run& medial, const geometry::FaceSet& cuts, const Options& options,
                           const Context& ctx) {
  RouteResult out;
  const auto t_split = std::chrono::steady_clock::now();
  std::optional<decompose::Decomposition> split;
  try {
    // A split that fails outright (the splitter at every fuzzy value) fails this route only.
    split = decompose::decompose_solid(medial.solid, medial.boundary, cuts, options.decompose, ctx);
  } catch (const StageError& e) {
    out.split_s = seconds_since(t_split);
    return failed(e, std::move(out));
  }
  out.split_s = seconds_since(t_split);
  decompose::Decomposition& d = *split;
  try {
    if (!d.problem.empty()) throw StageError("decompose", d.problem);
    if (const int other = d.count(decompose::BlockKind::Other); other > 0) {
      const auto& b = *std::find_if(d.blocks.begin(), d.blocks.end(),
                                    [](const decompose::Block& x) { return x.kind == decompose::BlockKind::Other; });
      throw StageError("decompose", "region " + std::to_string(b.id.value) + " is not a block (" + b.why + "); " +
                                        std::to_string(other) + " of " + std::to_string(d.blocks.size()) +
                                        " regions are neither mappable nor swept");
    }
    const auto t_mesh = std::chrono::steady_clock::now();
    hexmesh::BlockMesh mesh = hexmesh::mesh_blocks(d, medial.boundary.diagonal, options.mesh, ctx);
    out.mesh_s = seconds_since(t_mesh);
    const hexmesh::MeshQuality q = quality_of(medial, mesh);
    out.mesh = RouteMesh{std::move(d), std::move(mesh), q};
    out.outcome = RouteOutcome::Meshed;
    return out;
  } catch (const StageError& e) {
    out.regions = std::move(d);
    return failed(e, std::move(out));
  }
}

/// The partition surfaces can close regions only when none ends inside the solid and no two
/// cross without sharing a line; otherwise the split cannot give blocks (and can take minutes
/// on curved parts). The reason it cannot, or empty.
std::string why_partition_cannot_close(const partition::Partition& p, double diagonal,
                                       const geometry::Normalisation& to_model) {
  if (const auto& ob = p.open; ob.length > 0) {
    const geometry::Vec3 at = to_model.to_model(ob.worst_at);
    std::ostringstream msg;
    msg << "partition surface " << ob.worst_surface << " ends inside the solid (at " << at.x() << ", " << at.y()
        << ", " << at.z() << ", " << ob.worst / diagonal
        << " of the diagonal from the boundary and every other partition surface; " << ob.length / diagonal
        << " diagonals of partition border end so), so the partition surfaces cannot close the regions; not split";
    return msg.str();
  }
  if (const auto& x = p.crossings; !x.empty())
    return "partition surfaces " + std::to_string(x.front().first.value) + " and " +
           std::to_string(x.front().second.value) + " cross without sharing a line (" + std::to_string(x.size()) +
           " such pairs), so the regions they cut are not blocks; not split";
  return {};
}

/// The medial route: the solid split by its partition surfaces.
RouteResult medial_split(const RouteInput& in, const Options& options, const Context& ctx) {
  if (options.skip_open_partitions && in.partition) {
    const auto t = std::chrono::steady_clock::now();
    if (std::string why = why_partition_cannot_close(*in.partition, in.run.boundary.diagonal, in.run.solid.normalisation); !why.empty()) {
      RouteResult out = failed(StageError("decompose", why), {});
      out.split_s = seconds_since(t);
      return out;
    }
  }
  return split_and_mesh(in.run, in.cuts, options, ctx);
}

/// The solid as one block, uncut (a twisted or tapered sweep, a warped box): it applies when the
/// solid is one mappable or swept region.
RouteResult one_block(const RouteInput& in, const Options& options, const Context& ctx) {
  Options uncut = options;
  uncut.decompose.cut_concave = false;
  uncut.decompose.cut_holes = false;
  RouteResult out = split_and_mesh(in.run, geometry::FaceSet{}, uncut, ctx);
  out.regions.reset();  // the uncut solid's region is not the one to look at
  if (!out.mesh) {
    if (out.error && out.error->stage == "decompose") {  // the uncut solid is no block: not of its kind
      out.outcome = RouteOutcome::NotApplicable;
      out.error.reset();
    }
    return out;
  }
  if (out.mesh->blocks.blocks.size() != 1) {
    out.reason = "the uncut solid is " + std::to_string(out.mesh->blocks.blocks.size()) + " regions";
    out.outcome = RouteOutcome::NotApplicable;
    out.mesh.reset();
    return out;
  }
  out.mesh->details = {{"kind", decompose::to_string(out.mesh->blocks.blocks[0].kind)}};
  return out;
}

/// The sweep route (hexmesh/sweep_mesher.h): applies to 2.5D parts.
RouteResult sweep(const RouteInput& in, const Options& options, const Context& ctx) {
  RouteResult out;
  const auto t = std::chrono::steady_clock::now();
  try {
    std::string why_not;
    auto swept = hexmesh::sweep_mesh(in.run.solid, in.run.boundary, options.mesh, why_not, ctx);
    out.mesh_s = seconds_since(t);
    if (!swept) {
      out.outcome = RouteOutcome::NotApplicable;
      out.reason = why_not;
      return out;
    }
    const hexmesh::MeshQuality q = quality_of(in.run, swept->mesh);
    nlohmann::json details = {{"axis", {swept->axis.x(), swept->axis.y(), swept->axis.z()}},
                              {"levels", swept->levels},
                              {"cells", swept->cells}};
    out.mesh = RouteMesh{std::move(swept->blocks), std::move(swept->mesh), q, std::move(details)};
    out.outcome = RouteOutcome::Meshed;
    return out;
  } catch (const StageError& e) {
    out.mesh_s = seconds_since(t);
    return failed(e, std::move(out));
  }
}

/// The corner route (decompose/corner_cuts.h): a convex polyhedron with three faces at every
/// corner, one block per corner.
RouteResult corner_blocks(const RouteInput& in, const Options& options, const Context& ctx) {
  std::string why_not;
  const auto cuts = decompose::corner_cuts(in.run.boundary, why_not);
  if (!cuts) {
    RouteResult out;
    out.outcome = RouteOutcome::NotApplicable;
    out.reason = why_not;
    return out;
  }
  RouteResult out = split_and_mesh(in.run, *cuts, options, ctx);
  out.regions.reset();
  if (out.mesh) out.mesh->details = {{"cut_faces", cuts->size()}};
  return out;
}

}  // namespace

std::vector<Route> stage7_routes(bool medial_route, const Options& options) {
  std::vector<Route> routes;
  routes.push_back({medial_route ? "medial" : "axis O-grid", "", "", false, medial_split});
  if (!options.sweep_fallback) return routes;
  routes.push_back({"one block", "one_block", "", false, one_block});
  routes.push_back({"sweep", "sweep", "why_not", true, sweep});
  if (options.corner_fallback) routes.push_back({"corner blocks", "corners", "failed", false, corner_blocks});
  return routes;
}

std::string invalid_mesh_reason(const hexmesh::HexMesh& mesh, const hexmesh::MeshQuality& q) {
  if (q.inverted == 0 && q.nonconformal_faces == 0) return {};
  std::set<int> bad;
  for (size_t e = 0; e < mesh.hexes.size(); ++e) {
    std::array<geometry::Vec3, 8> x;
    for (int j = 0; j < 8; ++j) x[j] = mesh.nodes[mesh.hexes[e][j]];
    if (hexmesh::scaled_jacobian(x) <= 0) bad.insert(mesh.block[e].value);
  }
  std::string which;
  for (int b : bad) which += (which.empty() ? "" : ", ") + std::to_string(b);
  return std::to_string(q.inverted) + " inverted hexes" + (which.empty() ? "" : " (blocks " + which + ")") + " and " +
         std::to_string(q.nonconformal_faces) + " non-conformal faces";
}

void reject_invalid_mesh(RouteResult& result) {
  if (!result.mesh) return;
  const std::string why = invalid_mesh_reason(result.mesh->mesh.mesh, result.mesh->quality);
  if (why.empty()) return;
  const StageError e("hexmesh", why);
  result.outcome = RouteOutcome::Failed;
  result.reason = e.what();
  result.error = e;
  result.rejected = std::move(result.mesh);
  result.mesh.reset();
}

bool better(const hexmesh::MeshQuality& a, const hexmesh::MeshQuality& b) {
  if (std::abs(a.min_scaled_jacobian - b.min_scaled_jacobian) > 0.01)
    return a.min_scaled_jacobian > b.min_scaled_jacobian;
  return a.avg_scaled_jacobian > b.avg_scaled_jacobian;
}

nlohmann::json blocks_report(const decompose::Decomposition& d) {
  nlohmann::json why = nlohmann::json::object();
  for (const auto& b : d.blocks)
    if (b.kind == decompose::BlockKind::Other) why[std::to_string(b.id.value)] = b.why;
  return {{"count", d.blocks.size()},
          {"mappable", d.count(decompose::BlockKind::Mappable)},
          {"swept", d.count(decompose::BlockKind::Swept)},
          {"other", d.count(decompose::BlockKind::Other)},
          {"other_reasons", why},
          {"cut_faces", d.tool_faces},
          {"cut_planes", d.cut_planes},
          {"hole_cuts", d.hole_cuts},
          {"internal_faces", d.internal_faces},
          {"internal_surfaces", d.internal_surfaces},
          {"slivers", d.slivers},
          {"invalid", d.invalid_blocks},
          {"volume_error", d.volume_error},
          {"fuzzy", d.fuzzy}};
}

std::string to_string(RouteOutcome outcome) {
  switch (outcome) {
    case RouteOutcome::Meshed:
      return "meshed";
    case RouteOutcome::Outranked:
      return "outranked";
    case RouteOutcome::Failed:
      return "failed";
    case RouteOutcome::NotApplicable:
      return "not applicable";
  }
  return "?";
}

}  // namespace mhx::app

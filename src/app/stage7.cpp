// Stage 7: the routes tried in order (app/routes.h), the kept mesh's report and checks.
#include <chrono>

#include "app/pipeline.h"
#include "app/routes.h"
#include "core/error.h"
#include "decompose/axis_cuts.h"

namespace mhx::app {

namespace {

/// The routes' report entries. The chosen route, if a fallback, gets its object with `because`
/// (why the one before it lost) and its details; the other routes tried, their reason under
/// their `failed_key`. `blocks` reports the chosen blocks, else the first route's regions.
void report_routes(const std::vector<Route>& routes, const std::vector<RouteResult>& results,
                   const std::vector<int>& attempt_of, int chosen, int outranked, const RouteMesh* mesh,
                   nlohmann::json& r) {
  const std::string& first = routes.front().name;
  r["route"] = chosen <= 0 ? first : first + ", then " + routes[chosen].name;
  for (size_t i = 1; i < results.size(); ++i) {
    if (attempt_of[i] < 0) continue;  // not tried
    const Route& route = routes[i];
    const RouteResult& res = results[i];
    if (static_cast<int>(i) == chosen) {
      const std::string because =
          outranked == 0 ? "the " + first + " route's single block meshes worse (min scaled Jacobian " +
                               std::to_string(results[0].mesh->quality.min_scaled_jacobian) + ")"
                         : results[0].reason;
      nlohmann::json entry = {{"because", because}};
      entry.update(mesh->details);
      r[route.report_key] = entry;
    } else if (!route.failed_key.empty()) {
      const bool failed = res.outcome == RouteOutcome::Failed;
      std::string why = res.reason;
      if (res.outcome == RouteOutcome::Outranked)
        why = chosen == 0 ? "the " + first + " route's single block meshes better" : "the solid as one block meshes better";
      r[route.report_key] = {{failed ? route.failed_key : "why_not", why}};
    }
  }
  if (mesh) r["blocks"] = blocks_report(mesh->blocks);
  else if (results.front().regions) r["blocks"] = blocks_report(*results.front().regions);
}

/// The route's attempt; an exception a library threw in it (neither InputError nor StageError,
/// which go on as they are) is its failure, so that the next route is still tried.
RouteResult attempt(const Route& route, const RouteInput& in, const Options& options, const Context& ctx) {
  try {
    return route.attempt(in, options, ctx);
  } catch (const InputError&) {
    throw;
  } catch (const StageError&) {
    throw;
  } catch (...) {
    const StageError e(route.name, geometry::library_failure_message(std::current_exception()));
    RouteResult out;
    out.outcome = RouteOutcome::Failed;
    out.reason = e.what();
    out.error = e;
    return out;
  }
}

/// Stage 7: tries the routes in order and keeps the best mesh. A route is tried while no mesh is
/// kept, or when the kept mesh is one uncut block and the route rivals it; it then replaces that
/// mesh when it meshes better (`better`). Throws the first route's StageError when none meshes.
void run_routes(Run& run, const RouteInput& in, const Options& options, const Context& ctx) {
  const std::vector<Route> routes = stage7_routes(run.medial_route, options);
  std::vector<RouteResult> results(routes.size());
  std::vector<int> attempt_of(routes.size(), -1);  // route → its entry in run.routes
  int chosen = -1, outranked = -1;
  double split_s = 0, mesh_s = 0;
  for (size_t i = 0; i < routes.size(); ++i) {
    const Route& route = routes[i];
    if (chosen >= 0 && !(route.rivals_one_block && results[chosen].mesh->blocks.blocks.size() == 1)) continue;
    ctx.report(route.name, 0);
    const auto start = std::chrono::steady_clock::now();
    RouteResult& res = results[i] = attempt(route, in, options, ctx);
    reject_invalid_mesh(res);
    attempt_of[i] = static_cast<int>(run.routes.size());
    run.routes.push_back({route.name, res.outcome, res.reason,
                          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
    split_s += res.split_s;
    mesh_s += res.mesh_s;
    if (!res.mesh) continue;
    if (chosen < 0) {
      chosen = static_cast<int>(i);
      continue;
    }
    const bool wins = better(res.mesh->quality, results[chosen].mesh->quality);
    const int loser = wins ? chosen : static_cast<int>(i);
    RouteAttempt& lost = run.routes[attempt_of[loser]];
    lost.outcome = results[loser].outcome = RouteOutcome::Outranked;
    lost.reason = "the " + routes[wins ? i : chosen].name + " route meshes better";
    if (wins) {
      outranked = chosen;
      chosen = static_cast<int>(i);
    }
  }
  nlohmann::json& r = run.report;
  r["time"]["decompose_s"] = split_s;
  if (mesh_s > 0) r["time"]["hexmesh_s"] = mesh_s;
  // No route meshed: the first route's rejected mesh, if any, is kept to be looked at (and its
  // checks fail in report_mesh).
  RouteMesh* kept = chosen >= 0 ? &*results[chosen].mesh : results.front().rejected ? &*results.front().rejected : nullptr;
  report_routes(routes, results, attempt_of, chosen, outranked, kept, r);
  if (!kept) {
    if (results.front().regions) run.blocks = std::move(*results.front().regions);
    throw *results.front().error;  // the first route is never "not applicable": it failed
  }
  if (chosen > 0)
    ctx.info("stage 7: the " + routes[chosen].name + " route meshed the solid (" +
             (outranked == 0 ? "better than the " + routes.front().name + " route's single block"
                             : "the " + routes.front().name + " route: " + results.front().reason) +
             ")");
  run.blocks = std::move(kept->blocks);
  run.mesh = std::move(kept->mesh);
  run.quality = kept->quality;
}

/// Report `hex.groups`: the physical groups as their tags, names and sizes.
nlohmann::json groups_report(const hexmesh::MeshGroups& g, const hexmesh::HexMesh& mesh) {
  nlohmann::json volumes = nlohmann::json::array(), surfaces = nlohmann::json::array(),
                 curves = nlohmann::json::array();
  std::vector<int> hexes(g.blocks, 0);
  for (const BlockId b : mesh.block) ++hexes[b.index()];
  for (int b = 0; b < g.blocks; ++b)
    volumes.push_back({{"tag", b + 1}, {"name", "block_" + std::to_string(b)}, {"hexes", hexes[b]}});
  volumes.push_back({{"tag", g.blocks + 1}, {"name", "solid"}, {"hexes", mesh.hexes.size()}});
  for (size_t k = 0; k < g.surfaces.size(); ++k)
    surfaces.push_back({{"tag", k + 1},
                        {"name", g.surfaces[k].name},
                        {"faces", values(g.surfaces[k].faces)},
                        {"quads", g.surfaces[k].quads.size()}});
  for (size_t k = 0; k < g.curves.size(); ++k)
    curves.push_back({{"tag", k + 1}, {"name", g.curves[k].name}, {"lines", g.curves[k].lines.size()}});
  return {{"volumes", volumes},
          {"surfaces", surfaces},
          {"curves", curves},
          {"unassigned_quads", g.unassigned_quads},
          {"edges_not_followed", values(g.edges_not_followed)}};
}

/// Report `hex`: counts, size, smoothing and quality of the run's mesh. Throws
/// StageError("hexmesh") when it has inverted hexes or non-conformal faces (naming their blocks).
void report_mesh(const Run& run, nlohmann::json& r) {
  const auto& b = run.boundary;
  const auto& q = run.quality;
  r["hex"] = {{"count", run.mesh->mesh.hexes.size()},
              {"nodes", run.mesh->mesh.nodes.size()},
              {"size", run.mesh->size},
              {"curve_classes", run.mesh->curve_classes},
              {"smoothing",
               {{"moves", run.mesh->smoothing.moves},
                {"min_before", run.mesh->smoothing.min_before},
                {"avg_before", run.mesh->smoothing.avg_before}}},
              {"min_scaled_jacobian", q.min_scaled_jacobian},
              {"avg_scaled_jacobian", q.avg_scaled_jacobian},
              {"inverted", q.inverted},
              {"volume_error", std::abs(q.volume - b.volume) / b.volume},
              {"max_boundary_distance", q.max_boundary_distance / b.diagonal},
              {"boundary_quads", q.boundary_quads},
              {"nonconformal_faces", q.nonconformal_faces},
              {"groups", groups_report(run.groups, run.mesh->mesh)}};
  if (const std::string why = invalid_mesh_reason(run.mesh->mesh, q); !why.empty()) throw StageError("hexmesh", why);
}

nlohmann::json routes_report(const std::vector<RouteAttempt>& routes) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& a : routes)
    out.push_back({{"name", a.name}, {"outcome", to_string(a.outcome)}, {"reason", a.reason}, {"seconds", a.seconds}});
  return out;
}

}  // namespace

void add_blocks(Run& run, const Options& model_options, const Context& ctx) {
  // The options give the size in model units; the routes mesh the normalised solid. The default
  // follows the equivalent diagonal, which does not change when the solid turns.
  Options options = model_options;
  options.mesh.size = options.mesh.size > 0 ? options.mesh.size * run.solid.normalisation.scale
                                            : run.boundary.equivalent_diagonal / 25;
  options.mesh.unit = run.solid.normalisation.to_model(1.0, 1);
  // Before any route: hexes of size h fill the solid's volume about once (the structured
  // mesher checks again from its interval counts).
  const double h = options.mesh.size;
  hexmesh::check_mesh_size(run.boundary.volume / (h * h * h), h, options.mesh.max_hexes, options.mesh.unit);
  geometry::FaceSet cuts = run.partition_faces;
  run.medial_route = run.medial.degeneracies.empty();
  if (!run.medial_route) {
    // Balls touching a cylinder along circles: its axis is part of the medial object, where
    // touching vectors fix no frame. The block structure is the O-grid the fields would give.
    std::vector<FaceId> faces;
    for (const auto& d : run.medial.degeneracies) faces.push_back(d.face);
    cuts = decompose::axis_ogrid_cuts(run.solid, run.boundary, faces);
    ctx.info("medial object degenerate at cylinders: O-grid around their axes instead of stages 3-6 (" +
             std::to_string(cuts.size()) + " cut faces)");
  }
  nlohmann::json& r = run.report;
  try {
    const RouteInput in{run, cuts, run.medial_route ? &run.partition : nullptr};
    run_routes(run, in, options, ctx);
    const auto t_quality = std::chrono::steady_clock::now();
    ctx.report("groups", 0);
    const geometry::ExactGeometry exact(run.solid, run.boundary);
    run.groups = hexmesh::mesh_groups(run.mesh->mesh, run.boundary, exact);
    report_mesh(run, r);
    r["time"]["quality_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_quality).count();
  } catch (const StageError& e) {
    if (e.stage != "hexmesh" || !r.contains("hex")) run.mesh.reset();  // a bad mesh is kept to be looked at
    run.failure = e;
    r["error"] = e.what();
  }
  r["routes"] = routes_report(run.routes);
}

}  // namespace mhx::app

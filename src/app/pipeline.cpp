#include "app/pipeline.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/error.h"
#include "decompose/axis_cuts.h"
#include "io/fields_io.h"
#include "io/medial_io.h"
#include "io/network_io.h"
#include "io/hex_io.h"
#include "decompose/corner_cuts.h"
#include "hexmesh/sweep_mesher.h"
#include "io/output_dir.h"
#include "medial/validate.h"

namespace mhx::app {

namespace {

class Stopwatch {
 public:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace

MedialRun run_medial(const std::string& input, const MedialOptions& options, const Context& ctx) {
  MedialRun run;
  nlohmann::json& r = run.report;
  r["input"] = input;
  Stopwatch t_load;
  ctx.report("load", 0);
  run.solid = geometry::load_solid(input, ctx);
  r["time"]["load_s"] = t_load.seconds();

  Stopwatch t_boundary;
  ctx.report("boundary", 0);
  run.boundary = geometry::build_boundary_model(run.solid, options.boundary);
  const auto& b = run.boundary;
  r["time"]["boundary_s"] = t_boundary.seconds();
  r["boundary"] = {{"faces", b.faces.size()},
                   {"edges", b.edges.size()},
                   {"vertices", b.vertices.size()},
                   {"concave_edges", b.concave_edge_count()},
                   {"diagonal", b.diagonal},
                   {"volume", b.volume},
                   {"area", b.area}};

  geometry::ExactGeometry exact(run.solid, run.boundary);
  Stopwatch t_medial;
  run.medial = medial::compute_medial_object(run.boundary, exact, options.medial, ctx);
  const double medial_s = t_medial.seconds();
  const auto& m = run.medial;
  if (!m.degeneracies.empty()) {
    std::string faces;
    nlohmann::json ids = nlohmann::json::array();
    for (const auto& d : m.degeneracies) {
      faces += (faces.empty() ? "" : ", ") + std::to_string(d.face.value);
      ids.push_back(d.face.value);
    }
    if (!options.keep_degenerate)
      throw StageError("medial", "degenerate medial object: balls touch face " + faces +
                                     " along a curve or patch (finite contact, e.g. a cylinder axis, a sphere "
                                     "centre or a torus circle); the direction fields cannot be built on it (`run` "
                                     "meshes solids degenerate only at cylinders by an O-grid)");
    r["medial"]["degenerate_faces"] = ids;
  }
  Stopwatch t_check;
  ctx.report("check", 0);
  const medial::MedialCheck check = medial::check_medial(m, exact, b.diagonal, options.check_stride);
  int remeshed = 0;
  for (const auto& s : m.surfaces) remeshed += s.remeshed;
  r["medial"].update({{"surfaces", m.surfaces.size()},
                 {"remeshed_surfaces", remeshed},
                 {"edges", m.edges.size()},
                 {"vertices", m.vertices.size()},
                 {"points", m.points.size()},
                 {"samples", m.samples},
                 {"failed_lifts", m.failed_lifts},
                 {"same_contact_facets", m.same_contact_facets},
                 {"lifted_points", m.lifted_points},
                 {"spacing", m.spacing},
                 {"max_radius_error", check.max_radius_error},
                 {"max_touch_length_error", check.max_touch_length_error},
                 {"checked_points", check.checked}});
  if (check.worst_point >= 0) {
    const auto& wp = m.points[check.worst_point];
    r["medial"]["worst_point"] = {{"position", {wp.position.x(), wp.position.y(), wp.position.z()}},
                                  {"radius", wp.radius},
                                  {"touches", wp.touches.size()}};
  }
  r["time"]["medial_s"] = medial_s;
  r["time"]["medial_steps"] = {{"sampling_s", m.times.sampling}, {"delaunay_s", m.times.delaunay},
                               {"refine_s", m.times.refine},     {"topology_s", m.times.topology},
                               {"remesh_s", m.times.remesh},     {"manifold_s", m.times.manifold}};
  r["time"]["check_s"] = t_check.seconds();
  return run;
}

namespace {

/// Writes the files (`write(dir)`) and report.json into `outdir`, whole or not at all.
template <class Write>
void write_output(const std::string& outdir, const nlohmann::json& report, const Context& ctx, Write write) {
  try {
    io::OutputDir out(outdir);
    ctx.report("write", 0);
    write(out.file(""));
    std::ofstream(out.file("report.json")) << report.dump(2) << "\n";
    out.commit();
  } catch (const std::runtime_error& e) {
    throw StageError("output", e.what());
  }
}

}  // namespace

nlohmann::json medial_command(const std::string& input, const std::string& outdir, const MedialOptions& options,
                              const Context& ctx) {
  const MedialRun run = run_medial(input, options, ctx);
  write_output(outdir, run.report, ctx,
               [&](const std::filesystem::path& dir) { io::write_medial_files(dir, run.boundary, run.medial); });
  return run.report;
}

FieldsRun run_fields(const std::string& input, const FieldsOptions& options, const Context& ctx) {
  return run_fields(run_medial(input, options.medial, ctx), options, ctx);
}

FieldsRun run_fields(MedialRun medial, const FieldsOptions& options, const Context& ctx) {
  FieldsRun run;
  run.medial = std::move(medial);
  const auto& mo = run.medial.medial;
  const auto& b = run.medial.boundary;
  nlohmann::json& r = run.report();
  geometry::ExactGeometry exact(run.medial.solid, b);

  Stopwatch t_frames;
  ctx.report("frames", 0);
  run.frames = frames::fit_medial_frames(mo, b, exact);
  r["time"]["frames_s"] = t_frames.seconds();
  r["frames"] = {{"points", run.frames.frames.size()}};

  Stopwatch t_cross;
  run.crossfield = crossfield::compute_cross_fields(mo, run.frames, options.crossfield, ctx);
  r["time"]["crossfield_s"] = t_cross.seconds();
  nlohmann::json failed = nlohmann::json::array();
  int singular_triangles = 0;
  for (size_t s = 0; s < run.crossfield.surfaces.size(); ++s) {
    const auto& f = run.crossfield.surfaces[s];
    if (!f.failure.empty()) failed.push_back({{"surface", s}, {"reason", f.failure}});
    for (int i : f.index) singular_triangles += i != 0;
  }
  r["crossfield"] = {{"index_defect", run.crossfield.max_index_defect},
                     {"singular_triangles", singular_triangles},
                     {"failed_surfaces", failed}};
  int worst = -1;
  for (size_t s = 0; s < run.crossfield.surfaces.size(); ++s) {
    const auto& f = run.crossfield.surfaces[s];
    if (f.failure.empty() && (worst < 0 || f.index_defect > run.crossfield.surfaces[worst].index_defect))
      worst = static_cast<int>(s);
  }
  if (worst >= 0) {
    const auto& f = run.crossfield.surfaces[worst];
    r["crossfield"]["worst_surface"] = {{"surface", worst},
                                        {"index_defect", f.index_defect},
                                        {"euler", f.euler},
                                        {"loops", f.loops},
                                        {"boundary_term", f.boundary_term},
                                        {"remeshed", mo.surfaces[worst].remeshed}};
  }

  Stopwatch t_sing;
  ctx.report("singularities", 0);
  run.singularities = network::find_singularities(mo, run.crossfield, b, exact, options.singularities);
  r["time"]["singularities_s"] = t_sing.seconds();
  const auto& sg = run.singularities;
  r["singularities"] = {{"positive", sg.positive},
                        {"negative", sg.negative},
                        {"type1", sg.type1},
                        {"type2", sg.type2},
                        {"unused_points", sg.unused_points.size()},
                        {"merged_triangles", sg.merged_triangles},
                        {"corner_points", sg.corner_points},
                        {"border_points", sg.border_points}};
  return run;
}

nlohmann::json fields_command(const std::string& input, const std::string& outdir, const FieldsOptions& options,
                              const Context& ctx) {
  FieldsRun run = run_fields(input, options, ctx);
  write_output(outdir, run.report(), ctx, [&](const std::filesystem::path& dir) {
    io::write_medial_files(dir, run.medial.boundary, run.medial.medial);
    io::write_fields_files(dir, run.medial.medial, run.frames, run.crossfield, run.singularities);
  });
  return run.report();
}

NetworkRun run_network(const std::string& input, const NetworkOptions& options, const Context& ctx) {
  return run_network(run_fields(input, options.fields, ctx), options, ctx);
}

NetworkRun run_network(FieldsRun fields, const NetworkOptions& options, const Context& ctx) {
  NetworkRun run;
  run.fields = std::move(fields);
  const auto& mo = run.fields.medial.medial;
  const auto& b = run.fields.medial.boundary;
  nlohmann::json& r = run.report();
  geometry::ExactGeometry exact(run.fields.medial.solid, b);

  Stopwatch t_net;
  ctx.report("streamlines", 0);
  const auto& sing = run.fields.singularities;
  const network::Closer closer = [&](const network::LineNetwork& net) {
    return partition::closing_generators(mo, sing, net, b, exact);
  };
  run.network = network::trace_network(mo, run.fields.crossfield, sing, b, exact, options.network, closer);
  r["time"]["network_s"] = t_net.seconds();
  const auto& net = run.network;
  nlohmann::json ends = nlohmann::json::object();
  int roots = 0;
  for (const auto& s : net.streamlines) {
    ends[network::to_string(s.end)] = ends.value(network::to_string(s.end), 0) + 1;
    roots += s.parent < 0;
  }
  size_t sheet_partitions = 0;
  for (const auto& sheets : net.sheet_partitions) sheet_partitions += sheets.size();
  nlohmann::json open = nlohmann::json::object();
  for (const auto& s : net.streamlines)
    if (s.end == network::LineEnd::Open) open[s.why] = open.value(s.why, 0) + 1;
  r["network"] = {{"streamlines", net.streamlines.size()},
                  {"dangling_reasons", open},
                  {"roots", roots},
                  {"dangling", net.dangling},
                  {"crossings", net.crossings.size()},
                  {"fallback_seeds", net.fallback_seeds},
                  {"seam_runs", std::count_if(net.streamlines.begin(), net.streamlines.end(),
                                              [](const auto& p) { return p.along_seam; })},
                  {"closed", net.closed.size()},
                  {"sheet_partitions", sheet_partitions},
                  {"edge_pieces", std::count_if(net.streamlines.begin(), net.streamlines.end(),
                                                [](const auto& p) { return p.edge >= 0; })},
                  {"ends", ends}};

  Stopwatch t_part;
  ctx.report("partition", 0);
  run.partition = partition::build_partition(mo, run.fields.singularities, net, b, exact);
  int surfaces = 0;
  std::vector<geometry::RuledStrip> strips;
  for (const auto& ps : run.partition.surfaces) {
    surfaces += !ps.triangles.empty();
    for (const auto& st : ps.strips) strips.push_back({st.line, st.feet, ps.id});
  }
  int skipped = 0;
  run.partition_faces = geometry::make_ruled_faces(
      geometry::simplify_strips(geometry::merge_flat_pairs(strips, options.face_tolerance * b.diagonal),
                                options.face_tolerance * b.diagonal),
      &skipped, options.face_tolerance * b.diagonal);
  r["time"]["partition_s"] = t_part.seconds();
  r["partition"] = {{"surfaces", surfaces},
                    {"boundary_lines", run.partition.boundary_lines.size()},
                    {"max_boundary_gap", run.partition.max_boundary_gap},
                    {"missing_feet", run.partition.missing_feet},
                    {"off_feet", run.partition.off_feet},
                    {"closing_strips", run.partition.closing_strips},
                    {"sheet_surfaces", run.partition.sheet_surfaces},
                    {"same_line_pieces", run.partition.same_line.size()},
                    {"crossing_pairs", run.partition.crossings.size()},
                    {"faces", run.partition_faces.size()},
                    {"planar_faces", run.partition_faces.planar()},
                    {"invalid_faces", run.partition_faces.invalid()},
                    {"skipped_strips", skipped}};
  const auto& ob = run.partition.open;
  r["partition"]["open_border"] = {{"length", ob.length / b.diagonal},
                                   {"worst", ob.worst / b.diagonal},
                                   {"worst_surface", ob.worst_surface},
                                   {"worst_at", {ob.worst_at.x(), ob.worst_at.y(), ob.worst_at.z()}}};
  auto& crossing = r["partition"]["crossings"] = nlohmann::json::array();
  for (const auto& [a, b2] : run.partition.crossings) crossing.push_back({a, b2});
  return run;
}

nlohmann::json network_command(const std::string& input, const std::string& outdir, const NetworkOptions& options,
                               const Context& ctx) {
  NetworkRun run = run_network(input, options, ctx);
  const auto& f = run.fields;
  write_output(outdir, run.report(), ctx, [&](const std::filesystem::path& dir) {
    io::write_medial_files(dir, f.medial.boundary, f.medial.medial);
    io::write_fields_files(dir, f.medial.medial, f.frames, f.crossfield, f.singularities);
    io::write_network_files(dir, f.singularities, run.network, run.partition);
    run.partition_faces.write_brep(dir / "partition_surfaces.brep");
  });
  return run.report();
}

namespace {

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

/// Splits the solid by `cuts`, classifies the regions and meshes the blocks, into `blocks` and
/// `mesh` (report keys `blocks`, `time.decompose_s`, `time.hexmesh_s` into `r`). Throws
/// StageError("decompose") when the split fails or a region is not a block, and the mesher's
/// StageError("hexmesh"); `blocks` then holds the regions, to be looked at.
void split_and_mesh(const MedialRun& medial, const geometry::FaceSet& cuts, const RunOptions& options,
                    const Context& ctx, decompose::Decomposition& blocks, std::optional<hexmesh::BlockMesh>& mesh,
                    nlohmann::json& r) {
  Stopwatch t_dec;
  blocks = decompose::decompose_solid(medial.solid, medial.boundary, cuts, options.decompose, ctx);
  const double before = r.contains("time") && r["time"].contains("decompose_s") ? r["time"]["decompose_s"].get<double>() : 0;
  r["time"]["decompose_s"] = before + t_dec.seconds();  // after the open-border check's
  const auto& d = blocks;
  r["blocks"] = blocks_report(d);
  if (!d.problem.empty()) throw StageError("decompose", d.problem);
  // Regions that are neither mappable nor swept are the decomposition's failure, not the
  // mesher's: it names the first and how many there are.
  if (const int other = d.count(decompose::BlockKind::Other); other > 0) {
    const auto& b = *std::find_if(d.blocks.begin(), d.blocks.end(),
                                  [](const decompose::Block& x) { return x.kind == decompose::BlockKind::Other; });
    throw StageError("decompose", "region " + std::to_string(b.id.value) + " is not a block (" + b.why + "); " +
                                      std::to_string(other) + " of " + std::to_string(d.blocks.size()) +
                                      " regions are neither mappable nor swept");
  }
  Stopwatch t_mesh;
  mesh = hexmesh::mesh_blocks(d, medial.boundary.diagonal, options.mesh, ctx);
  r["time"]["hexmesh_s"] = t_mesh.seconds();
}

hexmesh::MeshQuality quality_of(const MedialRun& medial, const hexmesh::BlockMesh& mesh) {
  geometry::ExactGeometry exact(medial.solid, medial.boundary);
  return hexmesh::assess_quality(
      mesh.mesh, [&](const geometry::Vec3& p) { return exact.distance_to_boundary_fast(p); }, 0.25 * mesh.size);
}

/// Whether mesh quality a beats b: a better worst hex (by more than 0.01), else a better mean.
bool better(const hexmesh::MeshQuality& a, const hexmesh::MeshQuality& b) {
  if (std::abs(a.min_scaled_jacobian - b.min_scaled_jacobian) > 0.01) return a.min_scaled_jacobian > b.min_scaled_jacobian;
  return a.avg_scaled_jacobian > b.avg_scaled_jacobian;
}

/// The whole solid as one block, uncut (a twisted or tapered sweep, a warped box): its mesh
/// when the solid is one mappable or swept region that meshes with no inverted hex.
std::optional<hexmesh::BlockMesh> mesh_as_one_block(const MedialRun& medial, const RunOptions& options,
                                                    const Context& ctx, decompose::Decomposition& blocks,
                                                    nlohmann::json& r, hexmesh::MeshQuality& q) {
  RunOptions uncut = options;
  uncut.decompose.cut_concave = false;
  uncut.decompose.cut_holes = false;
  std::optional<hexmesh::BlockMesh> mesh;
  try {
    split_and_mesh(medial, geometry::FaceSet{}, uncut, ctx, blocks, mesh, r);
  } catch (const StageError&) {
    return std::nullopt;
  }
  if (!mesh || blocks.blocks.size() != 1) return std::nullopt;
  q = quality_of(medial, *mesh);
  if (q.inverted > 0 || q.nonconformal_faces > 0) return std::nullopt;
  return mesh;
}

/// Makes the sweep route's blocks and mesh the run's, with `route` and why in the report.
void take_sweep(PipelineRun& run, hexmesh::SweptSolid& swept, const std::string& route, const std::string& because) {
  nlohmann::json& r = run.report();
  r["route"] = route;
  r["sweep"] = {{"because", because},
                {"axis", {swept.axis.x(), swept.axis.y(), swept.axis.z()}},
                {"levels", swept.levels},
                {"cells", swept.cells}};
  run.blocks = std::move(swept.blocks);
  run.mesh = std::move(swept.mesh);
  r["blocks"] = blocks_report(run.blocks);
}

/// The medial route left the solid as one block (no partition surface, no cut): that is the
/// uncut solid, which the fallback routes compare with the sweep route. So does this: a sweep
/// that meshes better (see `better`) replaces it, and the report says so.
void prefer_a_better_sweep(PipelineRun& run, const RunOptions& options, const Context& ctx) {
  const auto& medial = run.network.fields.medial;
  nlohmann::json& r = run.report();
  Stopwatch t_sweep;
  std::string why_not;
  std::optional<hexmesh::SweptSolid> swept;
  try {
    swept = hexmesh::sweep_mesh(medial.solid, medial.boundary, options.mesh, why_not, ctx);
  } catch (const StageError& failed) {
    why_not = failed.what();
  }
  r["time"]["sweep_s"] = t_sweep.seconds();
  if (!swept) {
    r["sweep"] = {{"why_not", why_not}};
    return;
  }
  const hexmesh::MeshQuality own = quality_of(medial, *run.mesh);
  if (!better(quality_of(medial, swept->mesh), own)) {
    r["sweep"] = {{"why_not", "the medial route's single block meshes better"}};
    return;
  }
  ctx.info("the medial route left one block; the sweep route meshes it better");
  take_sweep(run, *swept, "medial, then sweep",
             "the medial route's single block meshes worse (min scaled Jacobian " +
                 std::to_string(own.min_scaled_jacobian) + ")");
}

/// After the route's decomposition or meshing failed with `e`: the better of the solid as one
/// block and the sweep route (a 2.5D part, or one sweep), else the corner split (a convex
/// polyhedron with three faces at every corner). True when one of them meshed the solid into
/// `run`; the report says which and why each other one does not apply (`sweep.why_not`,
/// `corners.why_not` or `corners.failed`).
bool mesh_by_fallback(PipelineRun& run, const StageError& e, const RunOptions& options, const Context& ctx) {
  const auto& medial = run.network.fields.medial;
  nlohmann::json& r = run.report();
  const std::string route = run.medial_route ? "medial" : "axis O-grid";
  if (!options.sweep_fallback) return false;
  Stopwatch t_one;
  decompose::Decomposition one_blocks;
  nlohmann::json one_report = nlohmann::json::object();
  hexmesh::MeshQuality one_quality;
  auto one = mesh_as_one_block(medial, options, ctx, one_blocks, one_report, one_quality);
  r["time"]["one_block_s"] = t_one.seconds();
  Stopwatch t_sweep;
  ctx.report("sweep", 0);
  std::string why_not;
  std::optional<hexmesh::SweptSolid> swept;
  try {
    swept = hexmesh::sweep_mesh(medial.solid, medial.boundary, options.mesh, why_not, ctx);
  } catch (const StageError& failed) {
    if (!one) throw;  // a 2.5D part whose cells Gmsh could not quad-mesh, and no other way
    why_not = failed.what();
  }
  r["time"]["sweep_s"] = t_sweep.seconds();
  if (one && (!swept || better(one_quality, quality_of(medial, swept->mesh)))) {
    ctx.info(std::string("the decomposition failed (") + e.what() + "); meshed as one block instead");
    r["route"] = route + ", then one block";
    r["one_block"] = {{"because", e.what()}, {"kind", decompose::to_string(one_blocks.blocks[0].kind)}};
    if (swept) r["sweep"] = {{"why_not", "the solid as one block meshes better"}};
    else r["sweep"] = {{"why_not", why_not}};
    r["blocks"] = one_report.at("blocks");
    run.blocks = std::move(one_blocks);
    run.mesh = std::move(one);
    return true;
  }
  if (swept) {
    ctx.info(std::string("the decomposition failed (") + e.what() + "); swept instead");
    take_sweep(run, *swept, route + ", then sweep", e.what());
    return true;
  }
  r["sweep"] = {{"why_not", why_not}};
  if (!options.corner_fallback) return false;
  std::string corner_why;
  const auto cuts = decompose::corner_cuts(medial.boundary, corner_why);
  if (!cuts) {
    r["corners"] = {{"why_not", corner_why}};
    return false;
  }
  ctx.report("corners", 0);
  Stopwatch t_corners;
  decompose::Decomposition blocks;
  std::optional<hexmesh::BlockMesh> mesh;
  nlohmann::json cr = nlohmann::json::object();
  try {
    split_and_mesh(medial, *cuts, options, ctx, blocks, mesh, cr);
  } catch (const StageError& failed) {
    r["corners"] = {{"failed", failed.what()}};
    return false;
  }
  ctx.info(std::string("the decomposition failed (") + e.what() + "); split at the corners instead");
  r["time"]["corners_s"] = t_corners.seconds();
  r["route"] = route + ", then corner blocks";
  r["corners"] = {{"because", e.what()}, {"cut_faces", cuts->size()}};
  r["blocks"] = cr.at("blocks");
  run.blocks = std::move(blocks);
  run.mesh = std::move(mesh);
  return true;
}

}  // namespace

PipelineRun run_pipeline(const std::string& input, const RunOptions& options, const Context& ctx) {
  PipelineRun run;
  MedialOptions medial_options = options.network.fields.medial;
  medial_options.keep_degenerate = true;
  MedialRun first = run_medial(input, medial_options, ctx);
  geometry::FaceSet cuts;
  if (first.medial.degeneracies.empty()) {
    run.network = run_network(run_fields(std::move(first), options.network.fields, ctx), options.network, ctx);
    cuts = run.network.partition_faces;
  } else {
    // Balls touching a cylinder along circles: its axis is part of the medial object, where
    // touching vectors fix no frame. The block structure is the O-grid the fields would give.
    std::vector<FaceId> faces;
    for (const auto& d : first.medial.degeneracies) faces.push_back(d.face);
    cuts = decompose::axis_ogrid_cuts(first.solid, first.boundary, faces);
    ctx.info("medial object degenerate at cylinders: O-grid around their axes instead of stages 3-6 (" +
             std::to_string(cuts.size()) + " cut faces)");
    run.medial_route = false;
    run.network.fields.medial = std::move(first);
  }
  const auto& medial = run.network.fields.medial;
  nlohmann::json& r = run.report();
  r["route"] = run.medial_route ? "medial" : "axis O-grid";
  try {
    try {
      Stopwatch t_dec;
      ctx.report("decompose", 0);
      if (const auto& ob = run.network.partition.open; run.medial_route && options.skip_open_partitions && ob.length > 0) {
        r["time"]["decompose_s"] = t_dec.seconds();
        const double diag = medial.boundary.diagonal;
        std::ostringstream msg;
        msg << "partition surface " << ob.worst_surface << " ends inside the solid (at " << ob.worst_at.x() << ", "
            << ob.worst_at.y() << ", " << ob.worst_at.z() << ", " << ob.worst / diag
            << " of the diagonal from the boundary and every other partition surface; " << ob.length / diag
            << " diagonals of partition border end so), so the partition surfaces cannot close the regions; not split";
        throw StageError("decompose", msg.str());
      }
      if (const auto& x = run.network.partition.crossings; run.medial_route && options.skip_open_partitions && !x.empty()) {
        r["time"]["decompose_s"] = t_dec.seconds();
        throw StageError("decompose", "partition surfaces " + std::to_string(x.front().first) + " and " +
                                          std::to_string(x.front().second) + " cross without sharing a line (" +
                                          std::to_string(x.size()) +
                                          " such pairs), so the regions they cut are not blocks; not split");
      }
      split_and_mesh(medial, cuts, options, ctx, run.blocks, run.mesh, r);
      if (run.medial_route && options.sweep_fallback && run.blocks.blocks.size() == 1 && run.mesh)
        prefer_a_better_sweep(run, options, ctx);
    } catch (const StageError& e) {
      if ((e.stage != "decompose" && e.stage != "hexmesh") || !mesh_by_fallback(run, e, options, ctx)) throw;
    }
    Stopwatch t_quality;
    ctx.report("quality", 0);
    geometry::ExactGeometry exact(medial.solid, medial.boundary);
    const double diag = medial.boundary.diagonal;
    run.quality = hexmesh::assess_quality(
        run.mesh->mesh, [&](const geometry::Vec3& p) { return exact.distance_to_boundary_fast(p); }, 0.25 * run.mesh->size);
    r["time"]["quality_s"] = t_quality.seconds();
    const auto& q = run.quality;
    r["hex"] = {{"count", run.mesh->mesh.hexes.size()},
                {"nodes", run.mesh->mesh.nodes.size()},
                {"size", run.mesh->size},
                {"curve_classes", run.mesh->curve_classes},
                {"smoothing", {{"moves", run.mesh->smoothing.moves},
                               {"min_before", run.mesh->smoothing.min_before},
                               {"avg_before", run.mesh->smoothing.avg_before}}},
                {"min_scaled_jacobian", q.min_scaled_jacobian},
                {"avg_scaled_jacobian", q.avg_scaled_jacobian},
                {"inverted", q.inverted},
                {"volume_error", std::abs(q.volume - medial.boundary.volume) / medial.boundary.volume},
                {"max_boundary_distance", q.max_boundary_distance / diag},
                {"boundary_quads", q.boundary_quads},
                {"nonconformal_faces", q.nonconformal_faces}};
    if (q.inverted > 0 || q.nonconformal_faces > 0) {
      std::set<int> bad;
      const auto& m = run.mesh->mesh;
      for (size_t e = 0; e < m.hexes.size(); ++e) {
        std::array<geometry::Vec3, 8> x;
        for (int j = 0; j < 8; ++j) x[j] = m.nodes[m.hexes[e][j]];
        if (hexmesh::scaled_jacobian(x) <= 0) bad.insert(m.block[e].value);
      }
      std::string which;
      for (int b : bad) which += (which.empty() ? "" : ", ") + std::to_string(b);
      throw StageError("hexmesh", std::to_string(q.inverted) + " inverted hexes" +
                                      (which.empty() ? "" : " (blocks " + which + ")") + " and " +
                                      std::to_string(q.nonconformal_faces) + " non-conformal faces");
    }
  } catch (const StageError& e) {
    if (e.stage != "hexmesh" || !r.contains("hex")) run.mesh.reset();  // a bad mesh is kept to be looked at
    run.failure = e.what();
    r["error"] = run.failure;
  }
  return run;
}

nlohmann::json run_command(const std::string& input, const std::string& outdir, const RunOptions& options,
                           const Context& ctx) {
  PipelineRun run = run_pipeline(input, options, ctx);
  const auto& f = run.network.fields;
  write_output(outdir, run.report(), ctx, [&](const std::filesystem::path& dir) {
    io::write_medial_files(dir, f.medial.boundary, f.medial.medial);
    if (run.medial_route) {
      io::write_fields_files(dir, f.medial.medial, f.frames, f.crossfield, f.singularities);
      io::write_network_files(dir, f.singularities, run.network.network, run.network.partition);
      run.network.partition_faces.write_brep(dir / "partition_surfaces.brep");
    }
    if (!run.blocks.blocks.empty()) io::write_block_files(dir, run.blocks);
    if (run.mesh) {
      io::write_vtu(dir / "mesh.vtu", io::hex_mesh_grid(run.mesh->mesh));
      std::ofstream(dir / "mesh.msh", std::ios::binary) << run.mesh->msh;
    }
  });
  if (!run.failure.empty()) {
    const auto colon = run.failure.find(':');
    throw StageError(run.failure.substr(0, colon), run.failure.substr(colon + 2));
  }
  return run.report();
}

}  // namespace mhx::app

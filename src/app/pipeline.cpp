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
#include "io/output_dir.h"
#include "app/routes.h"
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

/// Stages 1–2 on `input`, or on `given` (already loaded) when there is one.
Run medial_stages(const std::string& input, const geometry::Solid* given, const Options& options,
                  const Context& ctx) {
  Run run;
  nlohmann::json& r = run.report;
  r["input"] = input;
  Stopwatch t_load;
  ctx.report("load", 0);
  // Every stage works on the solid at a canonical size and place (an exact copy): no tolerance
  // of its own or of a library then depends on the model's units or placement.
  run.solid = geometry::normalised(given ? *given : geometry::load_solid(input, ctx));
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
                   {"equivalent_diagonal", b.equivalent_diagonal},
                   {"volume", b.volume},
                   {"area", b.area}};
  const auto& n = run.solid.normalisation;
  r["boundary"]["normalisation"] = {{"offset", {n.centre.x(), n.centre.y(), n.centre.z()}}, {"scale", n.scale}};
  const auto& k = run.solid.recognised;
  r["boundary"]["recognised_faces"] = {{"planes", k.planes},   {"cylinders", k.cylinders}, {"cones", k.cones},
                                       {"spheres", k.spheres}, {"tori", k.tori},           {"total", k.total()}};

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
  nlohmann::json unmeshed = nlohmann::json::array();
  for (const auto& u : m.unmeshed_footprints) unmeshed.push_back({{"face", u.face.value}, {"reason", u.reason}});
  r["medial"].update({{"surfaces", m.surfaces.size()},
                 {"remeshed_surfaces", remeshed},
                 {"unmeshed_footprints", unmeshed},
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

void fields_stages(Run& run, const Options& options, const Context& ctx) {
  const auto& mo = run.medial;
  const auto& b = run.boundary;
  nlohmann::json& r = run.report;
  geometry::ExactGeometry exact(run.solid, b);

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
}

void network_stages(Run& run, const Options& options, const Context& ctx) {
  const auto& mo = run.medial;
  const auto& b = run.boundary;
  nlohmann::json& r = run.report;
  geometry::ExactGeometry exact(run.solid, b);

  Stopwatch t_net;
  ctx.report("streamlines", 0);
  const auto& sing = run.singularities;
  const network::Closer closer = [&](const network::LineNetwork& net) {
    return partition::closing_generators(mo, sing, net, b, exact);
  };
  run.network = network::trace_network(mo, run.crossfield, sing, b, exact, options.network, closer);
  r["time"]["network_s"] = t_net.seconds();
  const auto& net = run.network;
  nlohmann::json ends = nlohmann::json::object();
  int roots = 0;
  for (const auto& s : net.streamlines) {
    ends[network::to_string(s.end)] = ends.value(network::to_string(s.end), 0) + 1;
    roots += !s.parent.valid();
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
                                                [](const auto& p) { return p.edge.valid(); })},
                  {"ends", ends}};

  Stopwatch t_part;
  ctx.report("partition", 0);
  run.partition = partition::build_partition(mo, run.singularities, net, b, exact);
  int surfaces = 0;
  std::vector<geometry::RuledStrip> strips;
  for (const auto& ps : run.partition.surfaces) {
    surfaces += !ps.triangles.empty();
    for (const auto& st : ps.strips) strips.push_back({st.line, st.feet, ps.id.value});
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
                                   {"worst_surface", ob.worst_surface.value}};
  // A place only where there is an open border (a zero in normalised coordinates is no place
  // in the model's).
  if (ob.length > 0) r["partition"]["open_border"]["worst_at"] = {ob.worst_at.x(), ob.worst_at.y(), ob.worst_at.z()};
  auto& crossing = r["partition"]["crossings"] = nlohmann::json::array();
  for (const auto& [a, b2] : run.partition.crossings) crossing.push_back({a.value, b2.value});
}

}  // namespace

nlohmann::json report_in_model_units(nlohmann::json report, const geometry::Normalisation& to_model) {
  // Every report value in model units (docs/report.md): its dimension (1 length, 2 area, 3
  // volume; 0 a position). The normalisation itself is written in model units already.
  static const std::pair<const char*, int> kDimensioned[] = {
      {"/boundary/diagonal", 1},           {"/boundary/equivalent_diagonal", 1}, {"/boundary/area", 2},
      {"/boundary/volume", 3},             {"/medial/spacing", 1},               {"/medial/worst_point/position", 0},
      {"/medial/worst_point/radius", 1},   {"/partition/open_border/worst_at", 0}, {"/blocks/fuzzy", 1},
      {"/hex/size", 1}};
  for (const auto& [where, dimension] : kDimensioned) {
    const nlohmann::json::json_pointer pointer(where);
    if (!report.contains(pointer)) continue;
    nlohmann::json& value = report[pointer];
    if (dimension == 0) {
      const geometry::Vec3 p = to_model.to_model(geometry::Vec3(value[0], value[1], value[2]));
      value = {p.x(), p.y(), p.z()};
    } else {
      value = to_model.to_model(value.get<double>(), dimension);
    }
  }
  return report;
}

Run run_medial(const std::string& input, const Options& options, const Context& ctx) {
  return in_stage("medial", [&] { return medial_stages(input, nullptr, options, ctx); });
}

void add_fields(Run& run, const Options& options, const Context& ctx) {
  in_stage("fields", [&] { fields_stages(run, options, ctx); });
}

void add_network(Run& run, const Options& options, const Context& ctx) {
  in_stage("network", [&] { network_stages(run, options, ctx); });
}

Run run_fields(const std::string& input, const Options& options, const Context& ctx) {
  Run run = run_medial(input, options, ctx);
  add_fields(run, options, ctx);
  return run;
}

Run run_network(const std::string& input, const Options& options, const Context& ctx) {
  Run run = run_fields(input, options, ctx);
  add_network(run, options, ctx);
  return run;
}

Run run_pipeline(const geometry::Solid& solid, const Options& options, const Context& ctx) {
  Options keep = options;
  keep.keep_degenerate = true;
  Run run = in_stage("medial", [&] { return medial_stages(solid.name, &solid, keep, ctx); });
  if (run.medial.degeneracies.empty()) {
    add_fields(run, options, ctx);
    add_network(run, options, ctx);
  }
  add_blocks(run, options, ctx);
  return run;
}

Run run_pipeline(const std::string& input, const Options& options, const Context& ctx) {
  Options keep = options;
  keep.keep_degenerate = true;
  Run run = run_medial(input, keep, ctx);
  if (run.medial.degeneracies.empty()) {
    add_fields(run, options, ctx);
    add_network(run, options, ctx);
  }
  add_blocks(run, options, ctx);
  return run;
}

}  // namespace mhx::app

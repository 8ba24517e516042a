#include "io/medial_io.h"

namespace mhx::io {

namespace {
DataArray scalar(const std::string& name, bool integer = false) { return DataArray{name, 1, {}, integer}; }
DataArray length(const std::string& name) { return DataArray{name, 1, {}, false, true}; }
}  // namespace

Grid boundary_grid(const geometry::BoundaryModel& model) {
  Grid g;
  g.points = model.mesh.points;
  auto fid = scalar("face_id", true), ftype = scalar("face_type", true);
  for (size_t t = 0; t < model.mesh.triangles.size(); ++t) {
    const auto& tri = model.mesh.triangles[t];
    g.add_cell(VtkCell::Triangle, {tri[0], tri[1], tri[2]});
    const FaceId f = model.mesh.triangle_face[t];
    fid.values.push_back(f.value);
    ftype.values.push_back(static_cast<int>(model.face(f).type));
  }
  g.cell_data = {fid, ftype};
  return g;
}

Grid medial_surfaces_grid(const medial::MedialObject& mo) {
  Grid g;
  auto radius = length("radius"), sid = scalar("surface_id", true);
  auto ga = scalar("generator_a", true), gb = scalar("generator_b", true);
  for (size_t s = 0; s < mo.surfaces.size(); ++s) {
    const auto& surf = mo.surfaces[s];
    const auto base = static_cast<std::int64_t>(g.points.size());
    for (int p : surf.points) {
      g.points.push_back(mo.points[p].position);
      radius.values.push_back(mo.points[p].radius);
    }
    for (const auto& t : surf.triangles) {
      g.add_cell(VtkCell::Triangle, {base + t[0], base + t[1], base + t[2]});
      sid.values.push_back(static_cast<double>(s));
      ga.values.push_back(surf.generators[0].value);
      gb.values.push_back(surf.generators[1].value);
    }
  }
  g.point_data = {radius};
  g.cell_data = {sid, ga, gb};
  return g;
}

Grid medial_edges_grid(const medial::MedialObject& mo) {
  Grid g;
  auto radius = length("radius"), eid = scalar("edge_id", true), touching = scalar("touching", true);
  for (size_t e = 0; e < mo.edges.size(); ++e) {
    std::vector<std::int64_t> nodes;
    for (int p : mo.edges[e].polyline) {
      nodes.push_back(static_cast<std::int64_t>(g.points.size()));
      g.points.push_back(mo.points[p].position);
      radius.values.push_back(mo.points[p].radius);
    }
    g.add_cell(VtkCell::PolyLine, nodes);
    eid.values.push_back(static_cast<double>(e));
    touching.values.push_back(static_cast<double>(mo.edges[e].generators.size()));
  }
  g.point_data = {radius};
  g.cell_data = {eid, touching};
  return g;
}

Grid medial_vertices_grid(const medial::MedialObject& mo) {
  Grid g;
  auto radius = length("radius"), vid = scalar("vertex_id", true), touching = scalar("touching", true);
  for (size_t v = 0; v < mo.vertices.size(); ++v) {
    const auto& p = mo.points[mo.vertices[v].point];
    g.add_cell(VtkCell::Vertex, {static_cast<std::int64_t>(g.points.size())});
    g.points.push_back(p.position);
    radius.values.push_back(p.radius);
    vid.values.push_back(static_cast<double>(v));
    touching.values.push_back(static_cast<double>(mo.vertices[v].generators.size()));
  }
  g.point_data = {radius};
  g.cell_data = {vid, touching};
  return g;
}

Grid touching_vectors_grid(const medial::MedialObject& mo) {
  Grid g;
  auto kind = scalar("entity_kind", true), id = scalar("entity_id", true), len = length("length");
  for (const auto& p : mo.points)
    for (const auto& t : p.touches) {
      const auto base = static_cast<std::int64_t>(g.points.size());
      g.points.push_back(p.position);
      g.points.push_back(p.position + t.vector);
      g.add_cell(VtkCell::Line, {base, base + 1});
      kind.values.push_back(static_cast<int>(t.entity.kind));
      id.values.push_back(t.entity.index);
      len.values.push_back(t.vector.norm());
    }
  g.cell_data = {kind, id, len};
  return g;
}

void write_medial_files(const std::filesystem::path& dir, const geometry::BoundaryModel& model,
                        const medial::MedialObject& mo, const geometry::Normalisation& to_model) {
  write_vtu(dir / "boundary.vtu", boundary_grid(model), to_model);
  write_vtu(dir / "medial_surfaces.vtu", medial_surfaces_grid(mo), to_model);
  write_vtu(dir / "medial_edges.vtu", medial_edges_grid(mo), to_model);
  write_vtu(dir / "medial_vertices.vtu", medial_vertices_grid(mo), to_model);
  write_vtu(dir / "touching_vectors.vtu", touching_vectors_grid(mo), to_model);
}

}  // namespace mhx::io

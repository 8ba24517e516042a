#include "io/network_io.h"

namespace mhx::io {

namespace {
std::vector<std::int64_t> append_polyline(Grid& g, const std::vector<Eigen::Vector3d>& pts) {
  std::vector<std::int64_t> nodes;
  for (const auto& p : pts) nodes.push_back(static_cast<std::int64_t>(g.points.size())), g.points.push_back(p);
  return nodes;
}
}  // namespace

Grid network_grid(const network::Singularities& sing, const network::LineNetwork& net) {
  Grid g;
  for (const char* name : {"kind", "type", "sign", "surface_id", "end", "partition", "piece", "parent", "line", "along_seam", "end_target",
                           "along_edge"})
    g.cell_data.push_back({name, 1, {}, true});
  auto data = [&](std::initializer_list<double> v) {
    int k = 0;
    for (double x : v) g.cell_data[k++].values.push_back(x);
  };
  for (size_t i = 0; i < sing.lines.size(); ++i) {
    const auto& l = sing.lines[i];
    if (l.polyline.size() < 2) continue;
    g.add_cell(VtkCell::PolyLine, append_polyline(g, l.polyline));
    data({0, static_cast<double>(l.type), l.positive() ? 1.0 : -1.0, static_cast<double>(l.surface.value), -1, -1, -1, -1,
          static_cast<double>(i), 0, -1, -1});
  }
  for (size_t i = 0; i < net.streamlines.size(); ++i) {
    const auto& s = net.streamlines[i];
    if (s.polyline.size() < 2) continue;
    const bool positive = s.singularity.valid() && sing.lines[s.singularity.index()].positive();
    g.add_cell(VtkCell::PolyLine, append_polyline(g, s.polyline));
    data({1, 0, positive ? 1.0 : -1.0, static_cast<double>(s.surface.value), static_cast<double>(s.end),
          static_cast<double>(s.partition.value), static_cast<double>(i), static_cast<double>(s.parent.value),
          static_cast<double>(s.singularity.value), s.along_seam ? 1.0 : 0.0,
          static_cast<double>(s.end_target), static_cast<double>(s.edge.value)});
  }
  return g;
}

Grid boundary_lines_grid(const partition::Partition& part) {
  Grid g;
  for (const char* name : {"partition", "generator", "streamline", "singularity"}) g.cell_data.push_back({name, 1, {}, true});
  for (const auto& bl : part.boundary_lines) {
    g.add_cell(VtkCell::PolyLine, append_polyline(g, bl.points));
    g.cell_data[0].values.push_back(bl.partition.value);
    g.cell_data[1].values.push_back(bl.generator.value);
    g.cell_data[2].values.push_back(bl.streamline.value);
    g.cell_data[3].values.push_back(bl.singularity.value);
  }
  return g;
}

Grid partition_surfaces_grid(const partition::Partition& part) {
  Grid g;
  DataArray id{"surface_id", 1, {}, true}, sing{"singularity", 1, {}, true};
  for (const auto& ps : part.surfaces) {
    const auto base = static_cast<std::int64_t>(g.points.size());
    g.points.insert(g.points.end(), ps.points.begin(), ps.points.end());
    for (const auto& t : ps.triangles) {
      g.add_cell(VtkCell::Triangle, {base + t[0], base + t[1], base + t[2]});
      id.values.push_back(ps.id.value);
      sing.values.push_back(ps.singularity.value);
    }
  }
  g.cell_data = {id, sing};
  return g;
}

Grid open_border_grid(const partition::Partition& part) {
  Grid g;
  DataArray id{"surface_id", 1, {}, true}, line{"on_medial_line", 1, {}, true};
  for (const auto& sg : part.open.segments) {
    g.add_cell(VtkCell::Line, append_polyline(g, {sg.a, sg.b}));
    id.values.push_back(sg.surface.value);
    line.values.push_back(sg.line ? 1 : 0);
  }
  g.cell_data = {id, line};
  return g;
}

void write_network_files(const std::filesystem::path& dir, const network::Singularities& sing,
                         const network::LineNetwork& net, const partition::Partition& part,
                         const geometry::Normalisation& to_model) {
  write_vtu(dir / "network.vtu", network_grid(sing, net), to_model);
  write_vtu(dir / "boundary_lines.vtu", boundary_lines_grid(part), to_model);
  write_vtu(dir / "partition_surfaces.vtu", partition_surfaces_grid(part), to_model);
  write_vtu(dir / "open_border.vtu", open_border_grid(part), to_model);
}

}  // namespace mhx::io

#include "io/fields_io.h"

namespace mhx::io {

namespace {
void push3(std::vector<double>& v, const Eigen::Vector3d& x) { v.insert(v.end(), {x.x(), x.y(), x.z()}); }

void line_cell_data(Grid& g, const network::SingularityLine& l) {
  g.cell_data[0].values.push_back(static_cast<int>(l.type));
  g.cell_data[1].values.push_back(l.positive() ? 1 : -1);
  g.cell_data[2].values.push_back(l.index);
  g.cell_data[3].values.push_back(l.surface.value);
  g.cell_data[4].values.push_back(l.edge.value);
}

Grid line_grid_base() {
  Grid g;
  for (const char* name : {"type", "sign", "index", "surface_id", "edge_id"}) g.cell_data.push_back({name, 1, {}, true});
  return g;
}
}  // namespace

Grid frames_grid(const medial::MedialObject& mo, const frames::FrameSet& fs) {
  Grid g;
  DataArray a1{"axis_1", 3, {}}, a2{"axis_2", 3, {}}, a3{"axis_3", 3, {}}, level{"level", 1, {}, true};
  for (const auto& f : fs.frames) {
    g.add_cell(VtkCell::Vertex, {static_cast<std::int64_t>(g.points.size())});
    g.points.push_back(mo.points[f.point].position);
    push3(a1.values, f.axes.col(0));
    push3(a2.values, f.axes.col(1));
    push3(a3.values, f.axes.col(2));
    level.values.push_back(f.level);
  }
  g.point_data = {a1, a2, a3, level};
  return g;
}

Grid crosses_grid(const medial::MedialObject& mo, const crossfield::CrossField& cf) {
  Grid g;
  DataArray cu{"cross_u", 3, {}}, cv{"cross_v", 3, {}}, fixed{"fixed", 1, {}, true};
  DataArray sid{"surface_id", 1, {}, true}, index{"index", 1, {}, true};
  for (size_t s = 0; s < mo.surfaces.size(); ++s) {
    const auto& surf = mo.surfaces[s];
    const auto& f = cf.surfaces[s];
    if (!f.failure.empty()) continue;
    const auto base = static_cast<std::int64_t>(g.points.size());
    for (size_t i = 0; i < surf.points.size(); ++i) {
      g.points.push_back(mo.points[surf.points[i]].position);
      const auto c = f.cross(static_cast<int>(i));
      push3(cu.values, c[0]);
      push3(cv.values, c[1]);
      fixed.values.push_back(f.fixed[i]);
    }
    for (size_t t = 0; t < surf.triangles.size(); ++t) {
      const auto& tri = surf.triangles[t];
      g.add_cell(VtkCell::Triangle, {base + tri[0], base + tri[1], base + tri[2]});
      sid.values.push_back(static_cast<double>(s));
      index.values.push_back(f.index[t]);
    }
  }
  g.point_data = {cu, cv, fixed};
  g.cell_data = {sid, index};
  return g;
}

Grid singularity_lines_grid(const network::Singularities& sing) {
  Grid g = line_grid_base();
  for (const auto& l : sing.lines) {
    std::vector<std::int64_t> nodes;
    for (const auto& p : l.polyline) nodes.push_back(static_cast<std::int64_t>(g.points.size())), g.points.push_back(p);
    g.add_cell(VtkCell::PolyLine, std::move(nodes));
    line_cell_data(g, l);
  }
  return g;
}

Grid singular_points_grid(const network::Singularities& sing) {
  Grid g = line_grid_base();
  for (const auto& l : sing.lines) {
    const auto& p = l.type == network::SingularityType::Type2 && l.polyline.size() == 3 ? l.polyline[1] : l.polyline.front();
    g.add_cell(VtkCell::Vertex, {static_cast<std::int64_t>(g.points.size())});
    g.points.push_back(p);
    line_cell_data(g, l);
  }
  return g;
}

void write_fields_files(const std::filesystem::path& dir, const medial::MedialObject& mo, const frames::FrameSet& fs,
                        const crossfield::CrossField& cf, const network::Singularities& sing,
                        const geometry::Normalisation& to_model) {
  write_vtu(dir / "frames.vtu", frames_grid(mo, fs), to_model);
  write_vtu(dir / "crosses.vtu", crosses_grid(mo, cf), to_model);
  write_vtu(dir / "singularity_lines.vtu", singularity_lines_grid(sing), to_model);
  write_vtu(dir / "singular_points.vtu", singular_points_grid(sing), to_model);
}

}  // namespace mhx::io

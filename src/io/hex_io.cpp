#include "io/hex_io.h"

namespace mhx::io {

Grid blocks_grid(const decompose::Decomposition& blocks) {
  Grid g;
  DataArray id{"block_id", 1, {}, true}, kind{"kind", 1, {}, true};
  for (const auto& b : blocks.blocks) {
    const auto base = static_cast<std::int64_t>(g.points.size());
    g.points.insert(g.points.end(), b.points.begin(), b.points.end());
    for (const auto& t : b.triangles) {
      g.add_cell(VtkCell::Triangle, {base + t[0], base + t[1], base + t[2]});
      id.values.push_back(b.id.value);
      kind.values.push_back(static_cast<double>(b.kind));
    }
  }
  g.cell_data = {id, kind};
  return g;
}

Grid hex_mesh_grid(const hexmesh::HexMesh& mesh) {
  Grid g;
  g.points = mesh.nodes;
  DataArray sj{"scaled_jacobian", 1, {}, false}, block{"block_id", 1, {}, true};
  for (size_t i = 0; i < mesh.hexes.size(); ++i) {
    const auto& h = mesh.hexes[i];
    std::array<Eigen::Vector3d, 8> x;
    std::vector<std::int64_t> nodes;
    for (int j = 0; j < 8; ++j) x[j] = mesh.nodes[h[j]], nodes.push_back(h[j]);
    g.add_cell(VtkCell::Hexahedron, nodes);
    sj.values.push_back(hexmesh::scaled_jacobian(x));
    block.values.push_back(mesh.block[i].value);
  }
  g.cell_data = {sj, block};
  return g;
}

void write_block_files(const std::filesystem::path& dir, const decompose::Decomposition& blocks,
                       const geometry::Normalisation& to_model) {
  write_vtu(dir / "blocks.vtu", blocks_grid(blocks), to_model);
  blocks.shapes.write_step(dir / "blocks.step", to_model);
}

}  // namespace mhx::io

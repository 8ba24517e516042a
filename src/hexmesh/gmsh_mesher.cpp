// Hex meshing of mappable blocks with the Gmsh API: the blocks' shared-face compound is handed to
// Gmsh's OpenCASCADE kernel, curves are grouped into classes of equal interval counts (opposite
// curves of every four-sided face, union-find), and every face and block is meshed transfinite
// with recombination, so that shared faces are meshed once and the mesh is conformal.
#include "hexmesh/gmsh_mesher.h"

#include <BRep_Builder.hxx>
#include <TopoDS_Compound.hxx>
#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <numbers>
#include <set>
#include <cstdio>

#include "core/error.h"
#include "decompose/occ_blocks.h"
#include "hexmesh/block_mesher.h"
#include "hexmesh/gmsh_session.h"

namespace mhx::hexmesh {

namespace {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int i) { return parent[i] == i ? i : parent[i] = find(parent[i]); }
  void unite(int a, int b) { parent[find(a)] = find(b); }
};

std::vector<int> boundary_tags(int dim, int tag) {
  gmsh::vectorpair out;
  gmsh::model::getBoundary({{dim, tag}}, out, false, false, false);
  std::vector<int> tags;
  for (const auto& [d, t] : out) tags.push_back(std::abs(t));
  std::sort(tags.begin(), tags.end());
  tags.erase(std::unique(tags.begin(), tags.end()), tags.end());
  return tags;
}

BlockMesh mesh_in_session(const decompose::Decomposition& blocks, double h, const HexMeshParams& params,
                          const Context& ctx) {
  BlockMesh out;
  out.size = h;
  BRep_Builder builder;
  TopoDS_Compound compound;
  builder.MakeCompound(compound);
  for (const auto& s : blocks.shapes.impl().solids) builder.Add(compound, s);
  gmsh::vectorpair imported;
  gmsh::model::occ::importShapesNativePointer(&compound, imported, true);
  gmsh::model::occ::synchronize();

  gmsh::vectorpair volumes;
  gmsh::model::getEntities(volumes, 3);
  if (volumes.size() != blocks.blocks.size())
    throw StageError("hexmesh", "Gmsh sees " + std::to_string(volumes.size()) + " volumes for " +
                                    std::to_string(blocks.blocks.size()) + " blocks");
  // Each volume's block, by the nearest centroid.
  std::map<int, BlockId> block_of;
  for (const auto& [d, v] : volumes) {
    double x, y, z;
    gmsh::model::occ::getCenterOfMass(3, v, x, y, z);
    const Vec3 c(x, y, z);
    BlockId best;
    double best_d = 1e300;
    for (const auto& b : blocks.blocks)
      if ((b.centroid - c).norm() < best_d) best_d = (b.centroid - c).norm(), best = b.id;
    block_of[v] = best;
  }

  // Interval assignment: opposite curves of each four-sided face are in one class.
  gmsh::vectorpair curve_list;
  gmsh::model::getEntities(curve_list, 1);
  std::map<int, int> curve_index;
  for (const auto& [d, c] : curve_list) curve_index.emplace(c, static_cast<int>(curve_index.size()));
  UnionFind classes(curve_index.size());
  std::set<int> surfaces;
  std::map<int, std::vector<int>> curve_ends;
  for (const auto& [d, c] : curve_list) curve_ends[c] = boundary_tags(1, c);
  for (const auto& [d, v] : volumes) {
    const std::vector<int> faces = boundary_tags(3, v);
    const int bid = block_of[v].value;
    if (faces.size() != 6)
      throw StageError("hexmesh", "block " + std::to_string(bid) + " has " + std::to_string(faces.size()) +
                                      " faces in Gmsh, not 6");
    for (int s : faces) {
      surfaces.insert(s);
      const std::vector<int> cs = boundary_tags(2, s);
      if (cs.size() != 4)
        throw StageError("hexmesh", "block " + std::to_string(bid) + ": a face has " + std::to_string(cs.size()) +
                                        " curves, not 4");
      for (size_t i = 0; i < 4; ++i) {
        int opposite = -1, count = 0;
        for (size_t j = 0; j < 4; ++j) {
          if (i == j) continue;
          const auto& a = curve_ends[cs[i]];
          const auto& b = curve_ends[cs[j]];
          const bool touch = std::any_of(a.begin(), a.end(), [&](int p) { return std::count(b.begin(), b.end(), p) > 0; });
          if (!touch) opposite = cs[j], ++count;
        }
        if (count != 1)
          throw StageError("hexmesh", "block " + std::to_string(bid) + ": a face's curves do not form a quadrilateral");
        classes.unite(curve_index[cs[i]], curve_index[opposite]);
      }
    }
  }
  std::map<int, double> class_length;
  for (const auto& [c, i] : curve_index) {
    double len = 0;
    gmsh::model::occ::getMass(1, c, len);
    double& l = class_length[classes.find(i)];
    l = std::max(l, len);
  }
  out.curves = static_cast<int>(curve_index.size());
  out.curve_classes = static_cast<int>(class_length.size());
  for (const auto& [c, i] : curve_index) {
    const int n = std::max(1, static_cast<int>(std::lround(class_length[classes.find(i)] / h)));
    gmsh::model::mesh::setTransfiniteCurve(c, n + 1);
  }
  for (int s : surfaces) {
    gmsh::model::mesh::setTransfiniteSurface(s);
    gmsh::model::mesh::setRecombine(2, s);
  }
  for (const auto& [d, v] : volumes) {
    gmsh::model::mesh::setTransfiniteVolume(v);
    const int group = gmsh::model::addPhysicalGroup(3, {v}, block_of[v].value + 1);
    gmsh::model::setPhysicalName(3, group, "block_" + std::to_string(block_of[v].value));
  }
  ctx.report("hexmesh", 0.2);
  gmsh::model::mesh::generate(3);
  ctx.report("hexmesh", 0.9);

  // The mesh back from Gmsh: every volume must be all hexes.
  std::vector<std::size_t> node_tags;
  std::vector<double> coords, params_unused;
  gmsh::model::mesh::getNodes(node_tags, coords, params_unused, -1, -1, false, false);
  std::map<std::size_t, int> node_index;
  for (size_t i = 0; i < node_tags.size(); ++i) {
    node_index[node_tags[i]] = static_cast<int>(i);
    out.mesh.nodes.emplace_back(coords[3 * i], coords[3 * i + 1], coords[3 * i + 2]);
  }
  for (const auto& [d, v] : volumes) {
    std::vector<int> types;
    std::vector<std::vector<std::size_t>> elem_tags, elem_nodes;
    gmsh::model::mesh::getElements(types, elem_tags, elem_nodes, 3, v);
    for (size_t k = 0; k < types.size(); ++k) {
      if (types[k] != 5)  // 5: 8-node hexahedron
        throw StageError("hexmesh", "block " + std::to_string(block_of[v].value) + " got elements that are not hexes");
      for (size_t e = 0; e + 8 <= elem_nodes[k].size(); e += 8) {
        std::array<int, 8> hex;
        for (int j = 0; j < 8; ++j) hex[j] = node_index.at(elem_nodes[k][e + j]);
        out.mesh.hexes.push_back(hex);
        out.mesh.block.push_back(block_of[v]);
      }
    }
  }
  if (out.mesh.hexes.empty()) throw StageError("hexmesh", "Gmsh made no hexahedra");

  return out;
}

}  // namespace

void check_mesh_size(double estimate, double h, double max_hexes, double unit) {
  if (estimate <= max_hexes) return;
  // Hexes go as h^-3; a tenth more than the exact ratio keeps rounding of intervals inside.
  const double fit = h * std::cbrt(estimate / max_hexes) * 1.1;
  char text[200];
  std::snprintf(text, sizeof text,
                "the mesh would have about %.3g hexes at size %.3g, over --max-hexes %.3g; --size %.2g or more fits",
                estimate, h * unit, max_hexes, fit * unit);
  throw InputError(text);
}

BlockMesh mesh_blocks(const decompose::Decomposition& blocks, double diagonal, const HexMeshParams& params,
                      const Context& ctx) {
  if (params.mesher == Mesher::Structured) {
    return mesh_blocks_structured(blocks, params.size > 0 ? params.size : diagonal / 25,
                                  params.max_turn_deg * std::numbers::pi / 180, ctx, params.max_hexes,
                                  params.unit);
  }
  for (const auto& b : blocks.blocks)
    if (b.kind != decompose::BlockKind::Mappable)
      throw StageError("hexmesh", "region " + std::to_string(b.id.value) + " is " + decompose::to_string(b.kind) +
                                      (b.why.empty() ? "" : " (" + b.why + ")") + ": only mappable blocks are meshed");
  const double h = params.size > 0 ? params.size : diagonal / 25;
  ctx.report("hexmesh", 0);
  GmshSession session;
  try {
    return mesh_in_session(blocks, h, params, ctx);
  } catch (const StageError&) {
    throw;
  } catch (...) {
    throw StageError("hexmesh", last_gmsh_error());
  }
}

}  // namespace mhx::hexmesh

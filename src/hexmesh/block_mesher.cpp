// Structured hex meshing of logical cubes: each chain of edges is divided by arc length into the
// number of intervals of its class (opposite edges of every block side are one class), each
// side is a Coons patch of its four chains projected onto its faces, each block's inside a
// transfinite interpolation of its six sides. Chains and sides are meshed once and shared by
// the blocks on both sides, so the mesh is conformal.
#include <BRepAdaptor_Curve.hxx>
#include <BRepTopAdaptor_FClass2d.hxx>
#include <BRep_Tool.hxx>
#include <GCPnts_AbscissaPoint.hxx>
#include <ShapeAnalysis_Surface.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <set>

#include "core/error.h"
#include "decompose/block_topology.h"
#include "decompose/occ_blocks.h"
#include "hexmesh/block_mesher.h"
#include "hexmesh/smooth.h"

namespace mhx::hexmesh {

namespace {

using decompose::Chain;
using decompose::CubeTopology;
using decompose::kCubeEdges;
using decompose::kCubeSides;

Vec3 to_vec(const gp_Pnt& p) { return {p.X(), p.Y(), p.Z()}; }

/// Closest points on a set of faces (a logical face), inside their trims.
class FaceProjector {
 public:
  explicit FaceProjector(const std::vector<TopoDS_Face>& faces) {
    for (const auto& f : faces) {
      Entry e;
      e.face = f;
      e.surface = std::make_unique<ShapeAnalysis_Surface>(BRep_Tool::Surface(f));
      e.classifier = std::make_unique<BRepTopAdaptor_FClass2d>(f, 1e-7);
      entries_.push_back(std::move(e));
    }
  }
  /// The nearest point of the faces to p, or p itself when no face has one inside its trim.
  Vec3 project(const Vec3& p, double tol) const { return nearest(p, tol).value_or(p); }
  /// The nearest point of the faces to p inside their trims, if any.
  std::optional<Vec3> nearest(const Vec3& p, double tol) const {
    const gp_Pnt q(p.x(), p.y(), p.z());
    double best = 1e300;
    std::optional<Vec3> out;
    for (const auto& e : entries_) {
      const gp_Pnt2d uv = e.surface->ValueOfUV(q, tol);
      if (e.classifier->Perform(uv) == TopAbs_OUT) continue;
      const gp_Pnt s = e.surface->Value(uv);
      const double d = s.Distance(q);
      if (d < best) best = d, out = to_vec(s);
    }
    return out;
  }

 private:
  struct Entry {
    TopoDS_Face face;
    std::unique_ptr<ShapeAnalysis_Surface> surface;
    std::unique_ptr<BRepTopAdaptor_FClass2d> classifier;
  };
  std::vector<Entry> entries_;
};

/// Points dividing a chain into n pieces of equal arc length, from chain.a to chain.b.
std::vector<Vec3> divide_chain(const Chain& chain, int n) {
  struct Piece {
    BRepAdaptor_Curve curve;
    double length;
    bool forward;  // traversed from its first parameter to its last
  };
  std::vector<Piece> pieces;
  TopoDS_Vertex at = chain.a;
  double total = 0;
  for (const auto& e : chain.edges) {
    TopoDS_Vertex v1, v2;
    TopExp::Vertices(e, v1, v2);  // v1 at the first parameter
    BRepAdaptor_Curve c(e);
    const bool forward = v1.IsSame(at);
    at = forward ? v2 : v1;
    const double len = GCPnts_AbscissaPoint::Length(c);
    pieces.push_back({c, len, forward});
    total += len;
  }
  std::vector<Vec3> out;
  out.push_back(to_vec(BRep_Tool::Pnt(chain.a)));
  size_t k = 0;
  double before = 0;  // arc length before piece k
  for (int i = 1; i < n; ++i) {
    const double s = total * i / n;
    while (k + 1 < pieces.size() && before + pieces[k].length < s) before += pieces[k++].length;
    const Piece& p = pieces[k];
    const double local = std::clamp(s - before, 0.0, p.length);
    const double u0 = p.forward ? p.curve.FirstParameter() : p.curve.LastParameter();
    GCPnts_AbscissaPoint ap(p.curve, p.forward ? local : -local, u0);
    out.push_back(to_vec(p.curve.Value(ap.IsDone() ? ap.Parameter() : u0)));
  }
  out.push_back(to_vec(BRep_Tool::Pnt(chain.b)));
  return out;
}

double chain_length(const Chain& chain) {
  double total = 0;
  for (const auto& e : chain.edges) {
    BRepAdaptor_Curve c(e);
    total += GCPnts_AbscissaPoint::Length(c);
  }
  return total;
}

/// How far the chain's tangent turns along it, radians (arcs exactly, other curves sampled).
double chain_turning(const Chain& chain) {
  double total = 0;
  for (const auto& e : chain.edges) {
    BRepAdaptor_Curve c(e);
    if (c.GetType() == GeomAbs_Line) continue;
    if (c.GetType() == GeomAbs_Circle) {
      total += std::abs(c.LastParameter() - c.FirstParameter());
      continue;
    }
    constexpr int kSamples = 32;
    gp_Vec prev;
    for (int i = 0; i < kSamples; ++i) {
      const double t0 = c.FirstParameter() + (c.LastParameter() - c.FirstParameter()) * i / kSamples;
      const double t1 = c.FirstParameter() + (c.LastParameter() - c.FirstParameter()) * (i + 1) / kSamples;
      const gp_Vec v(c.Value(t0), c.Value(t1));
      if (i > 0 && v.Magnitude() > 0 && prev.Magnitude() > 0) total += prev.Angle(v);
      prev = v;
    }
  }
  return total;
}

struct UnionFind {
  std::vector<int> parent;
  int add() {
    parent.push_back(static_cast<int>(parent.size()));
    return parent.back();
  }
  int find(int i) { return parent[i] == i ? i : parent[i] = find(parent[i]); }
  void unite(int a, int b) { parent[find(a)] = find(b); }
};

/// A meshed chain: node ids from vertex a to vertex b.
struct ChainNodes {
  int a = -1, b = -1;  // vertex ids
  std::vector<int> nodes;
};

/// A meshed side: node ids on an (n1+1) × (n2+1) grid whose corner (0,0) is vertex q[0],
/// (n1,0) q[1], (n1,n2) q[2], (0,n2) q[3].
struct SideNodes {
  std::array<int, 4> q{};
  int n1 = 0, n2 = 0;
  std::vector<int> nodes;
  int at(int i, int j) const { return nodes[static_cast<size_t>(j) * (n1 + 1) + i]; }
};

class StructuredMesher {
 public:
  StructuredMesher(const decompose::Decomposition& d, double h, double max_turn) : d_(d), h_(h), max_turn_(max_turn) {}

  BlockMesh run(const Context& ctx) {
    const auto& solids = d_.shapes.impl().solids;
    for (size_t b = 0; b < solids.size(); ++b) {
      cubes_.push_back(decompose::cube_topology(solids[b], d_.smooth_angle, d_.sliver_width, d_.shapes.impl().origin));
      if (!cubes_.back().ok)
        throw StageError("hexmesh", "region " + std::to_string(b) + " is not a block: " + cubes_.back().why);
    }
    // Chains and their interval classes.
    block_chains_.resize(cubes_.size());
    for (size_t b = 0; b < cubes_.size(); ++b) {
      for (int k = 0; k < 12; ++k) block_chains_[b][k] = chain_id(cubes_[b].edges[k]);
      for (int axis = 0; axis < 3; ++axis)
        for (int k = 1; k < 4; ++k) classes_.unite(block_chains_[b][4 * axis], block_chains_[b][4 * axis + k]);
    }
    // A class's count: its longest chain over the size, and enough that no interval of its
    // most curved chain turns by more than max_turn.
    std::map<int, double> class_length;
    std::map<int, int> class_min;
    for (size_t c = 0; c < chains_.size(); ++c) {
      const int k = classes_.find(static_cast<int>(c));
      double& l = class_length[k];
      l = std::max(l, chain_length(chains_[c]));
      int& m = class_min[k];
      m = std::max(m, static_cast<int>(std::ceil(chain_turning(chains_[c]) / max_turn_ - 1e-9)));
    }
    for (size_t c = 0; c < chains_.size(); ++c) {
      const int k = classes_.find(static_cast<int>(c));
      intervals_.push_back(std::max({1, class_min[k], static_cast<int>(std::lround(class_length[k] / h_))}));
    }
    out_.curve_classes = static_cast<int>(class_length.size());
    out_.curves = static_cast<int>(chains_.size());
    out_.size = h_;

    for (size_t b = 0; b < cubes_.size(); ++b) {
      mesh_block(b);
      ctx.report("hexmesh", static_cast<double>(b + 1) / cubes_.size());
    }
    // Smoothing: nodes inside the solid move freely, nodes on one boundary side stay on its
    // faces, nodes on two or more (edges and corners of the boundary) stay where they are.
    NodeFreedom freedom;
    freedom.kind.assign(out_.mesh.nodes.size(), NodeFreedom::kFree);
    for (const auto& [node, sides] : node_sides_)
      freedom.kind[node] = sides.size() == 1 ? *sides.begin() : NodeFreedom::kFixed;
    freedom.project = [&](int side, const Vec3& p) { return boundary_sides_[side]->nearest(p, 1e-7 * h_); };
    out_.smoothing = smooth_mesh(out_.mesh, freedom, smooth_);
    return std::move(out_);
  }

 private:
  int vertex_node(const TopoDS_Vertex& v) {
    const int before = vertices_.Extent();
    const int i = vertices_.Add(v);
    if (i > before) vertex_nodes_.push_back(new_node(to_vec(BRep_Tool::Pnt(v))));
    return i - 1;
  }
  int new_node(const Vec3& p) {
    out_.mesh.nodes.push_back(p);
    return static_cast<int>(out_.mesh.nodes.size()) - 1;
  }
  /// The id of a chain, the same for the two blocks that share it.
  int chain_id(const Chain& c) {
    std::vector<int> key;
    for (const auto& e : c.edges) key.push_back(edges_.Add(e));
    std::sort(key.begin(), key.end());
    const auto [it, added] = chain_ids_.emplace(key, static_cast<int>(chains_.size()));
    if (added) {
      chains_.push_back(c);
      classes_.add();
    }
    return it->second;
  }
  /// Node ids of chain c from vertex `from` to its other end.
  std::vector<int> chain_nodes(int c, int from) {
    auto it = chain_nodes_.find(c);
    if (it == chain_nodes_.end()) {
      ChainNodes cn;
      cn.a = vertex_node(chains_[c].a);
      cn.b = vertex_node(chains_[c].b);
      const auto pts = divide_chain(chains_[c], intervals_[c]);
      cn.nodes.push_back(vertex_nodes_[cn.a]);
      for (size_t i = 1; i + 1 < pts.size(); ++i) cn.nodes.push_back(new_node(pts[i]));
      cn.nodes.push_back(vertex_nodes_[cn.b]);
      it = chain_nodes_.emplace(c, std::move(cn)).first;
    }
    std::vector<int> nodes = it->second.nodes;
    if (from != it->second.a) std::reverse(nodes.begin(), nodes.end());
    return nodes;
  }

  /// Side s of block b: node id at (i, j), i along the side's first edge (corner 0 → 1).
  const SideNodes& side_nodes(size_t b, int s) {
    const auto& cube = cubes_[b];
    std::array<int, 4> q;
    for (int k = 0; k < 4; ++k) q[k] = vertex_node(cube.corners[kCubeSides[s][k]]);
    std::array<int, 4> sorted = q;
    std::sort(sorted.begin(), sorted.end());
    auto it = sides_.find(sorted);
    if (it != sides_.end()) return it->second;
    // The four chains around the side, each from q[k] to q[k+1].
    std::array<std::vector<int>, 4> border;
    for (int k = 0; k < 4; ++k) {
      const int c0 = kCubeSides[s][k], c1 = kCubeSides[s][(k + 1) % 4];
      int chain = -1;
      for (int e = 0; e < 12; ++e)
        if ((kCubeEdges[e][0] == c0 && kCubeEdges[e][1] == c1) || (kCubeEdges[e][0] == c1 && kCubeEdges[e][1] == c0))
          chain = block_chains_[b][e];
      border[k] = chain_nodes(chain, q[k]);
    }
    SideNodes sn;
    sn.q = q;
    sn.n1 = static_cast<int>(border[0].size()) - 1;
    sn.n2 = static_cast<int>(border[1].size()) - 1;
    if (static_cast<int>(border[2].size()) - 1 != sn.n1 || static_cast<int>(border[3].size()) - 1 != sn.n2)
      throw StageError("hexmesh", "block " + std::to_string(b) + ": opposite edges of a side got different intervals");
    sn.nodes.assign(static_cast<size_t>(sn.n1 + 1) * (sn.n2 + 1), -1);
    auto set = [&](int i, int j, int node) { sn.nodes[static_cast<size_t>(j) * (sn.n1 + 1) + i] = node; };
    for (int i = 0; i <= sn.n1; ++i) set(i, 0, border[0][i]), set(i, sn.n2, border[2][sn.n1 - i]);
    for (int j = 0; j <= sn.n2; ++j) set(sn.n1, j, border[1][j]), set(0, j, border[3][sn.n2 - j]);
    auto projector = std::make_unique<FaceProjector>(cube.sides[s]);
    auto X = [&](int i, int j) -> const Vec3& { return out_.mesh.nodes[sn.at(i, j)]; };
    for (int j = 1; j < sn.n2; ++j)
      for (int i = 1; i < sn.n1; ++i) {
        const double u = static_cast<double>(i) / sn.n1, v = static_cast<double>(j) / sn.n2;
        const Vec3 p = (1 - v) * X(i, 0) + v * X(i, sn.n2) + (1 - u) * X(0, j) + u * X(sn.n1, j) -
                       ((1 - u) * (1 - v) * X(0, 0) + u * (1 - v) * X(sn.n1, 0) + u * v * X(sn.n1, sn.n2) +
                        (1 - u) * v * X(0, sn.n2));
        set(i, j, new_node(projector->project(p, 1e-7 * h_)));
      }
    // A side on the solid's boundary (if only in part: a cut may go on from a boundary face
    // in one logical face): its nodes stay on its boundary faces when smoothed.
    const auto& origin = d_.shapes.impl().origin;
    std::vector<TopoDS_Face> on_boundary;
    for (const auto& f : cube.sides[s])
      if (!origin.IsBound(f) || origin.Find(f) < 0) on_boundary.push_back(f);
    if (!on_boundary.empty()) {
      const int id = static_cast<int>(boundary_sides_.size());
      boundary_sides_.push_back(on_boundary.size() == cube.sides[s].size() ? std::move(projector)
                                                                           : std::make_unique<FaceProjector>(on_boundary));
      for (int node : sn.nodes) node_sides_[node].insert(id);
    }
    return sides_.emplace(sorted, std::move(sn)).first->second;
  }

  void mesh_block(size_t b) {
    const auto& cube = cubes_[b];
    const int n[3] = {intervals_[block_chains_[b][0]], intervals_[block_chains_[b][4]], intervals_[block_chains_[b][8]]};
    auto index = [&](int i, int j, int k) { return (static_cast<size_t>(k) * (n[1] + 1) + j) * (n[0] + 1) + i; };
    std::vector<int> node(static_cast<size_t>(n[0] + 1) * (n[1] + 1) * (n[2] + 1), -1);
    // Local cube coordinates of each corner, in units of the block's intervals.
    static constexpr int kCorner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                          {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    for (int s = 0; s < 6; ++s) {
      const SideNodes& sn = side_nodes(b, s);
      // Where this block's side corners 0, 1, 3 sit on the stored grid: an affine index map.
      std::array<std::array<int, 2>, 4> grid_at;  // stored (i, j) of the side's corner k
      for (int k = 0; k < 4; ++k) {
        const int v = vertex_node(cube.corners[kCubeSides[s][k]]);
        const int slot = static_cast<int>(std::find(sn.q.begin(), sn.q.end(), v) - sn.q.begin());
        grid_at[k] = {slot == 1 || slot == 2 ? sn.n1 : 0, slot >= 2 ? sn.n2 : 0};
      }
      const int* c0 = kCorner[kCubeSides[s][0]];
      const int* c1 = kCorner[kCubeSides[s][1]];
      const int* c3 = kCorner[kCubeSides[s][3]];
      int a1 = 0, a2 = 0;  // the block axes along the side's corner 0 → 1 and 0 → 3
      for (int a = 0; a < 3; ++a) {
        if (c1[a] != c0[a]) a1 = a;
        if (c3[a] != c0[a]) a2 = a;
      }
      const int m1 = n[a1], m2 = n[a2];
      for (int t2 = 0; t2 <= m2; ++t2)
        for (int t1 = 0; t1 <= m1; ++t1) {
          int ijk[3];
          for (int a = 0; a < 3; ++a) ijk[a] = c0[a] * n[a];
          ijk[a1] += (c1[a1] > c0[a1] ? 1 : -1) * t1;
          ijk[a2] += (c3[a2] > c0[a2] ? 1 : -1) * t2;
          const double f1 = m1 ? static_cast<double>(t1) / m1 : 0, f2 = m2 ? static_cast<double>(t2) / m2 : 0;
          const int gi = static_cast<int>(std::lround(grid_at[0][0] + f1 * (grid_at[1][0] - grid_at[0][0]) +
                                                      f2 * (grid_at[3][0] - grid_at[0][0])));
          const int gj = static_cast<int>(std::lround(grid_at[0][1] + f1 * (grid_at[1][1] - grid_at[0][1]) +
                                                      f2 * (grid_at[3][1] - grid_at[0][1])));
          node[index(ijk[0], ijk[1], ijk[2])] = sn.at(gi, gj);
        }
    }
    auto X = [&](int i, int j, int k) -> const Vec3& { return out_.mesh.nodes[node[index(i, j, k)]]; };
    for (int k = 1; k < n[2]; ++k)
      for (int j = 1; j < n[1]; ++j)
        for (int i = 1; i < n[0]; ++i) {
          const double u = static_cast<double>(i) / n[0], v = static_cast<double>(j) / n[1],
                       w = static_cast<double>(k) / n[2];
          const int I = n[0], J = n[1], K = n[2];
          const Vec3 faces = (1 - u) * X(0, j, k) + u * X(I, j, k) + (1 - v) * X(i, 0, k) + v * X(i, J, k) +
                             (1 - w) * X(i, j, 0) + w * X(i, j, K);
          const Vec3 edges = (1 - u) * (1 - v) * X(0, 0, k) + u * (1 - v) * X(I, 0, k) + u * v * X(I, J, k) +
                             (1 - u) * v * X(0, J, k) + (1 - u) * (1 - w) * X(0, j, 0) + u * (1 - w) * X(I, j, 0) +
                             u * w * X(I, j, K) + (1 - u) * w * X(0, j, K) + (1 - v) * (1 - w) * X(i, 0, 0) +
                             v * (1 - w) * X(i, J, 0) + v * w * X(i, J, K) + (1 - v) * w * X(i, 0, K);
          const Vec3 corners = (1 - u) * (1 - v) * (1 - w) * X(0, 0, 0) + u * (1 - v) * (1 - w) * X(I, 0, 0) +
                               u * v * (1 - w) * X(I, J, 0) + (1 - u) * v * (1 - w) * X(0, J, 0) +
                               (1 - u) * (1 - v) * w * X(0, 0, K) + u * (1 - v) * w * X(I, 0, K) +
                               u * v * w * X(I, J, K) + (1 - u) * v * w * X(0, J, K);
          node[index(i, j, k)] = new_node(faces - edges + corners);
        }
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) {
          out_.mesh.hexes.push_back({node[index(i, j, k)], node[index(i + 1, j, k)], node[index(i + 1, j + 1, k)],
                                     node[index(i, j + 1, k)], node[index(i, j, k + 1)], node[index(i + 1, j, k + 1)],
                                     node[index(i + 1, j + 1, k + 1)], node[index(i, j + 1, k + 1)]});
          out_.mesh.block.push_back(d_.blocks[b].id);
        }
  }

  const decompose::Decomposition& d_;
  double h_;
  BlockMesh out_;
  std::vector<CubeTopology> cubes_;
  std::vector<std::array<int, 12>> block_chains_;
  TopTools_IndexedMapOfShape vertices_, edges_;
  std::vector<int> vertex_nodes_;
  std::map<std::vector<int>, int> chain_ids_;
  std::vector<Chain> chains_;
  UnionFind classes_;
  double max_turn_ = 0;
  std::vector<int> intervals_;
  std::map<int, ChainNodes> chain_nodes_;
  std::map<std::array<int, 4>, SideNodes> sides_;
  std::vector<std::unique_ptr<FaceProjector>> boundary_sides_;  ///< sides on the solid's boundary
  std::map<int, std::set<int>> node_sides_;                      ///< node -> the boundary sides it is on
  SmoothParams smooth_;
};

}  // namespace

BlockMesh mesh_blocks_structured(const decompose::Decomposition& blocks, double h, double max_turn,
                                 const Context& ctx) {
  for (const auto& b : blocks.blocks)
    if (b.kind != decompose::BlockKind::Mappable)
      throw StageError("hexmesh", "region " + std::to_string(b.id.value) + " is " + decompose::to_string(b.kind) +
                                      (b.why.empty() ? "" : " (" + b.why + ")") + ": only mappable blocks are meshed");
  ctx.report("hexmesh", 0);
  try {
    return StructuredMesher(blocks, h, max_turn).run(ctx);
  } catch (const Standard_Failure& e) {
    const char* what = e.GetMessageString();
    throw StageError("hexmesh", std::string("OpenCASCADE failed: ") + (what && *what ? what : e.DynamicType()->Name()));
  }
}

}  // namespace mhx::hexmesh

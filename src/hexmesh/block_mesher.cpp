// Structured hex meshing of logical cubes: each chain of edges is divided by arc length into the
// number of intervals of its class (opposite edges of every block side are one class), each
// side is a Coons patch of its four chains projected onto its faces, each block's inside a
// transfinite interpolation of its six sides. A straight swept block is a prism over a quad
// mesh of its source face. Chains and sides are meshed once and shared by the blocks on both
// sides, so the mesh is conformal.
#include <BRepAdaptor_Curve.hxx>
#include <BRepAdaptor_Surface.hxx>
#include <BRepTools.hxx>
#include <BRepTools_WireExplorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopoDS_Wire.hxx>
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
#include "hexmesh/gmsh_session.h"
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

/// The node of a stored side at fractions (f1, f2) from the asking block's corner 0 towards
/// its corners 1 and 3, whose corner nodes are `corners` (the side may have been stored from
/// the other block's view, turned or mirrored): an affine map of the grid indices.
int side_node_at(const SideNodes& sn, const std::array<int, 4>& corners, double f1, double f2) {
  std::array<std::array<int, 2>, 4> at;  // stored (i, j) of the asking block's corner k
  for (int k = 0; k < 4; ++k) {
    const int slot = static_cast<int>(std::find(sn.q.begin(), sn.q.end(), corners[k]) - sn.q.begin());
    at[k] = {slot == 1 || slot == 2 ? sn.n1 : 0, slot >= 2 ? sn.n2 : 0};
  }
  const int gi = static_cast<int>(std::lround(at[0][0] + f1 * (at[1][0] - at[0][0]) + f2 * (at[3][0] - at[0][0])));
  const int gj = static_cast<int>(std::lround(at[0][1] + f1 * (at[1][1] - at[0][1]) + f2 * (at[3][1] - at[0][1])));
  return sn.at(gi, gj);
}

/// A swept block: an n-gon planar source face, a planar target face of n edges, and one
/// four-edged side face per source edge. A straight extrusion moves every source point by
/// `shift`; otherwise (a twisted or tapered sweep) the inner nodes follow the side faces.
struct Prism {
  TopoDS_Face source, target;
  std::vector<TopoDS_Vertex> v, w;  ///< source corners in the wire's order, and the target corner each goes to
  std::vector<Chain> a, b, lat;     ///< a[k]: v[k] → v[k+1]; b[k]: w[k] → w[k+1]; lat[k]: v[k] → w[k]
  std::vector<TopoDS_Face> sides;   ///< sides[k] holds a[k] and b[k]
  Vec3 shift = Vec3::Zero();        ///< the mean move of the corners, source to target
  bool straight = true;             ///< every corner moves by `shift`, along straight edges
};

/// The prism of a swept region, or nullopt with the reason in `why`: planar source and target
/// faces with n edges each, n side faces of four edges, one edge from each source corner to the
/// target.
std::optional<Prism> prism_topology(const TopoDS_Solid& solid, double tol, std::string& why) {
  TopTools_IndexedMapOfShape faces;
  TopExp::MapShapes(solid, TopAbs_FACE, faces);
  TopTools_IndexedDataMapOfShapeListOfShape edge_faces, vertex_edges;
  TopExp::MapShapesAndUniqueAncestors(solid, TopAbs_EDGE, TopAbs_FACE, edge_faces);
  TopExp::MapShapesAndUniqueAncestors(solid, TopAbs_VERTEX, TopAbs_EDGE, vertex_edges);
  auto edges_of = [](const TopoDS_Shape& f) {
    TopTools_IndexedMapOfShape m;
    TopExp::MapShapes(f, TopAbs_EDGE, m);
    return m;
  };
  const int nf = faces.Extent();
  for (int si = 1; si <= nf; ++si)
    for (int ti = 1; ti <= nf; ++ti) {
      if (si == ti) continue;
      const TopoDS_Face src = TopoDS::Face(faces(si)), tgt = TopoDS::Face(faces(ti));
      const auto es = edges_of(src), et = edges_of(tgt);
      if (es.Extent() != et.Extent() || nf != es.Extent() + 2) continue;
      if (BRepAdaptor_Surface(src).GetType() != GeomAbs_Plane) continue;
      Prism p;
      p.source = src;
      p.target = tgt;
      bool ok = true;
      for (BRepTools_WireExplorer wx(BRepTools::OuterWire(src), src); wx.More() && ok; wx.Next()) {
        const TopoDS_Edge e = wx.Current();
        const TopoDS_Vertex v0 = wx.CurrentVertex();
        TopoDS_Vertex e0, e1;
        TopExp::Vertices(e, e0, e1);
        const TopoDS_Vertex v1 = e0.IsSame(v0) ? e1 : e0;
        p.v.push_back(v0);
        p.a.push_back({v0, v1, {e}});
        // The side face across e, of four edges.
        const auto& around = edge_faces.FindFromKey(e);
        TopoDS_Face side;
        for (const auto& f : around)
          if (!f.IsSame(src)) side = TopoDS::Face(f);
        ok = !side.IsNull() && edges_of(side).Extent() == 4;
        if (ok) p.sides.push_back(side);
      }
      const size_t n = p.v.size();
      if (!ok || static_cast<int>(n) != es.Extent()) continue;
      // Each corner's lateral edge (in neither cap) and the target corner it leads to.
      for (size_t k = 0; k < n && ok; ++k) {
        int found = 0;
        for (const auto& e : vertex_edges.FindFromKey(p.v[k])) {
          if (es.Contains(e) || et.Contains(e)) continue;
          TopoDS_Vertex e0, e1;
          TopExp::Vertices(TopoDS::Edge(e), e0, e1);
          const TopoDS_Vertex w = e0.IsSame(p.v[k]) ? e1 : e0;
          p.w.push_back(w);
          p.lat.push_back({p.v[k], w, {TopoDS::Edge(e)}});
          ++found;
        }
        ok = found == 1;
      }
      if (!ok) continue;
      // The target's edge between consecutive target corners.
      for (size_t k = 0; k < n && ok; ++k) {
        const TopoDS_Vertex &w0 = p.w[k], &w1 = p.w[(k + 1) % n];
        bool got = false;
        for (int i = 1; i <= et.Extent() && !got; ++i) {
          TopoDS_Vertex e0, e1;
          TopExp::Vertices(TopoDS::Edge(et(i)), e0, e1);
          if ((e0.IsSame(w0) && e1.IsSame(w1)) || (e0.IsSame(w1) && e1.IsSame(w0))) {
            p.b.push_back({w0, w1, {TopoDS::Edge(et(i))}});
            got = true;
          }
        }
        ok = got;
      }
      if (!ok) continue;
      // A straight extrusion: every corner moves by the same vector, along straight edges.
      for (size_t k = 0; k < n; ++k) p.shift += to_vec(BRep_Tool::Pnt(p.w[k])) - to_vec(BRep_Tool::Pnt(p.v[k]));
      p.shift /= static_cast<double>(n);
      for (size_t k = 0; k < n && p.straight; ++k) {
        const Vec3 v = to_vec(BRep_Tool::Pnt(p.v[k])), d = to_vec(BRep_Tool::Pnt(p.w[k])) - v;
        BRepAdaptor_Curve c(p.lat[k].edges[0]);
        const Vec3 mid = to_vec(c.Value(0.5 * (c.FirstParameter() + c.LastParameter())));
        p.straight = (d - p.shift).norm() < tol && (mid - (v + 0.5 * d)).norm() < tol;
      }
      if (!p.straight && BRepAdaptor_Surface(tgt).GetType() != GeomAbs_Plane) {
        why = "its target is neither its source moved along straight parallel edges nor a planar face";
        return std::nullopt;
      }
      return p;
    }
  why = "no planar source face with four-edged side faces";
  return std::nullopt;
}

/// Mean-value coordinates (Floater 2003) of x, inside the planar polygon `ring`, with
/// respect to its vertices: they sum to one and reproduce affine functions.
std::vector<double> mean_value_coordinates(const std::vector<Vec3>& ring, const Vec3& x) {
  const size_t n = ring.size();
  std::vector<double> w(n, 0.0);
  Vec3 normal = Vec3::Zero();
  for (size_t i = 0; i < n; ++i) normal += (ring[i] - x).cross(ring[(i + 1) % n] - x);
  if (!(normal.norm() > 0)) {
    w.assign(n, 1.0 / static_cast<double>(n));
    return w;
  }
  normal.normalize();
  std::vector<double> half_tan(n), dist(n);
  for (size_t i = 0; i < n; ++i) {
    const Vec3 a = ring[i] - x, b = ring[(i + 1) % n] - x;
    dist[i] = a.norm();
    const double angle = std::atan2(a.cross(b).dot(normal), a.dot(b));
    half_tan[i] = std::tan(0.5 * angle);
  }
  double sum = 0;
  for (size_t i = 0; i < n; ++i) {
    if (!(dist[i] > 0)) {  // x is a vertex
      w.assign(n, 0.0);
      w[i] = 1;
      return w;
    }
    w[i] = (half_tan[(i + n - 1) % n] + half_tan[i]) / dist[i];
    sum += w[i];
  }
  for (auto& v : w) v /= sum;
  return w;
}

class StructuredMesher {
 public:
  StructuredMesher(const decompose::Decomposition& d, double h, double max_turn, double max_hexes, double unit)
      : d_(d), h_(h), max_turn_(max_turn), max_hexes_(max_hexes), unit_(unit) {}

  BlockMesh run(const Context& ctx) {
    const auto& solids = d_.shapes.impl().solids;
    prisms_.resize(solids.size());
    for (size_t b = 0; b < solids.size(); ++b) {
      if (d_.blocks[b].kind == decompose::BlockKind::Swept) {
        std::string why;
        prisms_[b] = prism_topology(solids[b], 1e-3 * h_, why);
        if (!prisms_[b]) throw StageError("hexmesh", "region " + std::to_string(b) + " is swept, but not meshed: " + why);
        cubes_.emplace_back();
        continue;
      }
      cubes_.push_back(decompose::cube_topology(solids[b], d_.smooth_angle, d_.sliver_width, d_.shapes.impl().origin));
      if (!cubes_.back().ok)
        throw StageError("hexmesh", "region " + std::to_string(b) + " is not a block: " + cubes_.back().why);
    }
    // Chains and their interval classes: a cube's four parallel edges are one class; a prism's
    // source and target edges pairwise, its lateral edges all together.
    block_chains_.resize(cubes_.size());
    prism_chains_.resize(cubes_.size());
    for (size_t b = 0; b < cubes_.size(); ++b) {
      if (prisms_[b]) {
        auto& pc = prism_chains_[b];
        for (size_t k = 0; k < prisms_[b]->v.size(); ++k) {
          pc.a.push_back(chain_id(prisms_[b]->a[k]));
          pc.b.push_back(chain_id(prisms_[b]->b[k]));
          pc.lat.push_back(chain_id(prisms_[b]->lat[k]));
          classes_.unite(pc.a[k], pc.b[k]);
          classes_.unite(pc.lat[0], pc.lat[k]);
        }
        continue;
      }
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
      // Bounded, so that a size far too small for the part reaches the size check, not an overflow.
      const double n = std::min(1e9, std::round(class_length[k] / h_));
      intervals_.push_back(std::max({1, class_min[k], static_cast<int>(n)}));
    }
    // A prism's source is quad-meshed by splitting a coarser mesh through its every other border
    // node (Gmsh's full-quad recombination): each of its edges needs an even interval count.
    for (size_t b = 0; b < cubes_.size(); ++b) {
      if (!prisms_[b]) continue;
      for (int c : prism_chains_[b].a) {
        if (intervals_[c] % 2 == 0) continue;
        const int cls = classes_.find(c);
        for (size_t o = 0; o < chains_.size(); ++o)
          if (classes_.find(static_cast<int>(o)) == cls) ++intervals_[o];
      }
    }
    check_mesh_size(hex_estimate(), h_, max_hexes_, unit_);
    out_.curve_classes = static_cast<int>(class_length.size());
    out_.curves = static_cast<int>(chains_.size());
    out_.size = h_;

    for (size_t b = 0; b < cubes_.size(); ++b) {
      if (prisms_[b])
        mesh_prism(b);
      else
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
  /// Hexes the intervals give: n0·n1·n2 per cube; per prism, its source's quads counted as a
  /// square of a quarter of its border's intervals, times its layers.
  double hex_estimate() const {
    double total = 0;
    for (size_t b = 0; b < cubes_.size(); ++b) {
      if (prisms_[b]) {
        double border = 0;
        for (int c : prism_chains_[b].a) border += intervals_[c];
        total += (border / 4) * (border / 4) * intervals_[prism_chains_[b].lat[0]];
        continue;
      }
      const auto& ch = block_chains_[b];
      total += static_cast<double>(intervals_[ch[0]]) * intervals_[ch[4]] * intervals_[ch[8]];
    }
    return total;
  }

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
    std::array<TopoDS_Vertex, 4> corners;
    std::array<int, 4> chains;
    for (int k = 0; k < 4; ++k) {
      corners[k] = cube.corners[kCubeSides[s][k]];
      const int c0 = kCubeSides[s][k], c1 = kCubeSides[s][(k + 1) % 4];
      for (int e = 0; e < 12; ++e)
        if ((kCubeEdges[e][0] == c0 && kCubeEdges[e][1] == c1) || (kCubeEdges[e][0] == c1 && kCubeEdges[e][1] == c0))
          chains[k] = block_chains_[b][e];
    }
    return side_grid(b, corners, chains, cube.sides[s]);
  }

  /// The side with these corners (chain k joining corner k to corner k + 1) on these faces,
  /// meshed once: node id at (i, j), i along corner 0 → 1. `b` names the block in errors.
  const SideNodes& side_grid(size_t b, const std::array<TopoDS_Vertex, 4>& corners, const std::array<int, 4>& chains,
                             const std::vector<TopoDS_Face>& faces) {
    std::array<int, 4> q;
    for (int k = 0; k < 4; ++k) q[k] = vertex_node(corners[k]);
    std::array<int, 4> sorted = q;
    std::sort(sorted.begin(), sorted.end());
    auto it = sides_.find(sorted);
    if (it != sides_.end()) return it->second;
    // The four chains around the side, each from q[k] to q[k+1].
    std::array<std::vector<int>, 4> border;
    for (int k = 0; k < 4; ++k) border[k] = chain_nodes(chains[k], q[k]);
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
    auto projector = std::make_unique<FaceProjector>(faces);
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
    for (const auto& f : faces)
      if (!origin.IsBound(f) || origin.Find(f) < 0) on_boundary.push_back(f);
    if (!on_boundary.empty()) {
      const int id = static_cast<int>(boundary_sides_.size());
      boundary_sides_.push_back(on_boundary.size() == faces.size() ? std::move(projector)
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
      std::array<int, 4> corners;
      for (int k = 0; k < 4; ++k) corners[k] = vertex_node(cube.corners[kCubeSides[s][k]]);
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
          node[index(ijk[0], ijk[1], ijk[2])] = side_node_at(sn, corners, f1, f2);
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

  /// A prism block: its source face quad-meshed by Gmsh within its edges' nodes, each quad
  /// extruded through the lateral intervals, the side faces' grids shared with the neighbours.
  void mesh_prism(size_t b) {
    const Prism& p = *prisms_[b];
    const auto& pc = prism_chains_[b];
    const size_t n = p.v.size();
    const int layers = intervals_[pc.lat[0]];
    const auto& origin = d_.shapes.impl().origin;
    for (const auto& f : {p.source, p.target})
      if (origin.IsBound(f) && origin.Find(f) >= 0)
        throw StageError("hexmesh", "region " + std::to_string(b) + " is swept from or onto a cut face, shared with "
                                                                     "another block");
    // Side k, with corners v[k], v[k+1], w[k+1], w[k]; node at (i along a[k], layer j).
    std::vector<const SideNodes*> sides(n);
    std::vector<std::array<int, 4>> q(n);
    for (size_t k = 0; k < n; ++k) {
      const size_t k1 = (k + 1) % n;
      sides[k] = &side_grid(b, {p.v[k], p.v[k1], p.w[k1], p.w[k]}, {pc.a[k], pc.lat[k1], pc.b[k], pc.lat[k]},
                            {p.sides[k]});
      q[k] = {vertex_node(p.v[k]), vertex_node(p.v[k1]), vertex_node(p.w[k1]), vertex_node(p.w[k])};
    }
    auto side_node = [&](size_t k, int i, int j) {
      return side_node_at(*sides[k], q[k], static_cast<double>(i) / intervals_[pc.a[k]],
                          static_cast<double>(j) / layers);
    };
    // The source's border, as (side, index along it), from v[0] round.
    std::vector<std::pair<size_t, int>> border;
    for (size_t k = 0; k < n; ++k)
      for (int i = 0; i < intervals_[pc.a[k]]; ++i) border.emplace_back(k, i);
    // Node ids per layer of each source node (Gmsh's tag).
    std::map<std::size_t, std::vector<int>> column;
    std::vector<std::array<std::size_t, 4>> quads;
    {
      GmshSession session;
      try {
        // Every other border node (the corners among them: every edge has an even count) as
        // Gmsh's points; the node in the middle of each line is the border node between.
        std::vector<int> points, lines;
        for (size_t i = 0; i < border.size(); i += 2) {
          const Vec3& x = out_.mesh.nodes[side_node(border[i].first, border[i].second, 0)];
          points.push_back(gmsh::model::geo::addPoint(x.x(), x.y(), x.z(), 2 * h_));
        }
        for (size_t i = 0; i < points.size(); ++i)
          lines.push_back(gmsh::model::geo::addLine(points[i], points[(i + 1) % points.size()]));
        const int surface = gmsh::model::geo::addPlaneSurface({gmsh::model::geo::addCurveLoop(lines)});
        gmsh::model::geo::synchronize();
        // Two elements per line: the full-quad recombination meshes through half of them and
        // splits every element in the end.
        for (int l : lines) gmsh::model::mesh::setTransfiniteCurve(l, 3);
        gmsh::model::mesh::setRecombine(2, surface);
        gmsh::option::setNumber("Mesh.MeshSizeMax", 2 * h_);
        gmsh::option::setNumber("Mesh.Algorithm", 6);
        gmsh::option::setNumber("Mesh.RecombinationAlgorithm", 3);  // Blossom, then every element split into quads
        gmsh::model::mesh::generate(2);
        std::vector<int> types;
        std::vector<std::vector<std::size_t>> etags, enodes;
        gmsh::model::mesh::getElements(types, etags, enodes, 2, surface);
        for (size_t t = 0; t < types.size(); ++t) {
          if (types[t] != 3)
            throw StageError("hexmesh", "region " + std::to_string(b) + ": Gmsh's quad mesh of its source face left "
                                                                         "other elements than quads");
          for (size_t e = 0; e + 3 < enodes[t].size(); e += 4)
            quads.push_back({enodes[t][e], enodes[t][e + 1], enodes[t][e + 2], enodes[t][e + 3]});
        }
        std::vector<std::size_t> tags;
        std::vector<double> xyz, uv;
        auto border_column = [&](std::size_t tag, size_t i) {
          auto& col = column[tag];
          for (int j = 0; j <= layers; ++j) col.push_back(side_node(border[i].first, border[i].second, j));
        };
        for (size_t i = 0; i < points.size(); ++i) {
          gmsh::model::mesh::getNodes(tags, xyz, uv, 0, points[i]);
          border_column(tags.at(0), 2 * i);
          gmsh::model::mesh::getNodes(tags, xyz, uv, 1, lines[i], false, false);
          if (tags.size() != 1)
            throw StageError("hexmesh", "region " + std::to_string(b) + ": Gmsh split a border line of its source "
                                                                         "face into " + std::to_string(tags.size() + 1));
          border_column(tags[0], 2 * i + 1);
        }
        gmsh::model::mesh::getNodes(tags, xyz, uv, 2, surface, false, false);
        // A straight extrusion moves the inner nodes with the corners. Otherwise each inner node
        // moves, layer by layer, by the mean-value blend of its source border's moves (which
        // keeps a translation, and an affine map, as they are); on the target it goes onto
        // the target's plane.
        std::vector<Vec3> ring;                // the source's border nodes
        std::vector<std::vector<Vec3>> moves;  // [layer][border node]
        Vec3 plane_point = Vec3::Zero(), plane_normal = Vec3::Zero();
        if (!p.straight) {
          for (const auto& [k, i] : border) ring.push_back(out_.mesh.nodes[side_node(k, i, 0)]);
          moves.assign(layers + 1, std::vector<Vec3>(border.size()));
          for (int j = 0; j <= layers; ++j)
            for (size_t i = 0; i < border.size(); ++i)
              moves[j][i] = out_.mesh.nodes[side_node(border[i].first, border[i].second, j)] - ring[i];
          const gp_Pln plane = BRepAdaptor_Surface(p.target).Plane();
          const gp_Dir& nz = plane.Axis().Direction();
          plane_point = to_vec(plane.Location());
          plane_normal = Vec3(nz.X(), nz.Y(), nz.Z());
        }
        for (size_t i = 0; i < tags.size(); ++i) {
          const Vec3 x(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
          auto& col = column[tags[i]];
          if (p.straight) {
            for (int j = 0; j <= layers; ++j) col.push_back(new_node(x + p.shift * (static_cast<double>(j) / layers)));
            continue;
          }
          const std::vector<double> lambda = mean_value_coordinates(ring, x);
          col.push_back(new_node(x));
          for (int j = 1; j <= layers; ++j) {
            Vec3 y = x;
            for (size_t r = 0; r < ring.size(); ++r) y += lambda[r] * moves[j][r];
            if (j == layers) y -= (y - plane_point).dot(plane_normal) * plane_normal;
            col.push_back(new_node(y));
          }
        }
      } catch (const StageError&) {
        throw;
      } catch (...) {
        throw StageError("hexmesh", "region " + std::to_string(b) + ": Gmsh's quad mesh of its source face failed: " +
                                        last_gmsh_error());
      }
    }
    if (quads.empty()) throw StageError("hexmesh", "region " + std::to_string(b) + ": no quads on its source face");
    for (auto qd : quads) {
      for (auto t : qd)
        if (!column.count(t)) throw StageError("hexmesh", "region " + std::to_string(b) + ": a quad node of its source face is unknown");
      const Vec3 &p0 = out_.mesh.nodes[column[qd[0]][0]], &p1 = out_.mesh.nodes[column[qd[1]][0]],
                 &p3 = out_.mesh.nodes[column[qd[3]][0]];
      if ((p1 - p0).cross(p3 - p0).dot(p.shift) < 0) std::swap(qd[1], qd[3]);
      for (int j = 0; j < layers; ++j) {
        out_.mesh.hexes.push_back({column[qd[0]][j], column[qd[1]][j], column[qd[2]][j], column[qd[3]][j],
                                   column[qd[0]][j + 1], column[qd[1]][j + 1], column[qd[2]][j + 1],
                                   column[qd[3]][j + 1]});
        out_.mesh.block.push_back(d_.blocks[b].id);
      }
    }
    // The source and target are on the solid's boundary: their nodes stay on them when smoothed.
    for (int layer : {0, layers}) {
      const int id = static_cast<int>(boundary_sides_.size());
      boundary_sides_.push_back(std::make_unique<FaceProjector>(std::vector<TopoDS_Face>{layer == 0 ? p.source : p.target}));
      for (const auto& [tag, col] : column) node_sides_[col[layer]].insert(id);
    }
  }

  const decompose::Decomposition& d_;
  double h_;
  BlockMesh out_;
  std::vector<CubeTopology> cubes_;
  std::vector<std::array<int, 12>> block_chains_;
  std::vector<std::optional<Prism>> prisms_;  ///< per block: its prism when it is swept
  struct PrismChains {
    std::vector<int> a, b, lat;
  };
  std::vector<PrismChains> prism_chains_;
  TopTools_IndexedMapOfShape vertices_, edges_;
  std::vector<int> vertex_nodes_;
  std::map<std::vector<int>, int> chain_ids_;
  std::vector<Chain> chains_;
  UnionFind classes_;
  double max_turn_ = 0;
  double max_hexes_ = 0;
  double unit_ = 1;
  std::vector<int> intervals_;
  std::map<int, ChainNodes> chain_nodes_;
  std::map<std::array<int, 4>, SideNodes> sides_;
  std::vector<std::unique_ptr<FaceProjector>> boundary_sides_;  ///< sides on the solid's boundary
  std::map<int, std::set<int>> node_sides_;                      ///< node -> the boundary sides it is on
  SmoothParams smooth_;
};

}  // namespace

BlockMesh mesh_blocks_structured(const decompose::Decomposition& blocks, double h, double max_turn, const Context& ctx,
                                 double max_hexes, double unit) {
  for (const auto& b : blocks.blocks)
    if (b.kind == decompose::BlockKind::Other)
      throw StageError("hexmesh", "region " + std::to_string(b.id.value) + " is " + decompose::to_string(b.kind) +
                                      (b.why.empty() ? "" : " (" + b.why + ")") +
                                      ": only mappable and swept blocks are meshed");
  ctx.report("hexmesh", 0);
  try {
    return StructuredMesher(blocks, h, max_turn, max_hexes, unit).run(ctx);
  } catch (const Standard_Failure& e) {
    const char* what = e.GetMessageString();
    throw StageError("hexmesh", std::string("OpenCASCADE failed: ") + (what && *what ? what : e.DynamicType()->Name()));
  }
}

}  // namespace mhx::hexmesh

// The logical cube of a region: smooth patches of faces, the vertices where three patches meet,
// the chains of edges between patches, and the cube's corner order from that graph alone.
#include "decompose/block_topology.h"

#include <BRepAdaptor_Curve.hxx>
#include <BRepAdaptor_Surface.hxx>
#include <BRepGProp.hxx>
#include <BRepLProp_SLProps.hxx>
#include <GCPnts_AbscissaPoint.hxx>
#include <GProp_GProps.hxx>
#include <Poly_Triangulation.hxx>
#include <BRep_Tool.hxx>
#include <ShapeAnalysis_Surface.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <algorithm>
#include <map>
#include <numeric>
#include <set>

namespace mhx::decompose {

namespace {

gp_Pnt edge_middle(const TopoDS_Edge& e) {
  BRepAdaptor_Curve c(e);
  return c.Value(0.5 * (c.FirstParameter() + c.LastParameter()));
}

double edge_length(const TopoDS_Edge& e) {
  if (BRep_Tool::Degenerated(e)) return 0;
  BRepAdaptor_Curve c(e);
  return GCPnts_AbscissaPoint::Length(c);
}

/// The area of the face's triangulation if it has one (robust to pcurves that a loose fuzzy
/// split left approximate), else OpenCASCADE's integration.
double face_area(const TopoDS_Face& face) {
  TopLoc_Location loc;
  const Handle(Poly_Triangulation) tri = BRep_Tool::Triangulation(face, loc);
  if (tri.IsNull()) {
    GProp_GProps props;
    BRepGProp::SurfaceProperties(face, props);
    return props.Mass();
  }
  double area = 0;
  for (int i = 1; i <= tri->NbTriangles(); ++i) {
    int a, b, c;
    tri->Triangle(i).Get(a, b, c);
    const gp_Pnt pa = tri->Node(a), pb = tri->Node(b), pc = tri->Node(c);
    area += 0.5 * gp_Vec(pa, pb).Crossed(gp_Vec(pa, pc)).Magnitude();
  }
  return area;
}

int find(std::vector<int>& parent, int i) { return parent[i] == i ? i : parent[i] = find(parent, parent[i]); }

}  // namespace

gp_Vec outward_normal(const TopoDS_Face& face, const gp_Pnt& p) {
  BRepAdaptor_Surface s(face);
  ShapeAnalysis_Surface sas(BRep_Tool::Surface(face));
  const gp_Pnt2d uv = sas.ValueOfUV(p, 1e-7);
  BRepLProp_SLProps props(s, uv.X(), uv.Y(), 1, 1e-9);
  if (!props.IsNormalDefined()) return {};
  gp_Vec n(props.Normal());
  if (face.Orientation() == TopAbs_REVERSED) n.Reverse();
  return n;
}

namespace {

/// The solid's faces and vertices, its edges with the faces around each, and each face as
/// oriented in the solid.
struct SolidMaps {
  TopTools_IndexedMapOfShape faces, vertices;
  TopTools_IndexedDataMapOfShapeListOfShape edge_faces;
  std::vector<TopoDS_Face> oriented;  ///< per face index: MapShapes keeps the first occurrence

  explicit SolidMaps(const TopoDS_Solid& solid) {
    TopExp::MapShapes(solid, TopAbs_FACE, faces);
    TopExp::MapShapes(solid, TopAbs_VERTEX, vertices);
    TopExp::MapShapesAndAncestors(solid, TopAbs_EDGE, TopAbs_FACE, edge_faces);
    oriented.resize(faces.Extent());
    for (TopExp_Explorer f(solid, TopAbs_FACE); f.More(); f.Next()) {
      const int i = faces.FindIndex(f.Current()) - 1;
      if (oriented[i].IsNull()) oriented[i] = TopoDS::Face(f.Current());
    }
  }
};

/// Per edge index (from 1): the two faces it joins, lower index first; {-1, -1} for a
/// degenerate edge, a seam (one face) or a non-manifold edge.
using EdgePairs = std::vector<std::pair<int, int>>;

/// Whether faces a and b are one logical face along `edge`. Pieces of one cut are one face.
/// Faces of the solid's boundary, or of different cuts (two streamlines that joined end to
/// end, a cut plane going on from a boundary face), are one face where they go on smoothly:
/// within the smooth angle for boundary faces, half of it across cuts (cuts meeting at a
/// crossing of the network are at right angles).
bool same_logical_face(const SolidMaps& maps, const TopoDS_Edge& edge, int a, int b, double smooth_angle,
                       const TopTools_DataMapOfShapeInteger& origin) {
  const auto& oriented = maps.oriented;
  const int ka = origin.IsBound(oriented[a]) ? origin.Find(oriented[a]) : -1;
  const int kb = origin.IsBound(oriented[b]) ? origin.Find(oriented[b]) : -1;
  bool same = ka >= 0 && ka == kb;
  if (!same) {
    const gp_Pnt p = edge_middle(edge);
    const gp_Vec na = outward_normal(oriented[a], p), nb = outward_normal(oriented[b], p);
    const double limit = ka < 0 && kb < 0 ? smooth_angle : 0.5 * smooth_angle;
    same = na.Magnitude() > 0 && nb.Magnitude() > 0 && na.Angle(nb) < limit;
  }
  return same;
}

/// Smooth patches: unites in `parent` the faces across edges where they are one logical face;
/// the faces each edge joins.
EdgePairs join_smooth_faces(const SolidMaps& maps, double smooth_angle, const TopTools_DataMapOfShapeInteger& origin,
                            std::vector<int>& parent) {
  const auto& edge_faces = maps.edge_faces;
  EdgePairs edge_pair(edge_faces.Extent() + 1, {-1, -1});
  for (int e = 1; e <= edge_faces.Extent(); ++e) {
    const TopoDS_Edge& edge = TopoDS::Edge(edge_faces.FindKey(e));
    if (BRep_Tool::Degenerated(edge)) continue;
    std::set<int> fs;
    for (const auto& f : edge_faces.FindFromIndex(e)) fs.insert(maps.faces.FindIndex(f) - 1);
    if (fs.size() != 2) continue;  // a seam (one face) or a non-manifold edge
    const int a = *fs.begin(), b = *fs.rbegin();
    edge_pair[e] = {a, b};
    if (same_logical_face(maps, edge, a, b, smooth_angle, origin)) parent[find(parent, a)] = find(parent, b);
  }
  return edge_pair;
}

/// The neighbour of face i across an edge at least half its longest (`longest`) whose normal
/// there is nearest to i's, or -1.
int smoothest_long_side_neighbour(const SolidMaps& maps, const EdgePairs& edge_pair, int i, double longest) {
  int best = -1;
  double best_angle = 1e300;
  for (TopExp_Explorer x(maps.oriented[i], TopAbs_EDGE); x.More(); x.Next()) {
    const TopoDS_Edge& edge = TopoDS::Edge(x.Current());
    const int e = maps.edge_faces.FindIndex(edge);
    if (e <= 0 || edge_pair[e].first < 0 || edge_length(edge) < 0.5 * longest) continue;
    const int j = edge_pair[e].first == i ? edge_pair[e].second : edge_pair[e].first;
    const gp_Pnt p = edge_middle(edge);
    const gp_Vec ni = outward_normal(maps.oriented[i], p), nj = outward_normal(maps.oriented[j], p);
    const double angle = ni.Magnitude() > 0 && nj.Magnitude() > 0 ? ni.Angle(nj) : 1e300;
    if (angle < best_angle) best_angle = angle, best = j;
  }
  return best;
}

/// Slivers: faces narrower than `sliver_width` (where cuts meet a little apart, within the
/// splitter's fuzzy value) join, in `parent`, the neighbour across their long side that they
/// go on most smoothly from. Only slivers that are a patch of their own: one already part of
/// a larger face (a piece of a cut) would fuse that face with another.
void absorb_slivers(const SolidMaps& maps, const EdgePairs& edge_pair, double sliver_width, std::vector<int>& parent) {
  const int nf = static_cast<int>(maps.oriented.size());
  std::vector<int> members(nf, 0);
  for (int i = 0; i < nf; ++i) ++members[find(parent, i)];
  if (!(sliver_width > 0)) return;
  for (int i = 0; i < nf; ++i) {
    if (members[find(parent, i)] > 1) continue;
    double longest = 0;
    for (TopExp_Explorer x(maps.oriented[i], TopAbs_EDGE); x.More(); x.Next())
      longest = std::max(longest, edge_length(TopoDS::Edge(x.Current())));
    if (!(longest > 0) || face_area(maps.oriented[i]) >= sliver_width * longest) continue;
    const int best = smoothest_long_side_neighbour(maps, edge_pair, i, longest);
    if (best >= 0) parent[find(parent, i)] = find(parent, best);
  }
}

/// Each face's patch, numbered in the order of the faces' first appearance; `count` patches.
std::vector<int> number_patches(std::vector<int>& parent, int& count) {
  const int nf = static_cast<int>(parent.size());
  std::map<int, int> patch_of_root;
  std::vector<int> patch(nf);
  for (int i = 0; i < nf; ++i)
    patch[i] = patch_of_root.emplace(find(parent, i), static_cast<int>(patch_of_root.size())).first->second;
  count = static_cast<int>(patch_of_root.size());
  return patch;
}

/// Per vertex index (from 0): the patches of the faces around it.
std::vector<std::set<int>> patches_around_vertices(const SolidMaps& maps, const std::vector<int>& patch) {
  std::vector<std::set<int>> vertex_patches(maps.vertices.Extent());
  for (size_t i = 0; i < maps.oriented.size(); ++i)
    for (TopExp_Explorer v(maps.oriented[i], TopAbs_VERTEX); v.More(); v.Next())
      vertex_patches[maps.vertices.FindIndex(v.Current()) - 1].insert(patch[i]);
  return vertex_patches;
}

/// The corners, where three patches meet, in vertex order; false, with `why`, at a vertex
/// where more meet or unless there are 8.
bool find_corners(const std::vector<std::set<int>>& vertex_patches, std::vector<int>& corner_ids, std::string& why) {
  for (size_t v = 0; v < vertex_patches.size(); ++v) {
    if (vertex_patches[v].size() > 3) {
      why = "a vertex where " + std::to_string(vertex_patches[v].size()) + " logical faces meet";
      return false;
    }
    if (vertex_patches[v].size() == 3) corner_ids.push_back(static_cast<int>(v));
  }
  if (corner_ids.size() != 8) {
    why = std::to_string(corner_ids.size()) + " corners";
    return false;
  }
  return true;
}

/// Vertex -> (edge index, other vertex) for the edges between two patches.
using EdgeWalk = std::map<int, std::vector<std::pair<int, int>>>;
/// (corner, corner) -> the chain of edges from the first.
using ChainMap = std::map<std::pair<int, int>, Chain>;

/// The edges between two patches, as an adjacency of vertices.
EdgeWalk logical_edge_graph(const SolidMaps& maps, const EdgePairs& edge_pair, const std::vector<int>& patch) {
  EdgeWalk walk;
  for (int e = 1; e <= maps.edge_faces.Extent(); ++e) {
    const auto [a, b] = edge_pair[e];
    if (a < 0 || patch[a] == patch[b]) continue;
    TopoDS_Vertex v1, v2;
    TopExp::Vertices(TopoDS::Edge(maps.edge_faces.FindKey(e)), v1, v2);
    const int i1 = maps.vertices.FindIndex(v1) - 1, i2 = maps.vertices.FindIndex(v2) - 1;
    walk[i1].emplace_back(e, i2);
    walk[i2].emplace_back(e, i1);
  }
  return walk;
}

/// The chains of edges between patches, walked from each corner along each of its three
/// logical edges to the next corner; false, with `why`, where they do not form such chains.
bool trace_chains(const SolidMaps& maps, EdgeWalk& walk, const std::vector<int>& corner_ids, ChainMap& chains,
                  std::string& why) {
  const std::set<int> is_corner(corner_ids.begin(), corner_ids.end());
  for (int c : corner_ids) {
    if (walk[c].size() != 3) {
      why = "a corner with " + std::to_string(walk[c].size()) + " logical edges";
      return false;
    }
    for (auto [e, next] : walk[c]) {
      Chain chain;
      chain.a = TopoDS::Vertex(maps.vertices(c + 1));
      int prev_edge = e, v = next;
      chain.edges.push_back(TopoDS::Edge(maps.edge_faces.FindKey(e)));
      while (!is_corner.count(v)) {
        if (walk[v].size() != 2 || chain.edges.size() > 10000) {
          why = "a logical edge that branches";
          return false;
        }
        const auto& nx = walk[v][0].first == prev_edge ? walk[v][1] : walk[v][0];
        prev_edge = nx.first;
        v = nx.second;
        chain.edges.push_back(TopoDS::Edge(maps.edge_faces.FindKey(prev_edge)));
      }
      if (v == c) {
        why = "a logical edge that closes on itself";
        return false;
      }
      chain.b = TopoDS::Vertex(maps.vertices(v + 1));
      chains[{c, v}] = chain;
    }
  }
  return true;
}

/// The direction in which a chain leaves its first vertex: the tangent at the corner, not a
/// chord near it.
gp_Vec leaving_direction(const Chain& chain) {
  const gp_Pnt a = BRep_Tool::Pnt(chain.a);
  BRepAdaptor_Curve c(chain.edges.front());
  const double t0 = c.FirstParameter(), t1 = c.LastParameter();
  const bool from_first = c.Value(t0).SquareDistance(a) <= c.Value(t1).SquareDistance(a);
  gp_Pnt p;
  gp_Vec d;
  c.D1(from_first ? t0 : t1, p, d);
  return from_first ? d : d.Reversed();
}

/// The corners (vertex indices) in cube order from the graph of chains alone: 0 and its
/// neighbours 1, 3, 4; the rest as common neighbours. False, with `why`, when they do not
/// form a cube.
bool order_cube(const std::vector<int>& corner_ids, const ChainMap& chains, std::array<int, 8>& cube,
                std::string& why) {
  auto adjacent = [&](int a, int b) { return chains.count({a, b}) > 0; };
  auto neighbours = [&](int a) {
    std::vector<int> n;
    for (int c : corner_ids)
      if (adjacent(a, c)) n.push_back(c);
    return n;
  };
  cube[0] = corner_ids[0];
  const auto n0 = neighbours(cube[0]);
  if (n0.size() != 3) {
    why = "a corner with " + std::to_string(n0.size()) + " neighbour corners";
    return false;
  }
  auto common = [&](int a, int b, int except) {
    for (int c : corner_ids)
      if (c != except && adjacent(a, c) && adjacent(b, c)) return c;
    return -1;
  };
  auto order = [&](int c1, int c3, int c4) {
    cube[1] = c1, cube[3] = c3, cube[4] = c4;
    cube[2] = common(c1, c3, cube[0]);
    cube[5] = common(c1, c4, cube[0]);
    cube[7] = common(c3, c4, cube[0]);
    cube[6] = cube[2] < 0 || cube[5] < 0 ? -1 : common(cube[2], cube[5], cube[1]);
  };
  order(n0[0], n0[1], n0[2]);
  // Right-handed at corner 0, from the directions its three chains leave it in (not the chords
  // to the neighbour corners: those of a block that bends by 180° are parallel).
  auto leaving = [&](int to) { return leaving_direction(chains.at({cube[0], to})); };
  if (std::count(cube.begin(), cube.end(), -1) == 0) {
    const gp_Vec a = leaving(cube[1]), b = leaving(cube[3]), c = leaving(cube[4]);
    if (a.Dot(b.Crossed(c)) < 0) order(n0[1], n0[0], n0[2]);
  }
  std::set<int> distinct(cube.begin(), cube.end());
  if (std::count(cube.begin(), cube.end(), -1) > 0 || distinct.size() != 8 || !adjacent(cube[6], cube[7])) {
    why = "its corners do not form a cube";
    return false;
  }
  return true;
}

/// Each side's faces: those of the one patch all four of its corners touch; false, with
/// out.why, when a side has no such single patch.
bool collect_sides(const SolidMaps& maps, const std::vector<int>& patch,
                   const std::vector<std::set<int>>& vertex_patches, const std::array<int, 8>& cube,
                   CubeTopology& out) {
  for (int s = 0; s < 6; ++s) {
    std::set<int> common_patches = vertex_patches[cube[kCubeSides[s][0]]];
    for (int k = 1; k < 4; ++k) {
      std::set<int> keep;
      for (int p : vertex_patches[cube[kCubeSides[s][k]]])
        if (common_patches.count(p)) keep.insert(p);
      common_patches = keep;
    }
    if (common_patches.size() != 1) {
      out.why = "a side of its cube is not one logical face";
      return false;
    }
    for (size_t i = 0; i < maps.oriented.size(); ++i)
      if (patch[i] == *common_patches.begin()) out.sides[s].push_back(maps.oriented[i]);
  }
  return true;
}
}  // namespace

CubeTopology cube_topology(const TopoDS_Solid& solid, double smooth_angle, double sliver_width,
                           const TopTools_DataMapOfShapeInteger& origin) {
  CubeTopology out;
  const SolidMaps maps(solid);
  // Smooth patches: union across edges where the outward normals agree; slivers join a neighbour.
  std::vector<int> parent(maps.faces.Extent());
  std::iota(parent.begin(), parent.end(), 0);
  const EdgePairs edge_pair = join_smooth_faces(maps, smooth_angle, origin, parent);
  absorb_slivers(maps, edge_pair, sliver_width, parent);
  const std::vector<int> patch = number_patches(parent, out.logical_faces);
  if (out.logical_faces != 6) {
    out.why = std::to_string(out.logical_faces) + " logical faces";
    return out;
  }
  // Patches around each vertex; corners are where three meet.
  const std::vector<std::set<int>> vertex_patches = patches_around_vertices(maps, patch);
  std::vector<int> corner_ids;
  if (!find_corners(vertex_patches, corner_ids, out.why)) return out;
  // Edges between two patches, as an adjacency of vertices, walked from corner to corner.
  EdgeWalk walk = logical_edge_graph(maps, edge_pair, patch);
  ChainMap chains;
  if (!trace_chains(maps, walk, corner_ids, chains, out.why)) return out;
  std::array<int, 8> cube{};
  if (!order_cube(corner_ids, chains, cube, out.why)) return out;
  for (int k = 0; k < 8; ++k) out.corners[k] = TopoDS::Vertex(maps.vertices(cube[k] + 1));
  for (int k = 0; k < 12; ++k) out.edges[k] = chains.at({cube[kCubeEdges[k][0]], cube[kCubeEdges[k][1]]});
  if (!collect_sides(maps, patch, vertex_patches, cube, out)) return out;
  out.ok = true;
  return out;
}

SideMismatch mismatched_sides(const std::vector<TopoDS_Solid>& solids, const std::vector<CubeTopology>& cubes) {
  // Faces and vertices numbered over all regions (shared ones once), the regions of each face.
  TopTools_IndexedMapOfShape faces, vertices;
  std::vector<std::vector<int>> owners;
  for (size_t i = 0; i < solids.size(); ++i)
    for (TopExp_Explorer f(solids[i], TopAbs_FACE); f.More(); f.Next()) {
      const int k = faces.Add(f.Current()) - 1;
      if (k >= static_cast<int>(owners.size())) owners.resize(k + 1);
      if (std::find(owners[k].begin(), owners[k].end(), static_cast<int>(i)) == owners[k].end())
        owners[k].push_back(static_cast<int>(i));
    }
  // Each cube's sides by their sorted corners.
  auto corners_of = [&](const CubeTopology& c, int s) {
    std::array<int, 4> k;
    for (int j = 0; j < 4; ++j) k[j] = vertices.Add(c.corners[kCubeSides[s][j]]);
    std::sort(k.begin(), k.end());
    return k;
  };
  std::set<std::pair<int, std::array<int, 4>>> sides;
  for (size_t i = 0; i < cubes.size(); ++i)
    if (cubes[i].ok)
      for (int s = 0; s < 6; ++s) sides.emplace(static_cast<int>(i), corners_of(cubes[i], s));
  SideMismatch out;
  for (size_t i = 0; i < cubes.size(); ++i) {
    if (!cubes[i].ok) continue;
    for (int s = 0; s < 6; ++s) {
      const std::array<int, 4> key = corners_of(cubes[i], s);
      int unmatched = -1;
      for (const TopoDS_Face& f : cubes[i].sides[s]) {
        const int k = faces.FindIndex(f) - 1;
        if (k < 0) continue;
        for (int j : owners[k])
          if (j != static_cast<int>(i) && cubes[j].ok && !sides.count({j, key})) unmatched = j;
      }
      if (unmatched < 0) continue;
      if (out.count++ == 0) out.block = static_cast<int>(i), out.neighbour = unmatched;
    }
  }
  return out;
}

}  // namespace mhx::decompose

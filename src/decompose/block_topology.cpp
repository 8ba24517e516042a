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

CubeTopology cube_topology(const TopoDS_Solid& solid, double smooth_angle, double sliver_width,
                           const TopTools_DataMapOfShapeInteger& origin) {
  CubeTopology out;
  TopTools_IndexedMapOfShape faces, vertices;
  TopExp::MapShapes(solid, TopAbs_FACE, faces);
  TopExp::MapShapes(solid, TopAbs_VERTEX, vertices);
  TopTools_IndexedDataMapOfShapeListOfShape edge_faces;
  TopExp::MapShapesAndAncestors(solid, TopAbs_EDGE, TopAbs_FACE, edge_faces);
  const int nf = faces.Extent();

  // The face (as oriented in the solid) for each index: MapShapes keeps the first occurrence.
  std::vector<TopoDS_Face> oriented(nf);
  for (TopExp_Explorer f(solid, TopAbs_FACE); f.More(); f.Next()) {
    const int i = faces.FindIndex(f.Current()) - 1;
    if (oriented[i].IsNull()) oriented[i] = TopoDS::Face(f.Current());
  }
  // Smooth patches: union across edges where the outward normals agree.
  std::vector<int> parent(nf);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<std::pair<int, int>> edge_pair(edge_faces.Extent() + 1, {-1, -1});
  for (int e = 1; e <= edge_faces.Extent(); ++e) {
    const TopoDS_Edge& edge = TopoDS::Edge(edge_faces.FindKey(e));
    if (BRep_Tool::Degenerated(edge)) continue;
    std::set<int> fs;
    for (const auto& f : edge_faces.FindFromIndex(e)) fs.insert(faces.FindIndex(f) - 1);
    if (fs.size() != 2) continue;  // a seam (one face) or a non-manifold edge
    const int a = *fs.begin(), b = *fs.rbegin();
    edge_pair[e] = {a, b};
    const int ka = origin.IsBound(oriented[a]) ? origin.Find(oriented[a]) : -1;
    const int kb = origin.IsBound(oriented[b]) ? origin.Find(oriented[b]) : -1;
    // Pieces of one cut are one face. Faces of the solid's boundary, or of different cuts
    // (two streamlines that joined end to end, a cut plane going on from a boundary face),
    // are one face where they go on smoothly: within the smooth angle for boundary faces,
    // half of it across cuts (cuts meeting at a crossing of the network are at right angles).
    bool same = ka >= 0 && ka == kb;
    if (!same) {
      const gp_Pnt p = edge_middle(edge);
      const gp_Vec na = outward_normal(oriented[a], p), nb = outward_normal(oriented[b], p);
      const double limit = ka < 0 && kb < 0 ? smooth_angle : 0.5 * smooth_angle;
      same = na.Magnitude() > 0 && nb.Magnitude() > 0 && na.Angle(nb) < limit;
    }
    if (same) parent[find(parent, a)] = find(parent, b);
  }
  // Slivers: faces narrower than `sliver_width` (where cuts meet a little apart, within the
  // splitter's fuzzy value) belong to the neighbour across their long side that they go on
  // most smoothly from.
  // Only slivers that are a patch of their own: one already part of a larger face (a piece of
  // a cut) would fuse that face with another.
  std::vector<int> members(nf, 0);
  for (int i = 0; i < nf; ++i) ++members[find(parent, i)];
  if (sliver_width > 0)
    for (int i = 0; i < nf; ++i) {
      if (members[find(parent, i)] > 1) continue;
      double longest = 0;
      for (TopExp_Explorer x(oriented[i], TopAbs_EDGE); x.More(); x.Next())
        longest = std::max(longest, edge_length(TopoDS::Edge(x.Current())));
      if (!(longest > 0) || face_area(oriented[i]) >= sliver_width * longest) continue;
      int best = -1;
      double best_angle = 1e300;
      for (TopExp_Explorer x(oriented[i], TopAbs_EDGE); x.More(); x.Next()) {
        const TopoDS_Edge& edge = TopoDS::Edge(x.Current());
        const int e = edge_faces.FindIndex(edge);
        if (e <= 0 || edge_pair[e].first < 0 || edge_length(edge) < 0.5 * longest) continue;
        const int j = edge_pair[e].first == i ? edge_pair[e].second : edge_pair[e].first;
        const gp_Pnt p = edge_middle(edge);
        const gp_Vec ni = outward_normal(oriented[i], p), nj = outward_normal(oriented[j], p);
        const double angle = ni.Magnitude() > 0 && nj.Magnitude() > 0 ? ni.Angle(nj) : 1e300;
        if (angle < best_angle) best_angle = angle, best = j;
      }
      if (best >= 0) parent[find(parent, i)] = find(parent, best);
    }
  std::map<int, int> patch_of_root;
  std::vector<int> patch(nf);
  for (int i = 0; i < nf; ++i)
    patch[i] = patch_of_root.emplace(find(parent, i), static_cast<int>(patch_of_root.size())).first->second;
  out.logical_faces = static_cast<int>(patch_of_root.size());
  if (out.logical_faces != 6) {
    out.why = std::to_string(out.logical_faces) + " logical faces";
    return out;
  }

  // Patches around each vertex; corners are where three meet.
  std::vector<std::set<int>> vertex_patches(vertices.Extent());
  for (int i = 0; i < nf; ++i)
    for (TopExp_Explorer v(oriented[i], TopAbs_VERTEX); v.More(); v.Next())
      vertex_patches[vertices.FindIndex(v.Current()) - 1].insert(patch[i]);
  std::vector<int> corner_ids;
  for (int v = 0; v < vertices.Extent(); ++v) {
    if (vertex_patches[v].size() > 3) {
      out.why = "a vertex where " + std::to_string(vertex_patches[v].size()) + " logical faces meet";
      return out;
    }
    if (vertex_patches[v].size() == 3) corner_ids.push_back(v);
  }
  if (corner_ids.size() != 8) {
    out.why = std::to_string(corner_ids.size()) + " corners";
    return out;
  }

  // Edges between two patches, as an adjacency of vertices, walked from corner to corner.
  std::map<int, std::vector<std::pair<int, int>>> walk;  // vertex -> (edge index, other vertex)
  for (int e = 1; e <= edge_faces.Extent(); ++e) {
    const auto [a, b] = edge_pair[e];
    if (a < 0 || patch[a] == patch[b]) continue;
    TopoDS_Vertex v1, v2;
    TopExp::Vertices(TopoDS::Edge(edge_faces.FindKey(e)), v1, v2);
    const int i1 = vertices.FindIndex(v1) - 1, i2 = vertices.FindIndex(v2) - 1;
    walk[i1].emplace_back(e, i2);
    walk[i2].emplace_back(e, i1);
  }
  std::set<int> is_corner(corner_ids.begin(), corner_ids.end());
  std::map<std::pair<int, int>, Chain> chains;  // (corner, corner) -> chain from the first
  for (int c : corner_ids) {
    if (walk[c].size() != 3) {
      out.why = "a corner with " + std::to_string(walk[c].size()) + " logical edges";
      return out;
    }
    for (auto [e, next] : walk[c]) {
      Chain chain;
      chain.a = TopoDS::Vertex(vertices(c + 1));
      int prev_edge = e, v = next;
      chain.edges.push_back(TopoDS::Edge(edge_faces.FindKey(e)));
      while (!is_corner.count(v)) {
        if (walk[v].size() != 2 || chain.edges.size() > 10000) {
          out.why = "a logical edge that branches";
          return out;
        }
        const auto& nx = walk[v][0].first == prev_edge ? walk[v][1] : walk[v][0];
        prev_edge = nx.first;
        v = nx.second;
        chain.edges.push_back(TopoDS::Edge(edge_faces.FindKey(prev_edge)));
      }
      if (v == c) {
        out.why = "a logical edge that closes on itself";
        return out;
      }
      chain.b = TopoDS::Vertex(vertices(v + 1));
      chains[{c, v}] = chain;
    }
  }
  auto adjacent = [&](int a, int b) { return chains.count({a, b}) > 0; };
  auto neighbours = [&](int a) {
    std::vector<int> n;
    for (int c : corner_ids)
      if (adjacent(a, c)) n.push_back(c);
    return n;
  };
  // Cube order from the graph: 0 and its neighbours 1, 3, 4; the rest as common neighbours.
  std::array<int, 8> cube{};
  cube[0] = corner_ids[0];
  const auto n0 = neighbours(cube[0]);
  if (n0.size() != 3) {
    out.why = "a corner with " + std::to_string(n0.size()) + " neighbour corners";
    return out;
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
  auto leaving = [&](int to) {
    const Chain& chain = chains.at({cube[0], to});
    const gp_Pnt a = BRep_Tool::Pnt(chain.a);
    BRepAdaptor_Curve c(chain.edges.front());
    const double t0 = c.FirstParameter(), t1 = c.LastParameter();
    const bool from_first = c.Value(t0).SquareDistance(a) <= c.Value(t1).SquareDistance(a);
    gp_Pnt p;
    gp_Vec d;
    c.D1(from_first ? t0 : t1, p, d);  // the tangent at the corner, not a chord near it
    return from_first ? d : d.Reversed();
  };
  if (std::count(cube.begin(), cube.end(), -1) == 0) {
    const gp_Vec a = leaving(cube[1]), b = leaving(cube[3]), c = leaving(cube[4]);
    if (a.Dot(b.Crossed(c)) < 0) order(n0[1], n0[0], n0[2]);
  }
  std::set<int> distinct(cube.begin(), cube.end());
  if (std::count(cube.begin(), cube.end(), -1) > 0 || distinct.size() != 8 || !adjacent(cube[6], cube[7])) {
    out.why = "its corners do not form a cube";
    return out;
  }
  for (int k = 0; k < 8; ++k) out.corners[k] = TopoDS::Vertex(vertices(cube[k] + 1));
  for (int k = 0; k < 12; ++k) out.edges[k] = chains.at({cube[kCubeEdges[k][0]], cube[kCubeEdges[k][1]]});
  // Each side: the one patch all four of its corners touch.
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
      return out;
    }
    for (int i = 0; i < nf; ++i)
      if (patch[i] == *common_patches.begin()) out.sides[s].push_back(oriented[i]);
  }
  out.ok = true;
  return out;
}

}  // namespace mhx::decompose

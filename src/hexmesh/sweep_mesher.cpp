// The sweep route: 2.5D solids as stacks of prisms over one quad mesh of their caps' cells.
#include "hexmesh/sweep_mesher.h"

#include <BRepAdaptor_Curve.hxx>
#include <BRepAdaptor_Surface.hxx>
#include <BRepBuilderAPI_MakeVertex.hxx>
#include <BRepExtrema_DistShapeShape.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopoDS_Vertex.hxx>
#include <Eigen/Dense>
#include <numeric>
#include <BRepAlgoAPI_BuilderAlgo.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRepClass3d_SolidClassifier.hxx>
#include <BRepClass_FaceClassifier.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Poly_Triangulation.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <gp_Trsf.hxx>

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include "core/error.h"
#include "decompose/occ_blocks.h"
#include "geometry/occ_solid.h"
#include "hexmesh/gmsh_session.h"

namespace mhx::hexmesh {

namespace {

/// Faces are along or across a direction to this, radians (STEP files carry about 1e-7).
constexpr double kAngleTol = 1e-6;

/// A direction that every face of `shape` is parallel or perpendicular to (planes whose normal
/// is along or across it, cylinders whose axis is along it), tried among the planar faces'
/// normals; its caps (planes across it) in `caps`.
std::optional<gp_Dir> sweep_direction(const TopoDS_Shape& shape, std::vector<TopoDS_Face>& caps, std::string& why_not) {
  TopTools_IndexedMapOfShape faces;
  TopExp::MapShapes(shape, TopAbs_FACE, faces);
  std::vector<gp_Dir> candidates;
  for (int i = 1; i <= faces.Extent(); ++i) {
    BRepAdaptor_Surface s(TopoDS::Face(faces(i)));
    if (s.GetType() != GeomAbs_Plane) continue;
    const gp_Dir n = s.Plane().Axis().Direction();
    if (std::none_of(candidates.begin(), candidates.end(), [&](const gp_Dir& c) { return c.IsParallel(n, kAngleTol); }))
      candidates.push_back(n);
  }
  why_not = candidates.empty() ? "it has no planar face" : "";
  for (const gp_Dir& d : candidates) {
    caps.clear();
    bool ok = true;
    for (int i = 1; i <= faces.Extent() && ok; ++i) {
      const TopoDS_Face& f = TopoDS::Face(faces(i));
      BRepAdaptor_Surface s(f);
      if (s.GetType() == GeomAbs_Plane) {
        const gp_Dir n = s.Plane().Axis().Direction();
        if (n.IsParallel(d, kAngleTol))
          caps.push_back(f);
        else
          ok = n.IsNormal(d, kAngleTol);
      } else {
        ok = s.GetType() == GeomAbs_Cylinder && s.Cylinder().Axis().Direction().IsParallel(d, kAngleTol);
      }
      if (!ok && why_not.empty())
        why_not = "face " + std::to_string(i - 1) + " is neither along nor across any planar face's normal";
    }
    if (ok) return d;
  }
  return std::nullopt;
}

/// A point inside `face`: the centroid of the largest triangle of its triangulation.
gp_Pnt inner_point(const TopoDS_Face& face, double deflection) {
  BRepMesh_IncrementalMesh(face, deflection);
  TopLoc_Location loc;
  const Handle(Poly_Triangulation) tri = BRep_Tool::Triangulation(face, loc);
  gp_Pnt best;
  double best_area = -1;
  if (tri.IsNull()) return best;
  for (int t = 1; t <= tri->NbTriangles(); ++t) {
    int a, b, c;
    tri->Triangle(t).Get(a, b, c);
    const gp_Pnt pa = tri->Node(a).Transformed(loc), pb = tri->Node(b).Transformed(loc),
                 pc = tri->Node(c).Transformed(loc);
    const double area = gp_Vec(pa, pb).Crossed(gp_Vec(pa, pc)).Magnitude();
    if (area > best_area) {
      best_area = area;
      best = gp_Pnt((pa.XYZ() + pb.XYZ() + pc.XYZ()) / 3);
    }
  }
  return best;
}

TopoDS_Shape translated(const TopoDS_Shape& s, const gp_Vec& v) {
  gp_Trsf t;
  t.SetTranslation(v);
  return BRepBuilderAPI_Transform(s, t, true).Shape();
}

/// Quads of every cell (node tags of Gmsh, cell index per quad) and the nodes' positions.
struct QuadMesh {
  std::unordered_map<std::size_t, Vec3> nodes;
  std::vector<std::vector<std::array<std::size_t, 4>>> quads;  ///< per cell
};

/// The index of the cell that holds point p (within tol of its plane), or -1.
int cell_holding(const std::vector<TopoDS_Face>& cells, const gp_Pnt& p, double tol) {
  for (size_t c = 0; c < cells.size(); ++c)
    if (BRepClass_FaceClassifier(cells[c], p, tol).State() == TopAbs_IN) return static_cast<int>(c);
  return -1;
}

/// One all-quad mesh of the cells (which share their common edges) at size h, edges along
/// curves turning by at most max_turn_deg.
QuadMesh quad_mesh(const std::vector<TopoDS_Face>& cells, double h, double max_turn_deg) {
  BRep_Builder builder;
  TopoDS_Compound compound;
  builder.MakeCompound(compound);
  for (const auto& c : cells) builder.Add(compound, c);
  GmshSession session;
  QuadMesh out;
  out.quads.resize(cells.size());
  try {
    gmsh::vectorpair imported;
    gmsh::model::occ::importShapesNativePointer(&compound, imported, true);
    gmsh::model::occ::synchronize();
    gmsh::option::setNumber("Mesh.MeshSizeMin", h / 8);  // room for the arcs' finer sizes
    gmsh::option::setNumber("Mesh.MeshSizeMax", h);
    // Sizes from curvature: this many elements per full turn.
    gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", std::ceil(360 / max_turn_deg));
    gmsh::option::setNumber("Mesh.MinimumElementsPerTwoPi", std::ceil(360 / max_turn_deg));
    gmsh::option::setNumber("Mesh.Algorithm", 6);  // frontal-Delaunay (8, its quad variant, crashes in 4.8)
    gmsh::option::setNumber("Mesh.RecombineAll", 1);
    gmsh::option::setNumber("Mesh.Smoothing", 10);
    // Blossom recombination gives the best quads (worst scaled Jacobian 0.70-0.71 on every 2.5D
    // model tested, against 0.26-0.75 for its full-quad variant, which splits every element)
    // but may leave a triangle; then the full-quad variant.
    for (int algorithm : {1, 3}) {
      gmsh::option::setNumber("Mesh.RecombinationAlgorithm", algorithm);
      gmsh::model::mesh::clear();
      gmsh::model::mesh::generate(2);
      std::vector<int> types;
      std::vector<std::vector<std::size_t>> etags, enodes;
      gmsh::model::mesh::getElements(types, etags, enodes, 2, -1);
      if (std::all_of(types.begin(), types.end(), [](int t) { return t == 3; })) break;
    }
    std::vector<std::size_t> tags;
    std::vector<double> xyz, uv;
    gmsh::model::mesh::getNodes(tags, xyz, uv, -1, -1, true, false);
    for (size_t i = 0; i < tags.size(); ++i) out.nodes[tags[i]] = {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
    gmsh::vectorpair surfaces;
    gmsh::model::getEntities(surfaces, 2);
    std::vector<char> meshed(cells.size(), 0);
    for (const auto& [dim, s] : surfaces) {
      std::vector<int> types;
      std::vector<std::vector<std::size_t>> etags, enodes;
      gmsh::model::mesh::getElements(types, etags, enodes, 2, s);
      if (types.empty() || enodes[0].size() < 4) continue;
      // The cell is the one holding a quad's centre (cells can share their centre of mass: a
      // ring around the rectangle it holds).
      Vec3 centre = Vec3::Zero();
      for (int k = 0; k < 4; ++k) centre += out.nodes.at(enodes[0][k]) / 4;
      const int cell = cell_holding(cells, gp_Pnt(centre.x(), centre.y(), centre.z()), 1e-3 * h);
      if (cell < 0 || meshed[cell]++)
        throw StageError("hexmesh", "sweep: Gmsh's surface " + std::to_string(s) + " is not one of the cells");
      for (size_t k = 0; k < types.size(); ++k) {
        if (types[k] != 3)
          throw StageError("hexmesh", "sweep: Gmsh left elements other than quads on cell " + std::to_string(cell));
        for (size_t e = 0; e + 3 < enodes[k].size(); e += 4)
          out.quads[cell].push_back({enodes[k][e], enodes[k][e + 1], enodes[k][e + 2], enodes[k][e + 3]});
      }
    }
    for (size_t c = 0; c < cells.size(); ++c)
      if (!meshed[c]) throw StageError("hexmesh", "sweep: Gmsh gave cell " + std::to_string(c) + " no quads");
  } catch (const StageError&) {
    throw;
  } catch (...) {
    throw StageError("hexmesh", "sweep: Gmsh's quad mesh of the cells failed: " + last_gmsh_error());
  }
  return out;
}

/// A block: a cell between two levels.
struct Slot {
  int cell, slab;
};

/// Hexes over the quads of each slot's cell through the slot's layers (first_layer[slab] to
/// first_layer[slab + 1]); `at(p, k)` places the cell-plane point p at layer k, and `up` is
/// the direction layers go in (the quads are oriented about it).
template <class At>
void extrude(const QuadMesh& qm, const std::vector<Slot>& slots, const std::vector<int>& first_layer, At at,
             const Vec3& up, HexMesh& mesh) {
  std::map<std::pair<std::size_t, int>, int> node_id;
  auto node = [&](std::size_t tag, int k) {
    auto [it, fresh] = node_id.try_emplace({tag, k}, static_cast<int>(mesh.nodes.size()));
    if (fresh) mesh.nodes.push_back(at(qm.nodes.at(tag), k));
    return it->second;
  };
  for (size_t b = 0; b < slots.size(); ++b) {
    const auto [c, slab] = slots[b];
    for (auto q : qm.quads[c]) {
      const Vec3 &p0 = qm.nodes.at(q[0]), &p1 = qm.nodes.at(q[1]), &p3 = qm.nodes.at(q[3]);
      if ((p1 - p0).cross(p3 - p0).dot(up) < 0) std::swap(q[1], q[3]);
      for (int k = first_layer[slab]; k < first_layer[slab + 1]; ++k) {
        mesh.hexes.push_back({node(q[0], k), node(q[1], k), node(q[2], k), node(q[3], k), node(q[0], k + 1),
                              node(q[1], k + 1), node(q[2], k + 1), node(q[3], k + 1)});
        mesh.block.push_back(BlockId(static_cast<int>(b)));
      }
    }
  }
}

/// The quality figures of `out`'s mesh (made at size h).
void finish(SweptSolid& out, double h) {
  const HexMesh& mesh = out.mesh.mesh;
  if (mesh.hexes.empty()) throw StageError("hexmesh", "sweep: no hexes (no cell inside the solid)");
  out.mesh.size = h;
  // No smoothing: the quads are Gmsh's, smoothed in their plane; the figures are the mesh's.
  double sum = 0, least = 1;
  for (const auto& e : mesh.hexes) {
    std::array<Vec3, 8> x;
    for (int j = 0; j < 8; ++j) x[j] = mesh.nodes[e[j]];
    const double sj = scaled_jacobian(x);
    sum += sj;
    least = std::min(least, sj);
  }
  out.mesh.smoothing.min_before = out.mesh.smoothing.min_after = least;
  out.mesh.smoothing.avg_before = out.mesh.smoothing.avg_after = sum / mesh.hexes.size();
}

Vec3 to_vec(const gp_Pnt& p) { return {p.X(), p.Y(), p.Z()}; }

/// The whole solid as one sweep: two planar faces (source and target) joined by side faces of
/// four edges each, one per edge of the source, whose edges between them are straight, and the
/// target the affine image of the source (its vertices, and the middle of each of its edges).
/// The source's quads go to the target by that map, and layers in between are linear.
std::optional<SweptSolid> single_sweep(const TopoDS_Shape& shape, const geometry::BoundaryModel& boundary,
                                       const HexMeshParams& params, std::string& why_not) {
  const double tol = 1e-6 * boundary.diagonal;
  TopTools_IndexedMapOfShape faces;
  TopExp::MapShapes(shape, TopAbs_FACE, faces);
  const int nf = faces.Extent();
  auto edges_of = [](const TopoDS_Shape& f) {
    TopTools_IndexedMapOfShape m;
    TopExp::MapShapes(f, TopAbs_EDGE, m);
    return m;
  };
  auto shares_edge = [&](const TopoDS_Shape& f, const TopoDS_Shape& g) {
    const auto ef = edges_of(f), eg = edges_of(g);
    for (int i = 1; i <= ef.Extent(); ++i)
      if (eg.Contains(ef(i))) return true;
    return false;
  };
  for (int si = 1; si <= nf; ++si)
    for (int ti = si + 1; ti <= nf; ++ti) {
      const TopoDS_Face src = TopoDS::Face(faces(si)), tgt = TopoDS::Face(faces(ti));
      if (BRepAdaptor_Surface(src).GetType() != GeomAbs_Plane || BRepAdaptor_Surface(tgt).GetType() != GeomAbs_Plane)
        continue;
      const auto es = edges_of(src), et = edges_of(tgt);
      if (es.Extent() != et.Extent() || nf != es.Extent() + 2 || shares_edge(src, tgt)) continue;
      bool ok = true;
      for (int k = 1; k <= nf && ok; ++k)
        if (k != si && k != ti) ok = edges_of(faces(k)).Extent() == 4 && shares_edge(faces(k), src) && shares_edge(faces(k), tgt);
      if (!ok) continue;
      // Each source vertex and the target vertex its sweep edge (straight) leads to.
      TopTools_IndexedDataMapOfShapeListOfShape vertex_edges;
      TopExp::MapShapesAndUniqueAncestors(shape, TopAbs_VERTEX, TopAbs_EDGE, vertex_edges);
      TopTools_IndexedMapOfShape vs;
      TopExp::MapShapes(src, TopAbs_VERTEX, vs);
      std::vector<std::pair<Vec3, Vec3>> pairs;
      double length = 0;
      for (int i = 1; i <= vs.Extent() && ok; ++i) {
        const TopoDS_Vertex v = TopoDS::Vertex(vs(i));
        int found = 0;
        for (const auto& e : vertex_edges.FindFromKey(v)) {
          if (es.Contains(e) || et.Contains(e)) continue;
          ++found;
          TopoDS_Vertex a, b;
          TopExp::Vertices(TopoDS::Edge(e), a, b);
          const TopoDS_Vertex w = a.IsSame(v) ? b : a;
          pairs.emplace_back(to_vec(BRep_Tool::Pnt(v)), to_vec(BRep_Tool::Pnt(w)));
          // Straight (whatever its curve type): its quarter points on the chord.
          BRepAdaptor_Curve c(TopoDS::Edge(e));
          const auto& [p0, p1] = pairs.back();
          for (double f : {0.25, 0.5, 0.75}) {
            const Vec3 m = to_vec(c.Value(c.FirstParameter() + f * (c.LastParameter() - c.FirstParameter())));
            const Vec3 chord = (p1 - p0).normalized();
            ok = ok && ((m - p0) - chord * (m - p0).dot(chord)).norm() < tol;
          }
          length += (pairs.back().second - pairs.back().first).norm();
        }
        ok = ok && found == 1;
      }
      if (!ok || pairs.size() < 3) continue;
      // w = c + u a + v b over the source plane's coordinates u, v: least squares.
      const gp_Pln pl = BRepAdaptor_Surface(src).Plane();
      const Vec3 o = to_vec(pl.Location()), e1 = to_vec(gp_Pnt(pl.XAxis().Direction().XYZ())),
                 e2 = to_vec(gp_Pnt(pl.YAxis().Direction().XYZ()));
      Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
      Eigen::Matrix3d atb = Eigen::Matrix3d::Zero();
      for (const auto& [v, w] : pairs) {
        const Eigen::Vector3d row(1, (v - o).dot(e1), (v - o).dot(e2));
        ata += row * row.transpose();
        atb += row * w.transpose();
      }
      const Eigen::Matrix3d coef = ata.ldlt().solve(atb);  // rows: c, a, b
      auto image = [&](const Vec3& p) -> Vec3 {
        return coef.row(0).transpose() + coef.row(1).transpose() * (p - o).dot(e1) +
               coef.row(2).transpose() * (p - o).dot(e2);
      };
      for (const auto& [v, w] : pairs) ok = ok && (image(v) - w).norm() < tol;
      for (int i = 1; i <= es.Extent() && ok; ++i) {  // curved source edges must map onto the target
        BRepAdaptor_Curve c(TopoDS::Edge(es(i)));
        const Vec3 m = image(to_vec(c.Value(0.5 * (c.FirstParameter() + c.LastParameter()))));
        BRepExtrema_DistShapeShape dist(BRepBuilderAPI_MakeVertex(gp_Pnt(m.x(), m.y(), m.z())).Vertex(), tgt);
        ok = dist.IsDone() && dist.Value() < tol;
      }
      if (!ok) continue;
      SweptSolid out;
      const double h = params.size > 0 ? params.size : boundary.diagonal / 25;
      const QuadMesh qm = quad_mesh({src}, h, params.max_turn_deg);
      const int n = std::max(1, static_cast<int>(std::lround(length / pairs.size() / h)));
      const Vec3 centre = std::accumulate(pairs.begin(), pairs.end(), Vec3(Vec3::Zero()),
                                          [](const Vec3& s, const auto& q) { return s + q.first; }) /
                          static_cast<double>(pairs.size());
      out.axis = (image(centre) - centre).normalized();
      out.levels = 2;
      out.cells = 1;
      out.blocks = decompose::make_decomposition({TopoDS::Solid(shape)}, boundary.diagonal, boundary.volume,
                                                 decompose::DecomposeParams{});
      extrude(qm, {{0, 0}}, {0, n},
              [&](const Vec3& p, int k) -> Vec3 { return p + (image(p) - p) * (static_cast<double>(k) / n); },
              out.axis, out.mesh.mesh);
      finish(out, h);
      return out;
    }
  why_not += "; nor is it one sweep (two planar faces joined by four-edged faces, the second an affine image of "
             "the first)";
  return std::nullopt;
}

}  // namespace

std::optional<SweptSolid> sweep_mesh(const geometry::Solid& solid, const geometry::BoundaryModel& boundary,
                                     const HexMeshParams& params, std::string& why_not, const Context& ctx) {
  const TopoDS_Shape& shape = solid.impl().shape;
  const double diag = boundary.diagonal, tol = 1e-7 * diag;
  std::vector<TopoDS_Face> caps;
  const auto dir = sweep_direction(shape, caps, why_not);
  if (!dir) return single_sweep(shape, boundary, params, why_not);
  const gp_Dir d = *dir;
  const gp_Vec dv(d);
  auto level = [&](const gp_Pnt& p) { return gp_Vec(gp_Pnt(0, 0, 0), p).Dot(dv); };

  // The caps' levels, and the caps moved onto the lowest one, cut into cells by each other.
  std::vector<double> levels;
  for (const auto& c : caps) levels.push_back(level(BRepAdaptor_Surface(c).Plane().Location()));
  std::sort(levels.begin(), levels.end());
  levels.erase(std::unique(levels.begin(), levels.end(), [&](double a, double b) { return b - a < tol; }), levels.end());
  if (levels.size() < 2) {
    why_not = "its caps lie on one level";
    return std::nullopt;
  }
  const double t0 = levels.front();
  TopTools_ListOfShape moved;
  for (const auto& c : caps) moved.Append(translated(c, dv * (t0 - level(BRepAdaptor_Surface(c).Plane().Location()))));
  BRepAlgoAPI_BuilderAlgo fuse;
  fuse.SetArguments(moved);
  fuse.SetFuzzyValue(tol);
  fuse.SetRunParallel(false);
  fuse.Build();
  if (fuse.HasErrors()) throw StageError("hexmesh", "sweep: the caps could not be cut into cells");
  TopTools_IndexedMapOfShape cell_map;
  TopExp::MapShapes(fuse.Shape(), TopAbs_FACE, cell_map);
  std::vector<TopoDS_Face> cells;
  for (int i = 1; i <= cell_map.Extent(); ++i) cells.push_back(TopoDS::Face(cell_map(i)));
  ctx.info("sweep along (" + std::to_string(d.X()) + ", " + std::to_string(d.Y()) + ", " + std::to_string(d.Z()) +
           "): " + std::to_string(levels.size()) + " levels, " + std::to_string(cells.size()) + " cells");

  // A block per cell and level interval inside the solid: the cell's prism.
  std::vector<Slot> slots;
  std::vector<TopoDS_Solid> regions;
  for (size_t c = 0; c < cells.size(); ++c) {
    const gp_Pnt p = inner_point(cells[c], 1e-3 * diag);
    for (size_t i = 0; i + 1 < levels.size(); ++i) {
      const gp_Pnt q = p.Translated(dv * (0.5 * (levels[i] + levels[i + 1]) - t0));
      BRepClass3d_SolidClassifier inside(shape, q, tol);
      if (inside.State() != TopAbs_IN) continue;
      const TopoDS_Shape base = translated(cells[c], dv * (levels[i] - t0));
      BRepPrimAPI_MakePrism prism(base, dv * (levels[i + 1] - levels[i]));
      TopoDS_Solid s;
      for (TopExp_Explorer e(prism.Shape(), TopAbs_SOLID); e.More() && s.IsNull(); e.Next()) s = TopoDS::Solid(e.Current());
      if (s.IsNull()) throw StageError("hexmesh", "sweep: no prism over cell " + std::to_string(c));
      regions.push_back(s);
      slots.push_back({static_cast<int>(c), static_cast<int>(i)});
    }
  }
  SweptSolid out;
  out.axis = {d.X(), d.Y(), d.Z()};
  out.levels = static_cast<int>(levels.size());
  out.cells = static_cast<int>(cells.size());
  out.blocks = decompose::make_decomposition(regions, diag, boundary.volume, decompose::DecomposeParams{});

  // One quad mesh of the cells, extruded through each block's level interval.
  const double h = params.size > 0 ? params.size : diag / 25;
  const QuadMesh qm = quad_mesh(cells, h, params.max_turn_deg);
  std::vector<double> layers = {t0};  // every node level
  std::vector<int> first_layer;       // per level interval, its first index in `layers`
  for (size_t i = 0; i + 1 < levels.size(); ++i) {
    first_layer.push_back(static_cast<int>(layers.size()) - 1);
    const int n = std::max(1, static_cast<int>(std::lround((levels[i + 1] - levels[i]) / h)));
    for (int k = 1; k <= n; ++k) layers.push_back(levels[i] + (levels[i + 1] - levels[i]) * k / n);
  }
  first_layer.push_back(static_cast<int>(layers.size()) - 1);
  const Vec3 axis = out.axis;
  extrude(qm, slots, first_layer,
          [&](const Vec3& p, int k) -> Vec3 { return p + axis * (layers[k] - t0); }, axis, out.mesh.mesh);
  finish(out, h);
  return out;
}

}  // namespace mhx::hexmesh

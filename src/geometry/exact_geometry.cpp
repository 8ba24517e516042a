// Exact closest-point queries on the CAD geometry (OpenCASCADE projectors and classifiers),
// used to refine medial points and to validate radii.
#include <BRepBuilderAPI_MakeVertex.hxx>
#include <BRepClass3d_SolidClassifier.hxx>
#include <BRepExtrema_DistShapeShape.hxx>
#include <BRepGProp_Face.hxx>
#include <BRepTools.hxx>
#include <BRepTopAdaptor_FClass2d.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <ElSLib.hxx>
#include <GeomAPI_ProjectPointOnCurve.hxx>
#include <GeomAPI_ProjectPointOnSurf.hxx>
#include <Geom_Curve.hxx>
#include <Geom_Plane.hxx>
#include <Geom_Surface.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Vertex.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>

#include <limits>
#include <memory>

#include "core/error.h"
#include "geometry/occ_solid.h"

namespace mhx::geometry {

namespace {
gp_Pnt pnt(const Vec3& v) { return gp_Pnt(v.x(), v.y(), v.z()); }
Vec3 vec(const gp_Pnt& p) { return {p.X(), p.Y(), p.Z()}; }
}  // namespace

/// Uniform-grid acceleration of point-in-face tests in a planar face's (u, v): cells wholly
/// inside or outside answer at once; cells the boundary crosses fall back to FClass2d.
class PlanarFaceGrid {
 public:
  enum State : char { Out = 0, In = 1, Border = 2 };
  void build(const std::vector<std::vector<gp_Pnt2d>>& loops, double pad) {
    if (loops.empty()) return;
    u0_ = v0_ = 1e300;
    double u1 = -1e300, v1 = -1e300;
    for (const auto& l : loops)
      for (const auto& p : l) u0_ = std::min(u0_, p.X()), v0_ = std::min(v0_, p.Y()), u1 = std::max(u1, p.X()), v1 = std::max(v1, p.Y());
    u0_ -= pad, v0_ -= pad, u1 += pad, v1 += pad;
    du_ = (u1 - u0_) / kN, dv_ = (v1 - v0_) / kN;
    cells_.assign(kN * kN, Out);
    // Border: cells touched by a boundary segment (sampled densely), and their neighbours.
    for (const auto& l : loops)
      for (size_t i = 0; i < l.size(); ++i) {
        const gp_Pnt2d a = l[i], b = l[(i + 1) % l.size()];
        const int steps = 2 + static_cast<int>(4 * std::max(std::abs(b.X() - a.X()) / du_, std::abs(b.Y() - a.Y()) / dv_));
        for (int k = 0; k <= steps; ++k) {
          const double t = static_cast<double>(k) / steps;
          const int cu = cell(a.X() + t * (b.X() - a.X()), u0_, du_), cv = cell(a.Y() + t * (b.Y() - a.Y()), v0_, dv_);
          for (int x = cu - 1; x <= cu + 1; ++x)
            for (int y = cv - 1; y <= cv + 1; ++y)
              if (x >= 0 && y >= 0 && x < kN && y < kN) cells_[x * kN + y] = Border;
        }
      }
    for (int x = 0; x < kN; ++x)
      for (int y = 0; y < kN; ++y) {
        if (cells_[x * kN + y] == Border) continue;
        const double u = u0_ + (x + 0.5) * du_, v = v0_ + (y + 0.5) * dv_;
        bool inside = false;  // even-odd rule over all loops
        for (const auto& l : loops)
          for (size_t i = 0, j = l.size() - 1; i < l.size(); j = i++) {
            const gp_Pnt2d &a = l[i], &b = l[j];
            if ((a.Y() > v) != (b.Y() > v) && u < (b.X() - a.X()) * (v - a.Y()) / (b.Y() - a.Y()) + a.X()) inside = !inside;
          }
        cells_[x * kN + y] = inside ? In : Out;
      }
    built_ = true;
  }
  /// In, Out, or Border (ask the exact classifier).
  State state(double u, double v) const {
    if (!built_) return Border;
    const int x = cell(u, u0_, du_), y = cell(v, v0_, dv_);
    if (x < 0 || y < 0 || x >= kN || y >= kN) return Out;
    return static_cast<State>(cells_[x * kN + y]);
  }

 private:
  static constexpr int kN = 96;
  static int cell(double t, double t0, double dt) { return static_cast<int>(std::floor((t - t0) / dt)); }
  double u0_ = 0, v0_ = 0, du_ = 1, dv_ = 1;
  std::vector<char> cells_;
  bool built_ = false;
};

struct FaceQuery {
  TopoDS_Face face;
  Handle(Geom_Surface) surface;
  bool plane = false;
  gp_Pln pln;
  std::unique_ptr<GeomAPI_ProjectPointOnSurf> projector;
  std::unique_ptr<BRepTopAdaptor_FClass2d> classifier;
  std::unique_ptr<BRepGProp_Face> normals;  ///< outward normals (face orientation applied)
  gp_Dir plane_normal;                      ///< outward normal, planes only
  PlanarFaceGrid grid;                      ///< fast in/out for planes
  bool outside(double u, double v) const {
    switch (grid.state(u, v)) {
      case PlanarFaceGrid::In: return false;
      case PlanarFaceGrid::Out: return true;
      default: return classifier->Perform(gp_Pnt2d(u, v)) == TopAbs_OUT;
    }
  }
};

struct EdgeQuery {
  TopoDS_Edge edge;
  Handle(Geom_Curve) curve;
  double first = 0, last = 0;
  std::unique_ptr<GeomAPI_ProjectPointOnCurve> projector;
};

struct ExactGeometryImpl {
  TopoDS_Shape solid;
  TopoDS_Compound boundary;  ///< all faces, for whole-boundary distances
  std::vector<FaceQuery> faces;
  std::vector<EdgeQuery> edges;
  std::vector<TopoDS_Vertex> vertices;
  double tol2d = 1e-9;
  BRepExtrema_DistShapeShape boundary_distance;  ///< boundary loaded once; S1 set per query
  std::vector<Box3> face_boxes, edge_boxes;
  std::vector<Vec3> vertex_points;
};

namespace {
double box_distance(const Box3& b, const Vec3& p) { return (p - p.cwiseMax(b.min()).cwiseMin(b.max())).norm(); }
}  // namespace

namespace {
/// Chains open 2D polylines into closed loops by matching end points; empty if they don't close.
std::vector<std::vector<gp_Pnt2d>> chain_polylines(std::vector<std::vector<gp_Pnt2d>> pieces, double tol) {
  std::vector<std::vector<gp_Pnt2d>> loops;
  std::vector<char> used(pieces.size(), 0);
  for (size_t s = 0; s < pieces.size(); ++s) {
    if (used[s]) continue;
    used[s] = 1;
    std::vector<gp_Pnt2d> loop = pieces[s];
    while (loop.front().Distance(loop.back()) > tol) {
      bool found = false;
      for (size_t k = 0; k < pieces.size() && !found; ++k) {
        if (used[k]) continue;
        if (pieces[k].front().Distance(loop.back()) <= tol) {
          loop.insert(loop.end(), pieces[k].begin() + 1, pieces[k].end());
          used[k] = found = true;
        } else if (pieces[k].back().Distance(loop.back()) <= tol) {
          loop.insert(loop.end(), pieces[k].rbegin() + 1, pieces[k].rend());
          used[k] = found = true;
        }
      }
      if (!found) return {};
    }
    loop.pop_back();
    if (loop.size() >= 3) loops.push_back(std::move(loop));
  }
  return loops;
}
}  // namespace

std::unique_ptr<ExactGeometry> ExactGeometry::clone() const { return std::make_unique<ExactGeometry>(solid_, *model_); }

ExactGeometry::ExactGeometry(const Solid& solid, const BoundaryModel& model)
    : impl_(std::make_unique<ExactGeometryImpl>()), solid_(solid), model_(&model) {
  const TopoDS_Shape& shape = solid.impl().shape;
  impl_->solid = shape;
  TopTools_IndexedMapOfShape fmap, emap, vmap;
  TopExp::MapShapes(shape, TopAbs_FACE, fmap);
  TopExp::MapShapes(shape, TopAbs_EDGE, emap);
  TopExp::MapShapes(shape, TopAbs_VERTEX, vmap);
  if (fmap.Extent() != static_cast<int>(model.faces.size()) || emap.Extent() != static_cast<int>(model.edges.size()))
    throw StageError("geometry", "boundary model does not match the solid");
  BRep_Builder builder;
  builder.MakeCompound(impl_->boundary);
  impl_->faces.resize(fmap.Extent());
  for (int i = 1; i <= fmap.Extent(); ++i) {
    FaceQuery& q = impl_->faces[i - 1];
    q.face = TopoDS::Face(fmap(i));
    builder.Add(impl_->boundary, q.face);
    q.surface = BRep_Tool::Surface(q.face);
    double u0, u1, v0, v1;
    BRepTools::UVBounds(q.face, u0, u1, v0, v1);
    Handle(Geom_Plane) plane = Handle(Geom_Plane)::DownCast(q.surface);
    if (!plane.IsNull()) {
      q.plane = true;
      q.pln = plane->Pln();
    } else {
      q.projector = std::make_unique<GeomAPI_ProjectPointOnSurf>();
      const double du = 1e-6 * (u1 - u0), dv = 1e-6 * (v1 - v0);
      q.projector->Init(q.surface, u0 - du, u1 + du, v0 - dv, v1 + dv);
    }
    q.classifier = std::make_unique<BRepTopAdaptor_FClass2d>(q.face, 1e-9);
    q.normals = std::make_unique<BRepGProp_Face>(q.face);
    if (q.plane) {
      gp_Pnt tmp;
      gp_Vec n;
      q.normals->Normal(0.5 * (u0 + u1), 0.5 * (v0 + v1), tmp, n);
      q.plane_normal = gp_Dir(n);
      // The face's wires in (u, v), from the edge polylines, for the grid.
      std::vector<std::vector<gp_Pnt2d>> loops;
      for (EdgeId e : model.faces[i - 1].edges) {
        const auto& pl = model.edges[e.index()].polyline;
        if (pl.size() < 2) continue;
        std::vector<gp_Pnt2d> seg;
        for (const auto& p : pl) {
          double u, v;
          ElSLib::Parameters(q.pln, gp_Pnt(p.x(), p.y(), p.z()), u, v);
          seg.emplace_back(u, v);
        }
        loops.push_back(std::move(seg));
      }
      // Edge polylines are not chained into wires here; the even-odd rule needs closed loops,
      // so the grid is built only when every edge polyline closes up with the others.
      std::vector<std::vector<gp_Pnt2d>> wires = chain_polylines(loops, 1e-9 * model.diagonal);
      if (!wires.empty()) q.grid.build(wires, 1e-6 * model.diagonal);
    }
  }
  impl_->edges.resize(emap.Extent());
  for (int i = 1; i <= emap.Extent(); ++i) {
    EdgeQuery& q = impl_->edges[i - 1];
    q.edge = TopoDS::Edge(emap(i));
    if (BRep_Tool::Degenerated(q.edge)) continue;
    q.curve = BRep_Tool::Curve(q.edge, q.first, q.last);
    if (q.curve.IsNull()) continue;
    q.projector = std::make_unique<GeomAPI_ProjectPointOnCurve>();
    q.projector->Init(q.curve, q.first, q.last);
  }
  for (int i = 1; i <= vmap.Extent(); ++i) impl_->vertices.push_back(TopoDS::Vertex(vmap(i)));
  impl_->boundary_distance.LoadS2(impl_->boundary);
  const double pad = 1e-9 * model.diagonal;
  for (const auto& f : model.faces) impl_->face_boxes.emplace_back(f.bbox.min().array() - pad, f.bbox.max().array() + pad);
  for (const auto& e : model.edges) {
    Box3 b;
    for (const auto& p : e.polyline) b.extend(p);
    // The polyline's chords may cut inside a curved edge: pad by the deflection they allow.
    const double sag = e.polyline.size() > 1 ? 0.5 * (e.polyline[1] - e.polyline[0]).norm() : 0.0;
    impl_->edge_boxes.emplace_back(b.min().array() - sag - pad, b.max().array() + sag + pad);
  }
  for (const auto& v : model.vertices) impl_->vertex_points.push_back(v.point);
}

double ExactGeometry::distance_to_boundary_fast(const Vec3& p) const {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& v : impl_->vertex_points) d = std::min(d, (p - v).norm());
  for (size_t f = 0; f < impl_->faces.size(); ++f) {
    if (box_distance(impl_->face_boxes[f], p) >= d) continue;
    if (const auto foot = project_to_face(FaceId(static_cast<int>(f)), p)) d = std::min(d, foot->distance);
  }
  for (size_t e = 0; e < impl_->edges.size(); ++e) {
    if (!impl_->edges[e].projector || box_distance(impl_->edge_boxes[e], p) >= d) continue;
    if (const auto foot = project_to_edge(EdgeId(static_cast<int>(e)), p)) d = std::min(d, foot->distance);
  }
  return d;
}

ExactGeometry::~ExactGeometry() = default;

std::optional<Foot> ExactGeometry::project_to_face(FaceId f, const Vec3& p) const {
  const FaceQuery& q = impl_->faces[f.index()];
  const gp_Pnt gp = pnt(p);
  std::optional<Foot> best;
  auto consider = [&](double u, double v, double d) {
    if (best && best->distance <= d) return;  // cheap test first: classification is the cost
    if (q.outside(u, v)) return;
    const Vec3 xv = vec(q.surface->Value(u, v));
    // Only a foot whose outward normal points away from p is a touching point from inside.
    gp_Vec n(q.plane_normal);
    if (!q.plane) {
      gp_Pnt tmp;
      q.normals->Normal(u, v, tmp, n);
    }
    const bool behind = d > 0 && n.Magnitude() > 0 && (p - xv).dot(Vec3(n.X(), n.Y(), n.Z())) > 0;
    best = Foot{xv, d, behind};
  };
  if (q.plane) {
    double u, v;
    ElSLib::Parameters(q.pln, gp, u, v);
    consider(u, v, std::abs(gp_Vec(q.pln.Location(), gp).Dot(gp_Vec(q.pln.Axis().Direction()))));
  } else {
    q.projector->Perform(gp);
    std::vector<std::pair<double, int>> order;  // nearest extrema first
    for (int k = 1; k <= q.projector->NbPoints(); ++k) order.emplace_back(q.projector->Distance(k), k);
    std::sort(order.begin(), order.end());
    for (const auto& [d, k] : order) {
      double u, v;
      q.projector->Parameters(k, u, v);
      consider(u, v, d);
    }
  }
  return best;
}

std::optional<Foot> ExactGeometry::project_to_edge(EdgeId e, const Vec3& p) const {
  const EdgeQuery& q = impl_->edges[e.index()];
  if (!q.projector) return std::nullopt;
  q.projector->Perform(pnt(p));
  std::optional<Foot> best;
  const double margin = 1e-9 * (q.last - q.first);
  for (int k = 1; k <= q.projector->NbPoints(); ++k) {
    const double t = q.projector->Parameter(k);
    if (t <= q.first + margin || t >= q.last - margin) continue;
    const double d = q.projector->Distance(k);
    if (!best || d < best->distance) best = Foot{vec(q.projector->Point(k)), d};
  }
  return best;
}

Vec3 ExactGeometry::face_normal(FaceId f, const Vec3& p) const {
  const FaceQuery& q = impl_->faces[f.index()];
  double u, v;
  if (q.plane) {
    ElSLib::Parameters(q.pln, pnt(p), u, v);
  } else {
    q.projector->Perform(pnt(p));
    if (q.projector->NbPoints() == 0) return Vec3::Zero();
    q.projector->LowerDistanceParameters(u, v);
  }
  gp_Pnt tmp;
  gp_Vec n;
  q.normals->Normal(u, v, tmp, n);
  const double len = n.Magnitude();
  return len > 0 ? Vec3(n.X() / len, n.Y() / len, n.Z() / len) : Vec3::Zero();
}

double ExactGeometry::distance_to_boundary(const Vec3& p) const {
  BRepExtrema_DistShapeShape& dss = impl_->boundary_distance;
  dss.LoadS1(BRepBuilderAPI_MakeVertex(pnt(p)).Vertex());
  if (!dss.Perform() || dss.NbSolution() == 0) return -1;
  return dss.Value();
}

double ExactGeometry::distance_to_entity(EntityRef entity, const Vec3& p) const {
  TopoDS_Shape target;
  switch (entity.kind) {
    case EntityKind::Face: target = impl_->faces[entity.index].face; break;
    case EntityKind::Edge: target = impl_->edges[entity.index].edge; break;
    case EntityKind::Vertex: target = impl_->vertices[entity.index]; break;
  }
  BRepExtrema_DistShapeShape dss(BRepBuilderAPI_MakeVertex(pnt(p)).Vertex(), target);
  if (!dss.IsDone() || dss.NbSolution() == 0) return -1;
  return dss.Value();
}

bool ExactGeometry::is_inside(const Vec3& p) const {
  BRepClass3d_SolidClassifier cls(impl_->solid, pnt(p), 1e-9);
  return cls.State() == TopAbs_IN;
}

}  // namespace mhx::geometry

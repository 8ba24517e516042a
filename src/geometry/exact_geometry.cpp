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

struct FaceQuery {
  TopoDS_Face face;
  Handle(Geom_Surface) surface;
  bool plane = false;
  gp_Pln pln;
  std::unique_ptr<GeomAPI_ProjectPointOnSurf> projector;
  std::unique_ptr<BRepTopAdaptor_FClass2d> classifier;
  std::unique_ptr<BRepGProp_Face> normals;  ///< outward normals (face orientation applied)
  gp_Dir plane_normal;                      ///< outward normal, planes only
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

ExactGeometry::ExactGeometry(const Solid& solid, const BoundaryModel& model) : impl_(std::make_unique<ExactGeometryImpl>()) {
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
  auto consider = [&](double u, double v) {
    if (q.classifier->Perform(gp_Pnt2d(u, v)) == TopAbs_OUT) return;
    const gp_Pnt x = q.surface->Value(u, v);
    const Vec3 xv = vec(x);
    const double d = (p - xv).norm();
    if (best && best->distance <= d) return;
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
    consider(u, v);
  } else {
    q.projector->Perform(gp);
    for (int k = 1; k <= q.projector->NbPoints(); ++k) {
      double u, v;
      q.projector->Parameters(k, u, v);
      consider(u, v);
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

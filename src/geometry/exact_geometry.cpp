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
#include <ElCLib.hxx>
#include <Extrema_ExtPElC.hxx>
#include <Extrema_ExtPElS.hxx>
#include <Extrema_GenLocateExtPS.hxx>
#include <Extrema_POnCurv.hxx>
#include <Extrema_POnSurf.hxx>
#include <Precision.hxx>
#include <ElSLib.hxx>
#include <GeomAdaptor_Curve.hxx>
#include <GeomAdaptor_Surface.hxx>
#include <GeomAPI_ProjectPointOnCurve.hxx>
#include <GeomAPI_ProjectPointOnSurf.hxx>
#include <BRepTools_WireExplorer.hxx>
#include <Geom2dAdaptor_Curve.hxx>
#include <Geom2d_Curve.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS_Wire.hxx>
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

#include <algorithm>
#include <array>
#include <limits>
#include <memory>

#include "core/error.h"
#include "geometry/face_classifier.h"
#include "geometry/occ_solid.h"

namespace mhx::geometry {

namespace {
gp_Pnt pnt(const Vec3& v) { return gp_Pnt(v.x(), v.y(), v.z()); }
Vec3 vec(const gp_Pnt& p) { return {p.X(), p.Y(), p.Z()}; }
}  // namespace

/// An elementary surface, whose extrema OCCT's Extrema_ExtPElS computes in closed form.
enum class Analytic { None, Cylinder, Cone, Sphere, Torus };

/// A local extremum of the distance to a surface: its parameters, distance and squared distance.
struct SurfaceExtremum {
  double u = 0, v = 0, distance = 0, squared = 0;
};

struct FaceQuery {
  TopoDS_Face face;
  Handle(Geom_Surface) surface;
  bool plane = false;
  gp_Pln pln;
  Analytic analytic = Analytic::None;
  gp_Cylinder cylinder;
  gp_Cone cone;
  gp_Sphere sphere;
  gp_Torus torus;
  std::array<double, 4> bounds{};  ///< u0, u1, v0, v1 the projector accepts (the face's, widened)
  bool u_periodic = false, v_periodic = false;
  double u_period = 0, v_period = 0;
  std::unique_ptr<Extrema_ExtPElS> elementary;  ///< the closed-form extrema, without the adaptor
  std::unique_ptr<GeomAPI_ProjectPointOnSurf> projector;
  std::unique_ptr<GeomAPI_ProjectPointOnSurf> nearest;   ///< free-form faces: the global minimum only
  std::unique_ptr<GeomAdaptor_Surface> adaptor;          ///< free-form faces: for `local`
  std::unique_ptr<Extrema_GenLocateExtPS> local;         ///< free-form faces: Newton from a guess
  std::unique_ptr<BRepTopAdaptor_FClass2d> classifier;
  std::unique_ptr<BRepGProp_Face> normals;  ///< outward normals (face orientation applied)
  gp_Dir plane_normal;                      ///< outward normal, planes only
  std::shared_ptr<const FaceClassifier> fast;  ///< fast in/out (shared by clones); null: OCCT only
  bool outside(double u, double v) const {
    if (fast) {
      switch (fast->classify(u, v)) {
        case FaceClassifier::In: return false;
        case FaceClassifier::Out: return true;
        default: break;
      }
    }
    return classifier->Perform(gp_Pnt2d(u, v)) == TopAbs_OUT;
  }
};

struct EdgeQuery {
  TopoDS_Edge edge;
  Handle(Geom_Curve) curve;
  double first = 0, last = 0;
  GeomAbs_CurveType type = GeomAbs_OtherCurve;  ///< lines and circles are projected in closed form
  gp_Lin line;
  gp_Circ circle;
  double tol_u = 0;                              ///< parameter tolerance (OCCT's resolution of 1e-7)
  double period = 0;                             ///< of a periodic curve, else 0
  std::unique_ptr<Extrema_ExtPElC> elementary;   ///< lines and circles only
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


std::unique_ptr<ExactGeometry> ExactGeometry::clone() const {
  return std::unique_ptr<ExactGeometry>(new ExactGeometry(solid_, *model_, options_, impl_.get()));
}

ExactGeometry::ExactGeometry(const Solid& solid, const BoundaryModel& model, const ExactGeometryOptions& options)
    : ExactGeometry(solid, model, options, nullptr) {}

ExactGeometry::ExactGeometry(const Solid& solid, const BoundaryModel& model, const ExactGeometryOptions& options,
                             const ExactGeometryImpl* share)
    : impl_(std::make_unique<ExactGeometryImpl>()), solid_(solid), model_(&model), options_(options) {
  const TopoDS_Shape& shape = solid.impl().shape;
  impl_->solid = shape;
  TopTools_IndexedMapOfShape fmap, emap, vmap;
  TopExp::MapShapes(shape, TopAbs_FACE, fmap);
  TopExp::MapShapes(shape, TopAbs_EDGE, emap);
  TopExp::MapShapes(shape, TopAbs_VERTEX, vmap);
  if (fmap.Extent() != static_cast<int>(model.faces.size()) || emap.Extent() != static_cast<int>(model.edges.size()))
    throw StageError("geometry", "boundary model does not match the solid");
  impl_->edges.resize(emap.Extent());
  std::vector<double> edge_tol(emap.Extent(), 0.0);  ///< OCCT's tolerance of the edge and its vertices
  for (int i = 1; i <= emap.Extent(); ++i) {
    EdgeQuery& q = impl_->edges[i - 1];
    q.edge = TopoDS::Edge(emap(i));
    edge_tol[i - 1] = BRep_Tool::Tolerance(q.edge);
    for (TopExp_Explorer vx(q.edge, TopAbs_VERTEX); vx.More(); vx.Next())  // OCCT's "on" grows near vertices
      edge_tol[i - 1] = std::max(edge_tol[i - 1], BRep_Tool::Tolerance(TopoDS::Vertex(vx.Current())));
    if (BRep_Tool::Degenerated(q.edge)) continue;
    q.curve = BRep_Tool::Curve(q.edge, q.first, q.last);
    if (q.curve.IsNull()) continue;
    q.projector = std::make_unique<GeomAPI_ProjectPointOnCurve>();
    q.projector->Init(q.curve, q.first, q.last);
    const GeomAdaptor_Curve adaptor(q.curve);
    q.type = options_.analytic_projections ? adaptor.GetType() : GeomAbs_OtherCurve;
    if (q.type == GeomAbs_Line) q.line = adaptor.Line();
    else if (q.type == GeomAbs_Circle) q.circle = adaptor.Circle();
    else q.type = GeomAbs_OtherCurve;
    q.tol_u = adaptor.Resolution(Precision::Confusion());
    if (adaptor.IsPeriodic()) q.period = adaptor.Period();
    if (q.type != GeomAbs_OtherCurve) q.elementary = std::make_unique<Extrema_ExtPElC>();
  }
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
      q.bounds = {u0 - du, u1 + du, v0 - dv, v1 + dv};
      const GeomAdaptor_Surface adaptor(q.surface);
      const GeomAbs_SurfaceType type = options_.analytic_projections ? adaptor.GetType() : GeomAbs_OtherSurface;
      if (type == GeomAbs_Cylinder) q.analytic = Analytic::Cylinder, q.cylinder = adaptor.Cylinder();
      else if (type == GeomAbs_Cone) q.analytic = Analytic::Cone, q.cone = adaptor.Cone();
      else if (type == GeomAbs_Sphere) q.analytic = Analytic::Sphere, q.sphere = adaptor.Sphere();
      else if (type == GeomAbs_Torus) q.analytic = Analytic::Torus, q.torus = adaptor.Torus();
      q.u_periodic = adaptor.IsUPeriodic(), q.v_periodic = adaptor.IsVPeriodic();  // as GeomAPI's adaptor sees it
      if (q.u_periodic) q.u_period = adaptor.UPeriod();
      if (q.v_periodic) q.v_period = adaptor.VPeriod();
      // Only a surface OpenCASCADE projects by its sample grid gets the local and the
      // nearest-first searches: revolved and extruded surfaces have their own extrema.
      const GeomAbs_SurfaceType real = adaptor.GetType();
      const bool grid = real == GeomAbs_BSplineSurface || real == GeomAbs_BezierSurface ||
                        real == GeomAbs_OffsetSurface || real == GeomAbs_OtherSurface;
      if (q.analytic != Analytic::None) q.elementary = std::make_unique<Extrema_ExtPElS>();
      else if (grid) {
        q.adaptor = std::make_unique<GeomAdaptor_Surface>(q.surface, u0 - du, u1 + du, v0 - dv, v1 + dv);
        q.local = std::make_unique<Extrema_GenLocateExtPS>(*q.adaptor);
        if (options_.nearest_first) {
          q.nearest = std::make_unique<GeomAPI_ProjectPointOnSurf>();
          q.nearest->Init(q.surface, u0 - du, u1 + du, v0 - dv, v1 + dv, Extrema_ExtAlgo_Tree);
          q.nearest->SetExtremaFlag(Extrema_ExtFlag_MIN);
        }
      }
    }
    q.classifier = std::make_unique<BRepTopAdaptor_FClass2d>(q.face, 1e-9);
    q.normals = std::make_unique<BRepGProp_Face>(q.face);
    if (q.plane) {
      gp_Pnt tmp;
      gp_Vec n;
      q.normals->Normal(0.5 * (u0 + u1), 0.5 * (v0 + v1), tmp, n);
      q.plane_normal = gp_Dir(n);
    }
    if (share) q.fast = share->faces[i - 1].fast;
    else if (options.polygon_classifier) q.fast = make_face_classifier(q.face, q.surface, emap, edge_tol, model);
  }
  for (int i = 1; i <= vmap.Extent(); ++i) impl_->vertices.push_back(TopoDS::Vertex(vmap(i)));
  impl_->boundary_distance.LoadS2(impl_->boundary);
  const double pad = 1e-9 * model.diagonal;
  for (const auto& f : model.faces) impl_->face_boxes.emplace_back(f.bbox.min().array() - pad, f.bbox.max().array() + pad);
  for (size_t i = 0; i < model.edges.size(); ++i) {
    const auto& e = model.edges[i];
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

namespace {

/// The extrema of an elementary surface from OCCT's closed-form Extrema_ExtPElS, filtered the
/// way GeomAPI_ProjectPointOnSurf does (parameters moved by periods into the face's widened
/// bounds, kept within PConfusion of them): the same answers, to the last bit, without the
/// adaptor and the sequences around it. Returns how many it kept (at most 2 for a cylinder,
/// cone or sphere, 4 for a torus); none when OCCT finds infinitely many (a point on the axis).
int analytic_extrema(const FaceQuery& q, const gp_Pnt& p, std::array<SurfaceExtremum, 4>& out) {
  Extrema_ExtPElS& ext = *q.elementary;
  const double tol = Precision::Confusion();
  switch (q.analytic) {
    case Analytic::Cylinder: ext.Perform(p, q.cylinder, tol); break;
    case Analytic::Cone: ext.Perform(p, q.cone, tol); break;
    case Analytic::Sphere: ext.Perform(p, q.sphere, tol); break;
    case Analytic::Torus: ext.Perform(p, q.torus, tol); break;
    case Analytic::None: return 0;
  }
  if (!ext.IsDone()) return 0;
  const auto& [ulo, uhi, vlo, vhi] = q.bounds;
  const double tol_uv = Precision::PConfusion();
  int n = 0;
  for (int k = 1; k <= ext.NbExt() && n < 4; ++k) {
    double u, v;
    ext.Point(k).Parameter(u, v);
    // As Extrema_ExtPS::TreatSolution: into the period from the lower bound, then one period
    // back or forth if that leaves the range of a face that covers less than a period.
    if (q.u_periodic) {
      u = ElCLib::InPeriod(u, ulo, ulo + q.u_period);
      if (u > uhi + tol_uv) u -= q.u_period;
      if (u < ulo - tol_uv) u += q.u_period;
    }
    if (q.v_periodic) {
      v = ElCLib::InPeriod(v, vlo, vlo + q.v_period);
      if (v > vhi + tol_uv) v -= q.v_period;
      if (v < vlo - tol_uv) v += q.v_period;
    }
    if (ulo - u <= tol_uv && u - uhi <= tol_uv && vlo - v <= tol_uv && v - vhi <= tol_uv)
      out[n++] = {u, v, std::sqrt(ext.SquareDistance(k)), ext.SquareDistance(k)};
  }
  return n;
}

/// The foot of query p at (u, v) on face q, at distance d; nullopt when (u, v) is outside the
/// trimmed face.
std::optional<Foot> foot_on_face(const FaceQuery& q, const Vec3& p, double u, double v, double d) {
  if (q.outside(u, v)) return std::nullopt;
  const Vec3 xv = vec(q.surface->Value(u, v));
  // Only a foot whose outward normal points away from p is a touching point from inside.
  gp_Vec n(q.plane_normal);
  if (!q.plane) {
    gp_Pnt tmp;
    q.normals->Normal(u, v, tmp, n);
  }
  const bool behind = d > 0 && n.Magnitude() > 0 && (p - xv).dot(Vec3(n.X(), n.Y(), n.Z())) > 0;
  return Foot{xv, d, behind, Eigen::Vector2d(u, v)};
}

}  // namespace

std::optional<Foot> ExactGeometry::project_to_face_from(FaceId f, const Vec3& p, const Eigen::Vector2d& uv) const {
  const FaceQuery& q = impl_->faces[f.index()];
  if (!q.local) return project_to_face(f, p);
  // Newton on the critical points; one farther than the start is no minimum near it (Newton
  // can leave for a maximum), and the caller then searches globally.
  const gp_Pnt gp = pnt(p);
  q.local->Perform(gp, uv.x(), uv.y(), Standard_False);
  if (!q.local->IsDone() || q.local->SquareDistance() > gp.SquareDistance(q.surface->Value(uv.x(), uv.y())))
    return std::nullopt;
  double u, v;
  q.local->Point().Parameter(u, v);
  const auto& [ulo, uhi, vlo, vhi] = q.bounds;
  if (!(u >= ulo && u <= uhi && v >= vlo && v <= vhi)) return std::nullopt;
  return foot_on_face(q, p, u, v, std::sqrt(q.local->SquareDistance()));
}

bool ExactGeometry::has_local_search(FaceId f) const { return impl_->faces[f.index()].local != nullptr; }

std::optional<Foot> ExactGeometry::project_to_face(FaceId f, const Vec3& p) const {
  const FaceQuery& q = impl_->faces[f.index()];
  const gp_Pnt gp = pnt(p);
  std::optional<Foot> best;
  auto consider = [&](double u, double v, double d) {
    if (best && best->distance <= d) return;  // cheap test first: classification is the cost
    if (auto foot = foot_on_face(q, p, u, v, d)) best = foot;
  };
  if (q.plane) {
    double u, v;
    ElSLib::Parameters(q.pln, gp, u, v);
    consider(u, v, std::abs(gp_Vec(q.pln.Location(), gp).Dot(gp_Vec(q.pln.Axis().Direction()))));
  } else if (q.analytic != Analytic::None) {
    std::array<SurfaceExtremum, 4> ext;
    const int n = analytic_extrema(q, gp, ext);
    std::array<std::pair<double, int>, 4> order;  // nearest extrema first, as below
    for (int k = 0; k < n; ++k) order[k] = {ext[k].distance, k};
    // At most 4: insertion sort (the pairs are all distinct, so any sort gives this order;
    // std::sort here made GCC 12 warn of an out-of-bounds read on a path dead for n <= 4).
    for (int k = 1; k < n; ++k)
      for (int j = k; j > 0 && order[j] < order[j - 1]; --j) std::swap(order[j], order[j - 1]);
    for (int k = 0; k < n; ++k) consider(ext[order[k].second].u, ext[order[k].second].v, order[k].first);
  } else {
    // The minimum over the face's parameter box, from the nearest point of the sample grid: where
    // it lies inside the face no other critical point inside it is nearer.
    if (q.nearest) {
      q.nearest->Perform(gp);
      if (q.nearest->NbPoints() > 0) {
        double u, v;
        q.nearest->LowerDistanceParameters(u, v);
        if (auto foot = foot_on_face(q, p, u, v, q.nearest->LowerDistance())) return foot;
      }
    }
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
  std::optional<Foot> best;
  const double margin = 1e-9 * (q.last - q.first);
  // A closed edge (a whole circle) has no ends: its vertex is a point of it like any other.
  const bool closed = q.period > 0 && q.last - q.first >= q.period - q.tol_u;
  const auto at_end = [&](double t) { return !closed && (t <= q.first + margin || t >= q.last - margin); };
  const gp_Pnt gp = pnt(p);
  if (q.type == GeomAbs_Line || q.type == GeomAbs_Circle) {
    // OCCT's closed-form extrema, filtered as GeomAPI_ProjectPointOnCurve does (periodic
    // parameters moved into [first, first + period), kept within the resolution of the range).
    Extrema_ExtPElC& ext = *q.elementary;
    if (q.type == GeomAbs_Line) ext.Perform(gp, q.line, Precision::Confusion(), q.first, q.last);
    else ext.Perform(gp, q.circle, Precision::Confusion(), q.first, q.last);
    if (!ext.IsDone()) return std::nullopt;
    for (int k = 1; k <= ext.NbExt(); ++k) {
      double t = ext.Point(k).Parameter();
      if (q.period > 0) t = ElCLib::InPeriod(t, q.first, q.first + q.period);
      if (t < q.first - q.tol_u || t > q.last + q.tol_u) continue;
      if (at_end(t)) continue;
      const double d = std::sqrt(ext.SquareDistance(k));
      if (!best || d < best->distance) best = Foot{vec(ext.Point(k).Value()), d};
    }
    return best;
  }
  q.projector->Perform(gp);
  for (int k = 1; k <= q.projector->NbPoints(); ++k) {
    const double t = q.projector->Parameter(k);
    if (at_end(t)) continue;
    const double d = q.projector->Distance(k);
    if (!best || d < best->distance) best = Foot{vec(q.projector->Point(k)), d};
  }
  return best;
}

namespace {
/// (u, v) of the projection of p onto the face's surface (the nearest one); nullopt if none.
std::optional<std::pair<double, double>> surface_parameters(const FaceQuery& q, const Vec3& p) {
  double u, v;
  if (q.plane) {
    ElSLib::Parameters(q.pln, pnt(p), u, v);
  } else if (q.analytic != Analytic::None) {
    std::array<SurfaceExtremum, 4> ext;
    const int n = analytic_extrema(q, pnt(p), ext);
    if (n == 0) return std::nullopt;
    int lowest = 0;  // the first of the nearest, as LowerDistanceParameters picks
    for (int k = 1; k < n; ++k)
      if (ext[k].squared < ext[lowest].squared) lowest = k;
    u = ext[lowest].u, v = ext[lowest].v;
  } else {
    q.projector->Perform(pnt(p));
    if (q.projector->NbPoints() == 0) return std::nullopt;
    q.projector->LowerDistanceParameters(u, v);
  }
  return std::make_pair(u, v);
}
}  // namespace

Vec3 ExactGeometry::face_normal(FaceId f, const Vec3& p) const {
  const FaceQuery& q = impl_->faces[f.index()];
  const auto uv = surface_parameters(q, p);
  if (!uv) return Vec3::Zero();
  const auto [u, v] = *uv;
  gp_Pnt tmp;
  gp_Vec n;
  q.normals->Normal(u, v, tmp, n);
  const double len = n.Magnitude();
  return len > 0 ? Vec3(n.X() / len, n.Y() / len, n.Z() / len) : Vec3::Zero();
}

ExactGeometry::FaceChart ExactGeometry::face_chart(FaceId f) const {
  const FaceQuery& q = impl_->faces[f.index()];
  FaceChart c;
  double u0, u1, v0, v1;
  BRepTools::UVBounds(q.face, u0, u1, v0, v1);
  gp_Pnt mid;
  gp_Vec su, sv;
  q.surface->D1(0.5 * (u0 + u1), 0.5 * (v0 + v1), mid, su, sv);
  if (!(su.Magnitude() > 0) || !(sv.Magnitude() > 0) || !q.fast) return c;
  c.su = su.Magnitude(), c.sv = sv.Magnitude();
  gp_Pnt tmp;
  gp_Vec n;
  q.normals->Normal(0.5 * (u0 + u1), 0.5 * (v0 + v1), tmp, n);
  c.reversed = su.Crossed(sv).Dot(n) < 0;
  for (const auto& poly : q.fast->polygons()) {
    c.wires.emplace_back();
    for (const auto& p : poly) c.wires.back().emplace_back(p.X() * c.su, p.Y() * c.sv);
  }
  return c;
}

Vec3 ExactGeometry::chart_point(FaceId f, const FaceChart& c, const Eigen::Vector2d& q) const {
  return vec(impl_->faces[f.index()].surface->Value(q.x() / c.su, q.y() / c.sv));
}

Vec3 ExactGeometry::chart_normal(FaceId f, const FaceChart& c, const Eigen::Vector2d& q) const {
  gp_Pnt tmp;
  gp_Vec n;
  impl_->faces[f.index()].normals->Normal(q.x() / c.su, q.y() / c.sv, tmp, n);
  const double len = n.Magnitude();
  return len > 0 ? Vec3(n.X() / len, n.Y() / len, n.Z() / len) : Vec3::Zero();
}

std::optional<Eigen::Vector2d> ExactGeometry::chart_coordinates(FaceId f, const FaceChart& c, const Vec3& p) const {
  const auto uv = surface_parameters(impl_->faces[f.index()], p);
  if (!uv) return std::nullopt;
  return Eigen::Vector2d(uv->first * c.su, uv->second * c.sv);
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

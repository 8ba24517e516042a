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
#include "geometry/occ_solid.h"

namespace mhx::geometry {

namespace {
gp_Pnt pnt(const Vec3& v) { return gp_Pnt(v.x(), v.y(), v.z()); }
Vec3 vec(const gp_Pnt& p) { return {p.X(), p.Y(), p.Z()}; }
}  // namespace

/// In/out for a face's (u, v) from its wires' pcurves. A uniform grid answers for cells the wires
/// do not come near; elsewhere the even-odd rule over the chords of the point's grid row decides,
/// corrected by the lens between each circular arc and its chord, so it is exact next to lines
/// and circles. Points within an edge's tolerance of it are on it (not outside). Next to other
/// curves, within twice their chords' sag, OpenCASCADE decides (`Unknown`).
class FaceClassifier {
 public:
  enum State : char { Out = 0, In = 1, Unknown = 2 };
  enum class Kind : char { Line, Arc, Curve };
  /// A chord of a wire: the edge itself (Line), a chord of a circular arc (Arc: decided exactly
  /// with the circle), or a chord of another curve (Curve: OCCT decides within `band`).
  struct Segment {
    gp_Pnt2d a, b;
    Kind kind = Kind::Line;
    double tol = 0;            ///< the edge's tolerance in (u, v): points that near are on it
    double band = 0;           ///< Curve: twice the chord's sag; Arc: the sag
    gp_Pnt2d centre;           ///< Arc: the circle
    double radius = 0;
    bool bulge_left = false;   ///< Arc: the arc lies left of a -> b
  };
  /// nullptr when the wires' sag bands are too wide for the grid (then OCCT decides everything).
  static std::shared_ptr<const FaceClassifier> make(const std::vector<std::vector<Segment>>& loops, double on_tol,
                                                          double pad, double u_period, double v_period) {
    auto c = std::make_shared<FaceClassifier>();
    c->u_period_ = u_period, c->v_period_ = v_period;
    return c->build(loops, on_tol, pad) ? c : nullptr;
  }

  /// The wires as closed polygons (chord start points), in (u, v).
  const std::vector<std::vector<gp_Pnt2d>>& polygons() const { return polygons_; }

  State classify(double u, double v) const {
    wrap(u, range_[0], range_[1], u_period_);
    wrap(v, range_[2], range_[3], v_period_);
    const int x = cell(u, u0_, du_), y = cell(v, v0_, dv_);
    if (x < 0 || y < 0 || x >= kN || y >= kN) return Out;
    const int c = x * kN + y;
    if (state_[c] != Unknown) return static_cast<State>(state_[c]);
    // inside = (inside the chord polygon) xor (inside the lens between an arc and its chord).
    bool lens = false;
    for (int k = near_begin_[c]; k < near_begin_[c + 1]; ++k) {
      const Segment& s = segments_[near_[k]];
      const double ex = s.b.X() - s.a.X(), ey = s.b.Y() - s.a.Y(), len2 = ex * ex + ey * ey;
      const double t = len2 > 0 ? std::clamp(((u - s.a.X()) * ex + (v - s.a.Y()) * ey) / len2, 0.0, 1.0) : 0.0;
      const double d = std::hypot(u - (s.a.X() + t * ex), v - (s.a.Y() + t * ey));
      switch (s.kind) {
        case Kind::Line:
          if (d <= s.tol) return In;  // on the border, within the edge's tolerance: not outside
          break;
        case Kind::Arc: {
          if (d > s.band + s.tol) break;
          const double pu = u - s.centre.X(), pv = v - s.centre.Y(), rho = std::hypot(pu, pv);
          const double au = s.a.X() - s.centre.X(), av = s.a.Y() - s.centre.Y();
          const double bu = s.b.X() - s.centre.X(), bv = s.b.Y() - s.centre.Y();
          const double turn = au * bv - av * bu;  // the chord's arc turns this way about the centre
          const bool within = (au * pv - av * pu) * turn >= 0 && (pu * bv - pv * bu) * turn >= 0;
          if (within && std::abs(rho - s.radius) <= s.tol) return In;  // on the arc, within tolerance
          const bool left = ex * (v - s.a.Y()) - ey * (u - s.a.X()) > 0;
          if (rho < s.radius && left == s.bulge_left && within) lens = !lens;
          break;
        }
        case Kind::Curve:
          if (d <= 2 * s.tol + s.band) return Unknown;  // next to the border: OCCT decides
          break;
      }
    }
    return (even_odd(u, v, y) != lens) ? In : Out;
  }

 private:
  static constexpr int kN = 96;
  static int cell(double t, double t0, double dt) { return static_cast<int>(std::floor((t - t0) / dt)); }
  /// Brings a periodic parameter outside the wires' range [t0, t1] in by whole periods.
  static void wrap(double& t, double t0, double t1, double period) {
    if (period <= 0 || (t >= t0 && t <= t1)) return;
    const double s = t < t0 ? t + period * std::ceil((t0 - t) / period) : t - period * std::ceil((t - t1) / period);
    if (s >= t0 && s <= t1) t = s;
  }

  /// Even-odd rule with a ray towards +u, over the chords whose v-range overlaps row y.
  bool even_odd(double u, double v, int y) const {
    bool inside = false;
    for (int k = row_begin_[y]; k < row_begin_[y + 1]; ++k) {
      const Segment& s = segments_[row_[k]];
      const double ax = s.a.X(), ay = s.a.Y(), bx = s.b.X(), by = s.b.Y();
      if ((ay > v) != (by > v) && u < (bx - ax) * (v - ay) / (by - ay) + ax) inside = !inside;
    }
    return inside;
  }

  bool build(const std::vector<std::vector<Segment>>& loops, double on_tol, double pad) {
    on_tol_ = on_tol;
    for (const auto& l : loops) {
      polygons_.emplace_back();
      for (const auto& sg : l) polygons_.back().push_back(sg.a);
    }
    for (const auto& l : loops) segments_.insert(segments_.end(), l.begin(), l.end());
    if (segments_.empty()) return false;
    u0_ = v0_ = 1e300;
    double u1 = -1e300, v1 = -1e300, band = on_tol;
    for (const auto& s : segments_) {
      for (const gp_Pnt2d& p : {s.a, s.b})
        u0_ = std::min(u0_, p.X()), v0_ = std::min(v0_, p.Y()), u1 = std::max(u1, p.X()), v1 = std::max(v1, p.Y());
      band = std::max(band, s.band + 2 * s.tol);
    }
    range_ = {u0_, u1, v0_, v1};
    pad += band;  // arcs bulge past their chords by up to their sag
    u0_ -= pad, v0_ -= pad, u1 += pad, v1 += pad;
    du_ = (u1 - u0_) / kN, dv_ = (v1 - v0_) / kN;
    // Cells within `reach` cells of a chord hold it in their near list; the rest see no wire.
    const int reach = 1 + static_cast<int>(std::ceil(band / std::min(du_, dv_)));
    if (reach > 4) return false;
    std::vector<std::vector<int>> near(kN * kN), rows(kN);
    for (int i = 0; i < static_cast<int>(segments_.size()); ++i) {
      const Segment& s = segments_[i];
      const int ya = std::clamp(cell(std::min(s.a.Y(), s.b.Y()), v0_, dv_), 0, kN - 1);
      const int yb = std::clamp(cell(std::max(s.a.Y(), s.b.Y()), v0_, dv_), 0, kN - 1);
      for (int y = ya; y <= yb; ++y) rows[y].push_back(i);
      const double ex = s.b.X() - s.a.X(), ey = s.b.Y() - s.a.Y();
      const int steps = 2 + static_cast<int>(4 * std::max(std::abs(ex) / du_, std::abs(ey) / dv_));
      for (int k = 0; k <= steps; ++k) {
        const double t = static_cast<double>(k) / steps;
        const int cu = cell(s.a.X() + t * ex, u0_, du_), cv = cell(s.a.Y() + t * ey, v0_, dv_);
        for (int x = cu - reach; x <= cu + reach; ++x)
          for (int y = cv - reach; y <= cv + reach; ++y)
            if (x >= 0 && y >= 0 && x < kN && y < kN && (near[x * kN + y].empty() || near[x * kN + y].back() != i))
              near[x * kN + y].push_back(i);
      }
    }
    row_begin_.assign(1, 0);
    for (const auto& r : rows) row_.insert(row_.end(), r.begin(), r.end()), row_begin_.push_back(static_cast<int>(row_.size()));
    near_begin_.assign(1, 0);
    state_.assign(kN * kN, Unknown);
    for (int c = 0; c < kN * kN; ++c) {
      near_.insert(near_.end(), near[c].begin(), near[c].end());
      near_begin_.push_back(static_cast<int>(near_.size()));
      if (near[c].empty()) {
        const int x = c / kN, y = c % kN;
        state_[c] = even_odd(u0_ + (x + 0.5) * du_, v0_ + (y + 0.5) * dv_, y) ? In : Out;
      }
    }
    return true;
  }

  std::vector<Segment> segments_;
  std::vector<std::vector<gp_Pnt2d>> polygons_;
  std::vector<int> row_, row_begin_;    ///< chords per grid row (v band), CSR
  std::vector<int> near_, near_begin_;  ///< chords near each cell, CSR
  std::vector<char> state_;             ///< In / Out for cells no chord comes near, else Unknown
  double u0_ = 0, v0_ = 0, du_ = 1, dv_ = 1, on_tol_ = 0;
  double u_period_ = 0, v_period_ = 0;  ///< of periodic surfaces; 0 otherwise
  std::array<double, 4> range_{};       ///< the wires' u and v ranges
};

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

namespace {
using Piece = std::vector<FaceClassifier::Segment>;


/// The face's wires in its (u, v) domain, sampled from the edges' pcurves in wire order, as a
/// FaceClassifier; null if a wire does not close up in (u, v).
std::shared_ptr<const FaceClassifier> make_face_classifier(const TopoDS_Face& face, const Handle(Geom_Surface)& surface,
                                                            const TopTools_IndexedMapOfShape& emap,
                                                            const std::vector<double>& edge_tol,
                                                            const BoundaryModel& model) {
  double u0, u1, v0, v1;
  BRepTools::UVBounds(face, u0, u1, v0, v1);
  // Length per unit of (u, v) at the middle of the face, to turn 3D tolerances into (u, v).
  gp_Pnt mid;
  gp_Vec su, sv;
  surface->D1(0.5 * (u0 + u1), 0.5 * (v0 + v1), mid, su, sv);
  const double metric = std::min(su.Magnitude(), sv.Magnitude());
  if (!(metric > 0)) return nullptr;
  const double extent = std::max(u1 - u0, v1 - v0), joint_tol = 1e-7 * extent;
  std::vector<Piece> loops;
  for (TopExp_Explorer wx(face, TopAbs_WIRE); wx.More(); wx.Next()) {
    Piece loop;
    for (BRepTools_WireExplorer ex(TopoDS::Wire(wx.Current()), face); ex.More(); ex.Next()) {
      const TopoDS_Edge& edge = ex.Current();
      double f, l;
      const Handle(Geom2d_Curve) pc = BRep_Tool::CurveOnSurface(edge, face, f, l);
      if (pc.IsNull()) return nullptr;
      const int id = emap.FindIndex(edge) - 1;
      if (id < 0) return nullptr;
      const Geom2dAdaptor_Curve adaptor(pc);
      const GeomAbs_CurveType type = adaptor.GetType();
      const int n = type == GeomAbs_Line ? 1 : std::max<int>(8, static_cast<int>(model.edges[id].polyline.size()) - 1);
      const bool reversed_edge = edge.Orientation() == TopAbs_REVERSED;
      auto param = [&](double k) { return reversed_edge ? l + (f - l) * k / n : f + (l - f) * k / n; };
      for (int k = 0; k < n; ++k) {
        FaceClassifier::Segment seg;
        seg.a = pc->Value(param(k)), seg.b = pc->Value(param(k + 1));
        seg.tol = std::max(2e-9, edge_tol[id] / metric);
        if (type != GeomAbs_Line) {
          const gp_Pnt2d m = pc->Value(param(k + 0.5));
          const double sag = m.Distance(gp_Pnt2d(0.5 * (seg.a.X() + seg.b.X()), 0.5 * (seg.a.Y() + seg.b.Y())));
          if (type == GeomAbs_Circle) {
            const gp_Circ2d circ = adaptor.Circle();
            seg.kind = FaceClassifier::Kind::Arc;
            seg.band = 1.5 * sag;  // the lens lies within the sag of the chord
            seg.centre = circ.Location();
            seg.radius = circ.Radius();
            const double ex = seg.b.X() - seg.a.X(), ey = seg.b.Y() - seg.a.Y();
            seg.bulge_left = ex * (m.Y() - seg.a.Y()) - ey * (m.X() - seg.a.X()) > 0;
          } else {
            seg.kind = FaceClassifier::Kind::Curve;
            seg.band = 2 * sag;
          }
        }
        if (!loop.empty()) {
          // Both pieces must use the very same joint, or the even-odd rule miscounts rays through it.
          if (loop.back().b.Distance(seg.a) > joint_tol) return nullptr;
          seg.a = loop.back().b;
        }
        loop.push_back(seg);
      }
    }
    if (loop.size() < 2 || loop.back().b.Distance(loop.front().a) > joint_tol) return nullptr;
    loop.back().b = loop.front().a;
    loops.push_back(std::move(loop));
  }
  if (loops.empty()) return nullptr;
  const double on_tol = 1e-9;  // OCCT's classifier's tolerance
  return FaceClassifier::make(loops, on_tol, 1e-6 * extent, surface->IsUPeriodic() ? surface->UPeriod() : 0.0,
                              surface->IsVPeriodic() ? surface->VPeriod() : 0.0);
}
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

// Puts B-spline and Bezier faces that are planes, cylinders, cones, spheres or tori back on their
// elementary surface (canonical_fit.cpp finds it). The solid is rebuilt by BRepTools_Modifier with
// new pcurves: each edge's 3D curve sampled and carried to the new (u, v) through
// canonical::ParameterMap (so a seam's two sides land one period apart), then approximated per C2
// span of the 3D curve; a curve on a plane takes its poles to the plane's (u, v) exactly.
#include "geometry/canonical.h"

#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <BRepTools.hxx>
#include <BRepTools_Modification.hxx>
#include <BRepTools_Modifier.hxx>
#include <BRep_Tool.hxx>
#include <ElSLib.hxx>
#include <GProp_GProps.hxx>
#include <Geom2dAPI_PointsToBSpline.hxx>
#include <Geom2d_BSplineCurve.hxx>
#include <GeomAdaptor_Curve.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_BezierSurface.hxx>
#include <Geom_RectangularTrimmedSurface.hxx>
#include <Standard_Failure.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array1OfPnt2d.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "geometry/canonical_fit.h"

namespace mhx::geometry {

namespace {

using canonical::ParameterMap;
using canonical::UvBox;

/// An edge's use by a face, as BRep_Tool::CurveOnSurface tells its pcurves apart: the edge and
/// whether its orientation in the face (face orientation included) is reversed.
using Use = std::pair<const TopoDS_TShape*, bool>;

Use use_of(const TopoDS_Edge& edge, const TopoDS_Face& face) {
  return {edge.TShape().get(), (edge.Orientation() == TopAbs_REVERSED) != (face.Orientation() == TopAbs_REVERSED)};
}

/// What one face becomes: its new surface and a pcurve per edge use, with the largest distance
/// from each edge's 3D curve to the new surface along its pcurves.
struct FacePlan {
  Handle(Geom_ElementarySurface) surface;
  std::map<Use, Handle(Geom2d_Curve)> pcurves;
  std::map<const TopoDS_TShape*, double> deviation;
};

using Plans = std::map<const TopoDS_TShape*, FacePlan>;

/// A degree-1 pcurve from a to b over [t0, t1].
Handle(Geom2d_BSplineCurve) segment(const gp_Pnt2d& a, const gp_Pnt2d& b, double t0, double t1) {
  TColgp_Array1OfPnt2d poles(1, 2);
  poles(1) = a;
  poles(2) = b;
  TColStd_Array1OfReal knots(1, 2);
  knots(1) = t0;
  knots(2) = t1;
  TColStd_Array1OfInteger mults(1, 2);
  mults.Init(2);
  return new Geom2d_BSplineCurve(poles, knots, mults, 1);
}

/// A curve through uv[b..e] at parameters t[b..e]: a segment if they lie on one within tol2d,
/// else an approximation to tol2d that keeps the end points.
Handle(Geom2d_BSplineCurve) fit_piece(const std::vector<double>& t, const std::vector<gp_Pnt2d>& uv, std::size_t b,
                                      std::size_t e, double tol2d) {
  bool straight = true;
  for (std::size_t j = b + 1; j < e && straight; ++j) {
    const double f = (t[j] - t[b]) / (t[e] - t[b]);
    straight = uv[j].Distance(gp_Pnt2d((1 - f) * uv[b].XY() + f * uv[e].XY())) <= tol2d;
  }
  if (straight) return segment(uv[b], uv[e], t[b], t[e]);
  const int n = static_cast<int>(e - b + 1);
  TColgp_Array1OfPnt2d points(1, n);
  TColStd_Array1OfReal params(1, n);
  for (int k = 0; k < n; ++k) {
    points(k + 1) = uv[b + k];
    params(k + 1) = t[b + k];
  }
  // The approximation runs on the parameters scaled to [0, 1]; its knots are scaled back.
  const Geom2dAPI_PointsToBSpline fit(points, params, 3, 8, GeomAbs_C2, tol2d);
  if (!fit.IsDone()) return nullptr;
  const Handle(Geom2d_BSplineCurve) c = fit.Curve();
  TColStd_Array1OfReal knots(1, c->NbKnots());
  c->Knots(knots);
  for (int k = knots.Lower(); k <= knots.Upper(); ++k) knots(k) = t[b] + (t[e] - t[b]) * knots(k);
  c->SetKnots(knots);
  c->SetPole(1, uv[b]);
  c->SetPole(c->NbPoles(), uv[e]);
  return c;
}

/// The pieces (clamped, each starting where the previous one ends) as one B-spline, C0 at the
/// joins; null if a piece is not clamped.
Handle(Geom2d_BSplineCurve) join(std::vector<Handle(Geom2d_BSplineCurve)> pieces) {
  int degree = 1;
  for (const auto& p : pieces) degree = std::max(degree, p->Degree());
  std::vector<gp_Pnt2d> poles;
  std::vector<double> knots;
  std::vector<int> mults;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    auto& p = pieces[i];
    p->IncreaseDegree(degree);
    if (p->IsPeriodic() || p->Multiplicity(1) != degree + 1 || p->Multiplicity(p->NbKnots()) != degree + 1) {
      return nullptr;
    }
    for (int k = i == 0 ? 1 : 2; k <= p->NbPoles(); ++k) poles.push_back(p->Pole(k));
    for (int k = i == 0 ? 1 : 2; k <= p->NbKnots(); ++k) {
      knots.push_back(p->Knot(k));
      mults.push_back(k == p->NbKnots() && i + 1 < pieces.size() ? degree : p->Multiplicity(k));
    }
  }
  TColgp_Array1OfPnt2d pole_array(1, static_cast<int>(poles.size()));
  TColStd_Array1OfReal knot_array(1, static_cast<int>(knots.size()));
  TColStd_Array1OfInteger mult_array(1, static_cast<int>(mults.size()));
  for (std::size_t k = 0; k < poles.size(); ++k) pole_array(static_cast<int>(k) + 1) = poles[k];
  for (std::size_t k = 0; k < knots.size(); ++k) {
    knot_array(static_cast<int>(k) + 1) = knots[k];
    mult_array(static_cast<int>(k) + 1) = mults[k];
  }
  return new Geom2d_BSplineCurve(pole_array, knot_array, mult_array, degree);
}

/// The samples' (u, v) on the new surface: the first one off the axis followed from the box's
/// centre, the others from their neighbour (so that u at a pole is its neighbour's); none if all
/// are on the axis or the end does not agree with its own path from the centre (the face would
/// wind round the axis).
std::optional<std::vector<gp_Pnt2d>> lift(const ParameterMap& map, const std::vector<gp_Pnt>& points,
                                          const std::vector<gp_Pnt2d>& old_uv) {
  const std::size_t n = points.size();
  std::size_t first = 0;
  while (first < n && map.on_axis(points[first])) ++first;
  if (first == n) return std::nullopt;
  std::vector<gp_Pnt2d> uv(n);
  const auto start = map.from_centre(old_uv[first], points[first]);
  if (!start) return std::nullopt;
  uv[first] = *start;
  for (std::size_t j = first + 1; j < n; ++j) uv[j] = map.next(points[j], uv[j - 1]);
  for (std::size_t j = first; j-- > 0;) uv[j] = map.next(points[j], uv[j + 1]);
  if (const auto end = map.from_centre(old_uv[n - 1], points[n - 1]); end && end->Distance(uv[n - 1]) > 1) {
    return std::nullopt;
  }
  return uv;
}

/// Largest distance, at `per_span` points between each pair of parameters in `t`, from the 3D
/// curve (moved by `to_local`) to the new surface at the pcurve.
double pcurve_deviation(const Handle(Geom2d_Curve) & pcurve, const Handle(Geom_Curve) & curve, const gp_Trsf& to_local,
                        const GeomAdaptor_Surface& surface, const std::vector<double>& t, int per_span) {
  double worst = 0;
  for (std::size_t j = 0; j + 1 < t.size(); ++j) {
    for (int k = 0; k < per_span; ++k) {
      const double s = t[j] + (t[j + 1] - t[j]) * k / per_span;
      const gp_Pnt2d uv = pcurve->Value(s);
      worst = std::max(worst, curve->Value(s).Transformed(to_local).Distance(surface.Value(uv.X(), uv.Y())));
    }
  }
  const gp_Pnt2d uv = pcurve->Value(t.back());
  return std::max(worst, curve->Value(t.back()).Transformed(to_local).Distance(surface.Value(uv.X(), uv.Y())));
}

/// A B-spline 3D curve on a plane, carried to the plane's (u, v) exactly: the plane's parameters
/// are affine in the point, so the poles go over with the same knots and weights.
Handle(Geom2d_Curve) curve_on_plane(const Handle(Geom_Curve) & curve, const gp_Trsf& to_local, const gp_Pln& plane) {
  const auto bs = Handle(Geom_BSplineCurve)::DownCast(curve);
  if (bs.IsNull()) return nullptr;
  TColgp_Array1OfPnt2d poles(1, bs->NbPoles());
  for (int k = 1; k <= bs->NbPoles(); ++k) {
    double u = 0, v = 0;
    ElSLib::Parameters(plane, bs->Pole(k).Transformed(to_local), u, v);
    poles(k) = gp_Pnt2d(u, v);
  }
  TColStd_Array1OfReal knots(1, bs->NbKnots()), weights(1, bs->NbPoles());
  TColStd_Array1OfInteger mults(1, bs->NbKnots());
  bs->Knots(knots);
  bs->Multiplicities(mults);
  bs->Weights(weights);
  return new Geom2d_BSplineCurve(poles, weights, knots, mults, bs->Degree(), bs->IsPeriodic());
}

struct Mapped {
  Handle(Geom2d_Curve) curve;
  double deviation = 0;
};

/// The pcurve on the new surface of a degenerate edge at a sphere's pole or a cone's apex: the
/// segment at the pole's v between the u of points next to the ends, a small step off the old
/// pcurve towards the box's centre.
std::optional<Mapped> degenerate_pcurve(const ParameterMap& map, const UvBox& box, const TopoDS_Edge& edge,
                                        const Handle(Geom2d_Curve) & old, double f, double l, const gp_Trsf& to_local) {
  const gp_Pnt pole = BRep_Tool::Pnt(TopExp::FirstVertex(edge)).Transformed(to_local);
  if (!map.on_axis(pole)) return std::nullopt;
  std::vector<gp_Pnt> points;
  std::vector<gp_Pnt2d> old_uv;
  for (int k = 0; k <= 32; ++k) {
    gp_Pnt2d q;
    gp_Vec2d d;
    old->D1(f + (l - f) * k / 32.0, q, d);
    if (!(d.Magnitude() > 0)) return std::nullopt;
    gp_Vec2d side(-d.Y(), d.X());
    side.Normalize();
    if (side.Dot(gp_Vec2d(q, box.centre())) < 0) side.Reverse();
    // The smallest step (a fraction of the box across the edge) that leaves the axis.
    const double extent = std::abs(side.X()) * (box.u2 - box.u1) + std::abs(side.Y()) * (box.v2 - box.v1);
    for (double fraction = 1e-4; fraction < 0.2; fraction *= 10) {
      const gp_Pnt2d moved = q.Translated(fraction * extent * side);
      if (map.on_axis(map.old_point(moved))) continue;
      old_uv.push_back(moved);
      points.push_back(map.old_point(moved));
      break;
    }
    if (points.size() != static_cast<std::size_t>(k + 1)) return std::nullopt;
  }
  const auto uv = lift(map, points, old_uv);
  if (!uv) return std::nullopt;
  const double v = map.raw(pole).Y();
  Mapped m{segment(gp_Pnt2d(uv->front().X(), v), gp_Pnt2d(uv->back().X(), v), f, l), 0};
  for (const auto& p : {uv->front(), uv->back()}) {
    m.deviation = std::max(m.deviation, pole.Distance(map.surface().Value(p.X(), v)));
  }
  return m;
}

/// The pcurve on the new surface of `edge`'s use by `face`, within `target` of its 3D curve if
/// 16 to 128 samples per C2 span reach it and within `limit` in any case; none otherwise.
/// The parameters in [f, l] between which `curve` is C2, both ends included: a pcurve is fitted
/// piecewise between them, as a smooth fit across a kink in the parametrisation misses it. The
/// adaptor's intervals, and a B-spline's knots of multiplicity above degree − 2 (moved by periods
/// into the range): OpenCASCADE's adaptor gives a periodic B-spline one interval, and a circle
/// stored as a B-spline is a periodic rational quadratic with double knots.
std::vector<double> c2_breaks(const Handle(Geom_Curve) & curve, double f, double l) {
  std::vector<double> breaks;
  const GeomAdaptor_Curve adaptor(curve, f, l);
  TColStd_Array1OfReal intervals(1, adaptor.NbIntervals(GeomAbs_C2) + 1);
  adaptor.Intervals(intervals, GeomAbs_C2);
  for (int k = intervals.Lower(); k <= intervals.Upper(); ++k) breaks.push_back(intervals(k));
  if (const Handle(Geom_BSplineCurve) bs = Handle(Geom_BSplineCurve)::DownCast(curve)) {
    const double period = bs->IsPeriodic() ? bs->Period() : 0, margin = 1e-9 * (l - f);
    for (int k = 1; k <= bs->NbKnots(); ++k) {
      if (bs->Multiplicity(k) <= bs->Degree() - 2) continue;
      double t = bs->Knot(k);
      if (period > 0) t = f + std::fmod(std::fmod(t - f, period) + period, period);
      if (t > f + margin && t < l - margin) breaks.push_back(t);
    }
  }
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end(), [&](double a, double b) { return b - a <= 1e-9 * (l - f); }),
               breaks.end());
  return breaks;
}

std::optional<Mapped> map_pcurve(const ParameterMap& map, const UvBox& box, const TopoDS_Edge& edge,
                                 const TopoDS_Face& face, const TopLoc_Location& surface_location, double target,
                                 double limit) {
  double f = 0, l = 0;
  const Handle(Geom2d_Curve) old = BRep_Tool::CurveOnSurface(edge, face, f, l);
  if (old.IsNull()) return std::nullopt;
  if (BRep_Tool::Degenerated(edge)) {
    return degenerate_pcurve(map, box, edge, old, f, l, surface_location.Inverted().Transformation());
  }
  TopLoc_Location loc;
  double cf = 0, cl = 0;
  const Handle(Geom_Curve) curve = BRep_Tool::Curve(edge, loc, cf, cl);
  if (curve.IsNull() || !BRep_Tool::SameParameter(edge) || !BRep_Tool::SameRange(edge)) return std::nullopt;
  const gp_Trsf to_local = (surface_location.Inverted() * loc).Transformation();
  const GeomAdaptor_Surface& surface = map.surface();
  const std::vector<double> breaks = c2_breaks(curve, f, l);
  if (surface.GetType() == GeomAbs_Plane) {
    if (const auto c = curve_on_plane(curve, to_local, surface.Plane()); !c.IsNull()) {
      const double dev = pcurve_deviation(c, curve, to_local, surface, breaks, 64);
      if (dev <= limit) return Mapped{c, dev};
    }
  }
  const double tol2d = std::min(surface.UResolution(target), surface.VResolution(target));
  std::optional<Mapped> best;
  for (int n = 16; n <= 128 && !(best && best->deviation <= target); n *= 2) {
    std::vector<double> t;
    for (std::size_t s = 0; s + 1 < breaks.size(); ++s) {
      for (int k = s == 0 ? 0 : 1; k <= n; ++k) t.push_back(breaks[s] + (breaks[s + 1] - breaks[s]) * k / n);
    }
    std::vector<gp_Pnt> points;
    std::vector<gp_Pnt2d> old_uv;
    for (const double s : t) {
      points.push_back(curve->Value(s).Transformed(to_local));
      old_uv.push_back(old->Value(s));
    }
    const auto uv = lift(map, points, old_uv);
    if (!uv) return std::nullopt;
    std::vector<Handle(Geom2d_BSplineCurve)> pieces;
    for (std::size_t s = 0; s + 1 < breaks.size(); ++s) pieces.push_back(fit_piece(t, *uv, s * n, (s + 1) * n, tol2d));
    if (std::any_of(pieces.begin(), pieces.end(), [](const auto& p) { return p.IsNull(); })) return std::nullopt;
    const Handle(Geom2d_BSplineCurve) c = pieces.size() == 1 ? pieces[0] : join(pieces);
    if (c.IsNull()) return std::nullopt;
    const double dev = pcurve_deviation(c, curve, to_local, surface, t, 4);
    if (!best || dev < best->deviation) best = Mapped{Handle(Geom2d_Curve)(c), dev};
  }
  if (!best || !(best->deviation <= limit)) return std::nullopt;
  return best;
}

/// The B-spline or Bezier surface under a face's surface (through a rectangular trim), or null.
Handle(Geom_Surface) freeform(const Handle(Geom_Surface) & s) {
  Handle(Geom_Surface) basis = s;
  if (const auto t = Handle(Geom_RectangularTrimmedSurface)::DownCast(s); !t.IsNull()) basis = t->BasisSurface();
  if (basis->IsKind(STANDARD_TYPE(Geom_BSplineSurface)) || basis->IsKind(STANDARD_TYPE(Geom_BezierSurface))) {
    return basis;
  }
  return nullptr;
}

/// The face's box of (u, v), within the surface's bounds where it is not periodic.
UvBox face_box(const TopoDS_Face& face, const Handle(Geom_Surface) & s) {
  UvBox b;
  BRepTools::UVBounds(face, b.u1, b.u2, b.v1, b.v2);
  double u1 = 0, u2 = 0, v1 = 0, v2 = 0;
  s->Bounds(u1, u2, v1, v2);
  if (!s->IsUPeriodic()) b = {std::max(b.u1, u1), std::min(b.u2, u2), b.v1, b.v2};
  if (!s->IsVPeriodic()) b = {b.u1, b.u2, std::max(b.v1, v1), std::min(b.v2, v2)};
  return b;
}

/// What `face` becomes, if it is a B-spline or Bezier face on an elementary surface and all its
/// pcurves carry over within half the tolerance.
std::optional<FacePlan> plan_face(const TopoDS_Face& face, double tolerance) {
  TopLoc_Location location;
  const Handle(Geom_Surface) surface = BRep_Tool::Surface(face, location);
  if (surface.IsNull() || freeform(surface).IsNull()) return std::nullopt;
  const UvBox box = face_box(face, surface);
  if (!(box.u2 > box.u1 && box.v2 > box.v1)) return std::nullopt;
  const gp_Trsf to_local = location.Inverted().Transformation();
  FacePlan plan{canonical::fit_elementary(face, surface, box, to_local, tolerance), {}, {}};
  if (plan.surface.IsNull()) return std::nullopt;
  const ParameterMap map(surface, box, plan.surface, tolerance);
  for (TopExp_Explorer ex(face, TopAbs_EDGE); ex.More(); ex.Next()) {
    const TopoDS_Edge& edge = TopoDS::Edge(ex.Current());
    // Aim at 1e-3 of the tolerance, or at keeping the edge's tolerance if that is tighter (down to
    // 1e-5 of the tolerance); accept up to half the tolerance.
    const double limit = 0.5 * tolerance;
    const double target = std::min(1e-3 * tolerance, std::max(0.5 * BRep_Tool::Tolerance(edge), 1e-5 * tolerance));
    const auto mapped = map_pcurve(map, box, edge, face, location, target, limit);
    if (!mapped) return std::nullopt;
    plan.pcurves[use_of(edge, face)] = mapped->curve;
    double& dev = plan.deviation[edge.TShape().get()];
    dev = std::max(dev, mapped->deviation);
  }
  return plan;
}

/// Puts the planned faces on their new surfaces with their new pcurves; the edges of those faces
/// are copied (same 3D curve, tolerance raised to twice their pcurves' deviation), so that the
/// input's edges get no pcurve on a new surface, and the other faces' pcurves go over to them.
class CanonicalModification : public BRepTools_Modification {
 public:
  explicit CanonicalModification(const Plans& plans) : plans_(plans) {
    for (const auto& [face, plan] : plans) {
      for (const auto& [edge, dev] : plan.deviation) edge_deviation_[edge] = std::max(edge_deviation_[edge], dev);
    }
  }

  Standard_Boolean NewSurface(const TopoDS_Face& f, Handle(Geom_Surface) & s, TopLoc_Location& l, Standard_Real& tol,
                              Standard_Boolean& rev_wires, Standard_Boolean& rev_face) override {
    const auto it = plans_.find(f.TShape().get());
    if (it == plans_.end()) return Standard_False;
    BRep_Tool::Surface(f, l);
    s = it->second.surface;
    tol = BRep_Tool::Tolerance(f);
    rev_wires = rev_face = Standard_False;
    return Standard_True;
  }

  Standard_Boolean NewCurve(const TopoDS_Edge& e, Handle(Geom_Curve) & c, TopLoc_Location& l,
                            Standard_Real& tol) override {
    const auto it = edge_deviation_.find(e.TShape().get());
    if (it == edge_deviation_.end()) return Standard_False;
    double f = 0, last = 0;
    c = BRep_Tool::Curve(e, l, f, last);
    if (!c.IsNull()) c = Handle(Geom_Curve)::DownCast(c->Copy());
    tol = std::max(BRep_Tool::Tolerance(e), 2 * it->second);
    return Standard_True;
  }

  Standard_Boolean NewPoint(const TopoDS_Vertex&, gp_Pnt&, Standard_Real&) override { return Standard_False; }

  Standard_Boolean NewCurve2d(const TopoDS_Edge& e, const TopoDS_Face& f, const TopoDS_Edge& new_e, const TopoDS_Face&,
                              Handle(Geom2d_Curve) & c, Standard_Real& tol) override {
    if (const auto it = plans_.find(f.TShape().get()); it != plans_.end()) {
      const auto pc = it->second.pcurves.find(use_of(e, f));
      if (pc == it->second.pcurves.end()) return Standard_False;
      c = pc->second;
      tol = std::max(BRep_Tool::Tolerance(e), 2 * edge_deviation_.at(e.TShape().get()));
      return Standard_True;
    }
    if (e.IsSame(new_e)) return Standard_False;
    double first = 0, last = 0;
    c = BRep_Tool::CurveOnSurface(e, f, first, last);
    if (c.IsNull()) return Standard_False;
    c = Handle(Geom2d_Curve)::DownCast(c->Copy());
    tol = BRep_Tool::Tolerance(e);
    return Standard_True;
  }

  Standard_Boolean NewParameter(const TopoDS_Vertex&, const TopoDS_Edge&, Standard_Real&, Standard_Real&) override {
    return Standard_False;
  }

  GeomAbs_Shape Continuity(const TopoDS_Edge& e, const TopoDS_Face& f1, const TopoDS_Face& f2, const TopoDS_Edge&,
                           const TopoDS_Face&, const TopoDS_Face&) override {
    return BRep_Tool::Continuity(e, f1, f2);
  }

  DEFINE_STANDARD_RTTI_INLINE(CanonicalModification, BRepTools_Modification)

 private:
  const Plans& plans_;
  std::map<const TopoDS_TShape*, double> edge_deviation_;
};

/// `solid` rebuilt with the planned faces, and the planned faces that came out invalid.
std::optional<TopoDS_Shape> rebuild(const TopoDS_Shape& solid, const Plans& plans,
                                    std::vector<const TopoDS_TShape*>& invalid) {
  const Handle(CanonicalModification) modification = new CanonicalModification(plans);
  BRepTools_Modifier modifier(solid, modification);
  if (!modifier.IsDone()) return std::nullopt;
  for (TopExp_Explorer ex(solid, TopAbs_FACE); ex.More(); ex.Next()) {
    if (plans.count(ex.Current().TShape().get()) &&
        !BRepCheck_Analyzer(modifier.ModifiedShape(ex.Current())).IsValid()) {
      invalid.push_back(ex.Current().TShape().get());
    }
  }
  return modifier.ModifiedShape(solid);
}

struct Measures {
  double volume = 0, area = 0;
  int faces = 0, edges = 0, vertices = 0;
};

Measures measure(const TopoDS_Shape& s) {
  Measures m;
  // The adaptive integration: the fixed Gauss rule is off by up to 1 % on B-spline faces.
  GProp_GProps volume, area;
  BRepGProp::VolumeProperties(s, volume, 1e-9, Standard_True);
  BRepGProp::SurfaceProperties(s, area, 1e-9);
  m.volume = volume.Mass();
  m.area = area.Mass();
  TopTools_IndexedMapOfShape map;
  TopExp::MapShapes(s, TopAbs_FACE, map);
  m.faces = map.Extent();
  map.Clear();
  TopExp::MapShapes(s, TopAbs_EDGE, map);
  m.edges = map.Extent();
  map.Clear();
  TopExp::MapShapes(s, TopAbs_VERTEX, map);
  m.vertices = map.Extent();
  return m;
}

/// Whether `after` is a valid solid with `before`'s topology counts, and volume and area within
/// what moving its faces by `tolerance` can change (plus 1e-6 relative for the integration).
bool same_solid(const Measures& before, const TopoDS_Shape& after, double tolerance) {
  if (!BRepCheck_Analyzer(after).IsValid()) return false;
  const Measures m = measure(after);
  const double displaced = before.area * tolerance;
  return m.faces == before.faces && m.edges == before.edges && m.vertices == before.vertices &&
         std::abs(m.volume - before.volume) <= 1e-6 * std::abs(before.volume) + displaced &&
         std::abs(m.area - before.area) <= 1e-6 * before.area + displaced * before.area / std::abs(before.volume);
}

/// The faces of `faces` on a planned surface, per kind (faces that share a TShape count apart).
Recognised count(const TopTools_IndexedMapOfShape& faces, const Plans& plans) {
  Recognised counts;
  for (int i = 1; i <= faces.Extent(); ++i) {
    const auto it = plans.find(faces(i).TShape().get());
    if (it == plans.end()) continue;
    switch (GeomAdaptor_Surface(it->second.surface).GetType()) {
      case GeomAbs_Plane:
        ++counts.planes;
        break;
      case GeomAbs_Cylinder:
        ++counts.cylinders;
        break;
      case GeomAbs_Cone:
        ++counts.cones;
        break;
      case GeomAbs_Sphere:
        ++counts.spheres;
        break;
      case GeomAbs_Torus:
        ++counts.tori;
        break;
      default:
        break;
    }
  }
  return counts;
}

}  // namespace

TopoDS_Shape recognise_canonical_faces(const TopoDS_Shape& solid, double tolerance, Recognised& counts) {
  counts = {};
  if (solid.IsNull() || !(tolerance > 0)) return solid;
  Plans plans;
  TopTools_IndexedMapOfShape faces;
  TopExp::MapShapes(solid, TopAbs_FACE, faces);
  std::set<const TopoDS_TShape*> tried;  // a face's surface and pcurves do not depend on its location
  for (int i = 1; i <= faces.Extent(); ++i) {
    if (!tried.insert(faces(i).TShape().get()).second) continue;
    try {
      if (auto plan = plan_face(TopoDS::Face(faces(i)), tolerance)) plans.emplace(faces(i).TShape().get(), *plan);
    } catch (const Standard_Failure&) {
      // The face keeps its surface.
    }
  }
  if (plans.empty()) return solid;
  try {
    const Measures before = measure(solid);
    // Faces that come out invalid keep their surface, and the rest is tried again.
    for (int round = 0; round < 3 && !plans.empty(); ++round) {
      std::vector<const TopoDS_TShape*> invalid;
      const auto result = rebuild(solid, plans, invalid);
      if (result && invalid.empty() && same_solid(before, *result, tolerance)) {
        counts = count(faces, plans);
        return *result;
      }
      if (invalid.empty()) break;
      for (const auto* face : invalid) plans.erase(face);
    }
  } catch (const Standard_Failure&) {
    // Rebuilding failed: the solid stays as it was.
  }
  return solid;
}

}  // namespace mhx::geometry

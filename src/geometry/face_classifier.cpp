// The face classifier's construction from the wires' pcurves (face_classifier.h).
#include "geometry/face_classifier.h"

#include <BRepTools.hxx>
#include <BRepTools_WireExplorer.hxx>
#include <BRep_Tool.hxx>
#include <Geom2dAdaptor_Curve.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Wire.hxx>
#include <gp_Circ2d.hxx>
#include <gp_Vec.hxx>

namespace mhx::geometry {

namespace {
using Piece = std::vector<FaceClassifier::Segment>;

/// Whether the pcurve's piece from ta (at a) to tb (at b) is a graph over its chord within
/// `band` of it: at 16 points its chord parameter rises strictly and its offset stays within
/// the band (the lens then lies within the band, and one curve point sits on each normal).
bool graph_over_chord(const Handle(Geom2d_Curve)& pc, const gp_Pnt2d& a, const gp_Pnt2d& b, double ta, double tb,
                      double band) {
  const double ex = b.X() - a.X(), ey = b.Y() - a.Y(), len2 = ex * ex + ey * ey;
  if (!(len2 > 0)) return false;
  const double len = std::sqrt(len2);
  double last = 0;
  constexpr int kSamples = 16;
  for (int k = 1; k <= kSamples; ++k) {
    const gp_Pnt2d c = pc->Value(ta + (tb - ta) * k / kSamples);
    gp_Vec2d d1;
    gp_Pnt2d tmp;
    pc->D1(ta + (tb - ta) * k / kSamples, tmp, d1);
    const double along = ((c.X() - a.X()) * ex + (c.Y() - a.Y()) * ey) / len2;
    const double rate = (d1.X() * ex + d1.Y() * ey) * (tb - ta);  // d(along)/dk, up to len2
    if (!(along > last) || !(rate > 0)) return false;
    if (std::abs(ex * (c.Y() - a.Y()) - ey * (c.X() - a.X())) / len > band) return false;
    last = along;
  }
  return true;
}

}  // namespace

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
            seg.ta = param(k), seg.tb = param(k + 1);
            if (graph_over_chord(pc, seg.a, seg.b, seg.ta, seg.tb, seg.band)) seg.curve = pc;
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

}  // namespace mhx::geometry

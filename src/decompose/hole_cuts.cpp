// O-grid cut faces around the through holes of regions that are not blocks: half-planes from
// each hole's axis to the corners of the faces it goes through, or a ring of planes parallel to
// a polygonal face's sides.
#include "decompose/hole_cuts.h"

#include <BRepAdaptor_Curve.hxx>
#include <BRepAdaptor_Surface.hxx>
#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Vertex.hxx>
#include <gp_Ax1.hxx>
#include <gp_Ax3.hxx>
#include <gp_Lin.hxx>
#include <gp_Pln.hxx>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <utility>

#include "decompose/occ_blocks.h"

namespace mhx::decompose {

namespace {

/// The line of a straight edge: its curve's if that is a line, else its chord's if the curve keeps
/// within `tolerance` of it (a line stored as a B-spline, as some exporters and converters write
/// them); none for a curved edge.
std::optional<gp_Lin> straight_line(const TopoDS_Edge& edge, double tolerance) {
  const BRepAdaptor_Curve c(edge);
  if (c.GetType() == GeomAbs_Line) return c.Line();
  const double t0 = c.FirstParameter(), t1 = c.LastParameter();
  const gp_Pnt a = c.Value(t0), b = c.Value(t1);
  if (!(a.Distance(b) > tolerance)) return std::nullopt;
  const gp_Lin chord(a, gp_Dir(gp_Vec(a, b)));
  constexpr int kSamples = 16;
  for (int k = 1; k < kSamples; ++k)
    if (chord.Distance(c.Value(t0 + (t1 - t0) * k / kSamples)) > tolerance) return std::nullopt;
  return chord;
}

/// A ring O-grid around a hole of radius `hole_r` (axis `axis`) in a cap whose outer wire is a
/// polygon of straight sides: a plane parallel to each side at distance a from the axis (a =
/// min(2 hole_r, 0.7 × the nearest side's distance)), through the whole solid, and half-planes
/// from the axis to the corners of the polygon these make. The ring's blocks then have 45°
/// corners, the rest are boxes. False (nothing added) when the cap is not such a polygon.
bool ring_cuts(const std::vector<TopoDS_Edge>& sides, const TopoDS_Face& cap, const gp_Ax1& axis, double extent,
               std::vector<std::pair<gp_Ax1, gp_Dir>>& made, std::vector<gp_Pln>& made_planes,
               std::vector<TopoDS_Face>& out) {
  if (sides.size() < 3) return false;
  const gp_Vec d(axis.Direction());
  const gp_Pnt o = axis.Location();
  // In-plane offset of each side from the axis: unit normal towards the side, distance.
  std::vector<std::pair<gp_Vec, double>> lines;
  for (const auto& e : sides) {
    const auto line = straight_line(e, 1e-6 * extent);
    if (!line) return false;
    gp_Vec dir(line->Direction());
    gp_Vec to(o, line->Location());
    to -= d * to.Dot(d);
    gp_Vec nrm = to - dir * to.Dot(dir);  // from the axis to the side, in the plane
    const double h = nrm.Magnitude();
    if (h <= 0) return false;
    const gp_Vec unit = nrm / h;
    // A side split into several edges is one line.
    if (!lines.empty() && lines.back().first.IsEqual(unit, 1e-9, 1e-6)) continue;
    if (lines.size() > 1 && lines.front().first.IsEqual(unit, 1e-9, 1e-6)) continue;
    lines.emplace_back(unit, h);
  }
  // The hole's radius: the smallest distance from the axis to the cap's inner-wire vertices.
  double hole_r = 1e300;
  const TopoDS_Wire outer = BRepTools::OuterWire(cap);
  for (TopExp_Explorer w(cap, TopAbs_WIRE); w.More(); w.Next()) {
    if (w.Current().IsSame(outer)) continue;
    for (TopExp_Explorer e(w.Current(), TopAbs_EDGE); e.More(); e.Next()) {
      BRepAdaptor_Curve c(TopoDS::Edge(e.Current()));
      gp_Vec r(o, c.Value(0.5 * (c.FirstParameter() + c.LastParameter())));
      r -= d * r.Dot(d);
      hole_r = std::min(hole_r, r.Magnitude());
    }
  }
  double nearest = 1e300;
  for (const auto& l : lines) nearest = std::min(nearest, l.second);
  const double a = std::min(2 * hole_r, 0.7 * nearest);
  if (!(hole_r < 1e300) || a < 1.2 * hole_r) return false;
  // The planes parallel to the sides, and the corners of the polygon they make.
  const size_t n = lines.size();
  std::vector<gp_Pnt> corners;
  for (size_t k = 0; k < n; ++k) {
    const gp_Vec& n1 = lines[k].first;
    const gp_Vec& n2 = lines[(k + 1) % n].first;
    // Solve x·n1 = a, x·n2 = a for x in the plane spanned by n1, n2 (normal d).
    const double c12 = n1.Dot(n2), det = 1 - c12 * c12;
    if (det < 1e-6) continue;  // parallel neighbours: no corner between them
    const double alpha = a * (1 - c12) / det, beta = a * (1 - c12) / det;
    corners.push_back(o.Translated(n1 * alpha + n2 * beta));
  }
  if (corners.size() < 3) return false;
  for (const auto& [nrm, h] : lines) {
    const gp_Pnt p = o.Translated(nrm * a);
    const gp_Pln plane(p, gp_Dir(nrm));
    if (std::any_of(made_planes.begin(), made_planes.end(), [&](const gp_Pln& q) {
          return q.Axis().IsParallel(plane.Axis(), 1e-6) && q.Distance(p) < 1e-6 * extent;
        }))
      continue;
    made_planes.push_back(plane);
    const gp_Ax3 frame(p, gp_Dir(nrm), gp_Dir(d));
    BRepBuilderAPI_MakeFace mf(gp_Pln(frame), -2 * extent, 2 * extent, -2 * extent, 2 * extent);
    if (mf.IsDone()) out.push_back(mf.Face());
  }
  for (const auto& q : corners) {
    gp_Vec r(o, q);
    r -= d * r.Dot(d);
    const double len = r.Magnitude();
    const gp_Dir rd(r);
    if (std::any_of(made.begin(), made.end(), [&](const std::pair<gp_Ax1, gp_Dir>& m) {
          return m.first.IsCoaxial(axis, 1e-6, 1e-6 * extent) && m.second.IsEqual(rd, 1e-6);
        }))
      continue;
    made.emplace_back(axis, rd);
    const gp_Ax3 frame(o, gp_Dir(d.Crossed(r)), rd);
    BRepBuilderAPI_MakeFace mf(gp_Pln(frame), 0, len, -2 * extent, 2 * extent);
    if (mf.IsDone()) out.push_back(mf.Face());
  }
  return true;
}

}  // namespace

std::vector<TopoDS_Face> hole_cuts(const std::vector<TopoDS_Solid>& regions, const TopTools_DataMapOfShapeInteger& origin,
                                   double corner_angle) {
  std::vector<TopoDS_Face> out;
  std::vector<std::pair<gp_Ax1, gp_Dir>> made;  // (axis, direction to the corner) of each cut
  std::vector<gp_Pln> made_planes;              // the ring's planes
  for (const auto& region : regions) {
    TopTools_IndexedDataMapOfShapeListOfShape edge_faces;
    TopExp::MapShapesAndAncestors(region, TopAbs_EDGE, TopAbs_FACE, edge_faces);
    Bnd_Box box;
    BRepBndLib::Add(region, box);
    const double extent = std::sqrt(box.SquareExtent());
    for (TopExp_Explorer fx(region, TopAbs_FACE); fx.More(); fx.Next()) {
      const TopoDS_Face& cap = TopoDS::Face(fx.Current());
      if (origin.IsBound(cap)) continue;  // only faces of the solid's own boundary
      BRepAdaptor_Surface cs(cap);
      if (cs.GetType() != GeomAbs_Plane) continue;
      const gp_Dir n = cs.Plane().Axis().Direction();
      const TopoDS_Wire outer = BRepTools::OuterWire(cap);
      for (TopExp_Explorer w(cap, TopAbs_WIRE); w.More(); w.Next()) {
        if (w.Current().IsSame(outer)) continue;
        // The cylinder that the inner wire bounds.
        std::optional<gp_Ax1> axis;
        for (TopExp_Explorer e(w.Current(), TopAbs_EDGE); e.More() && !axis; e.Next()) {
          const int k = edge_faces.FindIndex(e.Current());
          if (k == 0) continue;
          for (const auto& f : edge_faces(k)) {
            BRepAdaptor_Surface s(TopoDS::Face(f));
            if (s.GetType() == GeomAbs_Cylinder && s.Cylinder().Axis().Direction().IsParallel(n, 1e-3))
              axis = s.Cylinder().Axis();
          }
        }
        if (!axis) continue;
        const std::vector<TopoDS_Edge> ordered = ordered_edges(outer, cap);
        if (ring_cuts(ordered, cap, *axis, extent, made, made_planes, out)) continue;
        // A half-plane from the axis towards p, to p or `beyond` past it (none if the same one
        // was made from the other cap of the hole).
        const gp_Vec d(axis->Direction());
        auto half_plane = [&](const gp_Pnt& p, double beyond) {
          gp_Vec r(axis->Location(), p);
          r -= d * r.Dot(d);
          const double len = r.Magnitude();
          if (len <= 1e-9 * extent) return;
          const gp_Dir rd(r);
          if (std::any_of(made.begin(), made.end(), [&](const std::pair<gp_Ax1, gp_Dir>& m) {
                return m.first.IsCoaxial(*axis, 1e-6, 1e-6 * extent) && m.second.IsEqual(rd, 1e-6);
              }))
            return;
          made.emplace_back(*axis, rd);
          const gp_Ax3 frame(axis->Location(), gp_Dir(d.Crossed(r)), rd);
          BRepBuilderAPI_MakeFace mf(gp_Pln(frame), 0, len + beyond, -2 * extent, 2 * extent);
          if (mf.IsDone()) out.push_back(mf.Face());
        };
        // Corners of the outer wire, and a half-plane from the axis to each.
        int corners = 0;
        for (size_t i = 0; i < ordered.size(); ++i) {
          const gp_Vec in = oriented_tangent(ordered[i], true), nx = oriented_tangent(ordered[(i + 1) % ordered.size()], false);
          if (std::acos(std::clamp(in.Dot(nx), -1.0, 1.0)) <= corner_angle) continue;
          ++corners;
          half_plane(BRep_Tool::Pnt(TopExp::LastVertex(ordered[i], true)), 0);
        }
        if (corners > 0 || ordered.empty()) continue;
        // A smooth outer wire (a round plate): four half-planes at right angles, the first
        // towards the outer wire's start; once per hole (the other cap's wire may start
        // elsewhere).
        if (std::any_of(made.begin(), made.end(), [&](const std::pair<gp_Ax1, gp_Dir>& m) {
              return m.first.IsCoaxial(*axis, 1e-6, 1e-6 * extent);
            }))
          continue;
        BRepAdaptor_Curve c0(ordered.front());
        gp_Vec r0(axis->Location(), c0.Value(c0.FirstParameter()));
        r0 -= d * r0.Dot(d);
        if (r0.Magnitude() <= 1e-9 * extent) continue;
        for (int k = 0; k < 4; ++k)
          half_plane(axis->Location().Translated(r0.Rotated(*axis, k * std::numbers::pi / 2)), extent);
      }
    }
  }
  return out;
}

}  // namespace mhx::decompose

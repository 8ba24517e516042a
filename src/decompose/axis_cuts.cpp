// O-grid cut faces around the cylinders at which the medial object degenerates to an axis.
#include "decompose/axis_cuts.h"

#include <BRepAdaptor_Surface.hxx>
#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakePolygon.hxx>
#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>

#include "core/error.h"
#include "decompose/occ_blocks.h"
#include "geometry/occ_faces.h"
#include "geometry/occ_solid.h"

namespace mhx::decompose {

namespace {

/// One O-grid: a cylinder around material and the axial range over which it bounds the solid.
struct Axis {
  gp_Cylinder cylinder;
  double v0 = 0, v1 = 0;           ///< axial range of its faces (the cylinder's v parameter)
  std::vector<TopoDS_Face> faces;  ///< the solid's faces on it
};

const char* surface_name(GeomAbs_SurfaceType t) {
  switch (t) {
    case GeomAbs_Plane: return "plane";
    case GeomAbs_Cylinder: return "cylinder";
    case GeomAbs_Cone: return "cone";
    case GeomAbs_Sphere: return "sphere";
    case GeomAbs_Torus: return "torus";
    default: return "free-form surface";
  }
}

/// Radial part of `v` (across the axis direction `d`).
gp_Vec radial(gp_Vec v, const gp_Dir& d) { return v - gp_Vec(d) * v.Dot(gp_Vec(d)); }

/// The corners, seen from the axis, of a planar face across the axis around the cylinder's rim
/// (its outer wire not on the cylinder): the directions to them and their distances, when there
/// are four; empty otherwise.
std::vector<std::pair<gp_Dir, double>> rim_face_corners(const Axis& axis, const TopoDS_Shape& shape,
                                                        double corner_angle) {
  TopTools_IndexedDataMapOfShapeListOfShape edge_faces;
  TopExp::MapShapesAndAncestors(shape, TopAbs_EDGE, TopAbs_FACE, edge_faces);
  const gp_Dir d = axis.cylinder.Axis().Direction();
  const gp_Pnt o = axis.cylinder.Location();
  for (const auto& cyl : axis.faces)
    for (TopExp_Explorer e(cyl, TopAbs_EDGE); e.More(); e.Next()) {
      const int k = edge_faces.FindIndex(e.Current());
      if (k == 0) continue;
      for (const auto& f : edge_faces(k)) {
        const TopoDS_Face& face = TopoDS::Face(f);
        BRepAdaptor_Surface s(face);
        if (s.GetType() != GeomAbs_Plane || !s.Plane().Axis().Direction().IsParallel(d, 1e-3)) continue;
        const TopoDS_Wire outer = BRepTools::OuterWire(face);
        bool on_rim = false;
        for (TopExp_Explorer w(outer, TopAbs_EDGE); w.More() && !on_rim; w.Next()) on_rim = w.Current().IsSame(e.Current());
        if (on_rim) continue;  // a cap of the cylinder, not a face it stands on
        const std::vector<TopoDS_Edge> ordered = ordered_edges(outer, face);
        std::vector<std::pair<gp_Dir, double>> corners;
        for (size_t i = 0; i < ordered.size(); ++i) {
          const gp_Vec in = oriented_tangent(ordered[i], true);
          const gp_Vec next = oriented_tangent(ordered[(i + 1) % ordered.size()], false);
          if (std::acos(std::clamp(in.Dot(next), -1.0, 1.0)) <= corner_angle) continue;
          const gp_Vec r = radial(gp_Vec(o, BRep_Tool::Pnt(TopExp::LastVertex(ordered[i], true))), d);
          if (r.Magnitude() <= 0) return {};
          corners.emplace_back(gp_Dir(r), r.Magnitude());
        }
        if (corners.size() == 4) return corners;
      }
    }
  return {};
}

/// A planar rectangle through `a` and `b` (points across the axis) from axial offset t0 to t1.
std::optional<TopoDS_Face> axial_rectangle(const gp_Pnt& a, const gp_Pnt& b, const gp_Dir& d, double t0, double t1) {
  const gp_Vec v(d);
  BRepBuilderAPI_MakePolygon poly(a.Translated(v * t0), b.Translated(v * t0), b.Translated(v * t1),
                                  a.Translated(v * t1), true);
  if (!poly.IsDone()) return std::nullopt;
  BRepBuilderAPI_MakeFace mf(poly.Wire(), true);
  if (!mf.IsDone()) return std::nullopt;
  return mf.Face();
}

}  // namespace

geometry::FaceSet axis_ogrid_cuts(const geometry::Solid& solid, const geometry::BoundaryModel& boundary,
                                  const std::vector<FaceId>& faces, const AxisCutParams& params) {
  const TopoDS_Shape& shape = solid.impl().shape;
  TopTools_IndexedMapOfShape fmap;
  TopExp::MapShapes(shape, TopAbs_FACE, fmap);
  const double tol = 1e-6 * boundary.diagonal;

  std::vector<Axis> axes;
  for (const FaceId id : faces) {
    if (id.value < 0 || id.value >= fmap.Extent()) continue;
    const TopoDS_Face& face = TopoDS::Face(fmap(id.value + 1));
    BRepAdaptor_Surface s(face);
    const std::string which = "degenerate medial object at face " + std::to_string(id.value) + ", a " +
                              surface_name(s.GetType());
    if (s.GetType() != GeomAbs_Cylinder)
      throw StageError("medial", which + " (balls touch it along a curve or a patch); only cylinders are handled, "
                                         "by an O-grid");
    const gp_Cylinder cyl = s.Cylinder();
    double u0, u1, v0, v1;
    BRepTools::UVBounds(face, u0, u1, v0, v1);
    // Material inside: the outward normal points away from the axis.
    gp_Pnt p;
    gp_Vec du, dv;
    s.D1(0.5 * (u0 + u1), 0.5 * (v0 + v1), p, du, dv);
    gp_Vec n = du.Crossed(dv);
    if (face.Orientation() == TopAbs_REVERSED) n.Reverse();
    if (n.Dot(radial(gp_Vec(cyl.Location(), p), cyl.Axis().Direction())) <= 0)
      throw StageError("medial", which + " around a hole, not material; not handled");
    // The cylinder's v runs along its axis from its location: map this face's range onto the
    // first coaxial cylinder of the same radius.
    auto same = std::find_if(axes.begin(), axes.end(), [&](const Axis& a) {
      return a.cylinder.Axis().IsCoaxial(cyl.Axis(), 1e-6, tol) && std::abs(a.cylinder.Radius() - cyl.Radius()) < tol;
    });
    const gp_Vec shift(same == axes.end() ? cyl.Location() : same->cylinder.Location(), cyl.Location());
    const gp_Dir d0 = same == axes.end() ? cyl.Axis().Direction() : same->cylinder.Axis().Direction();
    const double sign = cyl.Axis().Direction().Dot(d0) > 0 ? 1 : -1, off = shift.Dot(gp_Vec(d0));
    const double a = off + sign * v0, b = off + sign * v1;
    if (same == axes.end()) {
      axes.push_back({cyl, std::min(a, b), std::max(a, b), {face}});
    } else {
      same->v0 = std::min(same->v0, std::min(a, b));
      same->v1 = std::max(same->v1, std::max(a, b));
      same->faces.push_back(face);
    }
  }

  Bnd_Box box;
  BRepBndLib::Add(shape, box);
  double x0, y0, z0, x1, y1, z1;
  box.Get(x0, y0, z0, x1, y1, z1);
  auto impl = std::make_shared<geometry::FaceSetImpl>();
  auto add = [&](const std::optional<TopoDS_Face>& f) {
    if (!f) return;
    impl->faces.push_back(*f);
    impl->strips.push_back(static_cast<int>(impl->ids.size()));
    impl->ids.push_back(static_cast<int>(impl->ids.size()));
  };
  const double pad = 0.05 * boundary.diagonal;
  // The solid's extent along an axis from `o`, from its bounding box (padded).
  auto extent = [&](const gp_Pnt& o, const gp_Dir& d) {
    double t0 = 1e300, t1 = -1e300;
    for (int c = 0; c < 8; ++c) {
      const gp_Pnt q(c & 1 ? x1 : x0, c & 2 ? y1 : y0, c & 4 ? z1 : z0);
      const double t = gp_Vec(o, q).Dot(gp_Vec(d));
      t0 = std::min(t0, t);
      t1 = std::max(t1, t);
    }
    return std::pair{t0 - pad, t1 + pad};
  };
  // Coaxial cylinders (a stepped shaft, a boss on a boss) share one column and its half-planes,
  // sized by the smallest; each is extended on its own.
  std::sort(axes.begin(), axes.end(),
            [](const Axis& a, const Axis& b) { return a.cylinder.Radius() < b.cylinder.Radius(); });
  std::vector<bool> done(axes.size(), false);
  for (size_t i = 0; i < axes.size(); ++i) {
    if (done[i]) continue;
    std::vector<const Axis*> group;
    for (size_t j = i; j < axes.size(); ++j)
      if (!done[j] && axes[j].cylinder.Axis().IsCoaxial(axes[i].cylinder.Axis(), 1e-6, tol)) {
        done[j] = true;
        group.push_back(&axes[j]);
      }
    const Axis& ref = *group.front();
    const gp_Dir d = ref.cylinder.Axis().Direction();
    const gp_Pnt o = ref.cylinder.Location();
    const double r = ref.cylinder.Radius();
    const auto [t0, t1] = extent(o, d);
    // Directions of the column's corners: to the corners of a face one of them stands on, or
    // at right angles from the smallest one's x direction (through its seam).
    std::vector<std::pair<gp_Dir, double>> dirs;
    for (const Axis* a : group)
      if (dirs.empty()) dirs = rim_face_corners(*a, shape, params.corner_angle_deg * std::numbers::pi / 180);
    if (dirs.empty()) {
      const gp_Ax1 ax = ref.cylinder.Axis();
      for (int k = 0; k < 4; ++k)
        dirs.emplace_back(ref.cylinder.Position().XDirection().Rotated(ax, k * std::numbers::pi / 2),
                          2 * boundary.diagonal);
    }
    std::vector<gp_Pnt> q;
    for (const auto& [dir, len] : dirs) q.push_back(o.Translated(gp_Vec(dir) * (params.inner * std::sqrt(2.0) * r)));
    for (size_t k = 0; k < q.size(); ++k) {
      add(axial_rectangle(q[k], q[(k + 1) % q.size()], d, t0, t1));
      add(axial_rectangle(q[k], o.Translated(gp_Vec(dirs[k].first) * dirs[k].second), d, t0, t1));
    }
    // Each cylinder extended where the solid is not bounded by it.
    for (const Axis* a : group) {
      const auto [s0, s1] = extent(a->cylinder.Location(), a->cylinder.Axis().Direction());
      for (const auto& [lo, hi] : {std::pair{s0, a->v0}, std::pair{a->v1, s1}}) {
        if (hi - lo <= tol) continue;
        BRepBuilderAPI_MakeFace mf(a->cylinder, 0, 2 * std::numbers::pi, lo, hi);
        if (mf.IsDone()) add(mf.Face());
      }
    }
  }
  return geometry::FaceSet(std::move(impl));
}

}  // namespace mhx::decompose

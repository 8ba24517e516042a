// Internal to canonical.cpp: which elementary surface a B-spline or Bezier face lies on (least
// squares fits on a grid of its surface, checked on a finer grid and on its edges), and the map
// from the face's old (u, v) to the new surface's. Includes OpenCASCADE.
#pragma once
#include <GeomAdaptor_Surface.hxx>
#include <Geom_ElementarySurface.hxx>
#include <Geom_Surface.hxx>
#include <TopoDS_Face.hxx>
#include <gp_Lin.hxx>
#include <gp_Pnt.hxx>
#include <gp_Pnt2d.hxx>
#include <gp_Trsf.hxx>
#include <optional>

namespace mhx::geometry::canonical {

/// \brief A rectangle of a surface's (u, v).
struct UvBox {
  double u1 = 0, u2 = 0, v1 = 0, v2 = 0;
  /// The point at fractions (s, t) of the rectangle.
  gp_Pnt2d at(double s, double t) const { return {u1 + s * (u2 - u1), v1 + t * (v2 - v1)}; }
  gp_Pnt2d centre() const { return at(0.5, 0.5); }
};

/// \brief Carries points of a face's old surface to the (u, v) of its new elementary surface,
/// continuously over the face's box: a periodic parameter (an angle) is followed along the
/// straight path in the old (u, v) from the box's centre, so that the two sides of a seam get
/// values one period apart. On the axis of a sphere or cone (within the tolerance) u has no value.
class ParameterMap {
 public:
  ParameterMap(const Handle(Geom_Surface) & old_surface, const UvBox& box,
               const Handle(Geom_ElementarySurface) & new_surface, double axis_tolerance);

  const GeomAdaptor_Surface& surface() const { return new_; }
  gp_Pnt old_point(const gp_Pnt2d& q) const { return old_->Value(q.X(), q.Y()); }
  /// Whether the new surface has points on its axis (a sphere's poles, a cone's apex).
  bool has_axis() const { return has_axis_; }
  bool on_axis(const gp_Pnt& p) const { return has_axis_ && axis_.Distance(p) <= axis_tolerance_; }
  /// (u, v) of `p`'s foot on the new surface, angles in [0, 2 pi).
  gp_Pnt2d raw(const gp_Pnt& p) const;
  /// (u, v) of `p` with each periodic parameter in the period nearest `near`'s; u is near's on
  /// the axis.
  gp_Pnt2d next(const gp_Pnt& p, const gp_Pnt2d& near) const;
  /// (u, v) of `p`, the old surface's point at `q`, followed from the box's centre; none when the
  /// path from the centre meets the axis before `p`, or `p` is on it.
  std::optional<gp_Pnt2d> from_centre(const gp_Pnt2d& q, const gp_Pnt& p) const;

 private:
  Handle(Geom_Surface) old_;
  UvBox box_;
  GeomAdaptor_Surface new_;
  double axis_tolerance_;
  gp_Lin axis_;
  bool has_axis_ = false;
};

/// \brief The elementary surface (plane, sphere, cylinder, cone, torus: the first that fits, in
/// this order of growing number of parameters) within `tolerance` of `face`'s surface `surface`
/// over its parameter box `box` and of the face's edges; null if none fits. The result is in
/// `surface`'s frame (`to_local` takes the face's edges there), its normal agrees with the old
/// surface's, and a periodic u starts where the face does. A sphere's poles are the old
/// surface's, if it has any.
Handle(Geom_ElementarySurface) fit_elementary(const TopoDS_Face& face, const Handle(Geom_Surface) & surface,
                                              const UvBox& box, const gp_Trsf& to_local, double tolerance);

}  // namespace mhx::geometry::canonical

// Internal to the medial stage: footprint maps of faces. For a face A (through its chart), the
// maximal ball tangent to A at a point, grown until it touches another generator, which labels
// the point by the sheet it belongs to.
#pragma once
#include <Eigen/Core>
#include <limits>
#include <optional>

#include "medial/medial_internal.h"

namespace mhx::medial::detail {

/// A plane's frame, and the maps between it and its own 2D coordinates.
struct Plane {
  Vec3 o, n, u, v;  ///< origin, outward normal, in-plane axes with u × v = n
  Eigen::Vector2d to2d(const Vec3& p) const { return {(p - o).dot(u), (p - o).dot(v)}; }
  Vec3 to3d(const Eigen::Vector2d& q) const { return o + q.x() * u + q.y() * v; }
};

/// Where face A's footprint map lives: a plane's own axes, or a curved face's scaled (u, v).
/// Curved charts evaluate through an ExactGeometry (one per worker thread).
struct Chart {
  bool planar = true;
  Plane P;
  FaceId face;
  geometry::ExactGeometry::FaceChart fc;
  Vec3 to3d(const geometry::ExactGeometry& ex, const Eigen::Vector2d& q) const {
    return planar ? P.to3d(q) : ex.chart_point(face, fc, q);
  }
  /// Unit normal into the solid.
  Vec3 inward(const geometry::ExactGeometry& ex, const Eigen::Vector2d& q) const {
    return planar ? Vec3(-P.n) : Vec3(-ex.chart_normal(face, fc, q));
  }
  std::optional<Eigen::Vector2d> to2d(const geometry::ExactGeometry& ex, const Vec3& p) const {
    if (planar) return P.to2d(p);
    return ex.chart_coordinates(face, fc, p);
  }
  /// Counter-clockwise in the chart is clockwise seen from outside.
  bool reversed() const { return !planar && fc.reversed; }
};

/// Solves dist(q + r m, G) = r for r (m: unit inward normal): in closed form when G is a plane
/// or a straight edge, else by grow_bracketed from r0. `foot`, if given, receives the contact
/// point on G. A finite `limit` lets a curved G give up early when it is not reached by then
/// (the closed forms ignore it: the caller compares anyway).
std::optional<double> grow_to(const Refiner& refiner, int g, const Vec3& q, const Vec3& m, double r0,
                              Vec3* foot = nullptr, double limit = std::numeric_limits<double>::infinity());

/// The maximal ball tangent to face generator `ga` at q: its radius and the generator it meets.
struct Growth {
  int label = -1;   ///< generator first touched, -1 if none found
  double r = 0;
};

/// The maximal balls tangent to face generator `ga` (through `chart`), grown with one refiner.
class FootprintMap {
 public:
  FootprintMap(const MedialObject& mo, const geometry::BoundaryModel& model, const Refiner& refiner, int ga,
               const Chart& chart)
      : mo_(mo), model_(model), refiner_(refiner), ga_(ga), chart_(chart) {}

  /// The maximal ball tangent to A at the chart point q2 (no label if none is found).
  Growth grow(const Eigen::Vector2d& q2) const;

 private:
  const MedialObject& mo_;
  const geometry::BoundaryModel& model_;
  const Refiner& refiner_;
  int ga_;
  const Chart& chart_;
};

/// The face generator across a convex edge of face A that passes through q (within 1e-9 of
/// the diagonal), or -1. At such a point the ball tangent to A has radius 0 and belongs to
/// the sheet between A and that face; growing a ball there would skip the face (it is met at
/// q itself) and pick a far generator, leaving a jagged sheet border along the edge.
int convex_rim_generator(const Refiner& refiner, int fa, const Vec3& q);

}  // namespace mhx::medial::detail

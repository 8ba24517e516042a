// Walking on one medial surface: triangle adjacency, point location, straight walks across
// triangles (the direction folded into each triangle's plane) and the cross field's branch
// nearest to a given direction at any point. The streamline tracer is built on these.
#pragma once
#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

#include "crossfield/cross_field.h"
#include "medial/medial_object.h"

namespace mhx::network {

using Vec3 = Eigen::Vector3d;

/// \brief One medial surface's triangles with their neighbours, for walking.
struct SurfaceMesh {
  std::vector<Vec3> positions;                 ///< #V vertex positions (local = MedialSurface::points order)
  std::vector<double> radius;                  ///< #V ball radius at each vertex
  std::vector<std::array<int, 3>> triangles;   ///< #T vertex indices
  std::vector<std::array<int, 3>> neighbour;   ///< #T triangle across edge k (vertices k, k+1); -1 on the border
  std::vector<Vec3> normal;                    ///< #T unit normal (zero for degenerate triangles)
  double mean_edge = 0;                        ///< mean edge length
};

/// \brief A point of a surface: the triangle holding it and its position.
struct SurfacePoint {
  int triangle = -1;
  Vec3 x = Vec3::Zero();
};

/// \brief The surface's walking mesh. Degenerate (zero-area) triangles are kept, never entered.
SurfaceMesh build_surface_mesh(const medial::MedialObject& mo, MedialSurfaceId s);

/// \brief Barycentric coordinates of x (projected to the triangle's plane) in triangle t.
Eigen::Vector3d barycentric(const SurfaceMesh& m, int t, const Vec3& x);

/// \brief Closest point of triangle (a, b, c) to q, by the region of q's projection (vertex,
/// edge or inside), from the signs of the barycentric sub-determinants.
Vec3 closest_on_triangle(const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c);

/// \brief Closest point of segment (a, b) to q (a when the segment has no length).
Vec3 closest_on_segment(const Vec3& q, const Vec3& a, const Vec3& b);

/// \brief The closest point of the surface to q (brute force over the triangles).
SurfacePoint closest_point(const SurfaceMesh& m, const Vec3& q);

/// \brief Ball radius interpolated at a surface point.
double radius_at(const SurfaceMesh& m, const SurfacePoint& p);

/// \brief Result of a straight walk.
struct Walk {
  SurfacePoint end;
  bool border = false;   ///< stopped on a border edge of the surface
  double length = 0;     ///< distance walked
  Vec3 direction = Vec3::Zero();  ///< direction at the end (in the last triangle's plane)
};

/// \brief Walks `length` from p along `dir`, crossing into neighbouring triangles (the
/// direction is folded into each new triangle's plane); stops early on the border.
Walk walk(const SurfaceMesh& m, const SurfacePoint& p, Vec3 dir, double length);

/// \brief The cross field's direction at p nearest to `ref` (the branch of each corner's cross
/// closest to `ref`, interpolated, in the triangle's plane, unit). Zero if undefined.
Vec3 cross_direction(const SurfaceMesh& m, const crossfield::SurfaceCrossField& f, const SurfacePoint& p,
                     const Vec3& ref);

/// \brief One Heun step of length h along the cross field from p: the branch nearest `dir` at p
/// and at the Euler end point, averaged, then walked. Where the field gives no direction, `dir`
/// itself is walked.
Walk cross_field_step(const SurfaceMesh& m, const crossfield::SurfaceCrossField& f, const SurfacePoint& p,
                      const Vec3& dir, double h);

}  // namespace mhx::network

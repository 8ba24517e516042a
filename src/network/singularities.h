// Stage 5, first half: singularity lines (paper §6, "Singularities"). Type-2 lines cross a
// medial surface at a singular point of its cross field and run along the touching vectors to
// the surface's two boundary faces. Type-1 lines lie on the medial object: carried by a medial
// edge whose cross-section (the touching vectors around it) needs a 3- or 5-valent frame, or
// entering a medial surface where the frames along a medial edge flip (an angle between
// neighbouring touching vectors passing 45° or 135°), then traced along the cross field.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "crossfield/cross_field.h"
#include "geometry/geometry.h"
#include "medial/medial_object.h"

namespace mhx::network {

using Vec3 = Eigen::Vector3d;

enum class SingularityType { Type1 = 1, Type2 = 2 };

/// \brief One singularity line. Paper naming: positive = 5 partition surfaces (index −1/4),
/// negative = 3 (index +1/4).
struct SingularityLine {
  SingularityType type = SingularityType::Type2;
  int index = 0;                    ///< quarter turns: +1 negative, −1 positive (±2… for stronger ones)
  std::vector<Vec3> polyline;       ///< the line, ≥ 2 points
  MedialSurfaceId surface;          ///< the surface it crosses (Type-2) or lies on (entering Type-1)
  MedialEdgeId edge;                ///< the medial edge carrying it or where it enters (Type-1)
  int triangle = -1;                ///< Type-2: the singular triangle of `surface`
  double extent = 0;                ///< Type-2: radius of the singular region it stands for (0: one triangle)
  bool positive() const { return index < 0; }
};

struct SingularityParams {
  /// Trace step along the cross field, relative to the medial spacing.
  double trace_step = 0.5;
  /// Stop a trace after this length, relative to the bounding-box diagonal.
  double max_trace_length = 2.0;
  /// A singular point closer than this (× the medial spacing) to a medial edge lies on its
  /// surface's border, within the first ring of its triangles: dropped
  /// (`Singularities::border_points`).
  double border_distance = 0.5;
};

struct Singularities {
  std::vector<SingularityLine> lines;
  int positive = 0, negative = 0, type1 = 0, type2 = 0;  ///< counts over `lines`
  /// Singular triangles not turned into lines (on surfaces not between two faces, or that kept
  /// their Voronoi-facet mesh): surface, triangle.
  std::vector<std::pair<MedialSurfaceId, int>> unused_points;
  /// Singular triangles in regions of several (closer than the spacing), each region made one
  /// singularity of its net index, or none if it cancels.
  int merged_triangles = 0;
  /// Singular regions dropped as a surface's corner: one of their triangles has a corner at a
  /// medial vertex of the surface, where the frame is that of a (nearly) singular cross-section.
  int corner_points = 0;
  /// Singular regions dropped as on a surface's border: their point is closer than
  /// SingularityParams::border_distance to a medial edge. The field there is
  /// that of the border's frames, as at a corner; a singularity the solid needs there is a
  /// Type-1 line of that edge, found from its touching vectors.
  int border_points = 0;
};

/// \brief How the frames of one medial point turn about a line of direction `tangent` (paper
/// Fig. 8): each touch gets its eq. (1) frame (its touching vector fitted against the others);
/// going around the line in the order of the touching vectors, neighbouring frames differ by
/// the smallest rotation (up to the cube symmetries), and the components of these rotations
/// about the line add up to the index in quarter turns (three faces at 120°: +1; five at 72°:
/// −1; a box's seams and corners: 0). `gaps` receives each step (touch a → touch b, its turn).
struct Gap {
  int a = -1, b = -1;  ///< indices into MedialPoint::touches, b following a counterclockwise
  double turn = 0;     ///< smallest frame rotation from a to b, its component about the tangent
};
int frame_turning_index(const medial::MedialPoint& p, const std::vector<std::vector<Vec3>>& directions,
                        const Vec3& tangent, std::vector<Gap>* gaps = nullptr);

/// \brief Both kinds of singularity lines.
Singularities find_singularities(const medial::MedialObject& mo, const crossfield::CrossField& field,
                                 const geometry::BoundaryModel& model, const geometry::ExactGeometry& exact,
                                 const SingularityParams& params = {});

}  // namespace mhx::network

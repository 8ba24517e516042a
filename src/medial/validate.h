// Checks of a medial object against the exact CAD geometry (OpenCASCADE's BRepExtrema):
// radius = distance to the boundary, touching vectors of length radius ending on their entity.
#pragma once
#include "geometry/geometry.h"
#include "medial/medial_object.h"

namespace mhx::medial {

struct MedialCheck {
  double max_radius_error = 0;   ///< max |dist(p, boundary) - r| / diagonal
  double max_touch_length_error = 0;  ///< max | |t| - r | / diagonal
  double max_touch_entity_error = 0;  ///< max dist(p + t, entity) / diagonal (only if asked)
  int checked = 0;               ///< number of points checked
  int worst_point = -1;          ///< index of the point with the largest radius error
};

/// \brief Measures every medial point (or every `stride`-th when stride > 1). With `brep_extrema`
/// the distances come from BRepExtrema_DistShapeShape (slow); otherwise from exact projections
/// onto every face, edge and vertex (ExactGeometry::distance_to_boundary_fast).
MedialCheck check_medial(const MedialObject& mo, const geometry::ExactGeometry& exact, double diagonal,
                         int stride = 1, bool check_entities = false, bool brep_extrema = false);

}  // namespace mhx::medial

// Stage 7 where stages 3–6 cannot go: an O-grid around each cylinder whose axis the medial
// object degenerates to (balls touching the cylinder along a whole circle). The direction
// fields need touching vectors that fix a frame; a circle of them fixes only the axis. The
// O-grid is the block structure those fields would give a cylinder: an inner column of four
// planes around the axis, four half-planes from its corners out through the ring, and the
// cylinder extended through the rest of the solid. OpenCASCADE stays in the .cpp.
#pragma once
#include <vector>

#include "core/ids.h"
#include "geometry/boundary_model.h"
#include "geometry/geometry.h"
#include "geometry/ruled_faces.h"

namespace mhx::decompose {

struct AxisCutParams {
  /// Half-width of the inner column, relative to the cylinder's radius. Its corners are then
  /// at √2 × this; 0.5 gives ring blocks with 135° and 90° corners.
  double inner = 0.5;
  /// A vertex of a face's outer wire is a corner where it turns by more than this, degrees.
  double corner_angle_deg = 40;
};

/// \brief Cut faces for an O-grid around every cylindrical face in `faces` (the faces at which
/// the medial object is degenerate; coaxial cylinders share one O-grid, sized by the smallest):
/// - four planar faces parallel to the axis making the inner column, as long as the solid;
/// - four half-planes from the column's corners outwards, towards the corners of the planar
///   face that the cylinder stands on (the face around its rim) when that face has four, else
///   at right angles from the cylinder's own x direction;
/// - the cylinder itself, extended along the axis where the solid is not bounded by it.
/// With the planes at the solid's concave edges these split a boss on a box, or a plain
/// cylinder, into mappable blocks. Throws StageError("medial", …) naming a face that is not a
/// cylinder around material (those degenerate medial objects are not handled).
geometry::FaceSet axis_ogrid_cuts(const geometry::Solid& solid, const geometry::BoundaryModel& boundary,
                                  const std::vector<FaceId>& faces, const AxisCutParams& params = {});

}  // namespace mhx::decompose

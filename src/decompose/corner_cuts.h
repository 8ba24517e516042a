// Stage 7 where neither the medial route nor the sweep route gives blocks, on a convex
// polyhedron whose every corner joins three faces (a tetrahedron, a dodecahedron): one hex
// block per corner, the classic split of such a solid about its centre. Its singular lines run
// from the centre to the faces' centres (on a regular solid, along the touching vectors of its
// medial vertex), and no cross field on a medial surface or frame on a medial edge sees them:
// the medial route finds no singularity on these solids. Uses the boundary model only; the
// faces are ruled strips.
#pragma once
#include <optional>
#include <string>

#include "geometry/boundary_model.h"
#include "geometry/ruled_faces.h"

namespace mhx::decompose {

struct CornerCutParams {
  /// Edges are straight and faces flat to this, relative to the diagonal.
  double straight = 1e-6;
  /// Cut faces flat to this (relative to the diagonal) are made planar (tight: a planar face
  /// moves the centroid it shares with the others by up to this).
  double planar = 1e-6;
};

/// \brief The cut faces of the corner split, or nullopt (with the reason in `why_not`) when
/// `boundary` is not a convex polyhedron with three faces at every corner. For each edge e
/// between faces F and G, the quadrilateral (middle of e, centroid of F, centroid of the
/// solid, centroid of G); together they split the solid into one block per corner, with that
/// corner, the middles of its three edges, the centroids of its three faces and the solid's
/// centroid as the block's eight corners.
std::optional<geometry::FaceSet> corner_cuts(const geometry::BoundaryModel& boundary, std::string& why_not,
                                             const CornerCutParams& params = {});

}  // namespace mhx::decompose

// Stage 2: the medial object of a solid from a labelled Voronoi diagram of boundary samples,
// refined against the exact CAD geometry (docs/method.md, stage 2; Sheehy et al. 1996 lineage).
#pragma once
#include "core/context.h"
#include "geometry/boundary_model.h"
#include "geometry/geometry.h"
#include "medial/medial_object.h"

namespace mhx::medial {

struct MedialParams {
  /// Boundary sample spacing, relative to the bounding-box diagonal.
  double spacing = 0.02;
  /// Spacing is also capped at this fraction of the thinnest wall found by a first pass.
  double thickness_fraction = 0.15;
  /// Lower bound of the spacing, relative to the diagonal (bounds the sample count).
  double min_spacing = 2e-3;
  /// Seed of the deterministic sampler.
  unsigned seed = 1;
  /// Touching tolerance: generators within this distance (relative to the diagonal) of the
  /// ball count as touched.
  double contact_tolerance = 1e-7;
  /// Sheets with fewer triangles than this are dropped as noise.
  int min_surface_triangles = 3;
  /// Re-mesh sheets that touch a planar face as clean constrained-Delaunay meshes.
  bool remesh = true;
  /// Worker threads for the exact refinement and the footprint maps. Each worker always takes
  /// the same share of the work, so a run is repeatable for a given count; OpenCASCADE's
  /// projectors start from their previous answer, so the last digits can differ between counts.
  int threads = 2;
};

/// \brief Computes the medial object. Throws StageError("medial", ...) on failure.
/// \brief The version of CGAL medialhex was built with.
std::string cgal_version();

MedialObject compute_medial_object(const geometry::BoundaryModel& model, const geometry::ExactGeometry& exact,
                                   const MedialParams& params, const Context& ctx = {});

}  // namespace mhx::medial

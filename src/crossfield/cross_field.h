// Stage 4: a smooth 4-symmetric direction field (cross field) on every medial surface, with
// the frames of its border points as boundary values (paper §5), and its singular triangles.
// Crosses are u = exp(4iθ) in a per-vertex tangent basis, neighbours compared through the
// parallel transport between their tangent planes; the smoothest field solves a sparse
// (complex, Hermitian) Laplace system with the border values fixed.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/context.h"
#include "frames/medial_frames.h"
#include "medial/medial_object.h"

namespace mhx::crossfield {

using Vec3 = Eigen::Vector3d;

struct CrossFieldParams {
  /// Relative weight of a tiny diagonal term keeping the system definite where a free region
  /// touches no fixed vertex.
  double regularisation = 1e-9;
  /// Diffusion and renormalisation steps after the harmonic solve (0: the harmonic field
  /// alone), at the diffusion time `diffusion_area` × the surface's area (at least
  /// (2 mean edges)²).
  int diffusion_steps = 2;
  double diffusion_area = 0.005;
  /// Worker threads (surfaces are independent; the result does not depend on this).
  int threads = 2;
};

/// \brief The cross field of one medial surface. Local vertex i is MedialSurface::points[i].
struct SurfaceCrossField {
  std::vector<Vec3> normal;        ///< #V unit surface normal (consistent with the triangles)
  std::vector<Vec3> e1;            ///< #V unit tangent: the basis direction of angle 0
  std::vector<double> theta;       ///< #V cross angle from e1 towards normal × e1 (mod π/2)
  std::vector<char> fixed;         ///< #V 1 where the value came from a determined frame (border)
  std::vector<int> index;          ///< #T singularity index in quarter turns (+1 = +1/4, 3 separatrices)
  int euler = 0;                   ///< V − E + F of the mesh
  int loops = 0;                   ///< number of border loops
  /// Σ over border loops of (turning of the border tangent − turning of the cross)/2π.
  double boundary_term = 0;
  /// |Σ indices − (euler − boundary_term)|, in units of index (0 when Poincaré–Hopf holds).
  double index_defect = 0;
  std::string failure;             ///< why the field could not be computed (empty: fine)

  /// The two tangent directions of the cross at vertex i (the other two are their negatives).
  std::array<Vec3, 2> cross(int i) const;
};

struct CrossField {
  std::vector<SurfaceCrossField> surfaces;     ///< one per MedialObject::surfaces
  double max_index_defect = 0;                 ///< over all computed surfaces
};

/// \brief The cross field of one surface with the given boundary frames.
SurfaceCrossField compute_surface_cross_field(const medial::MedialObject& mo, MedialSurfaceId s,
                                              const frames::FrameSet& frames, const CrossFieldParams& params = {});

/// \brief Cross fields on every medial surface.
CrossField compute_cross_fields(const medial::MedialObject& mo, const frames::FrameSet& frames,
                                const CrossFieldParams& params = {}, const Context& ctx = {});

}  // namespace mhx::crossfield

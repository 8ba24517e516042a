// Stage 7b data model: an all-hexahedral mesh and its quality figures.
#pragma once
#include <array>
#include <functional>
#include <vector>

#include "core/ids.h"
#include "geometry/boundary_model.h"

namespace mhx::hexmesh {

using geometry::Vec3;

/// \brief An all-hex mesh. Node order of a hex (as in Gmsh and VTK): 0,1,2,3 around the bottom
/// face, 4,5,6,7 around the top face with node 4 above node 0; a positive hex has
/// (n1−n0, n3−n0, n4−n0) right-handed.
struct HexMesh {
  std::vector<Vec3> nodes;                ///< #nodes positions, model units
  std::vector<std::array<int, 8>> hexes;  ///< #hexes node indices
  std::vector<BlockId> block;             ///< #hexes block each hex belongs to
};

/// \brief The scaled Jacobian of a trilinear hex with corners `x` (node order of HexMesh): the
/// minimum over the 8 corners and the centre of the determinant of the three unit edge (or, at
/// the centre, principal axis) vectors. 1 for a cube, ≤ 0 for an inverted or degenerate hex.
double scaled_jacobian(const std::array<Vec3, 8>& x);

/// \brief The volume of a trilinear hex (2×2×2 Gauss quadrature of its Jacobian, exact for it).
double hex_volume(const std::array<Vec3, 8>& x);

/// \brief Quality figures of a hex mesh.
struct MeshQuality {
  double min_scaled_jacobian = 0;
  double avg_scaled_jacobian = 0;
  int inverted = 0;               ///< hexes with scaled Jacobian ≤ 0
  double volume = 0;              ///< Σ hex volumes, model units³
  int boundary_quads = 0;         ///< quads used by one hex that lie on the boundary
  double boundary_area = 0;       ///< their area (each quad as two triangles), model units²
  int nonconformal_faces = 0;     ///< quads used by more than two hexes, or by one hex off the boundary
  double max_boundary_distance = 0;  ///< largest distance of a boundary-quad node to the solid's boundary
};

/// \brief Quality of `mesh`. `distance_to_boundary` gives the distance of a point to the solid's
/// boundary; a quad used by one hex is on the boundary if its centre is within `boundary_tol`.
MeshQuality assess_quality(const HexMesh& mesh, const std::function<double(const Vec3&)>& distance_to_boundary,
                           double boundary_tol);

}  // namespace mhx::hexmesh

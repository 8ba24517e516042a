// Stage 7b: conformal hex meshing of the mappable blocks, by the structured block mesher
// (default; logical cubes whose sides are patchworks of faces) or by Gmsh's transfinite meshes
// (blocks of exactly six four-curve faces), after an interval assignment that makes opposite
// edges of every side agree. Gmsh's state is global: one mesher at a time in a process.
#pragma once
#include <string>

#include "core/context.h"
#include "decompose/decompose.h"
#include "hexmesh/hex_mesh.h"
#include "hexmesh/smooth.h"

namespace mhx::hexmesh {

enum class Mesher : std::uint8_t {
  Structured = 0,  ///< medialhex's own transfinite interpolation on logical cubes
  Gmsh = 1,        ///< Gmsh transfinite curves/surfaces/volumes (six-face blocks only)
};

struct HexMeshParams {
  Mesher mesher = Mesher::Structured;
  /// Target element size in the units of the solid meshed; 0 = the diagonal / 25. (The
  /// pipeline's Options give it in model units; stage 7 scales it to the normalised solid.)
  double size = 0;
  /// Element edges along a curved boundary turn by at most this, degrees: a hex's faces are
  /// chords of the curve, cutting off θ²/6 of a cylinder's volume (θ in radians), so 7.5°
  /// keeps that to 0.29 % (10° would be 0.51 %, over the 0.5 % a mesh may lose).
  double max_turn_deg = 7.5;
  /// Meshing stops (InputError) before it starts when the mesh would have more hexes.
  double max_hexes = 5e6;
  /// The model length of one unit of the solid meshed, for the sizes that messages name.
  double unit = 1;
};

/// \brief Throws InputError when a mesh of about `estimate` hexes at size `h` has more than
/// `max_hexes`, naming the estimate and the size at which it would fit, in model units (a
/// length of the solid meshed is `unit` of them).
void check_mesh_size(double estimate, double h, double max_hexes, double unit = 1);

/// \brief The meshed blocks.
struct BlockMesh {
  HexMesh mesh;
  double size = 0;           ///< element size used, model units
  int curve_classes = 0;     ///< classes of curves that must have the same number of intervals
  int curves = 0;            ///< curves of the block faces
  SmoothStats smoothing;     ///< what smoothing did (the structured mesher's)
};

/// \brief Meshes every block of `blocks` (all must be mappable) as one conformal hex mesh.
/// Throws StageError("hexmesh", …) naming the block that cannot be meshed.
BlockMesh mesh_blocks(const decompose::Decomposition& blocks, double diagonal, const HexMeshParams& params,
                      const Context& ctx = {});

}  // namespace mhx::hexmesh

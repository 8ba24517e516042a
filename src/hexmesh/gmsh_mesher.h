// Stage 7b: conformal hex meshing of the mappable blocks, by the structured block mesher
// (default; logical cubes whose sides are patchworks of faces) or by Gmsh's transfinite meshes
// (blocks of exactly six four-curve faces), after an interval assignment that makes opposite
// edges of every side agree; the .msh file is written by Gmsh. Gmsh's state is global: one
// mesher at a time in a process.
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
  /// Target element size, model units; 0 = the diagonal / 25.
  double size = 0;
  /// Version of the .msh file returned: 4.1 or 2.2.
  double msh_version = 4.1;
  /// Element edges along a curved boundary turn by at most this, degrees: a hex's faces are
  /// chords of the curve, cutting off θ²/6 of a cylinder's volume (θ in radians), so 7.5°
  /// keeps that to 0.29 % (10° would be 0.51 %, over the 0.5 % a mesh may lose).
  double max_turn_deg = 7.5;
};

/// \brief The meshed blocks.
struct BlockMesh {
  HexMesh mesh;
  std::string msh;           ///< the mesh as a Gmsh .msh file (physical volume k+1 = block k)
  double size = 0;           ///< element size used, model units
  int curve_classes = 0;     ///< classes of curves that must have the same number of intervals
  int curves = 0;            ///< curves of the block faces
  SmoothStats smoothing;     ///< what smoothing did (the structured mesher's)
};

/// \brief The mesh as a Gmsh .msh file of `version` (4.1 or 2.2): one discrete volume and
/// physical group per block (physical k+1 = block k).
std::string write_msh(const HexMesh& mesh, double version);

/// \brief Meshes every block of `blocks` (all must be mappable) as one conformal hex mesh.
/// Throws StageError("hexmesh", …) naming the block that cannot be meshed.
BlockMesh mesh_blocks(const decompose::Decomposition& blocks, double diagonal, const HexMeshParams& params,
                      const Context& ctx = {});

}  // namespace mhx::hexmesh

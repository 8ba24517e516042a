// Stage 7b, the default mesher: structured hex meshes of logical cubes (chains divided by arc
// length, sides as projected Coons patches, insides by transfinite interpolation) and of
// straight swept blocks, conformal because chains and sides are meshed once for the blocks on
// both sides.
#pragma once
#include "core/context.h"
#include "decompose/decompose.h"
#include "hexmesh/gmsh_mesher.h"

namespace mhx::hexmesh {

/// \brief Meshes every block with target size `h`: mappable ones as logical cubes, swept ones
/// that are straight extrusions as prisms over a quad mesh of their source (none may be
/// `Other`). Throws StageError("hexmesh", …) naming the block that cannot be meshed, and
/// InputError when the intervals would give more than `max_hexes` hexes (check_mesh_size).
BlockMesh mesh_blocks_structured(const decompose::Decomposition& blocks, double h, double max_turn,
                                 const Context& ctx = {}, double max_hexes = HexMeshParams{}.max_hexes,
                                 double unit = 1);

}  // namespace mhx::hexmesh

// Stage 7b, the default mesher: structured hex meshes of logical cubes (chains divided by arc
// length, sides as projected Coons patches, insides by transfinite interpolation), conformal
// because chains and sides are meshed once for the blocks on both sides.
#pragma once
#include "core/context.h"
#include "decompose/decompose.h"
#include "hexmesh/gmsh_mesher.h"

namespace mhx::hexmesh {

/// \brief Meshes every block (all must be mappable) with target size `h`. `msh` is left empty.
/// Throws StageError("hexmesh", …) naming the block that cannot be meshed.
BlockMesh mesh_blocks_structured(const decompose::Decomposition& blocks, double h, double max_turn,
                                 const Context& ctx = {});

}  // namespace mhx::hexmesh

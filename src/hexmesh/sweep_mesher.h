// Stage 7, the sweep route: a solid whose faces are all parallel or perpendicular to one
// direction (a 2.5D part: an extrusion with steps, pockets, notches, bosses) is a stack of
// prisms. Its caps, moved onto one plane, cut each other into 2D cells; each cell between two
// consecutive cap levels, where inside the solid, is a swept block. One quad mesh of all the
// cells (Gmsh, full-quad recombination), extruded level by level, is a conformal hex mesh.
// The pipeline takes this route when the medial route's decomposition fails.
#pragma once
#include <optional>
#include <string>

#include "core/context.h"
#include "decompose/decompose.h"
#include "geometry/boundary_model.h"
#include "geometry/geometry.h"
#include "hexmesh/gmsh_mesher.h"

namespace mhx::hexmesh {

/// \brief The blocks and hex mesh of the sweep route.
struct SweptSolid {
  decompose::Decomposition blocks;  ///< one swept (or mappable) block per cell and level interval
  BlockMesh mesh;
  Vec3 axis = Vec3::Zero();  ///< the sweep direction (unit)
  int levels = 0;            ///< distinct cap levels along it
  int cells = 0;             ///< 2D cells of the caps' arrangement
};

/// \brief The sweep route on `solid`, or nothing when the solid is not a 2.5D part (`why_not`
/// says which face is in the way). Throws StageError("hexmesh", …) when it is one but Gmsh
/// gives no all-quad mesh of its cells.
std::optional<SweptSolid> sweep_mesh(const geometry::Solid& solid, const geometry::BoundaryModel& boundary,
                                     const HexMeshParams& params, std::string& why_not, const Context& ctx = {});

}  // namespace mhx::hexmesh

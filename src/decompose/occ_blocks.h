// Internal: what BlockShapes holds. Includes OpenCASCADE; only decompose/ and hexmesh/ .cpp
// files may include this.
#pragma once
#include <TopoDS_Solid.hxx>
#include <vector>

#include "decompose/decompose.h"

namespace mhx::decompose {

struct BlockShapesImpl {
  std::vector<TopoDS_Solid> solids;  ///< one per block, in block order; neighbours share faces
};

}  // namespace mhx::decompose

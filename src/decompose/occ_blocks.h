// Internal: what BlockShapes holds. Includes OpenCASCADE; only decompose/ and hexmesh/ .cpp
// files may include this.
#pragma once
#include <TopTools_DataMapOfShapeInteger.hxx>
#include <TopoDS_Solid.hxx>
#include <vector>

#include "decompose/decompose.h"

namespace mhx::decompose {

struct BlockShapesImpl {
  std::vector<TopoDS_Solid> solids;  ///< one per block, in block order; neighbours share faces
  /// Where each face came from: the key of its partition surface or cut plane (≥ 0); faces of
  /// the solid's own boundary are not in it.
  TopTools_DataMapOfShapeInteger origin;
};

}  // namespace mhx::decompose

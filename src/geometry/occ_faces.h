// Internal: what a FaceSet holds. Includes OpenCASCADE; only the .cpp files of the
// OpenCASCADE stages (geometry, decompose) may include this.
#pragma once
#include <TopoDS_Face.hxx>
#include <vector>

#include "geometry/ruled_faces.h"

namespace mhx::geometry {

struct FaceSetImpl {
  std::vector<TopoDS_Face> faces;
  std::vector<int> ids;     ///< faces[i] came from the strip of caller id ids[i]
  std::vector<int> strips;  ///< and it was the input strip (or cut) of index strips[i]
};

}  // namespace mhx::geometry

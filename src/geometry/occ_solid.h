// Internal: what a Solid holds. Includes OpenCASCADE; only the .cpp files of the
// OpenCASCADE stages (geometry, decompose, hexmesh) may include this.
#pragma once
#include <TopoDS_Shape.hxx>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "geometry/geometry.h"

namespace mhx::geometry {

struct SolidImpl {
  TopoDS_Shape shape;  ///< a TopoDS_Solid
  /// Faces the CAD file names (STEP), with their names; a face the loader's repair rebuilt
  /// keeps none.
  std::vector<std::pair<TopoDS_Shape, std::string>> face_names;
};

/// `shape`, stored as normalised by `n`, in the model's own coordinates (a copy; `shape` itself
/// when `n` is the identity).
TopoDS_Shape in_model_units(const TopoDS_Shape& shape, const Normalisation& n);

/// Builds built-in model `name` with `values` overriding defaults. Throws InputError.
TopoDS_Shape make_builtin(const std::string& name, const std::map<std::string, double>& values);

}  // namespace mhx::geometry

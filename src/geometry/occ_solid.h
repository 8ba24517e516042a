// Internal: what a Solid holds. Includes OpenCASCADE; only the .cpp files of the
// OpenCASCADE stages (geometry, decompose, hexmesh) may include this.
#pragma once
#include <TopoDS_Shape.hxx>
#include <map>
#include <string>

#include "geometry/geometry.h"

namespace mhx::geometry {

struct SolidImpl {
  TopoDS_Shape shape;  ///< a TopoDS_Solid
};

/// Builds built-in model `name` with `values` overriding defaults. Throws InputError.
TopoDS_Shape make_builtin(const std::string& name, const std::map<std::string, double>& values);

}  // namespace mhx::geometry

// Internal: planes, cylinders, cones, spheres and tori stored as B-spline or Bezier faces (as
// BRepBuilderAPI_NurbsConvert and some exporters write them) put back on their elementary surface.
// Includes OpenCASCADE; only the .cpp files of the OpenCASCADE stages (geometry, decompose,
// hexmesh) may include this.
#pragma once
#include <TopoDS_Shape.hxx>

#include "geometry/geometry.h"

namespace mhx::geometry {

/// \brief `solid` with every B-spline or Bezier face (also under a rectangular trim) that lies
/// within `tolerance` of a plane, cylinder, cone, sphere or torus put on that surface, its
/// pcurves recomputed; edges, vertices, 3D curves and face orientations stay as they were.
///
/// `tolerance` is a length (the caller passes a fraction of the model's size): the largest
/// distance allowed from the old surface, over a grid of the face's parameter box finer than its
/// knot spans, and from the face's edges, to the new surface. An edge's tolerance grows to twice
/// its new pcurves' distance from its 3D curve where that is larger, and by at most `tolerance`.
/// A face that fits no kind, or whose pcurves cannot be carried over, keeps its surface, as does
/// one that comes out invalid (BRepCheck_Analyzer). When the rebuilt solid is invalid, has other
/// numbers of faces, edges or vertices, or changes volume or area by more than moving its faces
/// by `tolerance` can explain (plus 1e-6 relative), `solid` itself is returned. `counts` gets the
/// faces replaced, per kind.
TopoDS_Shape recognise_canonical_faces(const TopoDS_Shape& solid, double tolerance, Recognised& counts);

}  // namespace mhx::geometry

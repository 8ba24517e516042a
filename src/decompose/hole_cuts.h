// Internal: O-grid cut faces around the through holes of regions that are not blocks.
// Includes OpenCASCADE; only decompose/ .cpp files may include this.
#pragma once
#include <TopTools_DataMapOfShapeInteger.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Solid.hxx>
#include <vector>

namespace mhx::decompose {

/// Half-plane cut faces for an O-grid around each through hole of a region that is not a
/// block: for a planar face with an inner wire that a cylinder (axis along the face's normal)
/// bounds, one face from the axis to each corner of the face's outer wire.
std::vector<TopoDS_Face> hole_cuts(const std::vector<TopoDS_Solid>& regions,
                                   const TopTools_DataMapOfShapeInteger& origin, double corner_angle);

}  // namespace mhx::decompose

// Internal: what BlockShapes holds. Includes OpenCASCADE; only decompose/ and hexmesh/ .cpp
// files may include this.
#pragma once
#include <TopTools_DataMapOfShapeInteger.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>
#include <TopoDS_Wire.hxx>
#include <gp_Vec.hxx>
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

/// Whether the edge bounds its face (not an internal edge left by a cut ending in the face),
/// or the face its solid.
bool bounds(const TopoDS_Shape& edge);

/// Unit tangent of `edge` as it runs in its orientation, at its start (at_end = false) or end.
gp_Vec oriented_tangent(const TopoDS_Edge& edge, bool at_end);

/// The bounding edges of `wire` in order around `face`, without degenerate ones. The wire
/// explorer may skip edges of a wire that also holds INTERNAL ones, so those go first.
std::vector<TopoDS_Edge> ordered_edges(const TopoDS_Wire& wire, const TopoDS_Face& face);

/// Blocks from regions already cut (each one block, in this order): their volumes, kinds and
/// triangulations, as decompose_solid gives them, and their volumes' error against
/// `solid_volume`. No faces come from cuts (`origin` is empty).
Decomposition make_decomposition(const std::vector<TopoDS_Solid>& regions, double diagonal, double solid_volume,
                                 const DecomposeParams& params);

}  // namespace mhx::decompose

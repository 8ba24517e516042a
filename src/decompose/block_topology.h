// Internal: the logical cube of a region. Faces of a region that meet smoothly form one logical
// face (a partition surface is a patchwork of ruled strips; a side of the solid may be split);
// a region is a mapped block when its logical faces, their common chains of edges and the
// vertices where three of them meet form a cube. Includes OpenCASCADE: decompose/ and hexmesh/
// .cpp files only.
#pragma once
#include <TopTools_DataMapOfShapeInteger.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Solid.hxx>
#include <TopoDS_Vertex.hxx>
#include <gp_Pnt.hxx>
#include <gp_Vec.hxx>
#include <array>
#include <string>
#include <vector>

namespace mhx::decompose {

/// Corners of the cube in HexMesh node order: 0–3 the bottom face, 4–7 the top face.
/// Edges of the cube as corner pairs; edges 0, 2, 4, 6 run along the first axis (0→1),
/// 1, 3, 5, 7 along the second (0→3), 8–11 along the third (0→4).
inline constexpr int kCubeEdges[12][2] = {{0, 1}, {3, 2}, {4, 5}, {7, 6}, {0, 3}, {1, 2},
                                          {4, 7}, {5, 6}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};

/// \brief A chain of edges from vertex `a` to vertex `b`, in order.
struct Chain {
  TopoDS_Vertex a, b;
  std::vector<TopoDS_Edge> edges;
};

/// \brief A region as a logical cube, or why it is not one.
struct CubeTopology {
  bool ok = false;
  std::string why;                        ///< when not ok
  int logical_faces = 0;                  ///< smooth patches of faces
  std::array<TopoDS_Vertex, 8> corners;   ///< in HexMesh node order, right-handed
  std::array<Chain, 12> edges;            ///< edges[k] runs from corners[kCubeEdges[k][0]] to [1]
  /// The OpenCASCADE faces of each side, sides in the order: corners {0,3,7,4}, {1,2,6,5},
  /// {0,1,5,4}, {3,2,6,7}, {0,1,2,3}, {4,5,6,7}.
  std::array<std::vector<TopoDS_Face>, 6> sides;
};

inline constexpr int kCubeSides[6][4] = {{0, 3, 7, 4}, {1, 2, 6, 5}, {0, 1, 5, 4},
                                         {3, 2, 6, 7}, {0, 1, 2, 3}, {4, 5, 6, 7}};

/// \brief Outward unit normal of `face` (oriented as in its solid) at the point of it nearest
/// `p`; zero where the surface has none.
gp_Vec outward_normal(const TopoDS_Face& face, const gp_Pnt& p);

/// \brief The logical cube of `solid`. `origin` tells where each face came from: faces cut from
/// one partition surface (the same key ≥ 0) are one logical face where they meet; faces of the
/// solid's own boundary (key −1, or not in the map) are one logical face where they meet at
/// less than `smooth_angle` (radians) between their normals; faces of different origins (two
/// cuts, or a cut and the boundary) where they meet at less than half of it. A face narrower
/// than `sliver_width` (area / longest edge) joins the neighbour across its long side that it
/// meets most smoothly (0: none is a sliver).
CubeTopology cube_topology(const TopoDS_Solid& solid, double smooth_angle, double sliver_width,
                           const TopTools_DataMapOfShapeInteger& origin);

/// \brief Where two blocks' cubes do not match: a side of one cube whose faces a neighbouring
/// region shares, but which is not a side of the neighbour's cube with the same four corners
/// (a T-junction, or a sliver between two cuts that one cube takes into a side and the other
/// into an edge). Structured meshes of the two cannot meet node to node there.
struct SideMismatch {
  int count = 0;                 ///< sides without their match
  int block = -1, neighbour = -1;  ///< the first such side: its region and the neighbour, as indices
};

/// \brief The sides of `cubes` (one per region of `solids`, adjacent regions sharing their common
/// faces) that their neighbours' cubes do not have. Regions that are not cubes (`ok` false) are
/// neither checked nor counted as neighbours: they are meshed by other means.
SideMismatch mismatched_sides(const std::vector<TopoDS_Solid>& solids, const std::vector<CubeTopology>& cubes);

}  // namespace mhx::decompose

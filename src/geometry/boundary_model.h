// The boundary model (stage 1 output): faces, edges and vertices of one solid with typed ids,
// adjacency, edge convexity and a fine triangulation. Plain data, no OpenCASCADE types.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "core/ids.h"

namespace mhx::geometry {

using Vec3 = Eigen::Vector3d;
using Box3 = Eigen::AlignedBox3d;

/// \brief Geometric kind of a face's underlying surface.
enum class SurfaceType { Plane, Cylinder, Cone, Sphere, Torus, Other };

/// \brief Convexity of an edge, from the dihedral angle measured inside the solid.
enum class Convexity { Convex, Concave, Smooth };

const char* to_string(SurfaceType t);
const char* to_string(Convexity c);

struct BoundaryFace {
  SurfaceType type = SurfaceType::Other;
  std::string name;             ///< the face's name in the CAD file (STEP), empty when it has none
  double area = 0;              ///< surface area (model units²)
  Box3 bbox;                    ///< axis-aligned bounding box
  std::vector<EdgeId> edges;    ///< bounding edges (each once, seams included)
  std::vector<VertexId> vertices;
  int loops = 1;                ///< number of boundary wires (1 + number of holes)
  Vec3 plane_normal = Vec3::Zero();  ///< outward unit normal (planes only)
  Vec3 plane_point = Vec3::Zero();   ///< a point of the plane (planes only)
};

struct BoundaryEdge {
  std::array<FaceId, 2> faces;        ///< the two faces it joins; faces[1] invalid if it has one face
  std::array<VertexId, 2> vertices;   ///< start and end vertex (equal for closed edges)
  Convexity convexity = Convexity::Smooth;
  double dihedral_deg = 180;          ///< interior dihedral angle (mean over samples), degrees
  double length = 0;
  bool seam = false;                  ///< both sides are the same face (e.g. a cylinder's seam)
  bool degenerate = false;            ///< zero-length edge (e.g. a sphere's pole)
  std::vector<Vec3> polyline;         ///< points along the edge, start to end
};

struct BoundaryVertex {
  Vec3 point = Vec3::Zero();
  std::vector<EdgeId> edges;    ///< incident non-degenerate edges
  std::vector<FaceId> faces;    ///< incident faces
  /// The solid is locally the complement of a convex cone here (every incident sharp edge
  /// is concave), so the vertex generates a medial region of its own.
  bool concave_corner = false;
};

/// \brief Triangulation of the boundary, per face (nodes are not shared between faces).
struct BoundaryMesh {
  std::vector<Vec3> points;                    ///< #P node positions
  std::vector<std::array<int, 3>> triangles;   ///< #T node indices, outward orientation
  std::vector<FaceId> triangle_face;           ///< #T face of each triangle
};

struct BoundaryModel {
  std::string name;                       ///< file name or built-in spec
  std::vector<BoundaryFace> faces;
  std::vector<BoundaryEdge> edges;
  std::vector<BoundaryVertex> vertices;
  BoundaryMesh mesh;
  Box3 bbox;
  double diagonal = 0;                    ///< bounding-box diagonal: the scale of the tolerances
  /// The diagonal of the solid's equivalent box (geometry::equivalent_diagonal): the bounding-box
  /// diagonal for a box, and unchanged when the solid turns; the default hex size is a 25th of it.
  double equivalent_diagonal = 0;
  double volume = 0;                      ///< solid volume (model units³)
  double area = 0;                        ///< boundary area

  const BoundaryFace& face(FaceId f) const { return faces[f.index()]; }
  const BoundaryEdge& edge(EdgeId e) const { return edges[e.index()]; }
  const BoundaryVertex& vertex(VertexId v) const { return vertices[v.index()]; }
  int concave_edge_count() const;
};

}  // namespace mhx::geometry

// Stage 7c data model: the hex mesh's groups for solvers — its outer quads sorted by the CAD
// face they lie on, the mesh edges along each CAD edge, and the hexes by block — so that a
// boundary condition can be set on a CAD face by name in any exported format.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "core/ids.h"
#include "geometry/geometry.h"
#include "hexmesh/hex_mesh.h"

namespace mhx::hexmesh {

/// \brief The quads of `mesh` used by one hex, each counter-clockwise seen from outside the mesh
/// (its normal points out), in the order of the hexes that use them.
std::vector<std::array<int, 4>> outer_quads(const HexMesh& mesh);

/// \brief A named set of outer quads: the CAD faces of one name (a STEP face name, shared by the
/// faces that carry it) or one unnamed face (`face_<id>`).
struct SurfaceGroup {
  std::string name;
  std::vector<FaceId> faces;
  std::vector<std::array<int, 4>> quads;  ///< outward
};

/// \brief The mesh edges along one CAD edge (`edge_<id>`), each from its lower node index.
struct CurveGroup {
  std::string name;
  EdgeId edge;
  std::vector<std::array<int, 2>> lines;
};

struct MeshGroups {
  std::vector<SurfaceGroup> surfaces;  ///< physical surface k+1 is surfaces[k]
  std::vector<CurveGroup> curves;      ///< physical curve k+1 is curves[k]
  int blocks = 0;                      ///< physical volume k+1 is block k; blocks+1 the whole solid
  /// Outer quads whose centre is farther from every face than a quarter of the quad's size
  /// (none in a mesh of the solid).
  int unassigned_quads = 0;
  /// Non-degenerate, non-seam CAD edges along which no mesh edge runs (the mesh cuts across
  /// them: a feature lost).
  std::vector<EdgeId> edges_not_followed;
};

/// \brief The groups of `mesh`, a mesh of the solid of `model`: each outer quad goes to the face
/// nearest its centre; each mesh edge between quads of two faces to the CAD edge they share,
/// and each one between quads of one face whose nodes lie on a seam of it to that seam. Face
/// names come from BoundaryFace::name; the faces of one name form one group.
MeshGroups mesh_groups(const HexMesh& mesh, const geometry::BoundaryModel& model, const geometry::ExactGeometry& exact);

}  // namespace mhx::hexmesh

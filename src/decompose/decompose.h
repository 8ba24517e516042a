// Stage 7a: the block decomposition. The solid is split by the partition surfaces (as
// OpenCASCADE faces) and by the planes of the faces at its concave edges, and each region is
// classified as a mappable block, a swept block or neither. OpenCASCADE stays in the .cpp.
#pragma once
#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/context.h"
#include "core/ids.h"
#include "geometry/boundary_model.h"
#include "geometry/geometry.h"
#include "geometry/ruled_faces.h"

namespace mhx::decompose {

using geometry::Vec3;

/// What a region is, for hex meshing.
enum class BlockKind : std::uint8_t {
  Mappable = 0,  ///< a logical cube: six smooth patches of faces meeting at 12 chains and 8 corners
  Swept = 1,     ///< a source and a target face joined by four-cornered side faces
  Other = 2,     ///< neither: has to be split further
};
const char* to_string(BlockKind kind);

/// \brief One face of a block, as the classification sees it.
struct BlockFace {
  int curves = 0;   ///< edges on its boundary (all wires)
  int corners = 0;  ///< vertices of its outer wire where the boundary turns by more than the corner angle
  int holes = 0;    ///< inner wires
};

/// \brief One region of the decomposition.
struct Block {
  BlockId id;
  BlockKind kind = BlockKind::Other;
  std::vector<BlockFace> faces;
  int concave_edges = 0;  ///< edges where the block's boundary is concave
  int logical_faces = 0;  ///< patches of faces that meet smoothly
  double volume = 0;      ///< model units³ (of its triangulation: to about 1e-3)
  Vec3 centroid = Vec3::Zero();
  std::string why;  ///< for Other: what keeps it from being a block (empty otherwise)
  /// Triangulated boundary of the block, for display (#points, #triangles).
  std::vector<Vec3> points;
  std::vector<std::array<int, 3>> triangles;
};

struct BlockShapesImpl;

/// \brief The blocks as OpenCASCADE solids in one compound, adjacent blocks sharing their common
/// faces. Opaque handle (copies share the shapes).
class BlockShapes {
 public:
  BlockShapes();
  explicit BlockShapes(std::shared_ptr<const BlockShapesImpl> impl);
  const BlockShapesImpl& impl() const { return *impl_; }
  std::size_t size() const;
  /// Writes one solid per block (in block order) as STEP, mapped to model units by `to_model`.
  /// Throws std::runtime_error on failure.
  void write_step(const std::filesystem::path& path, const geometry::Normalisation& to_model = {}) const;

 private:
  std::shared_ptr<const BlockShapesImpl> impl_;
};

struct DecomposeParams {
  /// Fuzzy values of the splitter relative to the diagonal, tried in this order until the
  /// result is accepted (below). The partition faces follow their strips to about 1e-3 of the
  /// diagonal, so the tries are that loose. Tighter ones (1e-5, 0) gave no accepted split on
  /// any model, and where partition surfaces do not close cells they cost up to 48 s each
  /// (docs/decisions.md).
  std::vector<double> fuzzy = {1e-4, 1e-3};
  /// A split is accepted when its regions are valid, no cut face is left inside one, and their
  /// volumes (of their triangulations, at 2e-3 of the diagonal) add up to the solid's within
  /// this fraction. A gap or overlap between cuts shows here; the hex mesh volume is the final
  /// check.
  double volume_tolerance = 1e-2;
  /// A vertex of a face's boundary is a corner where the boundary turns by more than this, degrees.
  double corner_angle_deg = 40;
  /// Faces of a region meeting at less than this between their normals are one logical face
  /// of its block (a partition surface is a patchwork of strips), degrees.
  double smooth_angle_deg = 30;
  /// Faces of a region narrower than this fraction of the diagonal (area / longest edge) are
  /// slivers where cuts meet a little apart: part of the neighbouring logical face. The
  /// partition faces follow their strips to about 1e-3 of the diagonal.
  double sliver_width = 1e-3;
  /// Regions smaller than this fraction of the solid's volume are slivers between cuts that
  /// nearly coincide: dropped.
  double sliver_volume = 1e-6;
  /// Also cut with the planes of the planar faces that meet at the solid's concave edges.
  bool cut_concave = true;
  /// Cut an O-grid around through holes that no partition surface reaches: a ring of planes
  /// parallel to the sides of a polygonal face the hole goes through, with half-planes from
  /// the axis to the ring's corners; else half-planes from the axis to the face's corners.
  bool cut_holes = true;
};

/// \brief The block decomposition of a solid.
struct Decomposition {
  std::vector<Block> blocks;  ///< #regions, in the order of `shapes`
  BlockShapes shapes;
  int tool_faces = 0;       ///< partition faces given to the splitter
  int cut_planes = 0;       ///< planes added at concave edges
  int hole_cuts = 0;        ///< O-grid half-planes added around through holes
  int slivers = 0;          ///< sliver regions dropped
  int internal_faces = 0;   ///< faces left inside a region (a cut that did not go through), removed
  std::vector<int> internal_surfaces;  ///< the partition surfaces (ids) those faces come from
  double fuzzy = 0;         ///< fuzzy value used, model units
  double volume_error = 0;  ///< |Σ block volumes − solid volume| / solid volume
  int invalid_blocks = 0;   ///< blocks BRepCheck_Analyzer rejects
  /// Why the split is not usable (empty when it is): the regions are kept to be looked at.
  std::string problem;
  double smooth_angle = 0;  ///< radians: faces meeting at less are one logical face (as classified)
  double sliver_width = 0;  ///< faces narrower than this are part of a neighbour (as classified)
  int count(BlockKind kind) const;
};

/// \brief Splits `solid` by `cuts` (and, if asked, the planes at its concave edges) and
/// classifies the regions. Throws StageError("decompose", …) when the splitter gives nothing;
/// a split it cannot accept is returned with `problem` set.
Decomposition decompose_solid(const geometry::Solid& solid, const geometry::BoundaryModel& boundary,
                              const geometry::FaceSet& cuts, const DecomposeParams& params, const Context& ctx = {});

}  // namespace mhx::decompose

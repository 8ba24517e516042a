// Stage 7b, after the structured mesher: quality-guarded Laplacian smoothing of a hex mesh. A
// transfinite interpolation spreads the angle of a block's corners over the whole block (a
// triangular prism's three blocks have 60° and 120° corners, and every hex in them leans);
// moving nodes towards the average of their neighbours, only where that raises the scaled
// Jacobian of the hexes around them and lowers none below the worst there was, keeps the
// distortion at the corners.
#pragma once
#include <functional>
#include <optional>
#include <vector>

#include "hexmesh/hex_mesh.h"

namespace mhx::hexmesh {

/// \brief How each node may move.
struct NodeFreedom {
  static constexpr int kFixed = -2;  ///< stays (a CAD vertex, or on two boundary faces)
  static constexpr int kFree = -1;   ///< anywhere (inside the solid)
  /// Per node: kFixed, kFree, or the index ≥ 0 of the boundary surface it must stay on.
  std::vector<int> kind;
  /// Nearest point of boundary surface `surface` to `p` (none: the move is refused).
  std::function<std::optional<Vec3>(int surface, const Vec3& p)> project;
};

struct SmoothParams {
  int passes = 30;  ///< at most this many sweeps over the movable nodes (0: no smoothing); they
                    ///< stop when one raises the mean scaled Jacobian by less than 1e-4
};

struct SmoothStats {
  int moves = 0;          ///< accepted node moves over all passes
  double avg_before = 0;  ///< mean scaled Jacobian before and after
  double avg_after = 0;
  double min_before = 0;  ///< least scaled Jacobian before and after (never lower after)
  double min_after = 0;
};

/// \brief Smooths `mesh` in place. A node moves to the mean of its edge neighbours (projected
/// onto its surface), or halfway or a quarter of the way there, or else a tenth of its mean
/// edge length along an axis: the first of these that raises the sum of the scaled Jacobians
/// of its hexes and keeps their least one at least what it was.
SmoothStats smooth_mesh(HexMesh& mesh, const NodeFreedom& freedom, const SmoothParams& params = {});

}  // namespace mhx::hexmesh

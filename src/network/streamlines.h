// Stage 5, second half: the line network (paper §6, "Streamlines", "Boundary association",
// "Local control", "Line network"). From each Type-2 singular point 3 or 5 streamlines follow
// the cross field of its surface; from each end of a Type-1 line carried by a medial edge,
// 3 or 5 start on the surfaces around that end, one per touching vector of the line (and one
// along the medial edge bounding each sheet that is a partition surface, when the line has
// fewer touching vectors than partition surfaces: SheetPartition). A trace
// reaching a medial edge continues into the other surfaces there that share a boundary
// entity with it (two on a non-degenerate edge), turned so that its partition surface stays
// smooth; it stops on the boundary (ball radius → 0), at a singularity, or where it comes
// within r/3 of another streamline (r the local radius) running its way, which it then joins.
// A streamline met across (at more than 45°) is crossed, so that the blocks on both sides
// of it meet face to face rather than at a T; a Type-1 line entering a surface is met the
// same way. Where a carried line leaves its edge for a surface, streamlines start across the
// edge's other surfaces (the cut where the blocks around the edge change their layout); an
// entering line that ends on a medial edge is carried on across it like a streamline.
#pragma once
#include <Eigen/Core>
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "crossfield/cross_field.h"
#include "geometry/geometry.h"
#include "medial/medial_object.h"
#include "network/singularities.h"

namespace mhx::network {

/// \brief How a streamline ends.
enum class LineEnd : std::uint8_t {
  Open = 0,         ///< nowhere valid (dangling): lost, too long, or a surface without a field
  Boundary = 1,     ///< on the solid's boundary (a border of its surface where the radius vanishes)
  Singularity = 2,  ///< at a singularity line (`end_target` = its index in Singularities::lines)
  Streamline = 3,   ///< joined another streamline (`end_target` = its index)
  MedialEdge = 4,   ///< on a medial edge, continued by its `children` on the other surfaces
};
const char* to_string(LineEnd e);

/// \brief One piece of streamline, on one medial surface.
struct Streamline {
  SingularityId singularity;       ///< the singularity line its root starts from
  PieceId parent;                  ///< the piece it continues across a medial edge (none: a root)
  PieceId root;                    ///< the root piece (starting at the singularity); itself for a root
  PartitionId partition;           ///< the partition surface it supports (one per root)
  MedialSurfaceId surface;         ///< the surface it runs on
  std::vector<Vec3> polyline;      ///< ≥ 1 points on the surface, from its start
  std::vector<double> radius;      ///< ball radius at each point
  std::vector<GeneratorId> associated;  ///< generators its partition surface runs to, sorted (paper's t_v × t ≈ n)
  LineEnd end = LineEnd::Open;
  int end_target = -1;             ///< see LineEnd
  std::vector<PieceId> children;   ///< pieces continuing it (end == MedialEdge)
  /// It went on along the seam it crossed (within 25°): its strips follow the seam, onto the
  /// generators every piece arriving there shared with the sheets along it; it is not closed
  /// onto its sheet's other generator.
  bool along_seam = false;
  /// A root run along this medial edge, from a carried line's end (a medial vertex) to the
  /// boundary: the border there of a sheet partition (LineNetwork::sheet_partitions). None:
  /// traced across its surface.
  MedialEdgeId edge;
  std::string why;                 ///< end == Open: why it could not go on
  double length() const;
};

struct NetworkParams {
  /// Trace step relative to the surface's mean edge length.
  double step = 0.5;
  /// Streamlines closer than this times the local radius are joined (paper: r/3).
  double join_distance = 1.0 / 3.0;
  /// A trace that heads for another singular point ends there once it is within this times
  /// the length it has travelled (and the point is ahead, within 45°): near singular points the
  /// field turns fast and a separatrix traced from one end misses the other by a few degrees.
  double singular_capture = 0.15;
  /// A trace meeting another streamline at more than 45° goes through it (both lines then
  /// share the crossing point) rather than ending there; one that gets lost afterwards ends
  /// at the first line it crossed. Off: every meeting is a join (the paper's network).
  bool cross_streamlines = true;
  /// A trace ends on the boundary where the radius drops below this times the medial spacing.
  double boundary_radius = 0.5;
  /// A border away from every medial edge is the boundary if the radius there is below this
  /// times the spacing (else the trace is lost there).
  double boundary_band = 3.0;
  /// At a seam, a surface's generator counts as one the piece already runs to if their feet
  /// are closer than this times the radius (a concave edge and the face it bounds).
  double same_foot = 0.05;
  /// Give up on a piece after this length, relative to the bounding-box diagonal.
  double max_length = 2.0;
  /// Laplacian smoothing passes on each piece (ends fixed, points kept on the surface).
  int smoothing = 3;
  /// Rounds of closing (with a closer): pieces closed onto their sheet's other generator are
  /// carried on across the seams they reach into the sheets holding it, and those traced.
  int closing_rounds = 2;
};

/// \brief A sheet of a carried Type-1 line's medial edge that is a partition surface itself.
/// A line whose index asks for more partition surfaces than it has touching generators (a
/// positive one, 5, on a seam of three) gets the difference from the sheets of its edge whose
/// two touching vectors lie farthest apart (over 135° the frames flip there, paper §5: such a
/// sheet bisects a corner under 45°, which no block corner fills). The partition surface is
/// the sheet between the line and the convex edge it runs to, from the curve bounding it at
/// one end of the line to the one at the other.
struct SheetPartition {
  MedialSurfaceId surface;
  PartitionId partition;
  /// At the line's first and last point: the piece bounding the sheet there (a root along the
  /// sheet's other medial edge at a medial vertex, Streamline::edge; or one started across the
  /// sheet where the line leaves its edge), or none.
  std::array<PieceId, 2> piece{};
  /// Or the Type-1 line that enters the sheet there, or none.
  std::array<SingularityId, 2> line{};
};

struct LineNetwork {
  std::vector<Streamline> streamlines;
  /// Per singularity line: its root streamlines (3 or 5 per Type-2 point, per Type-1 end).
  std::vector<std::vector<PieceId>> roots;
  /// Per singularity line: how many of its ends were seeded (Type-2: 1, the point itself;
  /// Type-1 carried by a medial edge: the ends at a medial vertex, 0–2).
  std::vector<int> seeded_ends;
  int dangling = 0;       ///< pieces ending Open
  /// Points where a streamline goes through another it met at more than 45°: a point of
  /// both polylines.
  struct Crossing {
    PieceId piece;       ///< the piece that crossed
    PieceId other;       ///< the piece it went through, or none for
    SingularityId line;  ///< the Type-1 line entering the surface it went through
    Vec3 x = Vec3::Zero();
  };
  std::vector<Crossing> crossings;
  int partitions = 0;     ///< number of partition ids handed out
  /// Per singularity line: the sheets of its medial edge that are partition surfaces.
  std::vector<std::vector<SheetPartition>> sheet_partitions;
  /// Type-2 points whose separatrices were not all found as zero crossings of the field
  /// (their streamlines then start at even angles from the one found).
  int fallback_seeds = 0;
  /// Per singularity line: the partition id of each of its touching generators (Type-1 lines
  /// carried by a medial edge: the partition surface from the line towards that generator).
  std::vector<std::vector<std::pair<GeneratorId, PartitionId>>> line_partitions;
  /// Pieces given their sheet's other generator by the closer (see trace_network): (piece,
  /// generator). Their continuations across seams carry that generator on.
  std::vector<std::pair<PieceId, GeneratorId>> closed;
};

/// \brief Given the network traced so far, the pieces whose partition surface would end at
/// their medial line, each with the generator that closes it (partition::closing_generators).
using Closer = std::function<std::vector<std::pair<PieceId, GeneratorId>>(const LineNetwork&)>;

/// \brief Traces the streamlines of every singularity line.
LineNetwork trace_network(const medial::MedialObject& mo, const crossfield::CrossField& field,
                          const Singularities& sing, const geometry::BoundaryModel& model,
                          const geometry::ExactGeometry& exact, const NetworkParams& params = {},
                          const Closer& closer = {});

}  // namespace mhx::network

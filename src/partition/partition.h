// Stage 6 (paper §7): boundary lines and partition surfaces. Every streamline, and every
// Type-1 line carried by a medial edge, is projected onto each boundary entity it is
// associated with (the foot of each of its points there, i.e. along its touching vectors):
// those are the boundary lines. The ruled strip swept by the touching vectors between the
// medial line and its boundary line is a piece of partition surface; the pieces of one root
// streamline (all its continuations) make one partition surface. A sheet that is a partition
// surface itself (network::SheetPartition) is one ruled strip from its border on the medial
// object to the convex edge it runs to.
#pragma once
#include <Eigen/Core>
#include <array>
#include <vector>

#include "geometry/geometry.h"
#include "medial/medial_object.h"
#include "network/singularities.h"
#include "network/streamlines.h"

namespace mhx::partition {

using Vec3 = Eigen::Vector3d;

/// \brief A medial line's projection onto one boundary generator.
struct BoundaryLine {
  PieceId streamline;           ///< the streamline piece projected (none: a singularity line)
  SingularityId singularity;    ///< the singularity line projected, or the one the streamline comes from
  GeneratorId generator;        ///< the boundary generator it lies on
  PartitionId partition;        ///< the partition surface it bounds
  std::vector<Vec3> points;     ///< feet, of the medial line's points that have one
  std::vector<int> index;       ///< per foot: the index of its point in the medial line
};

/// \brief A ruled piece of a partition surface: point i of `line` (a medial line) is joined to
/// point i of `feet` (its boundary line) by a straight segment.
struct Strip {
  std::vector<Vec3> line, feet;
};

/// \brief One partition surface as a triangle mesh (strips, not welded to each other).
struct PartitionSurface {
  PartitionId id;                              ///< partition id (LineNetwork)
  SingularityId singularity;                   ///< the singularity line it emanates from
  std::vector<Vec3> points;                    ///< #P
  std::vector<std::array<int, 3>> triangles;   ///< #T indices into points
  double area = 0;
  std::vector<Strip> strips;                   ///< the ruled pieces it is made of
};

struct Partition {
  std::vector<BoundaryLine> boundary_lines;
  std::vector<PartitionSurface> surfaces;      ///< indexed by partition id (some may be empty)
  /// max over boundary-line points of their distance to the solid's boundary / diagonal
  double max_boundary_gap = 0;
  int missing_feet = 0;                        ///< points of medial lines with no foot on their generator
  /// Points of streamline pieces whose nearest point on a generator of theirs is farther than
  /// twice the ball radius (plus a spacing): not a touching vector's foot (next to the
  /// boundary, the nearest point of a curved face can jump to its far side). Left out of that
  /// boundary line and strip, which would otherwise flap across the solid.
  int off_feet = 0;
  /// Pieces on the medial line of an earlier one (its retraced twin, or a piece joined to the
  /// same one that runs along it all the way, within r/3): (piece, earlier piece). Their strips
  /// onto the earlier one's generators are left out, so a partition surface made of such
  /// pieces alone is empty.
  std::vector<std::pair<PieceId, PieceId>> same_line;
  /// Sheet partitions (network::SheetPartition) built: bounded at both ends of their line by a
  /// curve to the boundary. The rest stay empty.
  int sheet_surfaces = 0;
  /// Strips added to close a partition surface: a piece projected onto one of its sheet's two
  /// generators, whose medial line no other strip went on from, also projected onto the other
  /// (those the network closed itself, LineNetwork::closed, and those closed here).
  int closing_strips = 0;
  /// Pairs of partition surfaces that cross: an edge of one's triangles pierces the inside of
  /// the other's (meeting along shared lines, or touching, does not count).
  std::vector<std::pair<PartitionId, PartitionId>> crossings;
  /// Length of strip borders (medial-line sides and end segments; the boundary lines lie on
  /// the boundary) that end inside the solid: farther than `OpenBorder::tolerance` from the
  /// boundary and from every other strip. Such a partition surface cannot close a cell.
  struct OpenBorder {
    double length = 0;                          ///< model units
    double worst = 0;                           ///< largest such distance, model units
    Vec3 worst_at = Vec3::Zero();               ///< where
    PartitionId worst_surface;                  ///< on which partition surface
    double tolerance = 0;
    /// The open segments themselves (written to open_border.vtu).
    struct Segment {
      Vec3 a, b;
      PartitionId surface;  ///< partition surface id
      bool line = false;   ///< on a strip's medial line (else a strip's end segment)
    };
    std::vector<Segment> segments;
  } open;
};

/// \brief The open border of `surfaces` (see Partition::OpenBorder), with the given tolerance.
Partition::OpenBorder open_border(const std::vector<PartitionSurface>& surfaces, const geometry::ExactGeometry& exact,
                                  double tolerance, double cell);

/// \brief Pairs (id, id) of surfaces whose triangles cross: an edge of one pierces the inside of
/// a triangle of the other (away from its edges). `cell`: grid size for the search.
std::vector<std::pair<PartitionId, PartitionId>> find_crossings(const std::vector<PartitionSurface>& surfaces, double cell);

/// \brief The pieces of the network whose partition surface ends at their medial line (no other
/// strip goes on from over half of it), each with its sheet's other generator, touched all
/// along: projected onto it too, the surface can close a region (Partition::closing_strips).
/// For network::trace_network's closer, which carries such pieces on across seams onto it.
std::vector<std::pair<PieceId, GeneratorId>> closing_generators(const medial::MedialObject& mo,
                                                                const network::Singularities& sing,
                                                                const network::LineNetwork& net,
                                                                const geometry::BoundaryModel& model,
                                                                const geometry::ExactGeometry& exact);

/// \brief Boundary lines and partition surfaces of a line network.
Partition build_partition(const medial::MedialObject& mo, const network::Singularities& sing,
                          const network::LineNetwork& net, const geometry::BoundaryModel& model,
                          const geometry::ExactGeometry& exact);

}  // namespace mhx::partition

// The tracing state of the line network (network/streamlines.h): one Tracer per call of
// trace_network, its members defined by concern: tracer.cpp (state and bookkeeping),
// tracer_seeds.cpp (seeds), tracer_trace.cpp (tracing), tracer_joins.cpp (joins and crossings),
// tracer_seams.cpp (continuation across seams), tracer_ends.cpp (ends on the boundary),
// tracer_smooth.cpp (smoothing). Private to the network module.
#pragma once
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <unordered_map>
#include <vector>

#include "network/lookup.h"
#include "network/streamlines.h"
#include "network/surface_mesh.h"

namespace mhx::network::detail {

constexpr double kPi = 3.14159265358979323846;

/// Adds g to the generator list v (in order); false if it was there already.
inline bool add_generator(std::vector<GeneratorId>& v, int g) {
  const GeneratorId id(g);
  if (std::count(v.begin(), v.end(), id)) return false;
  v.insert(std::upper_bound(v.begin(), v.end(), id), id);
  return true;
}

/// `to` takes `from`'s line in reverse (a piece that retraces another).
inline void take_reversed(Streamline& to, const Streamline& from) {
  to.polyline.assign(from.polyline.rbegin(), from.polyline.rend());
  to.radius.assign(from.radius.rbegin(), from.radius.rend());
}

/// Points of the traced pieces, per surface, in a uniform hash grid (for joins).
class PointGrid {
 public:
  explicit PointGrid(double cell) : cell_(cell) {}
  struct Entry {
    Vec3 x;
    int piece;
    double radius;
    size_t index;  ///< in the piece's polyline
  };
  void add(MedialSurfaceId s, const Vec3& x, int piece, double radius, size_t index) {
    cells_[key(s, cell_of(x))].push_back({x, piece, radius, index});
  }
  /// Nearest entry within `radius` of x on surface s for which `accept` holds.
  template <class Accept>
  const Entry* nearest(MedialSurfaceId s, const Vec3& x, double radius, Accept accept) const {
    const Eigen::Vector3i c = cell_of(x);
    const int reach = std::min(64, static_cast<int>(std::ceil(radius / cell_)));
    const Entry* best = nullptr;
    double best_d = radius;
    for (int i = -reach; i <= reach; ++i)
      for (int j = -reach; j <= reach; ++j)
        for (int k = -reach; k <= reach; ++k) {
          const auto it = cells_.find(key(s, c + Eigen::Vector3i(i, j, k)));
          if (it == cells_.end()) continue;
          for (const Entry& e : it->second) {
            const double d = (e.x - x).norm();
            if (d <= best_d && accept(e)) best_d = d, best = &e;
          }
        }
    return best;
  }

 private:
  Eigen::Vector3i cell_of(const Vec3& x) const {
    return Eigen::Vector3i(static_cast<int>(std::floor(x.x() / cell_)), static_cast<int>(std::floor(x.y() / cell_)),
                           static_cast<int>(std::floor(x.z() / cell_)));
  }
  static std::uint64_t key(MedialSurfaceId s, const Eigen::Vector3i& c) {
    auto h = static_cast<std::uint64_t>(s.value) * 0x9E3779B97F4A7C15ull;
    for (int i = 0; i < 3; ++i)
      h = (h ^ static_cast<std::uint64_t>(static_cast<std::uint32_t>(c[i]))) * 0x100000001B3ull;
    return h;
  }
  double cell_;
  std::unordered_map<std::uint64_t, std::vector<Entry>> cells_;
};

/// A piece waiting to be traced.
struct Seed {
  int piece = -1;
  SurfacePoint start;
  Vec3 direction = Vec3::Zero();
};

class Tracer {
 public:
  Tracer(const medial::MedialObject& mo, const crossfield::CrossField& field, const Singularities& sing,
         const geometry::BoundaryModel& model, const geometry::ExactGeometry& exact, const NetworkParams& params,
         const Closer& closer);

  LineNetwork run();

 private:
  bool has_field(MedialSurfaceId s) const {
    const auto& f = field_.surfaces[s.index()];
    return f.failure.empty() && !f.normal.empty();
  }

  const SurfaceMesh& mesh(MedialSurfaceId s);

  std::array<int, 2> generators(MedialSurfaceId s) const {
    const auto& g = mo_.surfaces[s.index()].generators;
    return {g[0].value, g[1].value};
  }

  /// The touching vector from x to generator g (exact foot; nullopt if it has none).
  std::optional<Vec3> touch_to(int g, const Vec3& x) const;

  /// Generators of surface s other than those in `have`, whose touching vector t at x keeps
  /// the partition surface of normal n smooth (t × d ∥ n).
  void add_smooth_generators(MedialSurfaceId s, const Vec3& x, const Vec3& d, const Vec3& n,
                             std::vector<GeneratorId>& have);

  /// Whether generator e is a concave edge or corner of a face of generator f.
  bool bounds(int e, int f) const;

  /// The faces a concave edge or corner generator bounds.
  std::vector<int> faces_bounded_by(const medial::Generator& gen) const;

  /// The generators of s2 that the piece's associated generators `assoc` hand on at the seam
  /// point x (x2: its nearest point on s2, where the seam is one the medial stage kept no edge
  /// for and the two meshes stop short of it): the same ones, or one touched at the same foot.
  /// At the end of a concave edge's sheet, the ball touches the edge and the face it bounds at
  /// one point: the partition surface goes on from the edge's strip to the face's. Two faces
  /// touched at one point meet there tangentially (a sphere on a cylinder): it goes on from
  /// one's strip to the other's.
  std::vector<int> shared_generators(MedialSurfaceId s2, const std::vector<int>& assoc, const Vec3& x, const Vec3& x2,
                                     double r) const;

  int new_piece(int singularity, int parent, MedialSurfaceId s);

  void push_point(int piece, const SurfacePoint& p);

  /// Type-2: the separatrix directions around the singular triangle (where the cross has a
  /// branch pointing straight away from the singular point), 4 − index of them.
  void seed_type2(int l);

  /// The last Type-1 line with an end at x (within 1e-6 spacings): one entering a surface, or
  /// (entering false) one carried by a medial edge.
  const SingularityLine* type1_ending_at(const Vec3& x, bool entering) const;

  /// Type-1 entering a surface: it is projected onto both of the surface's generators (paper
  /// §6: the boundary entities of the medial surface it lies on), one partition surface each.
  /// Where the carried line it comes from stops, those strips go on from that line's own.
  /// A line that ends on a medial edge of its surface (not on the boundary, and not where it
  /// meets another carried line) goes on across it as the streamlines do: from its end, one
  /// piece per partition surface (on its generator) continues into the surfaces there that
  /// share that generator, so that its strips do not stop inside the solid.
  void project_entering_type1(int l);

  /// Where a streamline seeded at x (a medial vertex, or a point of a medial edge) along d starts:
  /// a little way in, since at x itself the triangle holding it is ambiguous and a re-meshed
  /// sheet's corner may be a sliver there. The first of a few trial points from which a walk
  /// of two edges along d stays on the surface, with that walk.
  static std::pair<SurfacePoint, Walk> step_in(const SurfaceMesh& m, const Vec3& x, const Vec3& d);

  /// Type-1 carried by a medial edge: at each end that is a medial vertex, one streamline per
  /// touching generator of the line, on a surface at the vertex holding that generator, in the
  /// plane through the line and the touching vector (the partition surface towards it).
  void seed_carried_type1(int l);

  /// The sheets of carried line `line`'s medial edge that are partition surfaces themselves
  /// (SheetPartition): as many as its valence (4 − index) exceeds its `touching` generators,
  /// those whose two touching vectors at x lie farthest apart (over 90°), each with a new
  /// partition id.
  std::vector<SheetPartition> sheet_partitions(const SingularityLine& line, const Vec3& x, int touching);

  /// The root bounding sheet partition `sp` at medial vertex v: along the sheet's medial edge
  /// there other than the line's own (`own`) to where it meets the boundary (a convex corner of
  /// the solid), projected onto that edge's generators the sheet lacks (the face across the
  /// vertex). -1 if the sheet has no such edge, or it runs into another medial vertex.
  int seed_along_edge(int l, const SheetPartition& sp, MedialVertexId v, MedialEdgeId own);

  /// The vertex of the solid nearest x (within `within`) that lies on every generator of
  /// `gens` (its nearest point on each is the vertex itself), if any: where a medial edge
  /// ending on the boundary meets it (a convex corner), or where a sheet between a face and a
  /// concave edge ending on it runs into the edge's end.
  std::optional<Vec3> vertex_on(const std::vector<int>& gens, const Vec3& x, double within) const;

  /// Traces the queue, then smooths the pieces from `first` on (the earlier ones are smoothed
  /// already) and lets retraced pieces take their lines.
  void trace_queue(size_t first);

  /// Pieces along a seam that project onto a generator their sheet does not have (one carried
  /// on along the seam) lie on the seam: each inner point within half a ball radius of its
  /// medial edge moves onto it (and stays there). Traced on the sheet, they drift into it,
  /// where the ball does not touch that generator: their feet on it would lie farther away
  /// than their ball radius.
  /// Done once the network is complete (the generators come in closing rounds); a piece and
  /// its retraced twin keep one line.
  void snap_to_seams();

  /// A piece running along a seam passes the points where other pieces crossed that seam (their
  /// ends there, where their continuations start): each within a mesh edge of its line, away
  /// from its ends, becomes a point of the line. Their partition surfaces then meet along the
  /// segments from that point to its feet, which both have, rather than across each other's
  /// triangles.
  /// A piece and its retraced twin keep one line.
  void pin_seam_crossings();

  /// A piece ending on a seam, just given generator g: it goes on into the surfaces there that
  /// hold g and that none of its continuations is on yet.
  void carry_on(int piece, int g);

  /// Where a carried line leaves its medial edge and enters one of the edge's surfaces (a
  /// Type-1 line on that surface starts at `end`, or ends there when it crosses the surface
  /// from another carried line: join_retraced_entering_lines), its partition surfaces towards that
  /// surface's two generators go on along the entering line's strips; each other one (towards
  /// generator g) stops at the segment from `end` to its foot on g. That segment is closed by a
  /// streamline from `end` on each other surface of the edge holding g, across the surface
  /// (towards the corner between its two generators), projected onto g: the cut where the
  /// blocks around the edge change their layout.
  void seed_transition(int l, const std::vector<std::pair<int, int>>& parts, const Vec3& end, const Vec3& inner);

  /// Distance below which the piece joins a streamline or a singularity near x.
  double join_radius(const SurfaceMesh& m, const SurfacePoint& p) const {
    return std::max(params_.join_distance * radius_at(m, p), 0.5 * m.mean_edge);
  }

  /// Moves the last stretch of the polyline (10 gaps long, at most half of it, and not back
  /// past a point it shares with another line: `tris` −1) towards c, each point by the gap
  /// times how close it is to c along the line, so that it runs into c. Each moved point gets
  /// the triangle of m now under it (later walks, the smoothing's, start from there).
  static void bend_towards(Streamline& sl, std::vector<int>& tris, const SurfaceMesh& m, const Vec3& c);

  /// The index of the point of `hit`'s line where the tracing piece crosses it, if it meets
  /// that line at more than 45° away from the line's ends (else it joins the line there): the
  /// cross field's two branches meet at right angles, and a line met along its own branch is
  /// one to merge with, not to cross. Lines through the point stay conformal block boundaries
  /// (paper's network ending on other streamlines leaves T-junctions: a block face that a
  /// neighbour only partly covers, which no structured mesh of whole blocks can follow).
  std::optional<size_t> crossing_point(int piece, const PointGrid::Entry& hit, double guard) const;

  /// Where a trace went through another streamline: that line's piece and point.
  struct Crossing {
    int other = -1;  ///< the piece gone through, or -1 for
    int line = -1;   ///< a Type-1 line entering the surface
    Vec3 x = Vec3::Zero();
    size_t index = 0;         ///< the crossing point's index in the tracing piece's polyline
    size_t other_index = 0;   ///< and in the other line's
    int other_triangle = -1;  ///< the other line's triangle there, before the point was pinned
  };

  enum class Join { None, Ended, Crossed };

  /// Ends the piece where it came near another streamline or a singular point (Ended), or
  /// takes it through a streamline it meets at a wide angle (Crossed: the point where they
  /// cross joins both polylines and p moves there; `crossed` lists the crossings so far, near
  /// which that line is not met again).
  Join try_join(int piece, const SurfaceMesh& m, SurfacePoint& p, double travelled, std::vector<Crossing>& crossed);

  /// A Type-1 line entering the surface, met within r: gone through where it is met at more
  /// than 45° away from its ends (at a point of the line, which both then share), as another
  /// streamline would be; else the piece ends on it. Not near where the piece started: the
  /// streamlines seeded at a carried line's end start where its entering line does.
  Join meet_entering_line(int piece, const SurfaceMesh& m, SurfacePoint& p, double r, double guard,
                          std::vector<Crossing>& crossed);

  /// A root whose direction is that of a line already arriving at its singularity is that
  /// line (the separatrix joining two singular points, traced from the other end).
  bool join_arrival(int piece);

  /// A piece not traced yet (a root's or a continuation's first points) that another piece
  /// ended on is that piece's line traced from its other end: two carried lines' transitions
  /// joined across a sheet, or two continuations that cross a sheet towards each other. It
  /// ends on it, and once smoothed takes its points in reverse (`retraced_`), so that both
  /// project along one medial line, each onto its own generators.
  bool retraces_arrival(int piece);

  /// Traces the piece; one that went through streamlines and then got lost ends at the first
  /// of them instead (joined there, as it would have without crossing).
  void trace(const Seed& seed);

  void trace_piece(const Seed& seed, std::vector<Crossing>& crossed);

  /// Ends a lost piece at the first streamline it crossed (false if it is not lost, or crossed none).
  bool end_at_first_crossing(int piece, const std::vector<Crossing>& crossed);

  /// The direction in which a trace reaching a seam at x along `dir` goes on into the sheet of
  /// `m2` (p2: x's nearest point there): along the line where the partition plane (touching
  /// vector to g × dir, returned in np) meets the sheet, the way that leads into it; else
  /// straight in from the border. Zero if there is none.
  Vec3 entry_direction(const SurfaceMesh& m2, const SurfacePoint& p2, int g, const Vec3& x, const Vec3& dir,
                       Vec3& np) const;

  /// The piece reached its surface's border at p going along dir: the boundary (radius → 0),
  /// or a medial edge, where it continues into the other surfaces sharing a generator with it.
  void finish_on_border(int piece, const SurfacePoint& p, const Vec3& dir, int only_generator = -1);

  /// Each surface's point nearest a piece's end x, found once per surface (a brute-force search).
  struct EndNearest {
    Vec3 x;
    std::vector<std::optional<SurfacePoint>> points;  ///< per surface
  };
  /// The point of s2 nearest x (from `near` when x is its point).
  SurfacePoint nearest_on(MedialSurfaceId s2, const Vec3& x, EndNearest& near);

  /// The medial edge a piece reached at its sheet's border.
  struct SeamHit {
    MedialEdgeId edge;  ///< invalid: no medial edge within reach
    double distance = 1e300;
    Vec3 x = Vec3::Zero();        ///< the foot on the edge (the piece's end when there is none)
    Vec3 tangent = Vec3::Zero();  ///< the edge's direction there
  };
  /// The medial edge of s nearest p, within `reach`, unless another surface comes much nearer
  /// (then the piece reached a seam without a medial edge).
  SeamHit seam_reached(MedialSurfaceId s, const SurfacePoint& p, double reach, EndNearest& near);

  /// At a border with no medial edge near: the sheets the piece goes on into, or none when it
  /// ends there (on the boundary, or open).
  std::vector<MedialSurfaceId> sheets_beyond_edgeless_border(int piece, const SurfacePoint& p, const Vec3& dir,
                                                             double r, double reach, EndNearest& near);

  /// Where a piece crossing a seam goes on from (finish_on_border's continuations).
  struct SeamCrossing {
    Vec3 x;                   ///< the crossing point, on the seam
    double radius;            ///< the exact ball radius at x
    double r;                 ///< the piece's radius at its end
    double reach;             ///< how far from x a sheet's nearest point may lie
    Vec3 dir;                 ///< the piece's direction at its end
    SeamHit seam;             ///< the medial edge crossed (invalid edge: none)
    std::vector<int> assoc;   ///< the generators handed on
    int only_generator = -1;  ///< >= 0: carried on once more, onto that generator only
  };
  enum class Across { Skipped, Traced, Stopped };
  /// Continues the piece across the seam into s2: a new piece traced from there, a generator
  /// given to the piece already going on along the seam, or (joined_to) the piece that
  /// entered s2 there before. Stopped: the piece ended (too many seam crossings).
  Across continue_across(int piece, MedialSurfaceId s2, const SeamCrossing& c, EndNearest& near, int& joined_to);

  /// The piece that entered s2 near x2 before (-1: none), which a piece crossing there joins.
  int entered_before(int piece, MedialSurfaceId s2, const Vec3& x2, bool once_more, double r) const;

  /// Where a continuation entering s2 at p2 along d2 starts tracing, and along which branch of
  /// the field: a little way in, on the branch nearest d2 that leads into the surface.
  std::pair<SurfacePoint, Vec3> entry_start(MedialSurfaceId s2, const SurfacePoint& p2, const Vec3& d2);

  /// At a seam whose generators include a concave edge (or corner): the sheets of a face that
  /// edge bounds and of another generator of the seam, touched from x at the edge's foot, that
  /// start here too though the seam does not list them (the medial stage names the contact
  /// by the edge, not by the face whose closure it also is). A boss's side face and top have
  /// a sheet that starts where the plate's bottom, the boss's top and its foot circle meet.
  void add_sheets_past_concave_feet(const std::vector<int>& seam, const Vec3& x, double r,
                                    std::vector<MedialSurfaceId>& next);

  /// Whether the balls at x touch generators a and b at one point (up to same_foot × r).
  bool same_foot(int a, int b, const Vec3& x, double r) const {
    const auto ta = touch_to(a, x), tb = touch_to(b, x);
    return ta && tb && (*ta - *tb).norm() < params_.same_foot * std::max(r, mo_.spacing);
  }

  /// Number of medial-edge crossings from the piece's root to it.
  int generation(int piece) const;

  /// Where the piece would reach the boundary going on along dir: its last stretch
  /// extrapolated to zero radius (from the rate at which the radius falls along the trace),
  /// with the distance between the feet of that point on the surface's two generators (small
  /// on a convex edge; infinite when either is unknown). None when the radius does not fall.
  struct BoundaryEnd {
    Vec3 x, feet_mid;
    double feet_gap = std::numeric_limits<double>::infinity();
  };
  std::optional<BoundaryEnd> boundary_end(int piece, const Vec3& dir) const;

  /// Ends the piece on the boundary. The surface's mesh stops where its balls are still a
  /// little away from the boundary: the last stretch is extrapolated to zero radius (from
  /// the rate at which the radius falls along the trace), then put on the boundary where
  /// the feet on the surface's two generators meet there (a convex edge).
  void end_on_boundary(int piece, const Vec3& dir);

  /// The same with the piece's boundary_end found already.
  void end_on_boundary(int piece, const std::optional<BoundaryEnd>& end);

  void push_point_raw(int piece, const Vec3& x, double r);

  /// A few Laplacian passes on every piece; the ends stay, the other points move by walking
  /// on the surface towards their smoothed position (so they stay on it), and take the
  /// radius found there.
  void smooth(size_t first);

  /// How near a trace must come to singular point l to end there (r: the join radius):
  /// within r, but never from halfway to another singular point: where they are closer
  /// together than the balls are large (a disc's four points under a small boss), a line
  /// running between them must reach the one it heads for.
  double capture_radius(int l, double r) const { return std::min(r, 0.25 * room_[l]); }

  /// A Type-2 line's singular point (the middle of its three points).
  Vec3 singular_point(int l) const {
    const auto& pl = sing_.lines[l].polyline;
    return pl.size() == 3 ? pl[1] : pl.front();
  }

  const medial::MedialObject& mo_;
  const crossfield::CrossField& field_;
  const Singularities& sing_;
  const geometry::BoundaryModel& model_;
  const geometry::ExactGeometry& exact_;
  const NetworkParams& params_;
  const Closer& closer_;
  int cap_ = 0;  ///< most pieces before giving up (a runaway network)
  PointGrid grid_;
  PointGrid line_grid_;  ///< points of the Type-1 lines entering surfaces (`piece`: the line)
  std::vector<std::unique_ptr<SurfaceMesh>> meshes_;
  std::map<std::pair<int, int>, int> gen_of_;
  std::map<std::pair<int, int>, int> singular_triangle_;  ///< (surface, triangle) → Type-2 line
  std::deque<Seed> queue_;
  std::vector<double> room_;  ///< per singularity line: distance to the nearest other Type-2 point of its surface
  std::vector<std::pair<int, int>> retraced_;  ///< (piece, the piece whose line it takes in reverse)
  std::set<int> given_;  ///< pieces along a seam given a generator carried on in this closing round
  struct Entry {
    Vec3 x;     ///< where the piece entered the surface
    int piece;  ///< the piece
    int seam;   ///< the medial edge it came across (-1: none)
  };
  std::map<int, std::vector<Entry>> crossings_;  ///< per surface: where pieces entered it
  static constexpr int kMaxGenerations = 64;
  std::vector<std::vector<int>> triangles_;  ///< per piece, per point: its triangle (-1 unknown)
  LineNetwork net_;
};

}  // namespace mhx::network::detail

// Internal to the medial stage: boundary samples, generators with bounding boxes, and the exact
// refinement of candidate ball centres. No CGAL here; voronoi.cpp and triangulate_2d.cpp are the only CGAL units.
#pragma once
#include <Eigen/Core>
#include <array>
#include <chrono>
#include <optional>
#include <vector>

#include "core/parallel.h"
#include "medial/medial.h"

namespace mhx::medial::detail {

using geometry::Box3;

/// A boundary sample: a point on a generator, with outward normals for the inside test.
struct Sample {
  Vec3 p;
  int generator = -1;
  Vec3 n0 = Vec3::Zero();   ///< outward normal (faces) or first parent face normal (edges)
  Vec3 n1 = Vec3::Zero();   ///< second parent face normal (edges/vertices), else zero
};

struct GeneratorSet {
  std::vector<Generator> generators;
  std::vector<Box3> boxes;              ///< bounding box of each generator
  std::vector<Box3> edge_boxes;         ///< bounding box of every boundary edge's polyline
  std::vector<int> face_generator;      ///< generator of each face
  std::vector<int> edge_generator;      ///< generator of each concave edge, else -1
  std::vector<int> vertex_generator;    ///< generator of each concave corner, else -1
};

/// Every face, concave edge and concave corner is a generator.
GeneratorSet make_generators(const geometry::BoundaryModel& model);

/// Poisson-disc samples of every generator at spacing h, deterministic for a seed.
std::vector<Sample> sample_boundary(const geometry::BoundaryModel& model, const geometry::ExactGeometry& exact,
                                    const GeneratorSet& gens, double h, unsigned seed);

/// One contact of a ball with a generator.
struct Contact {
  int generator = -1;
  EntityRef entity;
  Vec3 foot = Vec3::Zero();
  double distance = 0;
  bool behind = false;   ///< the point is on the outer side of this face: outside the solid
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();  ///< a face contact's surface parameters
};

/// A ball centre moved onto the exact medial object.
struct Refined {
  bool valid = false;
  Vec3 c = Vec3::Zero();
  double r = 0;
  std::vector<Contact> contacts;   ///< sorted by generator, one per distinct contact point
  /// Generators touched at the same point as a kept contact (a face at its own concave edge,
  /// where two sheets join tangentially); sorted.
  std::vector<int> merged;
  int rank = 0;                    ///< rank of the equidistance constraints: 1 sheet, 2 seam, 3 junction
};

/// Exact distances to generators and the Gauss–Newton projection onto the medial object.
class Refiner {
 public:
  Refiner(const geometry::BoundaryModel& model, const geometry::ExactGeometry& exact, const GeneratorSet& gens,
          double tolerance);
  /// Closest contact of point c with generator g from inside (nullopt if none).
  std::optional<Contact> contact(int g, const Vec3& c) const;
  /// The same from `near`, a contact of g at a nearby point: on near's face by a local search
  /// from its foot (ExactGeometry::project_to_face_from), where that finds one; else contact().
  /// Not always the closest: callers check their answer with contact().
  std::optional<Contact> contact_from(int g, const Vec3& c, const Contact& near) const;
  /// Moves c onto the points equidistant from `start` generators (adding any generator found
  /// closer on the way) and returns the ball with all its contacts.
  Refined refine(const Vec3& c, std::vector<int> start) const;
  /// Whether two entities touch each other (face–its edge/vertex, edge–its vertex, faces
  /// joined by a smooth edge): only such contacts can merge into one.
  bool incident(EntityRef a, EntityRef b) const;
  /// The ball centred at c reaching the nearest generator, with every contact within the
  /// tolerance of that distance (no moving). Invalid if c is outside the solid.
  Refined ball_at(const Vec3& c) const;
  const GeneratorSet& generators() const { return gens_; }
  const geometry::BoundaryModel& model() const { return model_; }
  const geometry::ExactGeometry& exact() const { return exact_; }

 private:
  const geometry::BoundaryModel& model_;
  const geometry::ExactGeometry& exact_;
  const GeneratorSet& gens_;
  double tol_;
};

/// Rank of the equidistance constraints of a set of unit touching directions.
int constraint_rank(const std::vector<Vec3>& unit_dirs);

/// What the CGAL part hands back: for every candidate Delaunay cell, its refined ball; and the
/// Voronoi facets (rings of cells) between samples of two different generators.
struct VoronoiResult {
  std::vector<Refined> balls;                   ///< one per candidate cell
  struct Facet {
    int ga = -1, gb = -1;                       ///< generators of the two samples (ga < gb)
    std::vector<int> ring;                      ///< indices into balls, in cyclic order
  };
  std::vector<Facet> facets;
  std::vector<Degeneracy> degeneracies;
  int cells = 0;                                ///< finite Delaunay cells
  double delaunay_s = 0, refine_s = 0, facets_s = 0;  ///< wall time of its three steps
};

/// Seconds since `start` on the steady clock.
inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// Runs fn(worker, i) for i in [0, n) on `workers` threads (worker w takes i ≡ w mod workers).
/// Results must be stored by i, so that the outcome does not depend on the scheduling.
using ::mhx::parallel_for;

/// A triangulation of a planar domain.
struct Mesh2d {
  std::vector<Eigen::Vector2d> points;
  std::vector<bool> on_constraint;             ///< the point lies on a loop
  std::vector<std::array<int, 3>> triangles;   ///< counter-clockwise
};

/// What came of triangulating a footprint's loops.
enum class Footprint : std::uint8_t {
  Meshed,      ///< `out` holds the triangulation
  Degenerate,  ///< no loop of three points and some area is left after the repairs
  NotFinite,   ///< a point is not a finite number
  Crossing,    ///< two loop segments cross
  Touching,    ///< two loop segments that are not neighbours touch, or come closer than the tolerance
  Refinement,  ///< the refinement did not finish within its step cap
  Lost,        ///< the triangles do not cover the loops' area (a failure of the library)
};
const char* to_string(Footprint f);

/// Constrained Delaunay triangulation of the region inside `loops` (odd nesting), refined to
/// edge length ≲ h and angles ≳ 20°. The loops are first repaired where that is safe, at a
/// tolerance of 1e-9 of the coordinates' size (a point that close to the one before merged,
/// back-and-forth spikes dropped, loops thinner than that dropped), then checked: what CGAL's
/// mesher does not accept (crossing or touching segments, shared points, folds) is returned as
/// such, not passed on.
/// The triangles returned are counter-clockwise and cover the loops' area.
Footprint triangulate_loops_2d(const std::vector<std::vector<Eigen::Vector2d>>& loops, double h, Mesh2d& out);

/// Replaces the Voronoi-fan mesh of every sheet with a planar generator by a clean mesh of its
/// footprint on that plane, lifted onto the exact sheet; sheets that cannot be re-meshed keep
/// their fan mesh. Unreferenced points are dropped at the end.
void remesh_sheets(MedialObject& mo, const geometry::BoundaryModel& model, const std::vector<const Refiner*>& refiners,
                   double h, const Context& ctx);

/// Makes every sheet mesh an oriented manifold (each edge in at most two triangles, used in
/// opposite directions), leaving out the fewest triangles it can. Returns how many it left out.
int make_sheets_oriented_manifold(MedialObject& mo);

/// Bare Delaunay triangulation of the sample points (for benchmarks); returns the cell count.
std::size_t delaunay_cells(const std::vector<Sample>& samples);

/// Delaunay of the samples, candidate cells refined with `refiner`, facets collected.
/// `refiners` holds one refiner per worker thread (the first one is used for sequential work).
VoronoiResult voronoi_medial(const std::vector<Sample>& samples, const GeneratorSet& gens,
                             const std::vector<const Refiner*>& refiners, const geometry::BoundaryModel& model,
                             const Context& ctx);

}  // namespace mhx::medial::detail

// Stage 1: read a solid (STEP / IGES / BREP file, or a built-in model) and build its boundary
// model; exact closest-point queries on the CAD geometry. OpenCASCADE stays inside the .cpp files.
#pragma once
#include <filesystem>
#include <exception>
#include <memory>
#include <optional>
#include <string>

#include "core/context.h"
#include "geometry/boundary_model.h"
#include "geometry/normalisation.h"

namespace mhx::geometry {

struct SolidImpl;

/// \brief What recognise_canonical_faces replaced: the number of faces put on each kind of
/// elementary surface.
struct Recognised {
  int planes = 0, cylinders = 0, cones = 0, spheres = 0, tori = 0;
  int total() const { return planes + cylinders + cones + spheres + tori; }
};

/// \brief One closed, valid solid. Opaque handle (copies share the shape).
class Solid {
 public:
  Solid();
  explicit Solid(std::shared_ptr<const SolidImpl> impl);
  const SolidImpl& impl() const { return *impl_; }
  std::shared_ptr<const SolidImpl> shared() const { return impl_; }
  std::string name;
  /// How the stored shape maps to the model as loaded (identity unless normalised()).
  Normalisation normalisation;
  /// The B-spline faces normalised() put back on elementary surfaces.
  Recognised recognised;

 private:
  std::shared_ptr<const SolidImpl> impl_;
};

/// \brief Loads `spec`: a path ending in .step/.stp/.iges/.igs/.brep, or `builtin:NAME[:k=v,...]`.
/// Throws InputError with one line naming the input and the problem.
Solid load_solid(const std::string& spec, const Context& ctx = {});

/// \brief The diameter of the solid's equivalent box: the box with its centre of mass and its
/// second moments of volume. It equals the diagonal of a box, and it does not change when the
/// solid turns (the bounding box's diagonal does): the pipeline's length scale.
double equivalent_diagonal(const Solid& solid);

/// Equivalent diagonals in model units within which a solid keeps its size: OpenCASCADE's fixed
/// tolerances (Precision::Confusion() = 1e-7) suit parts of 1 to 1000 units (millimetres).
constexpr double kWorkingRange[2] = {1, 1000};
/// Outside that range a solid is scaled to this equivalent diagonal, within a factor √2.
constexpr double kNormalisedDiagonal = 128;
/// A solid whose centre of mass is farther from the origin than this many equivalent diagonals
/// is moved near it.
constexpr double kFarFromOrigin = 8;

/// Largest distance, relative to the equivalent diagonal, at which normalised() takes a B-spline
/// face for a plane, cylinder, cone, sphere or torus.
constexpr double kCanonicalTolerance = 1e-6;

/// \brief The solid, when its equivalent diagonal is outside kWorkingRange, scaled by the power
/// of two that brings it nearest to kNormalisedDiagonal; when it is far from the origin, moved
/// near it by a multiple of a power of two (`normalisation` maps it back). Both are exact in
/// floating point: the normalised solid has the model's digits. With its B-spline
/// faces that are canonical surfaces within kCanonicalTolerance put on them (`recognised`).
/// Face names follow.
Solid normalised(const Solid& solid);

/// \brief What a failure a library threw says: OpenCASCADE's Standard_Failure (its message or
/// type), a standard exception's what() (CGAL's checks among them), a thrown string, or that it
/// was of an unknown kind.
std::string library_failure_message(std::exception_ptr failure);

/// \brief The version of OpenCASCADE medialhex was built with.
std::string occ_version();

/// \brief Writes the solid in OpenCASCADE's BREP format (for other tools, e.g. Gmsh). Throws
/// std::runtime_error on failure.
void write_brep(const Solid& solid, const std::filesystem::path& path);

/// \brief How a solid is moved, scaled or stored anew (tests and benchmarks of invariance).
struct Transform {
  double scale = 1;                                  ///< about the origin, first
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();   ///< then rotated by `angle` (radians)
  double angle = 0;                                  ///< about `axis` through the origin
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();   ///< then translated
  bool bsplines = false;  ///< every face and edge stored as a B-spline (BRepBuilderAPI_NurbsConvert)
};

/// \brief The solid transformed by `t`, its geometry copied, so that it carries no location:
/// planes stay planes and cylinders cylinders unless `t.bsplines`.
Solid transformed(const Solid& solid, const Transform& t);

/// \brief The solid moved rigidly: rotated by `angle` (radians) about the axis `axis` through
/// the origin, then translated by `shift`. The same shape to every later stage but for the last
/// digits of its coordinates (tests of invariance and robustness).
inline Solid moved(const Solid& solid, const Eigen::Vector3d& axis, double angle, const Eigen::Vector3d& shift) {
  return transformed(solid, Transform{1, axis, angle, shift, false});
}

struct BoundaryParams {
  /// Edges whose face normals differ by less than this are smooth (tangent-continuous), degrees.
  double smooth_angle_deg = 3.0;
  /// Linear deflection of the triangulation, relative to the bounding-box diagonal.
  double mesh_deflection = 1e-3;
  /// Spacing of edge polylines, relative to the diagonal.
  double edge_spacing = 5e-3;
};

/// \brief Ids, adjacency, convexity and triangulation of the solid's boundary.
BoundaryModel build_boundary_model(const Solid& solid, const BoundaryParams& params = {});

/// \brief A closest point on a boundary entity.
struct Foot {
  Vec3 point;            ///< the closest point
  double distance;       ///< |query - point|
  bool behind = false;   ///< the query is on the outer side of the face there (outside the solid)
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();  ///< a face foot's surface parameters
};

struct ExactGeometryImpl;

struct ExactGeometryOptions {
  /// Decide whether a face's (u, v) is inside it from its wires' pcurve polygons (OpenCASCADE's
  /// classifier only next to the border). Off: OpenCASCADE decides every query (slow; the
  /// reference in tests).
  bool polygon_classifier = true;
  /// Project onto elementary surfaces (cylinders, cones, spheres, tori) and curves (lines,
  /// circles) through OCCT's closed-form extrema directly, without GeomAPI's adaptors and
  /// sequences: the same answers to the last bit, a 1.2-1.5x faster medial stage on curved
  /// parts. Off: GeomAPI for all (the reference in tests).
  bool analytic_projections = true;
  /// Project onto a free-form face from the nearest point of its sample grid first (OCCT's tree
  /// of the grid, then Newton), and look at every extremum only where that foot is outside the
  /// face. Off: every extremum for every query (the reference in tests).
  bool nearest_first = true;
};

/// \brief Exact closest-point queries on the CAD geometry of a solid.
/// Not thread-safe (OpenCASCADE's projectors keep state): one instance per thread (clone()).
/// Keeps a pointer to `model`, which must outlive it and stay where it is.
class ExactGeometry {
 public:
  ExactGeometry(const Solid& solid, const BoundaryModel& model, const ExactGeometryOptions& options = {});
  ~ExactGeometry();
  ExactGeometry(const ExactGeometry&) = delete;
  ExactGeometry& operator=(const ExactGeometry&) = delete;
  /// An independent instance on the same solid, for another thread.
  std::unique_ptr<ExactGeometry> clone() const;

  /// Nearest critical point of the distance to face f's surface that lies inside the trimmed
  /// face (nullopt if none does), flagged `behind` when p is on the face's outer side. For a
  /// point inside the solid whose true closest point on f is on f's border, some other entity
  /// is at least as close.
  std::optional<Foot> project_to_face(FaceId f, const Vec3& p) const;
  /// The critical point of the distance to face f's surface that Newton's method reaches from
  /// the surface parameters `uv` (a nearby query's foot), if it lies inside the trimmed face: a
  /// local search, for a sequence of nearby queries. Not necessarily the nearest one, so nullopt
  /// only says that this search found none. Planes and elementary surfaces: project_to_face.
  std::optional<Foot> project_to_face_from(FaceId f, const Vec3& p, const Eigen::Vector2d& uv) const;
  /// Whether project_to_face_from searches locally on face f (a free-form face), rather than
  /// calling project_to_face.
  bool has_local_search(FaceId f) const;
  /// Nearest point of edge e strictly between its ends (nullopt if the foot is at/over an end).
  std::optional<Foot> project_to_edge(EdgeId e, const Vec3& p) const;
  /// Outward unit normal of face f at (the projection of) point p on it.
  Vec3 face_normal(FaceId f, const Vec3& p) const;

  /// \brief A chart of face f: (u, v) scaled by the surface's speeds at the face's middle, so
  /// that lengths in it are roughly model lengths. Empty `wires` when the face has none usable.
  struct FaceChart {
    double su = 1, sv = 1;       ///< scale of u and v
    bool reversed = false;       ///< S_u × S_v points inwards (the face is reversed)
    std::vector<std::vector<Eigen::Vector2d>> wires;  ///< closed polygons in scaled (u, v)
  };
  FaceChart face_chart(FaceId f) const;
  /// The point of face f's surface at scaled chart coordinates q.
  Vec3 chart_point(FaceId f, const FaceChart& c, const Eigen::Vector2d& q) const;
  /// Outward unit normal of face f's surface at scaled chart coordinates q.
  Vec3 chart_normal(FaceId f, const FaceChart& c, const Eigen::Vector2d& q) const;
  /// Scaled chart coordinates of the projection of p onto face f's surface (nullopt if none).
  std::optional<Eigen::Vector2d> chart_coordinates(FaceId f, const FaceChart& c, const Vec3& p) const;
  /// Distance from p to the whole boundary, by OpenCASCADE's BRepExtrema (slow, exact).
  double distance_to_boundary(const Vec3& p) const;
  /// The same distance from exact projections onto every face, edge and vertex (critical
  /// points inside faces and edges, and the vertices), culled by bounding boxes: fast.
  double distance_to_boundary_fast(const Vec3& p) const;
  /// Distance from p to one boundary entity, by BRepExtrema (slow, exact; for validation).
  double distance_to_entity(EntityRef entity, const Vec3& p) const;
  /// Whether p is strictly inside the solid (OpenCASCADE's classifier; slow).
  bool is_inside(const Vec3& p) const;

 private:
  /// With `share`, the immutable acceleration data is shared with that instance, not rebuilt.
  ExactGeometry(const Solid& solid, const BoundaryModel& model, const ExactGeometryOptions& options,
                const ExactGeometryImpl* share);
  std::unique_ptr<ExactGeometryImpl> impl_;
  Solid solid_;
  const BoundaryModel* model_;
  ExactGeometryOptions options_;
};

}  // namespace mhx::geometry

// Partition surfaces as OpenCASCADE faces (for the decomposition stage): each strip between a
// medial line and its boundary line becomes a ruled face between degree-1 B-spline curves
// through the two polylines (sharing the medial line's parameters). OpenCASCADE stays in the .cpp.
#pragma once
#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "geometry/normalisation.h"

namespace mhx::geometry {

/// \brief Two polylines with the same number of points; point i of one is ruled to point i of
/// the other.
struct RuledStrip {
  std::vector<Eigen::Vector3d> a, b;
  int id = -1;  ///< caller's id (the partition surface it belongs to)
};

struct FaceSetImpl;

/// \brief A set of OpenCASCADE faces, each with the id of the strip it came from. Opaque
/// handle (copies share the faces).
class FaceSet {
 public:
  FaceSet();
  explicit FaceSet(std::shared_ptr<const FaceSetImpl> impl);
  const FaceSetImpl& impl() const { return *impl_; }
  std::size_t size() const;
  int id(std::size_t i) const;
  /// Index of the input strip face i came from (a fan gives several faces; see make_ruled_faces).
  int strip(std::size_t i) const;
  /// Faces that BRepCheck_Analyzer finds invalid.
  int invalid() const;
  /// Faces on a plane (the rest are ruled B-spline faces).
  int planar() const;
  /// Total area (BRepGProp) of the faces.
  double area() const;
  /// Writes the faces as one compound in BREP format, mapped to model units by `to_model`.
  /// Throws std::runtime_error on failure.
  void write_brep(const std::filesystem::path& path, const Normalisation& to_model = {}) const;

 private:
  std::shared_ptr<const FaceSetImpl> impl_;
};

/// \brief Pairs of strips on the same medial polyline whose boundary lines lie on opposite
/// sides of it, in line with it to `tol` (a plate's mid-surface strips to its two faces), made
/// one strip between the two boundary lines. Two faces meeting flat along a shared edge are the
/// worst case of OpenCASCADE's surface–surface intersection; one face has no such edge.
std::vector<RuledStrip> merge_flat_pairs(const std::vector<RuledStrip>& strips, double tol);

/// \brief The strips with points dropped where both polylines stay within `tol` of their chords
/// (Douglas–Peucker on each, indices merged). Strips with the same medial polyline `a` keep the
/// same indices, so their faces still share that edge.
std::vector<RuledStrip> simplify_strips(const std::vector<RuledStrip>& strips, double tol);

/// \brief One ruled face per strip; strips that give no face (too short, degenerate) are
/// skipped and counted in `skipped`. A fan (a strip whose boundary line is one point to within
/// `planar_tol`, when it is > 0) gives the planar triangles from its medial line's segments to
/// that point instead.
/// When `planar_tol` > 0, the strips of one id whose points all lie within `planar_tol` of one
/// plane are projected onto it and made planar polygon faces instead (OpenCASCADE intersects
/// planes analytically; two B-spline faces meeting flat along an edge cost it minutes).
FaceSet make_ruled_faces(const std::vector<RuledStrip>& strips, int* skipped = nullptr, double planar_tol = 0);

}  // namespace mhx::geometry

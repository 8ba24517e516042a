// Cut faces splitting a convex polyhedron with three faces at every corner into one hex block
// per corner.
#include "decompose/corner_cuts.h"

#include <vector>

namespace mhx::decompose {

using geometry::Vec3;

namespace {

/// Largest distance of the polyline's points from the chord between its ends.
double off_chord(const std::vector<Vec3>& pts) {
  if (pts.size() < 3) return 0;
  const Vec3 a = pts.front(), d = pts.back() - a;
  const double len2 = d.squaredNorm();
  double worst = 0;
  for (const Vec3& p : pts) {
    const double t = len2 > 0 ? (p - a).dot(d) / len2 : 0;
    worst = std::max(worst, (p - (a + t * d)).norm());
  }
  return worst;
}

}  // namespace

std::optional<geometry::FaceSet> corner_cuts(const geometry::BoundaryModel& boundary, std::string& why_not,
                                             const CornerCutParams& params) {
  const double tol = params.straight * boundary.diagonal;
  const auto refuse = [&](const std::string& why) {
    why_not = "no corner split: " + why;
    return std::nullopt;
  };
  if (boundary.faces.size() < 4 || boundary.vertices.size() < 4) return refuse("fewer than four faces or corners");
  for (size_t f = 0; f < boundary.faces.size(); ++f) {
    const auto& face = boundary.faces[f];
    if (face.type != geometry::SurfaceType::Plane || face.loops != 1)
      return refuse("face " + std::to_string(f) + " is not a planar polygon without holes");
  }
  for (size_t e = 0; e < boundary.edges.size(); ++e) {
    const auto& edge = boundary.edges[e];
    if (edge.degenerate || edge.seam || !edge.faces[1].valid() || edge.convexity != geometry::Convexity::Convex)
      return refuse("edge " + std::to_string(e) + " is not a convex edge between two faces");
    if (off_chord(edge.polyline) > tol) return refuse("edge " + std::to_string(e) + " is not straight");
  }
  for (size_t v = 0; v < boundary.vertices.size(); ++v)
    if (boundary.vertices[v].edges.size() != 3 || boundary.vertices[v].faces.size() != 3)
      return refuse("corner " + std::to_string(v) + " joins " + std::to_string(boundary.vertices[v].faces.size()) +
                    " faces, not three");
  // Centroids of the faces (of their triangulations: exact for planar polygons) and of the
  // solid (the divergence theorem over the same triangles, oriented outwards).
  std::vector<Vec3> face_centre(boundary.faces.size(), Vec3::Zero());
  std::vector<double> face_area(boundary.faces.size(), 0);
  Vec3 moment = Vec3::Zero();
  double volume = 0;
  const auto& mesh = boundary.mesh;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Vec3 &a = mesh.points[mesh.triangles[t][0]], &b = mesh.points[mesh.triangles[t][1]],
               &c = mesh.points[mesh.triangles[t][2]];
    const double area = 0.5 * (b - a).cross(c - a).norm();
    const int f = mesh.triangle_face[t].index();
    face_centre[f] += area * (a + b + c) / 3;
    face_area[f] += area;
    const double v6 = a.dot(b.cross(c));  // six times the signed volume of (0, a, b, c)
    volume += v6 / 6;
    moment += v6 / 6 * (a + b + c) / 4;
  }
  for (size_t f = 0; f < face_centre.size(); ++f) {
    if (!(face_area[f] > 0)) return refuse("face " + std::to_string(f) + " has no triangulation");
    face_centre[f] /= face_area[f];
  }
  if (!(volume > 0)) return refuse("the boundary triangulation encloses no volume");
  const Vec3 centre = moment / volume;
  // Convex: the centroid is strictly inside every face's plane.
  for (size_t f = 0; f < boundary.faces.size(); ++f) {
    const auto& face = boundary.faces[f];
    if ((centre - face.plane_point).dot(face.plane_normal) > -tol)
      return refuse("the centroid is not inside face " + std::to_string(f) + "'s plane");
  }
  std::vector<geometry::RuledStrip> strips;
  for (size_t e = 0; e < boundary.edges.size(); ++e) {
    const auto& edge = boundary.edges[e];
    const Vec3 middle = 0.5 * (edge.polyline.front() + edge.polyline.back());
    const Vec3 cf = face_centre[edge.faces[0].index()], cg = face_centre[edge.faces[1].index()];
    // The polygon a[0], a[1], b[1], b[0]: middle, centroid of F, the solid's, centroid of G.
    strips.push_back({{middle, cf}, {cg, centre}, static_cast<int>(e)});
  }
  int skipped = 0;
  geometry::FaceSet faces = geometry::make_ruled_faces(strips, &skipped, params.planar * boundary.diagonal);
  if (skipped > 0 || faces.invalid() > 0)
    return refuse(std::to_string(skipped + faces.invalid()) + " of its cut faces could not be made");
  return faces;
}

}  // namespace mhx::decompose

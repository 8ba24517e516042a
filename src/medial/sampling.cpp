// Boundary sampling for the medial stage: generators, and Poisson-disc samples on faces
// (dart throwing on the triangulation, exact projection on curved faces) and concave edges.
#include <cmath>
#include <random>
#include <unordered_map>
#include <algorithm>

#include "medial/medial_internal.h"

namespace mhx::medial::detail {

using geometry::Convexity;

GeneratorSet make_generators(const geometry::BoundaryModel& model) {
  GeneratorSet out;
  // Every face is a generator of its own, also across smooth (tangent-continuous) edges: two
  // such faces have no interior point equidistant from both with both feet inside, so no
  // spurious sheet arises, while a part whose faces are all joined smoothly (a rounded cube)
  // keeps its sheets between opposite faces.
  const int nf = static_cast<int>(model.faces.size());
  out.face_generator.assign(nf, -1);
  for (int f = 0; f < nf; ++f) {
    out.face_generator[f] = static_cast<int>(out.generators.size());
    out.generators.push_back({EntityKind::Face, {f}});
    out.boxes.push_back(model.faces[f].bbox);
  }
  out.edge_generator.assign(model.edges.size(), -1);
  for (size_t e = 0; e < model.edges.size(); ++e) {
    const auto& be = model.edges[e];
    if (be.degenerate || be.convexity != Convexity::Concave) continue;
    out.edge_generator[e] = static_cast<int>(out.generators.size());
    out.generators.push_back({EntityKind::Edge, {static_cast<std::int32_t>(e)}});
    Box3 b;
    for (const auto& p : be.polyline) b.extend(p);
    out.boxes.push_back(b);
  }
  out.vertex_generator.assign(model.vertices.size(), -1);
  for (size_t v = 0; v < model.vertices.size(); ++v) {
    if (!model.vertices[v].concave_corner) continue;
    out.vertex_generator[v] = static_cast<int>(out.generators.size());
    out.generators.push_back({EntityKind::Vertex, {static_cast<std::int32_t>(v)}});
    out.boxes.emplace_back(model.vertices[v].point, model.vertices[v].point);
  }
  return out;
}

namespace {

/// Uniform grid hash for the Poisson-disc rejection test.
class GridHash {
 public:
  explicit GridHash(double cell) : cell_(cell) {}
  bool near(const Vec3& p, double r) const {
    const auto k = key(p);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = cells_.find(pack(k[0] + dx, k[1] + dy, k[2] + dz));
          if (it == cells_.end()) continue;
          for (const Vec3& q : it->second)
            if ((q - p).squaredNorm() < r * r) return true;
        }
    return false;
  }
  void add(const Vec3& p) {
    const auto k = key(p);
    cells_[pack(k[0], k[1], k[2])].push_back(p);
  }

 private:
  std::array<long, 3> key(const Vec3& p) const {
    return {static_cast<long>(std::floor(p.x() / cell_)), static_cast<long>(std::floor(p.y() / cell_)),
            static_cast<long>(std::floor(p.z() / cell_))};
  }
  static long pack(long x, long y, long z) { return (x * 73856093L) ^ (y * 19349663L) ^ (z * 83492791L); }
  double cell_;
  std::unordered_map<long, std::vector<Vec3>> cells_;
};

}  // namespace

std::vector<Sample> sample_boundary(const geometry::BoundaryModel& model, const geometry::ExactGeometry& exact,
                                    const GeneratorSet& gens, double h, unsigned seed) {
  std::vector<Sample> out;
  const auto& mesh = model.mesh;
  const double rmin = 0.7 * h;
  // Triangles grouped by face, in face order, for determinism.
  std::vector<std::vector<int>> face_tris(model.faces.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t) face_tris[mesh.triangle_face[t].index()].push_back(static_cast<int>(t));
  for (size_t f = 0; f < model.faces.size(); ++f) {
    std::mt19937_64 rng(seed * 1000003ULL + f);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    GridHash grid(rmin);
    const bool planar = model.faces[f].type == geometry::SurfaceType::Plane;
    // Candidates: 6 per disc area, thrown triangle by triangle, then shuffled.
    std::vector<std::pair<Vec3, Vec3>> cands;
    for (int t : face_tris[f]) {
      const auto& tri = mesh.triangles[t];
      const Vec3 a = mesh.points[tri[0]], b = mesh.points[tri[1]], c = mesh.points[tri[2]];
      const Vec3 cr = (b - a).cross(c - a);
      const double area = 0.5 * cr.norm();
      if (area <= 0) continue;
      const double expected = 6.0 * area / (M_PI * 0.25 * rmin * rmin);
      int n = static_cast<int>(std::floor(expected));
      if (uni(rng) < expected - n) ++n;
      for (int k = 0; k < n; ++k) {
        double u = uni(rng), v = uni(rng);
        if (u + v > 1) u = 1 - u, v = 1 - v;
        cands.emplace_back(a + u * (b - a) + v * (c - a), cr.normalized());
      }
    }
    std::shuffle(cands.begin(), cands.end(), rng);
    for (auto& [p, n] : cands) {
      if (grid.near(p, rmin)) continue;
      Vec3 q = p, normal = n;
      if (!planar) {
        const auto foot = exact.project_to_face(FaceId(static_cast<int>(f)), p + 1e-3 * h * (-n));
        if (!foot) continue;
        q = foot->point;
        normal = exact.face_normal(FaceId(static_cast<int>(f)), q);
        if (normal.squaredNorm() == 0) normal = n;
      } else {
        normal = model.faces[f].plane_normal;
      }
      grid.add(q);
      out.push_back({q, gens.face_generator[f], normal, Vec3::Zero()});
    }
  }
  // Concave edges: evenly spaced with a little jitter along the edge, ends excluded.
  std::mt19937_64 rng(seed * 7919ULL + 17);
  std::uniform_real_distribution<double> jitter(-0.15, 0.15);
  for (size_t e = 0; e < model.edges.size(); ++e) {
    const int g = gens.edge_generator[e];
    if (g < 0) continue;
    const auto& be = model.edges[e];
    std::vector<double> s(be.polyline.size(), 0);
    for (size_t k = 1; k < be.polyline.size(); ++k) s[k] = s[k - 1] + (be.polyline[k] - be.polyline[k - 1]).norm();
    const double len = s.back();
    const int n = std::max(1, static_cast<int>(std::round(len / h)));
    const Vec3 n0 = be.faces[0].valid() ? exact.face_normal(be.faces[0], be.polyline[be.polyline.size() / 2]) : Vec3::Zero();
    const Vec3 n1 = be.faces[1].valid() ? exact.face_normal(be.faces[1], be.polyline[be.polyline.size() / 2]) : Vec3::Zero();
    for (int k = 1; k < n; ++k) {
      const double target = (k + jitter(rng)) * len / n;
      size_t i = 1;
      while (i + 1 < s.size() && s[i] < target) ++i;
      const double w = (target - s[i - 1]) / std::max(s[i] - s[i - 1], 1e-300);
      out.push_back({be.polyline[i - 1] + w * (be.polyline[i] - be.polyline[i - 1]), g, n0, n1});
    }
  }
  for (size_t v = 0; v < model.vertices.size(); ++v) {
    const int g = gens.vertex_generator[v];
    if (g < 0) continue;
    const auto& bv = model.vertices[v];
    Vec3 n0 = Vec3::Zero(), n1 = Vec3::Zero();
    if (!bv.faces.empty()) n0 = exact.face_normal(bv.faces[0], bv.point);
    if (bv.faces.size() > 1) n1 = exact.face_normal(bv.faces[1], bv.point);
    out.push_back({bv.point, g, n0, n1});
  }
  return out;
}

}  // namespace mhx::medial::detail

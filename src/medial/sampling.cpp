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
  for (const auto& be : model.edges) {
    Box3 b;
    for (const auto& p : be.polyline) b.extend(p);
    out.edge_boxes.push_back(b);
  }
  for (size_t e = 0; e < model.edges.size(); ++e) {
    const auto& be = model.edges[e];
    if (be.degenerate || be.convexity != Convexity::Concave) continue;
    out.edge_generator[e] = static_cast<int>(out.generators.size());
    out.generators.push_back({EntityKind::Edge, {static_cast<std::int32_t>(e)}});
    out.boxes.push_back(out.edge_boxes[e]);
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

/// The accepted samples of one face, bucketed in cells as wide as the rejection radius, for
/// the Poisson-disc test: a dense grid over the face's bounding box when that is small (every
/// axis-aligned planar face), else a hash of the cells.
class SampleGrid {
 public:
  SampleGrid(const Box3& box, double cell, std::size_t expected) : cell_(cell), lo_(box.min()) {
    const Eigen::Array3d n = ((box.max() - box.min()).array() / cell).floor() + 1;
    if (n.prod() <= 8.0 * static_cast<double>(expected) + 4096) {
      dims_ = {static_cast<long>(n[0]), static_cast<long>(n[1]), static_cast<long>(n[2])};
      dense_.assign(static_cast<std::size_t>(dims_[0] * dims_[1] * dims_[2]), -1);
    }
  }
  bool near(const Vec3& p, double r) const {
    const auto k = key(p);
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dz = -1; dz <= 1; ++dz)
          for (int i = head({k[0] + dx, k[1] + dy, k[2] + dz}); i >= 0; i = next_[i])
            if ((points_[i] - p).squaredNorm() < r * r) return true;
    return false;
  }
  void add(const Vec3& p) {
    const auto k = key(p);
    int& h = slot(k);
    next_.push_back(h);
    h = static_cast<int>(points_.size());
    points_.push_back(p);
  }

 private:
  using Key = std::array<long, 3>;
  Key key(const Vec3& p) const {
    return {static_cast<long>(std::floor((p.x() - lo_.x()) / cell_)), static_cast<long>(std::floor((p.y() - lo_.y()) / cell_)),
            static_cast<long>(std::floor((p.z() - lo_.z()) / cell_))};
  }
  bool in_dense(const Key& k) const {
    return k[0] >= 0 && k[1] >= 0 && k[2] >= 0 && k[0] < dims_[0] && k[1] < dims_[1] && k[2] < dims_[2];
  }
  long index(const Key& k) const { return (k[0] * dims_[1] + k[1]) * dims_[2] + k[2]; }
  static long pack(const Key& k) { return (k[0] * 73856093L) ^ (k[1] * 19349663L) ^ (k[2] * 83492791L); }
  int head(const Key& k) const {
    if (!dense_.empty() && in_dense(k)) return dense_[index(k)];
    if (hashed_.empty()) return -1;
    const auto it = hashed_.find(pack(k));
    return it == hashed_.end() ? -1 : it->second;
  }
  int& slot(const Key& k) {
    if (!dense_.empty() && in_dense(k)) return dense_[index(k)];
    return hashed_.try_emplace(pack(k), -1).first->second;  // also points a little off the box
  }
  double cell_;
  Vec3 lo_;
  Key dims_{0, 0, 0};
  std::vector<int> dense_;                 ///< first point of each cell (dense mode)
  std::unordered_map<long, int> hashed_;   ///< first point of each cell (hash mode, and strays)
  std::vector<int> next_;                  ///< next point in the same cell
  std::vector<Vec3> points_;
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
    const Box3& box = model.faces[f].bbox;
    SampleGrid grid(Box3(box.min().array() - rmin, box.max().array() + rmin), rmin, cands.size());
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

// Frames fitted to touching vectors on medial edges, vertices and sheet borders (paper eq. 1–2).
#include "frames/medial_frames.h"

#include <algorithm>
#include <memory>

#include "core/parallel.h"

namespace mhx::frames {

namespace {

using Vec3 = Eigen::Vector3d;

/// Inward unit normal of face f at (the foot of) point p.
Vec3 inward_normal(const geometry::ExactGeometry& exact, FaceId f, const Vec3& p) { return -exact.face_normal(f, p); }

std::vector<FaceId> parent_faces(const geometry::BoundaryModel& model, EntityRef e) {
  std::vector<FaceId> out;
  if (e.kind == EntityKind::Edge) {
    for (FaceId f : model.edges[e.index].faces)
      if (f.valid() && std::find(out.begin(), out.end(), f) == out.end()) out.push_back(f);
  } else if (e.kind == EntityKind::Vertex) {
    for (size_t f = 0; f < model.faces.size(); ++f)
      for (VertexId v : model.faces[f].vertices)
        if (v.value == e.index) out.push_back(FaceId(static_cast<int>(f)));
  }
  return out;
}

}  // namespace

std::vector<std::vector<Vec3>> touch_directions(const medial::MedialPoint& p, const geometry::BoundaryModel& model,
                                                const geometry::ExactGeometry& exact, int* level) {
  auto rank = [](EntityKind k) { return k == EntityKind::Vertex ? 2 : k == EntityKind::Edge ? 1 : 0; };
  int best = 0;
  for (const auto& t : p.touches) best = std::max(best, rank(t.entity.kind));
  std::vector<std::vector<Vec3>> out(p.touches.size());
  for (size_t i = 0; i < p.touches.size(); ++i) {
    const auto& t = p.touches[i];
    if (rank(t.entity.kind) != best) continue;  // less constrained than the others: left out
    if (t.entity.kind == EntityKind::Face) {
      const double len = t.vector.norm();
      out[i] = {len > 0 ? Vec3(t.vector / len) : inward_normal(exact, FaceId(t.entity.index), p.position)};
    } else {
      for (FaceId f : parent_faces(model, t.entity)) out[i].push_back(inward_normal(exact, f, p.position + t.vector));
    }
  }
  if (level) *level = best;
  return out;
}

PointFrame fit_point_frame(const medial::MedialObject& mo, int point, const geometry::BoundaryModel& model,
                           const geometry::ExactGeometry& exact) {
  PointFrame pf;
  pf.point = point;
  const auto dirs = touch_directions(mo.points[point], model, exact, &pf.level);
  std::vector<SH9> per_touch;
  if (pf.level == 0) {
    // Eq. (1) per face touch against the other face touches, then eq. (2).
    std::vector<Vec3> all;
    for (const auto& d : dirs)
      if (!d.empty()) all.push_back(d[0]);
    for (size_t i = 0; i < all.size(); ++i) {
      std::vector<Vec3> others;
      for (size_t j = 0; j < all.size(); ++j)
        if (j != i) others.push_back(all[j]);
      per_touch.push_back(fit_frame_per_vector(all[i], others));
    }
  } else {
    // Edge or vertex touches: each one's frame fits its parent faces' normals.
    for (const auto& d : dirs)
      if (!d.empty()) per_touch.push_back(fit_frame_to_vectors(d));
  }
  std::vector<Vec3> used;
  for (const auto& d : dirs) used.insert(used.end(), d.begin(), d.end());
  for (size_t i = 0; i < used.size() && !pf.determined; ++i)
    for (size_t j = i + 1; j < used.size() && !pf.determined; ++j)
      pf.determined = used[i].cross(used[j]).norm() > 1e-3 * used[i].norm() * used[j].norm();
  pf.sh = average_frames(per_touch);
  pf.axes = rotation_from_sh(pf.sh);
  return pf;
}

FrameSet fit_medial_frames(const medial::MedialObject& mo, const geometry::BoundaryModel& model,
                           const geometry::ExactGeometry& exact, int threads) {
  FrameSet fs;
  fs.frame_of_point.assign(mo.points.size(), -1);
  std::vector<int> points;  // in a fixed order: seams, junctions, sheet borders
  auto add = [&](int p) {
    if (p < 0 || fs.frame_of_point[p] >= 0) return;
    fs.frame_of_point[p] = static_cast<int>(points.size());
    points.push_back(p);
  };
  for (const auto& e : mo.edges)
    for (int p : e.polyline) add(p);
  for (const auto& v : mo.vertices) add(v.point);
  // Border vertices of every sheet mesh: edges used by one triangle only.
  for (const auto& s : mo.surfaces) {
    std::vector<std::pair<int, int>> half;
    for (const auto& t : s.triangles)
      for (int k = 0; k < 3; ++k) half.emplace_back(std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3]));
    std::sort(half.begin(), half.end());
    for (size_t i = 0; i < half.size();) {
      size_t j = i;
      while (j < half.size() && half[j] == half[i]) ++j;
      if (j - i == 1) add(s.points[half[i].first]), add(s.points[half[i].second]);
      i = j;
    }
  }
  // One exact-geometry instance per worker (OpenCASCADE's projectors keep state).
  const std::size_t workers = static_cast<std::size_t>(std::max(1, threads));
  std::vector<std::unique_ptr<geometry::ExactGeometry>> clones;
  for (std::size_t w = 1; w < workers; ++w) clones.push_back(exact.clone());
  fs.frames.resize(points.size());
  parallel_for(points.size(), workers, [&](std::size_t w, std::size_t i) {
    fs.frames[i] = fit_point_frame(mo, points[i], model, w == 0 ? exact : *clones[w - 1]);
  });
  return fs;
}

}  // namespace mhx::frames

// Smoothing of the traced pieces, keeping their ends and shared points.
#include "network/tracer.h"

namespace mhx::network::detail {

void Tracer::smooth(size_t first) {
  for (size_t i = first; i < net_.streamlines.size(); ++i) {
    auto& sl = net_.streamlines[i];
    auto& pl = sl.polyline;
    if (pl.size() < 3) continue;
    const SurfaceMesh& m = mesh(sl.surface);
    for (int pass = 0; pass < params_.smoothing; ++pass) {
      std::vector<Vec3> next = pl;
      for (size_t k = 1; k + 1 < pl.size(); ++k) {
        const int t = triangles_[i][k];
        if (t < 0) continue;
        const Vec3 target = 0.5 * pl[k] + 0.25 * (pl[k - 1] + pl[k + 1]);
        const Vec3 move = target - pl[k];
        if (move.norm() == 0) continue;
        const Walk w = walk(m, {t, pl[k]}, move, move.norm());
        next[k] = w.end.x;
        triangles_[i][k] = w.end.triangle;
      }
      pl = std::move(next);
    }
    for (size_t k = 1; k + 1 < pl.size(); ++k)
      if (triangles_[i][k] >= 0) sl.radius[k] = radius_at(m, {triangles_[i][k], pl[k]});
  }
  // A joined end goes where the line it joined now passes.
  for (size_t i = first; i < net_.streamlines.size(); ++i) {
    auto& sl = net_.streamlines[i];
    if (sl.end != LineEnd::Streamline || sl.end_target < 0 || sl.polyline.size() < 2) continue;
    const auto& target = net_.streamlines[sl.end_target];
    Vec3 best = sl.polyline.back();
    double best_d = 1e300, best_r = sl.radius.back();
    for (size_t k = 0; k < target.polyline.size(); ++k) {
      const size_t k1 = std::min(k + 1, target.polyline.size() - 1);
      const Vec3 a = target.polyline[k], ab = target.polyline[k1] - a;
      const double t =
          ab.squaredNorm() > 0 ? std::clamp((sl.polyline.back() - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
      const Vec3 q = a + t * ab;
      if ((q - sl.polyline.back()).norm() < best_d)
        best_d = (q - sl.polyline.back()).norm(), best = q, best_r = (1 - t) * target.radius[k] + t * target.radius[k1];
    }
    sl.polyline.back() = best;
    sl.radius.back() = best_r;
  }
}

}  // namespace mhx::network::detail

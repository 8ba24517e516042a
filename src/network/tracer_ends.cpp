// Ends on the boundary: where the ball radius vanishes, and at the solid's vertices.
#include "network/tracer.h"

namespace mhx::network::detail {

std::optional<Vec3> Tracer::vertex_on(const std::vector<int>& gens, const Vec3& x, double within) const {
  const double on = 1e-9 * model_.diagonal;
  std::optional<Vec3> best;
  double best_d = within;
  for (const auto& v : model_.vertices) {
    const double d = (v.point - x).norm();
    if (d >= best_d) continue;
    const bool all = std::all_of(gens.begin(), gens.end(), [&](int g) {
      const auto f = g >= 0 ? closest_on_generator(mo_.generators[g], model_, exact_, v.point) : std::nullopt;
      return f && (*f - v.point).norm() <= on;
    });
    if (all) best = v.point, best_d = d;
  }
  return best;
}

std::optional<Tracer::BoundaryEnd> Tracer::boundary_end(int piece, const Vec3& dir) const {
  const auto& sl = net_.streamlines[piece];
  const size_t n = sl.polyline.size();
  if (n < 2) return std::nullopt;
  double run = 0;
  size_t k = n - 1;
  while (k > 0 && run < 2 * mo_.spacing) run += (sl.polyline[k] - sl.polyline[k - 1]).norm(), --k;
  if (!(run > 0)) return std::nullopt;
  const double rate = (sl.radius[k] - sl.radius[n - 1]) / run;
  const double r = sl.radius[n - 1];
  if (!(rate > 0.05) || !(r > 0)) return std::nullopt;
  const double ext = std::min(r / rate, 3 * mo_.spacing);
  BoundaryEnd end;
  end.x = end.feet_mid = sl.polyline[n - 1] + ext * dir.normalized();
  const auto gens = generators(sl.surface);
  if (gens[0] >= 0 && gens[1] >= 0) {
    const auto f0 = closest_on_generator(mo_.generators[gens[0]], model_, exact_, end.x);
    const auto f1 = closest_on_generator(mo_.generators[gens[1]], model_, exact_, end.x);
    if (f0 && f1) end.feet_gap = (*f0 - *f1).norm(), end.feet_mid = 0.5 * (*f0 + *f1);
  }
  return end;
}

void Tracer::end_on_boundary(int piece, const Vec3& dir) { end_on_boundary(piece, boundary_end(piece, dir)); }

void Tracer::end_on_boundary(int piece, const std::optional<BoundaryEnd>& end) {
  net_.streamlines[piece].end = LineEnd::Boundary;
  if (!end) return;
  // Where the two generators' feet do not meet along a convex edge, a sheet between a face
  // and a concave edge ending on it runs into the edge's end.
  const auto gs = generators(net_.streamlines[piece].surface);
  Vec3 x = end->x;
  if (end->feet_gap < 0.5 * mo_.spacing)
    x = end->feet_mid;
  else if (const auto v = vertex_on({gs[0], gs[1]}, end->x, 2 * mo_.spacing))
    x = *v;
  push_point_raw(piece, x, exact_.distance_to_boundary_fast(x));
}

}  // namespace mhx::network::detail

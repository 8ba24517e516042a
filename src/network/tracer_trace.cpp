// Tracing one piece along its surface's cross field, and the direction it enters the next
// surface across a seam.
#include "network/tracer.h"

namespace mhx::network::detail {

void Tracer::trace_queue(size_t first) {
  const size_t retraced_before = retraced_.size();
  while (!queue_.empty()) {
    Seed s = queue_.front();
    queue_.pop_front();
    if (static_cast<int>(net_.streamlines.size()) > cap_) {
      net_.streamlines[s.piece].end = LineEnd::Open;
      net_.streamlines[s.piece].why = "too many pieces";
      continue;
    }
    trace(s);
  }
  smooth(first);
  for (size_t k = retraced_before; k < retraced_.size(); ++k) {
    auto& a = net_.streamlines[retraced_[k].first];
    auto& b = net_.streamlines[retraced_[k].second];
    b.polyline.back() = a.polyline.front();
    b.radius.back() = a.radius.front();
    take_reversed(a, b);
  }
}

void Tracer::trace(const Seed& seed) {
  std::vector<Crossing> crossed;
  trace_piece(seed, crossed);
  if (!end_at_first_crossing(seed.piece, crossed))
    for (const auto& c : crossed) net_.crossings.push_back({PieceId(seed.piece), PieceId(c.other), SingularityId(c.line), c.x});
}

void Tracer::trace_piece(const Seed& seed, std::vector<Crossing>& crossed) {
  const int piece = seed.piece;
  const MedialSurfaceId s = net_.streamlines[piece].surface;
  const SurfaceMesh& m = mesh(s);
  const auto& f = field_.surfaces[s.index()];
  const double h = params_.step * m.mean_edge;
  if (!(h > 0)) return;
  SurfacePoint p = seed.start;
  Vec3 dir = seed.direction;
  double travelled = 0;
  if (join_arrival(piece) || retraces_arrival(piece)) return;
  if (try_join(piece, m, p, travelled, crossed) == Join::Ended) return;
  const double max_length = params_.max_length * model_.diagonal;
  int short_steps = 0;
  while (travelled < max_length) {
    const Walk w = cross_field_step(m, f, p, dir, h);
    // Stuck: a walk that gets nowhere, or many in a row that get almost nowhere.
    short_steps = w.length < 0.01 * h ? short_steps + 1 : 0;
    if ((w.length <= 1e-12 * h || short_steps > 20) && !w.border) {
      net_.streamlines[piece].end = LineEnd::Open;
      net_.streamlines[piece].why = "stuck (the walk on the surface makes no progress)";
      return;
    }
    p = w.end;
    dir = w.direction;
    travelled += w.length;
    push_point(piece, p);
    if (w.border) {
      finish_on_border(piece, p, dir);
      return;
    }
    const auto st = singular_triangle_.find({s.value, p.triangle});
    if (st != singular_triangle_.end() && st->second != net_.streamlines[piece].singularity.value) {
      auto& sl = net_.streamlines[piece];
      const Vec3 c =
          sing_.lines[st->second].polyline.size() == 3 ? sing_.lines[st->second].polyline[1] : sl.polyline.back();
      sl.polyline.push_back(c);
      sl.radius.push_back(radius_at(m, {p.triangle, c}));
      triangles_[piece].push_back(p.triangle);
      sl.end = LineEnd::Singularity;
      sl.end_target = st->second;
      return;
    }
    if (try_join(piece, m, p, travelled, crossed) == Join::Ended) return;
  }
  net_.streamlines[piece].end = LineEnd::Open;
  net_.streamlines[piece].why = "longer than the limit";
}

Vec3 Tracer::entry_direction(const SurfaceMesh& m2, const SurfacePoint& p2, int g, const Vec3& x, const Vec3& dir,
                             Vec3& np) const {
  const auto& tri = m2.triangles[p2.triangle];
  Vec3 inward = (m2.positions[tri[0]] + m2.positions[tri[1]] + m2.positions[tri[2]]) / 3 - p2.x;
  const Vec3 n2 = m2.normal[p2.triangle];
  inward -= inward.dot(n2) * n2;
  // The partition surface's normal: the shared touching vector × the trace's direction.
  const auto t = touch_to(g, x);
  Vec3 d2 = inward;
  if (t && t->norm() > 0 && t->normalized().cross(dir).norm() > 0.1) {
    np = t->normalized().cross(dir).normalized();
    const Vec3 c = np.cross(n2);
    if (c.norm() > 0.2) {
      // Of ±c, the one that leads into s2 from its border: towards the bulk of s2's mesh
      // within a few edges of the foot. The foot's triangle alone does not tell: at a
      // corner, or on a sliver along the border, its centroid lies almost along the border,
      // and the sign would follow the last digits of the mesh.
      double side = 0;
      const double reach = 3 * m2.mean_edge;
      for (const Vec3& q : m2.positions)
        if ((q - p2.x).squaredNorm() < reach * reach) side += (q - p2.x).dot(c);
      const bool forward = side != 0 ? side > 0 : c.dot(inward) >= 0;
      d2 = forward ? c : Vec3(-c);
    }
  }
  if (d2.norm() > 0) d2.normalize();
  return d2;
}

}  // namespace mhx::network::detail

// Joins and crossings: a piece within r/3 of another running its way joins it (paper §6,
// "Local control"), one met across is crossed at a shared point, and entering Type-1 lines
// are met the same way.
#include "network/tracer.h"

namespace mhx::network::detail {

void Tracer::bend_towards(Streamline& sl, std::vector<int>& tris, const SurfaceMesh& m, const Vec3& c) {
  const Vec3 delta = c - sl.polyline.back();
  const double g = delta.norm();
  double total = 0;
  for (size_t i = 1; i < sl.polyline.size(); ++i) total += (sl.polyline[i] - sl.polyline[i - 1]).norm();
  const double span = std::min(10 * g, 0.5 * total);
  if (!(span > 0)) return;
  double from_end = 0;
  for (size_t i = sl.polyline.size() - 1; i > 0; --i) {
    if (i + 1 < sl.polyline.size()) from_end += (sl.polyline[i + 1] - sl.polyline[i]).norm();
    if (from_end >= span || (i < tris.size() && tris[i] < 0)) break;
    sl.polyline[i] += (1 - (from_end + g) / (span + g)) * delta;
    if (i < tris.size()) {
      const SurfacePoint on = closest_point(m, sl.polyline[i]);
      sl.polyline[i] = on.x;
      tris[i] = on.triangle;
    }
  }
}

std::optional<size_t> Tracer::crossing_point(int piece, const PointGrid::Entry& hit, double guard) const {
  if (!params_.cross_streamlines) return std::nullopt;
  const auto& sl = net_.streamlines[piece];
  const auto& o = net_.streamlines[hit.piece];
  if (sl.polyline.size() < 2 || o.polyline.size() < 3 || triangles_[hit.piece].size() != o.polyline.size())
    return std::nullopt;
  size_t k = 0;
  double best = 1e300;
  for (size_t i = 0; i < o.polyline.size(); ++i) {
    const double d = (o.polyline[i] - hit.x).squaredNorm();
    if (d < best) best = d, k = i;
  }
  if (k == 0 || k + 1 >= o.polyline.size() || triangles_[hit.piece][k] < 0) return std::nullopt;
  // Near an end of the other line, meeting it is joining it; a piece that goes on across a
  // seam (into its children) has no end there. Near is within the guard, or a quarter of a
  // line shorter than four guards: the sides of a disc's inner square under a small boss
  // are shorter than its balls are large, and their middles are where lines cross them.
  const bool goes_on = o.end == LineEnd::MedialEdge && !o.children.empty();
  if (o.parent.value < 0 && o.end == LineEnd::Singularity) guard = std::min(guard, 0.25 * o.length());
  if ((o.polyline[k] - o.polyline.front()).norm() < guard ||
      (!goes_on && (o.polyline[k] - o.polyline.back()).norm() < guard))
    return std::nullopt;
  const Vec3 d = sl.polyline.back() - sl.polyline[sl.polyline.size() - 2];
  const Vec3 t = o.polyline[k + 1] - o.polyline[k - 1];
  if (d.norm() == 0 || t.norm() == 0) return std::nullopt;
  if (std::abs(d.normalized().dot(t.normalized())) > std::cos(kPi / 4)) return std::nullopt;
  return k;
}

Tracer::Join Tracer::try_join(int piece, const SurfaceMesh& m, SurfacePoint& p, double travelled,
                              std::vector<Crossing>& crossed) {
  auto& sl = net_.streamlines[piece];
  const double r = join_radius(m, p);
  const Vec3 start = sl.polyline.front();
  const double guard = 2 * r + 3 * m.mean_edge;
  // Singular points of this surface (other than its own, until it has gone far).
  for (const auto& [key, l] : singular_triangle_) {
    if (key.first != sl.surface.value) continue;
    if (l == sl.singularity.value && travelled < 2 * guard) continue;
    const Vec3 c = singular_point(l);
    const double gap = (c - p.x).norm();
    const double capture = capture_radius(l, r);
    // Heading for another singular point: captured within a cone around the direction.
    const bool heading =
        l != sl.singularity.value && gap < params_.singular_capture * travelled && sl.polyline.size() >= 2 &&
        (p.x - sl.polyline[sl.polyline.size() - 2]).normalized().dot((c - p.x) / gap) > std::cos(kPi / 4);
    if ((gap < capture && (l != sl.singularity.value || (c - start).norm() > guard || travelled > 2 * guard)) || heading) {
      if (heading && gap >= capture) bend_towards(sl, triangles_[piece], m, c);
      sl.polyline.push_back(c);
      sl.radius.push_back(radius_at(m, {key.second, c}));
      triangles_[piece].push_back(key.second);
      sl.end = LineEnd::Singularity;
      sl.end_target = l;
      return Join::Ended;
    }
  }
  const auto* hit = grid_.nearest(sl.surface, p.x, r, [&](const PointGrid::Entry& e) {
    if (e.piece == piece) return false;
    const auto& other = net_.streamlines[e.piece];
    if (e.index >= other.polyline.size()) return false;  // cut off when its piece ended at a crossing
    if (other.polyline.size() == 1 && other.end == LineEnd::Streamline)
      return false;  // a root found to be another line (join_arrival): its stub is gone
    for (const auto& c : crossed)
      if (c.other == e.piece && (e.x - c.x).norm() < guard) return false;  // the line just crossed
    // Siblings from the same singularity start together, and lines ending at it arrive
    // there: not a join near the start.
    const bool at_own = other.singularity.value == sl.singularity.value ||
                        (other.end == LineEnd::Singularity && other.end_target == sl.singularity.value);
    if (at_own && (e.x - start).norm() < guard) return false;
    if (other.parent.value == sl.parent.value && sl.parent.value >= 0 && (e.x - start).norm() < guard) return false;
    return true;
  });
  if (const Join j = meet_entering_line(piece, m, p, r, guard, crossed); j != Join::None) return j;
  if (!hit) return Join::None;
  // Reaching the first stretch of another singular point's streamline is reaching that point.
  const auto& other = net_.streamlines[hit->piece];
  if (other.parent.value < 0 && other.singularity.value >= 0 && other.singularity.value != sl.singularity.value &&
      sing_.lines[other.singularity.value].type == SingularityType::Type2 && other.polyline.size() >= 2 &&
      (hit->x - other.polyline.front()).norm() <= (other.polyline[1] - other.polyline.front()).norm() * 1.01) {
    // Not from farther than that point captures traces (see above): go on towards it.
    const double capture = capture_radius(other.singularity.value, r);
    if (capture < r && (other.polyline.front() - p.x).norm() > capture) return Join::None;
    sl.polyline.push_back(other.polyline.front());
    sl.radius.push_back(other.radius.front());
    triangles_[piece].push_back(-1);
    sl.end = LineEnd::Singularity;
    sl.end_target = other.singularity.value;
    return Join::Ended;
  }
  if (const auto c = crossing_point(piece, *hit, guard)) {
    auto& o = net_.streamlines[hit->piece];
    // Not yet: the trace goes on until it reaches the line, so that it crosses where the
    // two meet rather than jumping up to r sideways onto the line's nearest point.
    const double reach = params_.step * m.mean_edge;
    double gap = 1e300;
    for (size_t k : {*c - 1, *c})
      gap = std::min(gap, (closest_on_segment(p.x, o.polyline[k], o.polyline[k + 1]) - p.x).norm());
    if (gap > reach) return Join::None;
    // Through it: both lines share the crossing point, which smoothing keeps in place.
    const int tri = triangles_[hit->piece][*c];
    triangles_[hit->piece][*c] = -1;
    p = {tri, o.polyline[*c]};
    sl.polyline.push_back(p.x);
    sl.radius.push_back(o.radius[*c]);
    triangles_[piece].push_back(-1);
    crossed.push_back({hit->piece, -1, p.x, sl.polyline.size() - 1, *c, tri});
    return Join::Crossed;
  }
  sl.polyline.push_back(hit->x);
  sl.radius.push_back(hit->radius);
  triangles_[piece].push_back(-1);
  sl.end = LineEnd::Streamline;
  sl.end_target = hit->piece;
  return Join::Ended;
}

Tracer::Join Tracer::meet_entering_line(int piece, const SurfaceMesh& m, SurfacePoint& p, double r, double guard,
                                        std::vector<Crossing>& crossed) {
  auto& sl = net_.streamlines[piece];
  const Vec3 start = sl.polyline.front();
  const auto* hit = line_grid_.nearest(sl.surface, p.x, r, [&](const PointGrid::Entry& e) {
    if ((e.x - start).norm() < guard) return false;
    for (const auto& c : crossed)
      if (c.line == e.piece && (e.x - c.x).norm() < guard) return false;
    return true;
  });
  if (!hit) return Join::None;
  const auto& line = sing_.lines[hit->piece].polyline;
  const size_t k = hit->index;
  const Vec3 x = line[k];
  const bool inner =
      k > 0 && k + 1 < line.size() && (x - line.front()).norm() >= guard && (x - line.back()).norm() >= guard;
  const Vec3 d =
      sl.polyline.size() >= 2 ? Vec3(sl.polyline.back() - sl.polyline[sl.polyline.size() - 2]) : Vec3::Zero();
  const Vec3 t = inner ? Vec3(line[k + 1] - line[k - 1]) : Vec3::Zero();
  const bool across = params_.cross_streamlines && inner && d.norm() > 0 && t.norm() > 0 &&
                      std::abs(d.normalized().dot(t.normalized())) <= std::cos(kPi / 4);
  const SurfacePoint on = closest_point(m, x);
  sl.polyline.push_back(x);
  sl.radius.push_back(radius_at(m, on));
  triangles_[piece].push_back(-1);
  if (across) {
    p = {on.triangle, x};
    Crossing c;
    c.line = hit->piece;
    c.x = x;
    c.index = sl.polyline.size() - 1;
    crossed.push_back(c);
    return Join::Crossed;
  }
  sl.end = LineEnd::Singularity;
  sl.end_target = hit->piece;
  return Join::Ended;
}

bool Tracer::join_arrival(int piece) {
  auto& sl = net_.streamlines[piece];
  if (sl.parent.value >= 0 || sl.polyline.size() < 2) return false;
  const Vec3 c = sl.polyline.front();
  const Vec3 out = (sl.polyline[1] - c).normalized();
  for (size_t i = 0; i < net_.streamlines.size(); ++i) {
    const auto& other = net_.streamlines[i];
    if (static_cast<int>(i) == piece || other.end != LineEnd::Singularity || other.end_target != sl.singularity.value ||
        other.surface != sl.surface || other.polyline.size() < 3)
      continue;
    // The direction it arrives from, over its last few points (its last step may be a snap).
    const Vec3 from =
        other.polyline[other.polyline.size() - std::min<size_t>(5, other.polyline.size())] - other.polyline.back();
    // The separatrix traced from the other end: within 45° of this root, and nearer to it
    // than to any sibling root (a capture bends the arriving line's last stretch).
    if (from.norm() <= 0) continue;
    const double cos_this = from.normalized().dot(out);
    bool nearest = true;
    for (const PieceId sib_id : net_.roots[sl.singularity.value]) {
      const int sib = sib_id.value;
      const auto& o = net_.streamlines[sib];
      if (sib == piece || o.polyline.size() < 2) continue;
      if (from.normalized().dot((o.polyline[1] - o.polyline.front()).normalized()) > cos_this) nearest = false;
    }
    if (nearest && cos_this > std::cos(45 * kPi / 180)) {
      // It is that line: this root keeps only the singular point, where the other ends.
      sl.polyline.resize(1);
      sl.radius.resize(1);
      triangles_[piece].resize(1);
      sl.end = LineEnd::Streamline;
      sl.end_target = static_cast<int>(i);
      return true;
    }
  }
  return false;
}

bool Tracer::retraces_arrival(int piece) {
  auto& sl = net_.streamlines[piece];
  if (sl.polyline.size() > 3) return false;
  for (size_t i = 0; i < net_.streamlines.size(); ++i) {
    const auto& o = net_.streamlines[i];
    if (static_cast<int>(i) == piece || o.surface != sl.surface || o.end != LineEnd::Streamline ||
        o.end_target != piece || o.polyline.size() < 2)
      continue;
    sl.end = LineEnd::Streamline;
    sl.end_target = static_cast<int>(i);
    retraced_.emplace_back(piece, static_cast<int>(i));
    return true;
  }
  return false;
}

bool Tracer::end_at_first_crossing(int piece, const std::vector<Crossing>& crossed) {
  auto& sl = net_.streamlines[piece];
  if (crossed.empty() || sl.end != LineEnd::Open) return false;
  // The lines crossed after the first are not crossed after all: their points move again.
  for (size_t i = 1; i < crossed.size(); ++i)
    if (crossed[i].other >= 0) triangles_[crossed[i].other][crossed[i].other_index] = crossed[i].other_triangle;
  const size_t n = crossed.front().index + 1;
  sl.polyline.resize(n);
  sl.radius.resize(n);
  triangles_[piece].resize(n);
  sl.end = crossed.front().other >= 0 ? LineEnd::Streamline : LineEnd::Singularity;
  sl.end_target = crossed.front().other >= 0 ? crossed.front().other : crossed.front().line;
  sl.why.clear();
  return true;
}

}  // namespace mhx::network::detail

// Continuation across seams: a piece reaching its sheet's border on a medial edge goes on into
// the sheets there that share its generators (paper §6, "Boundary association"); pieces along
// a seam are snapped onto it and get the points where others crossed it.
#include "network/tracer.h"

namespace mhx::network::detail {

void Tracer::snap_to_seams() {
  std::set<int> snapped;
  for (size_t i = 0; i < net_.streamlines.size(); ++i) {
    auto& sl = net_.streamlines[i];
    if (!sl.along_seam || sl.parent.value < 0) continue;
    const auto gs = generators(sl.surface);
    if (std::all_of(sl.associated.begin(), sl.associated.end(), [&](GeneratorId g) { return g.value == gs[0] || g.value == gs[1]; }))
      continue;
    const int e = net_.streamlines[sl.parent.value].end_target;
    if (e < 0 || net_.streamlines[sl.parent.value].end != LineEnd::MedialEdge) continue;
    for (size_t k = 1; k + 1 < sl.polyline.size(); ++k) {
      const auto f = foot_on_medial_edge(mo_, mo_.edges[e], sl.polyline[k]);
      if (!f || (f->point - sl.polyline[k]).norm() > 0.5 * sl.radius[k]) continue;
      sl.polyline[k] = f->point;
      sl.radius[k] = exact_.distance_to_boundary_fast(f->point);
      snapped.insert(static_cast<int>(i));
    }
  }
  for (const auto& [a, b] : retraced_) {
    const bool from_b = snapped.count(b) > 0;
    if (!from_b && !snapped.count(a)) continue;
    take_reversed(net_.streamlines[from_b ? a : b], net_.streamlines[from_b ? b : a]);
  }
}

void Tracer::pin_seam_crossings() {
  std::set<int> pinned;
  for (size_t i = 0; i < net_.streamlines.size(); ++i) {
    if (!net_.streamlines[i].along_seam || net_.streamlines[i].parent.value < 0) continue;
    const int seam = net_.streamlines[net_.streamlines[i].parent.value].end_target;
    const double near = mesh(net_.streamlines[i].surface).mean_edge;
    for (size_t j = 0; j < net_.streamlines.size(); ++j) {
      auto& sl = net_.streamlines[i];
      const auto& o = net_.streamlines[j];
      if (j == i || seam < 0 || o.end != LineEnd::MedialEdge || o.end_target != seam || o.children.empty() ||
          o.polyline.empty() || sl.polyline.size() < 2)
        continue;
      const Vec3 x = o.polyline.back();
      if ((x - sl.polyline.front()).norm() < near || (x - sl.polyline.back()).norm() < near) continue;
      size_t at = 0;
      double best = 1e300;
      for (size_t k = 0; k + 1 < sl.polyline.size(); ++k) {
        const double d = (closest_on_segment(x, sl.polyline[k], sl.polyline[k + 1]) - x).norm();
        if (d < best) best = d, at = k + 1;
      }
      if (best > near || std::any_of(sl.polyline.begin(), sl.polyline.end(), [&](const Vec3& p) { return p == x; }))
        continue;
      if (triangles_[i].size() == sl.polyline.size())  // kept in step while traced; pinned here
        triangles_[i].insert(triangles_[i].begin() + static_cast<std::ptrdiff_t>(at), -1);
      sl.polyline.insert(sl.polyline.begin() + static_cast<std::ptrdiff_t>(at), x);
      sl.radius.insert(sl.radius.begin() + static_cast<std::ptrdiff_t>(at), o.radius.back());
      pinned.insert(static_cast<int>(i));
    }
  }
  for (const auto& [a, b] : retraced_) {
    if (pinned.count(a))
      take_reversed(net_.streamlines[b], net_.streamlines[a]);
    else if (pinned.count(b))
      take_reversed(net_.streamlines[a], net_.streamlines[b]);
  }
}

void Tracer::carry_on(int piece, int g) {
  const auto& sl = net_.streamlines[piece];
  if (sl.polyline.size() < 2) return;
  const SurfaceMesh& m = mesh(sl.surface);
  const Vec3 x = sl.polyline.back();
  const SurfacePoint p{closest_point(m, x).triangle, x};
  if (p.triangle < 0) return;
  const Vec3 d = x - sl.polyline[sl.polyline.size() - 2];
  if (d.norm() == 0) return;
  finish_on_border(piece, p, d.normalized(), g);
}

SurfacePoint Tracer::nearest_on(MedialSurfaceId s2, const Vec3& x, EndNearest& near) {
  if (x != near.x) return closest_point(mesh(s2), x);
  auto& q = near.points[s2.index()];
  if (!q) q = closest_point(mesh(s2), near.x);
  return *q;
}

Tracer::SeamHit Tracer::seam_reached(MedialSurfaceId s, const SurfacePoint& p, double reach, EndNearest& near) {
  SeamHit hit;
  hit.x = p.x;
  for (MedialEdgeId eid : mo_.surfaces[s.index()].edges) {
    const auto q = foot_on_medial_edge(mo_, mo_.edges[eid.index()], p.x);
    if (q && (q->point - p.x).norm() < hit.distance)
      hit.distance = (q->point - p.x).norm(), hit.edge = eid, hit.x = q->point, hit.tangent = q->tangent;
  }
  const SeamHit none{MedialEdgeId(), 1e300, p.x, Vec3::Zero()};
  if (!hit.edge.valid() || hit.distance > reach) return none;
  // A medial edge more than twice as far as another surface that is not on it is not the seam
  // the piece reached: that one is a seam the medial stage kept no edge for (the sheets meet
  // tangentially there), and the edge's foot lies off to one side.
  if (hit.distance <= 2 * mesh(s).mean_edge) return hit;
  const auto& on_edge = mo_.edges[hit.edge.index()].surfaces;
  for (size_t k = 0; k < mo_.surfaces.size(); ++k) {
    const MedialSurfaceId s2(static_cast<int>(k));
    if (s2 == s || std::find(on_edge.begin(), on_edge.end(), s2) != on_edge.end()) continue;
    const SurfacePoint q = nearest_on(s2, p.x, near);
    if (q.triangle >= 0 && (q.x - p.x).norm() < 0.5 * hit.distance) return none;
  }
  return hit;
}

std::vector<MedialSurfaceId> Tracer::sheets_beyond_edgeless_border(int piece, const SurfacePoint& p, const Vec3& dir,
                                                                   double r, double reach, EndNearest& near) {
  const MedialSurfaceId s = net_.streamlines[piece].surface;
  const SurfaceMesh& m = mesh(s);
  // Near the boundary the surface's mesh stops short of it (its last ring of balls is still a
  // little away from the convex edge): the piece ends there, unless its radius does not fall,
  // or going on to zero radius would not reach where its two generators meet (their feet
  // there farther apart than the ball is large), and another surface comes this close. That
  // is a seam the medial stage did not keep as a medial edge, where the nearest entity
  // changes along one smooth sheet (a face ending at a cylinder it is tangent to, or at a
  // concave edge).
  const bool near_boundary = r < params_.boundary_band * mo_.spacing;
  const auto end = near_boundary ? boundary_end(piece, dir) : std::nullopt;
  if (end && end->feet_gap <= std::max(mo_.spacing, r)) {
    end_on_boundary(piece, end);
    return {};
  }
  // The surfaces that come nearest (within a mesh edge of the nearest): the sheet the piece's
  // own goes on into there, not others that merely come within reach.
  std::vector<std::pair<double, MedialSurfaceId>> close;
  for (size_t k = 0; k < mo_.surfaces.size(); ++k) {
    const MedialSurfaceId s2(static_cast<int>(k));
    if (s2 == s || !has_field(s2)) continue;
    const SurfacePoint q = nearest_on(s2, p.x, near);
    if (q.triangle < 0 || (q.x - p.x).norm() > reach) continue;
    // Near the boundary, where the sheets meeting there all come close, only the one the
    // surface goes on smoothly into.
    if (near_boundary && p.triangle >= 0 && std::abs(m.normal[p.triangle].dot(mesh(s2).normal[q.triangle])) < 0.85)
      continue;
    close.push_back({(q.x - p.x).norm(), s2});
  }
  const double nearest = close.empty() ? 0 : std::min_element(close.begin(), close.end())->first;
  std::vector<MedialSurfaceId> next;
  for (const auto& [d, s2] : close)
    if (d <= nearest + m.mean_edge) next.push_back(s2);
  if (next.empty() && near_boundary) {
    end_on_boundary(piece, end);
  } else if (next.empty()) {
    net_.streamlines[piece].end = LineEnd::Open;
    net_.streamlines[piece].why = "a border away from every seam, far from the boundary";
  }
  return next;
}

std::pair<SurfacePoint, Vec3> Tracer::entry_start(MedialSurfaceId s2, const SurfacePoint& p2, const Vec3& d2) {
  const SurfaceMesh& m2 = mesh(s2);
  const auto& f2 = field_.surfaces[s2.index()];
  SurfacePoint in = p2;
  for (double k : {0.5, 1.0, 2.0}) {
    in = closest_point(m2, p2.x + k * m2.mean_edge * d2);
    const Vec3 c = cross_direction(m2, f2, in, d2);
    const Vec3& nt = m2.normal[in.triangle];
    const Vec3 c2 = nt.cross(c);
    std::vector<Vec3> options{c, c2, Vec3(-c2), Vec3(-c)};
    std::sort(options.begin(), options.end(), [&](const Vec3& a, const Vec3& b) { return a.dot(d2) > b.dot(d2); });
    for (const Vec3& o : options) {
      if (o.squaredNorm() == 0 || o.dot(d2) < 0) continue;
      const Walk probe = walk(m2, in, o, m2.mean_edge);
      if (!probe.border || probe.length >= 0.5 * m2.mean_edge) return {in, o};
    }
  }
  return {in, d2};
}

int Tracer::entered_before(int piece, MedialSurfaceId s2, const Vec3& x2, bool once_more, double r) const {
  // Crossing where a piece already crossed into s2 (a trace looping around a junction, or two
  // reaching the same seam point) joins that piece instead of tracing it again. Carried on
  // once more, only at the same point: another piece that entered a little way along the seam
  // has its own end segments there, not this one's. So too for a piece of another partition
  // surface that entered across another medial edge (where two seams meet): joined to it,
  // this piece's strips would stop at its seam.
  const double mean_edge = meshes_[s2.index()]->mean_edge;
  const double near = once_more ? mean_edge : std::max(params_.join_distance * r, mean_edge);
  const int seam = net_.streamlines[piece].end_target;
  int again = -1;
  const auto it = crossings_.find(s2.value);
  if (it == crossings_.end()) return again;
  for (const auto& c : it->second) {
    const bool elsewhere = c.seam >= 0 && seam >= 0 && c.seam != seam &&
                           net_.streamlines[c.piece].partition.value != net_.streamlines[piece].partition.value;
    if ((c.x - x2).norm() < (elsewhere ? mean_edge : near)) again = c.piece;
  }
  return again;
}

Tracer::Across Tracer::continue_across(int piece, MedialSurfaceId s2, const SeamCrossing& c, EndNearest& near,
                                       int& joined_to) {
  const bool once_more = c.only_generator >= 0;
  const SurfacePoint p2 = nearest_on(s2, c.x, near);
  const std::vector<int> shared = shared_generators(s2, c.assoc, c.x, p2.triangle >= 0 ? p2.x : c.x, c.r);
  if (shared.empty()) return Across::Skipped;
  if (!has_field(s2)) {
    // The trace has nowhere to go on: a dangling end of the network.
    const int id = new_piece(net_.streamlines[piece].singularity.value, piece, s2);
    net_.streamlines[piece].children.push_back(PieceId(id));
    net_.streamlines[id].associated = ids_of<GeneratorId>(shared);
    push_point_raw(id, c.x, c.r);
    net_.streamlines[id].end = LineEnd::Open;
    net_.streamlines[id].why = "continues into a surface without a cross field";
    return Across::Traced;
  }
  if (p2.triangle < 0 || (p2.x - c.x).norm() > c.reach) return Across::Skipped;
  if (const int again = entered_before(piece, s2, p2.x, once_more, c.r); again >= 0) {
    joined_to = again;
    return Across::Skipped;
  }
  if (generation(piece) >= kMaxGenerations) {
    net_.streamlines[piece].end = LineEnd::Open;
    net_.streamlines[piece].why = "too many seam crossings";
    return Across::Stopped;
  }
  Vec3 np = Vec3::Zero();
  const SurfaceMesh& m2 = mesh(s2);
  const Vec3 d2 = entry_direction(m2, p2, shared.front(), c.x, c.dir, np);
  if (d2.norm() == 0) return Across::Skipped;
  // Setting off along the seam (within 25°): the partition surface follows the seam there.
  // Its strips go on with the generators shared across it, without the sheet's others: the
  // partition plane is no guide along the seam. A generator carried on once more along a seam
  // the piece already goes on along is taken by that continuation (their strips follow the
  // seam together).
  const bool along = c.seam.edge.valid() && std::abs(d2.dot(c.seam.tangent)) > std::cos(25 * kPi / 180);
  if (along && once_more) {
    const auto& kids = net_.streamlines[piece].children;
    const auto k =
        std::find_if(kids.begin(), kids.end(), [&](PieceId id) { return net_.streamlines[id.index()].along_seam; });
    if (k != kids.end()) {
      add_generator(net_.streamlines[k->index()].associated, c.only_generator);
      given_.insert(k->value);
      return Across::Traced;
    }
  }
  const int id = new_piece(net_.streamlines[piece].singularity.value, piece, s2);
  net_.streamlines[piece].children.push_back(PieceId(id));
  net_.streamlines[id].associated = ids_of<GeneratorId>(shared);
  net_.streamlines[id].along_seam = along;
  if (!along && np.norm() > 0) add_smooth_generators(s2, p2.x, d2, np, net_.streamlines[id].associated);
  crossings_[s2.value].push_back({p2.x, id, net_.streamlines[piece].end_target});
  push_point_raw(id, c.x, c.radius);
  push_point(id, p2);
  // Go on from a little way in (on the border, and at corners, the triangle is ambiguous),
  // along the field's branch nearest d2 that leads into the surface.
  const auto [in, go] = entry_start(s2, p2, d2);
  push_point(id, in);
  queue_.push_back({id, in, go});
  return Across::Traced;
}

void Tracer::finish_on_border(int piece, const SurfacePoint& p, const Vec3& dir, int only_generator) {
  const MedialSurfaceId s = net_.streamlines[piece].surface;
  const SurfaceMesh& m = mesh(s);
  const double r = radius_at(m, p);
  const bool once_more = only_generator >= 0;  // carried on once more, onto that generator only
  if (once_more && r < params_.boundary_radius * mo_.spacing) return;
  if (r < params_.boundary_radius * mo_.spacing) {
    end_on_boundary(piece, dir);
    return;
  }
  const double reach = std::max(3 * mo_.spacing, 0.5 * r);
  EndNearest near{p.x, std::vector<std::optional<SurfacePoint>>(mo_.surfaces.size())};
  const SeamHit seam = seam_reached(s, p, reach, near);
  std::vector<MedialSurfaceId> next;
  if (seam.edge.valid()) {
    next = mo_.edges[seam.edge.index()].surfaces;
    add_sheets_past_concave_feet(values(mo_.edges[seam.edge.index()].generators), seam.x, r, next);
  } else if (once_more) {
    return;
  } else {
    next = sheets_beyond_edgeless_border(piece, p, dir, r, reach, near);
    if (next.empty()) return;
  }
  // A continuation that cannot get into its surface (it meets the border at once) stops
  // here rather than bouncing between the surfaces at a junction.
  if (!once_more && net_.streamlines[piece].parent.value >= 0 && net_.streamlines[piece].length() < 0.25 * m.mean_edge) {
    net_.streamlines[piece].end = LineEnd::Open;
    net_.streamlines[piece].why = "stuck at a seam (its continuation met the border at once)";
    return;
  }
  net_.streamlines[piece].end = LineEnd::MedialEdge;
  net_.streamlines[piece].end_target = seam.edge.value;
  // The piece and its continuations meet exactly on the seam, so that their partition
  // strips share their end lines (a gap there leaves the cut open).
  SeamCrossing c{seam.x, exact_.distance_to_boundary_fast(seam.x), r, reach, dir, seam,
                 once_more ? std::vector<int>{only_generator} : values(net_.streamlines[piece].associated), only_generator};
  if (once_more) {
    c.x = p.x;  // the piece's end, on the seam already
  } else if ((c.x - p.x).norm() > 0) {
    push_point_raw(piece, c.x, c.radius);
  }
  std::set<MedialSurfaceId> taken;
  for (const PieceId k : net_.streamlines[piece].children) taken.insert(net_.streamlines[k.index()].surface);
  int joined_to = -1;
  for (MedialSurfaceId s2 : next) {
    if (s2 == s || (once_more && taken.count(s2))) continue;
    if (continue_across(piece, s2, c, near, joined_to) == Across::Stopped) return;
  }
  if (once_more || !net_.streamlines[piece].children.empty()) return;
  if (joined_to >= 0) {
    // Joined where the other piece entered: the line jumps onto it there.
    const auto& other = net_.streamlines[joined_to];
    push_point_raw(piece, other.polyline.front(), other.radius.front());
    net_.streamlines[piece].end = LineEnd::Streamline;
    net_.streamlines[piece].end_target = joined_to;
  } else {
    net_.streamlines[piece].end = LineEnd::Open;
    net_.streamlines[piece].why = "no surface to continue into at the seam";
  }
}

void Tracer::add_sheets_past_concave_feet(const std::vector<int>& seam, const Vec3& x, double r,
                                          std::vector<MedialSurfaceId>& next) {
  std::vector<int> concave;
  for (int g : seam)
    if (mo_.generators[g].kind != EntityKind::Face && !mo_.generators[g].members.empty()) concave.push_back(g);
  if (concave.empty()) return;
  const double near = 2 * mo_.spacing;
  for (size_t k = 0; k < mo_.surfaces.size(); ++k) {
    const MedialSurfaceId s2(static_cast<int>(k));
    if (!has_field(s2) || std::find(next.begin(), next.end(), s2) != next.end()) continue;
    // One of its generators is a face that a concave generator of the seam bounds, touched
    // from x at the same foot; the other is the seam's.
    bool ends_here = false;
    for (int i = 0; i < 2 && !ends_here; ++i) {
      const int g = generators(s2)[i], other = generators(s2)[1 - i];
      if (g < 0 || !std::binary_search(seam.begin(), seam.end(), other)) continue;
      for (int e : concave)
        if (bounds(e, g) && same_foot(e, g, x, r)) ends_here = true;
    }
    if (!ends_here) continue;
    const SurfacePoint q = closest_point(mesh(s2), x);
    if (q.triangle >= 0 && (q.x - x).norm() <= near) next.push_back(s2);
  }
}

}  // namespace mhx::network::detail

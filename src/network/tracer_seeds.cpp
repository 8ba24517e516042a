// Seeds of the line network: separatrices at Type-2 points, streamlines around the ends of
// Type-1 lines carried by medial edges, entering Type-1 lines projected onto their generators,
// and the cuts where a carried line leaves its edge (paper §6, "Streamlines").
#include "network/tracer.h"

namespace mhx::network::detail {

void Tracer::seed_type2(int l) {
  const auto& line = sing_.lines[l];
  const MedialSurfaceId s = line.surface;
  if (!has_field(s)) return;
  const SurfaceMesh& m = mesh(s);
  const auto& f = field_.surfaces[s.index()];
  const auto& tri = m.triangles[line.triangle];
  const Vec3 c = (m.positions[tri[0]] + m.positions[tri[1]] + m.positions[tri[2]]) / 3;
  const Vec3 n = m.normal[line.triangle];
  if (n.squaredNorm() == 0) return;
  const int count = std::clamp(4 - line.index, 1, 8);
  net_.seeded_ends[l] = 1;
  const Vec3 e1 = (m.positions[tri[1]] - m.positions[tri[0]]).normalized();
  const Vec3 e2 = n.cross(e1);
  const double rho = 1.5 * m.mean_edge + line.extent;
  constexpr int kSamples = 144;
  std::vector<double> g(kSamples, 1e300);
  std::vector<Walk> w(kSamples);
  for (int i = 0; i < kSamples; ++i) {
    const double phi = 2 * kPi * i / kSamples;
    w[i] = walk(m, {line.triangle, c}, std::cos(phi) * e1 + std::sin(phi) * e2, rho);
    if (w[i].border) continue;
    const Vec3 radial = w[i].direction;
    const Vec3 cd = cross_direction(m, f, w[i].end, radial);
    if (cd.squaredNorm() == 0) continue;
    const Vec3& nt = m.normal[w[i].end.triangle];
    g[i] = std::atan2(radial.cross(cd).dot(nt), radial.dot(cd));
  }
  // Zero crossings of g where it varies smoothly: eight samples in a row, monotone and away
  // from the ±π/4 jumps (where the nearest branch switches and interpolation blurs it).
  // Along the circle the radial direction turns by 2π and the cross by 2π·index/4, so g
  // falls overall (by 3π/2 at +1/4, 5π/2 at −1/4) and each falling zero is a separatrix;
  // rising ones are blur next to a jump.
  std::vector<double> zeros_by_trend[2];
  auto at = [&](int i) { return g[((i % kSamples) + kSamples) % kSamples]; };
  for (int i = 0; i < kSamples; ++i) {
    const double a = at(i), b = at(i + 1);
    bool falling = true, rising = true;
    for (int k = i - 3; k <= i + 3; ++k) {
      falling = falling && at(k) >= at(k + 1) && std::abs(at(k)) < 0.2 * kPi;
      rising = rising && at(k) <= at(k + 1) && std::abs(at(k)) < 0.2 * kPi;
    }
    if ((falling && a >= 0 && b < 0) || (rising && a <= 0 && b > 0)) {
      const double t = a == b ? 0 : a / (a - b);
      zeros_by_trend[falling ? 0 : 1].push_back(2 * kPi * (i + t) / kSamples);
    }
  }
  std::vector<double> zeros = zeros_by_trend[0];
  std::vector<double> phis = zeros;
  if (static_cast<int>(zeros.size()) != count) {
    ++net_.fallback_seeds;
    const double phi0 = zeros.empty() ? 0 : zeros.front();
    phis.clear();
    for (int k = 0; k < count; ++k) phis.push_back(phi0 + 2 * kPi * k / count);
  }
  const auto& gens = generators(s);
  for (double phi : phis) {
    const Walk start = walk(m, {line.triangle, c}, std::cos(phi) * e1 + std::sin(phi) * e2, rho);
    const int id = new_piece(l, -1, s);
    auto& p = net_.streamlines[id];
    p.partition = PartitionId(net_.partitions++);
    for (int gi : gens)
      if (gi >= 0) p.associated.emplace_back(gi);
    std::sort(p.associated.begin(), p.associated.end());
    push_point(id, {line.triangle, c});
    push_point(id, start.end);
    net_.roots[l].push_back(PieceId(id));
    if (start.border) {
      finish_on_border(id, start.end, start.direction);
      continue;
    }
    queue_.push_back({id, start.end, start.direction});
  }
}

const SingularityLine* Tracer::type1_ending_at(const Vec3& x, bool entering) const {
  const double tol = 1e-6 * mo_.spacing;
  const SingularityLine* found = nullptr;
  for (const auto& o : sing_.lines)
    if (o.type == SingularityType::Type1 && o.surface.valid() == entering && !o.polyline.empty() &&
        ((o.polyline.front() - x).norm() <= tol || (o.polyline.back() - x).norm() <= tol))
      found = &o;
  return found;
}

void Tracer::project_entering_type1(int l) {
  const auto& line = sing_.lines[l];
  for (const GeneratorId g : mo_.surfaces[line.surface.index()].generators)
    if (g.valid()) net_.line_partitions[l].emplace_back(g, PartitionId(net_.partitions++));
  if (line.polyline.size() < 2 || !has_field(line.surface)) return;
  const Vec3 end = line.polyline.back();
  if (type1_ending_at(end, false)) return;
  const SurfaceMesh& m = mesh(line.surface);
  const SurfacePoint p = closest_point(m, end);
  if (p.triangle < 0 || radius_at(m, p) < params_.boundary_radius * mo_.spacing) return;
  const Vec3 dir = (end - line.polyline[line.polyline.size() - 2]).normalized();
  for (const auto& [g, partition] : net_.line_partitions[l]) {
    const int id = new_piece(l, -1, line.surface);
    net_.streamlines[id].partition = partition;
    net_.streamlines[id].associated = {g};
    push_point_raw(id, end, radius_at(m, p));
    finish_on_border(id, p, dir);
  }
}

std::pair<SurfacePoint, Walk> Tracer::step_in(const SurfaceMesh& m, const Vec3& x, const Vec3& d) {
  SurfacePoint q;
  Walk probe;
  for (double k : {0.5, 1.0, 2.0, 3.0}) {
    q = closest_point(m, x + k * m.mean_edge * d);
    probe = walk(m, q, d, 2 * m.mean_edge);
    if (!probe.border) break;
  }
  return {q, probe};
}

void Tracer::seed_carried_type1(int l) {
  const auto& line = sing_.lines[l];
  const auto& e = mo_.edges[line.edge.index()];
  if (line.polyline.size() < 2) return;
  // The generators around the line, with their partition ids (shared by both ends).
  const Vec3 mid = line.polyline[line.polyline.size() / 2];
  int mid_point = -1;
  double best = 1e300;
  for (int pi : e.polyline) {
    const double d = (mo_.points[pi].position - mid).norm();
    if (d < best) best = d, mid_point = pi;
  }
  if (mid_point < 0) return;
  std::vector<std::pair<int, int>> parts;  // (generator, partition)
  for (const auto& t : mo_.points[mid_point].touches) {
    const auto it = gen_of_.find({static_cast<int>(t.entity.kind), t.entity.index});
    if (it == gen_of_.end()) continue;
    if (std::none_of(parts.begin(), parts.end(), [&](const auto& q) { return q.first == it->second; }))
      parts.emplace_back(it->second, net_.partitions++);
  }
  for (const auto& [g, partition] : parts) net_.line_partitions[l].emplace_back(GeneratorId(g), PartitionId(partition));
  auto& sheets = net_.sheet_partitions[l];
  sheets = sheet_partitions(line, mo_.points[mid_point].position, static_cast<int>(parts.size()));
  const std::set<MedialSurfaceId> own(e.surfaces.begin(), e.surfaces.end());
  for (int side = 0; side < 2; ++side) {
    const Vec3 end = side == 0 ? line.polyline.front() : line.polyline.back();
    const Vec3 inner = side == 0 ? line.polyline[1] : line.polyline[line.polyline.size() - 2];
    // The medial vertex at this end.
    MedialVertexId vid;
    double vd = 1e300;
    for (MedialVertexId v : e.ends) {
      if (!v.valid()) continue;
      const double d = (mo_.points[mo_.vertices[v.index()].point].position - end).norm();
      if (d < vd) vd = d, vid = v;
    }
    if (!vid.valid() || vd > 4 * mo_.spacing) {  // ends on the boundary, or enters a surface
      const size_t first = net_.streamlines.size();
      seed_transition(l, parts, end, inner);
      // The sheet partitions are bounded there by the line entering one of them, or by the
      // streamline just started across it. That one goes to both faces of its sheet: the
      // regions on either side of the sheet end at the cut through the section there.
      const SingularityLine* entering = type1_ending_at(end, true);
      for (auto& sp : sheets) {
        if (entering && entering->surface == sp.surface)
          sp.line[side] = SingularityId(static_cast<int>(entering - sing_.lines.data()));
        for (size_t k = first; k < net_.streamlines.size(); ++k)
          if (net_.streamlines[k].surface == sp.surface) sp.piece[side] = PieceId(static_cast<int>(k));
        if (sp.piece[side].valid())
          for (int g : generators(sp.surface))
            if (g >= 0) add_generator(net_.streamlines[sp.piece[side].index()].associated, g);
      }
      continue;
    }
    const Vec3 vpos = mo_.points[mo_.vertices[vid.index()].point].position;
    const Vec3 tau = (end - inner).normalized();
    ++net_.seeded_ends[l];
    std::set<MedialSurfaceId> around;
    for (MedialEdgeId ve : mo_.vertices[vid.index()].edges)
      for (MedialSurfaceId s : mo_.edges[ve.index()].surfaces)
        if (!own.count(s) && has_field(s)) around.insert(s);
    for (const auto& [g, partition] : parts) {
      const auto t = touch_to(g, vpos);
      if (!t || t->norm() == 0) continue;
      const Vec3 tk = t->normalized();
      const Vec3 nk = tau.cross(tk);
      if (nk.norm() < 1e-6) continue;
      // The surface at the vertex holding g where the partition plane cuts a direction into it.
      double best_score = -1;
      Seed chosen;
      MedialSurfaceId chosen_s;
      Vec3 chosen_n;
      for (MedialSurfaceId s : around) {
        const auto gs = generators(s);
        if (gs[0] != g && gs[1] != g) continue;
        const SurfaceMesh& m = mesh(s);
        const SurfacePoint p = closest_point(m, vpos);
        if (p.triangle < 0 || (p.x - vpos).norm() > 3 * mo_.spacing) continue;
        Vec3 d = nk.normalized().cross(m.normal[p.triangle]);
        if (d.norm() < 0.2) continue;  // the surface is nearly the partition plane itself
        d.normalize();
        if (d.dot(tau + tk) < 0) d = -d;
        if (std::abs(d.dot(tau)) > 0.95) continue;  // along the line itself
        const auto [q, probe] = step_in(m, vpos, d);
        if (probe.border && probe.length < m.mean_edge) continue;  // the plane leaves the surface at once
        const double score = probe.length / (2 * m.mean_edge) + d.dot(tau + tk);
        if (score > best_score) best_score = score, chosen = {-1, q, d}, chosen_s = s, chosen_n = nk.normalized();
      }
      if (!chosen_s.valid()) continue;
      const int id = new_piece(l, -1, chosen_s);
      auto& piece = net_.streamlines[id];
      piece.partition = PartitionId(partition);
      piece.associated = {GeneratorId(g)};
      add_smooth_generators(chosen_s, chosen.start.x, chosen.direction, chosen_n, piece.associated);
      net_.streamlines[id].polyline.push_back(vpos);
      net_.streamlines[id].radius.push_back(mo_.points[mo_.vertices[vid.index()].point].radius);
      triangles_[id].push_back(-1);
      push_point(id, chosen.start);
      net_.roots[l].push_back(PieceId(id));
      chosen.piece = id;
      queue_.push_back(chosen);
    }
    for (auto& sp : sheets)
      if ((sp.piece[side] = PieceId(seed_along_edge(l, sp, vid, line.edge))).valid()) net_.roots[l].push_back(sp.piece[side]);
  }
}

std::vector<SheetPartition> Tracer::sheet_partitions(const SingularityLine& line, const Vec3& x, int touching) {
  const int extra = 4 - line.index - touching;
  if (extra <= 0) return {};
  std::vector<std::pair<double, MedialSurfaceId>> gaps;
  for (MedialSurfaceId s : mo_.edges[line.edge.index()].surfaces) {
    const auto gs = generators(s);
    if (gs[0] < 0 || gs[1] < 0) continue;
    const auto t0 = touch_to(gs[0], x), t1 = touch_to(gs[1], x);
    if (!t0 || !t1 || t0->norm() == 0 || t1->norm() == 0) continue;
    gaps.emplace_back(std::acos(std::clamp(t0->normalized().dot(t1->normalized()), -1.0, 1.0)), s);
  }
  std::sort(gaps.begin(), gaps.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<SheetPartition> out;
  for (size_t k = 0; k < gaps.size() && static_cast<int>(k) < extra && gaps[k].first > kPi / 2; ++k) {
    SheetPartition sp;
    sp.surface = gaps[k].second;
    sp.partition = PartitionId(net_.partitions++);
    out.push_back(sp);
  }
  return out;
}

int Tracer::seed_along_edge(int l, const SheetPartition& sp, MedialVertexId v, MedialEdgeId own) {
  const auto gs = generators(sp.surface);
  for (MedialEdgeId ve : mo_.vertices[v.index()].edges) {
    const auto& ed = mo_.edges[ve.index()];
    if (ve == own || std::find(ed.surfaces.begin(), ed.surfaces.end(), sp.surface) == ed.surfaces.end()) continue;
    const bool forward = ed.ends[0] == v;
    if ((!forward && ed.ends[1] != v) || ed.ends[forward ? 1 : 0].valid() || ed.polyline.size() < 2) continue;
    std::vector<int> across;
    for (const GeneratorId id : ed.generators)
      if (const int g = id.value; g != gs[0] && g != gs[1]) across.push_back(g);
    const auto far = mo_.points[forward ? ed.polyline.back() : ed.polyline.front()].position;
    const auto corner = vertex_on(values(ed.generators), far, std::numeric_limits<double>::infinity());
    if (across.empty() || !corner) continue;
    const int id = new_piece(l, -1, sp.surface);
    auto& piece = net_.streamlines[id];
    piece.partition = sp.partition;
    piece.associated = ids_of<GeneratorId>(across);
    piece.edge = ve;
    const auto& vp = mo_.points[mo_.vertices[v.index()].point];
    push_point_raw(id, vp.position, vp.radius);
    for (size_t k = 0; k < ed.polyline.size(); ++k) {
      const auto& p = mo_.points[ed.polyline[forward ? k : ed.polyline.size() - 1 - k]];
      if ((p.position - vp.position).norm() > 1e-9 * model_.diagonal) push_point_raw(id, p.position, p.radius);
    }
    push_point_raw(id, *corner, 0);
    piece.end = LineEnd::Boundary;
    for (size_t k = 0; k < piece.polyline.size(); ++k) grid_.add(sp.surface, piece.polyline[k], id, piece.radius[k], k);
    return id;
  }
  return -1;
}

void Tracer::seed_transition(int l, const std::vector<std::pair<int, int>>& parts, const Vec3& end, const Vec3& inner) {
  const auto& e = mo_.edges[sing_.lines[l].edge.index()];
  const double tol = 1e-6 * mo_.spacing;
  const SingularityLine* entering = type1_ending_at(end, true);
  if (!entering) return;
  const auto into = generators(entering->surface);
  const Vec3 tau = (end - inner).normalized();
  double r_end = 0;
  for (int pi : e.polyline)
    if ((mo_.points[pi].position - end).norm() <= tol) r_end = mo_.points[pi].radius;
  for (const auto& [g, partition] : parts) {
    if (g == into[0] || g == into[1]) continue;
    const auto tg = touch_to(g, end);
    if (!tg || tg->norm() == 0) continue;
    const Vec3 n = tau.cross(tg->normalized());
    if (n.norm() < 1e-6) continue;
    for (MedialSurfaceId s : e.surfaces) {
      const auto gs = generators(s);
      if (s == entering->surface || (gs[0] != g && gs[1] != g) || !has_field(s)) continue;
      const auto tx = touch_to(gs[0] == g ? gs[1] : gs[0], end);
      if (!tx || tx->norm() == 0) continue;
      const Vec3 bis = tg->normalized() + tx->normalized();
      Vec3 d = bis - bis.dot(tau) * tau;
      if (d.norm() < 1e-6) continue;
      d.normalize();
      const SurfaceMesh& m = mesh(s);
      const auto [q, probe] = step_in(m, end, d);
      if (q.triangle < 0 || (probe.border && probe.length < m.mean_edge)) continue;
      const int id = new_piece(l, -1, s);
      auto& piece = net_.streamlines[id];
      piece.partition = PartitionId(partition);
      piece.associated = {GeneratorId(g)};
      add_smooth_generators(s, q.x, d, n.normalized(), piece.associated);
      piece.polyline.push_back(end);
      piece.radius.push_back(r_end);
      triangles_[id].push_back(-1);
      push_point(id, q);
      queue_.push_back({id, q, d});
    }
  }
}

}  // namespace mhx::network::detail

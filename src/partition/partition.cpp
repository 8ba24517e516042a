// Boundary lines by exact projection; partition surfaces as ruled strips.
#include "partition/partition.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <unordered_map>

#include "network/lookup.h"
#include "network/surface_mesh.h"

namespace mhx::partition {

namespace {

/// Adds the strip between `line` and its feet `feet` (same length) to surface `ps`.
void add_strip(PartitionSurface& ps, const std::vector<Vec3>& line, const std::vector<Vec3>& feet, double tiny) {
  const int base = static_cast<int>(ps.points.size());
  const int n = static_cast<int>(line.size());
  for (int i = 0; i < n; ++i) ps.points.push_back(line[i]);
  for (int i = 0; i < n; ++i) ps.points.push_back(feet[i]);
  auto add = [&](int a, int b, int c) {
    const double area = 0.5 * (ps.points[b] - ps.points[a]).cross(ps.points[c] - ps.points[a]).norm();
    if (area <= tiny) return;
    ps.triangles.push_back({a, b, c});
    ps.area += area;
  };
  for (int i = 0; i + 1 < n; ++i) {
    const int m0 = base + i, m1 = base + i + 1, b0 = base + n + i, b1 = base + n + i + 1;
    // Split each quad along its shorter diagonal.
    if ((ps.points[m0] - ps.points[b1]).squaredNorm() < (ps.points[m1] - ps.points[b0]).squaredNorm()) {
      add(m0, m1, b1);
      add(m0, b1, b0);
    } else {
      add(m0, m1, b0);
      add(m1, b1, b0);
    }
  }
}

/// Whether segment pq pierces triangle abc: p and q strictly on opposite sides of its plane
/// and the crossing point strictly inside it (margins relative to the sizes involved).
bool pierces(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  const double area2 = n.norm();
  if (!(area2 > 0)) return false;
  const Vec3 u = n / area2;
  const double dp = (p - a).dot(u), dq = (q - a).dot(u);
  const double margin = 1e-6 * std::max((q - p).norm(), std::sqrt(area2));
  if (!((dp > margin && dq < -margin) || (dp < -margin && dq > margin))) return false;
  const Vec3 x = p + (dp / (dp - dq)) * (q - p);
  const double w0 = (c - b).cross(x - b).dot(n) / (area2 * area2);
  const double w1 = (a - c).cross(x - c).dot(n) / (area2 * area2);
  const double w2 = 1 - w0 - w1;
  const double inside = 1e-3;  // keep off the edges: surfaces meet along shared lines
  return w0 > inside && w1 > inside && w2 > inside;
}

}  // namespace

std::vector<std::pair<PartitionId, PartitionId>> find_crossings(const std::vector<PartitionSurface>& surfaces,
                                                                double cell) {
  struct Tri {
    PartitionId surface;
    Vec3 v[3];
  };
  std::vector<Tri> tris;
  for (const auto& ps : surfaces)
    for (const auto& t : ps.triangles) tris.push_back({ps.id, {ps.points[t[0]], ps.points[t[1]], ps.points[t[2]]}});
  auto key = [](int i, int j, int k) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(i)) * 73856093u) ^
           (static_cast<std::uint64_t>(static_cast<std::uint32_t>(j)) * 19349663u) ^
           (static_cast<std::uint64_t>(static_cast<std::uint32_t>(k)) * 83492791u);
  };
  std::unordered_map<std::uint64_t, std::vector<int>> grid;
  auto cells_of = [&](const Tri& t, auto fn) {
    Vec3 lo = t.v[0].cwiseMin(t.v[1]).cwiseMin(t.v[2]), hi = t.v[0].cwiseMax(t.v[1]).cwiseMax(t.v[2]);
    const Eigen::Vector3i a = (lo / cell).array().floor().cast<int>(), b = (hi / cell).array().floor().cast<int>();
    for (int i = a.x(); i <= b.x(); ++i)
      for (int j = a.y(); j <= b.y(); ++j)
        for (int k = a.z(); k <= b.z(); ++k) fn(key(i, j, k));
  };
  for (size_t t = 0; t < tris.size(); ++t) cells_of(tris[t], [&](std::uint64_t k) { grid[k].push_back(static_cast<int>(t)); });
  std::set<std::pair<PartitionId, PartitionId>> out;
  for (size_t t = 0; t < tris.size(); ++t) {
    std::set<int> near;
    cells_of(tris[t], [&](std::uint64_t k) {
      for (int u : grid[k])
        if (tris[u].surface != tris[t].surface) near.insert(u);
    });
    for (int u : near) {
      const auto key2 = std::minmax(tris[t].surface, tris[u].surface);
      if (out.count(key2)) continue;
      for (int e = 0; e < 3; ++e)
        if (pierces(tris[t].v[e], tris[t].v[(e + 1) % 3], tris[u].v[0], tris[u].v[1], tris[u].v[2])) {
          out.insert(key2);
          break;
        }
    }
  }
  return {out.begin(), out.end()};
}

namespace {

/// A strip border segment that ends inside the solid.
struct OpenSegment {
  PartitionId surface;  ///< partition surface id
  int strip = -1;     ///< index into that surface's strips
  bool line = false;  ///< on the strip's medial line (else an end segment)
  double length = 0, distance = 0;
  Vec3 a = Vec3::Zero(), b = Vec3::Zero(), middle = Vec3::Zero();
};

/// Every border segment of every strip (medial-line pieces and the two end segments; the
/// boundary line lies on the boundary) whose middle is farther than `tolerance` from the
/// solid's boundary and from every other strip.
std::vector<OpenSegment> open_segments(const std::vector<PartitionSurface>& surfaces,
                                       const geometry::ExactGeometry& exact, double tolerance, double cell) {
  struct Tri {
    int strip;
    Vec3 v[3];
  };
  std::vector<Tri> tris;
  struct Segment {
    Vec3 a, b;
    int strip;
    OpenSegment info;
  };
  std::vector<Segment> borders;
  int strip_id = 0;
  for (const auto& ps : surfaces)
    for (size_t k = 0; k < ps.strips.size(); ++k, ++strip_id) {
      const auto& st = ps.strips[k];
      const size_t n = st.line.size();
      OpenSegment info;
      info.surface = ps.id;
      info.strip = static_cast<int>(k);
      for (size_t i = 0; i + 1 < n; ++i) {
        tris.push_back({strip_id, {st.line[i], st.line[i + 1], st.feet[i + 1]}});
        tris.push_back({strip_id, {st.line[i], st.feet[i + 1], st.feet[i]}});
        info.line = true;
        borders.push_back({st.line[i], st.line[i + 1], strip_id, info});
      }
      if (n >= 2) {
        info.line = false;
        borders.push_back({st.line.front(), st.feet.front(), strip_id, info});
        borders.push_back({st.line.back(), st.feet.back(), strip_id, info});
      }
    }
  using Key = std::array<int, 3>;
  auto key_of = [&](const Vec3& x) {
    const Eigen::Vector3i k = (x / cell).array().floor().cast<int>();
    return Key{k.x(), k.y(), k.z()};
  };
  std::map<Key, std::vector<int>> grid;
  for (size_t t = 0; t < tris.size(); ++t) {
    const Tri& tr = tris[t];
    const Vec3 lo = tr.v[0].cwiseMin(tr.v[1]).cwiseMin(tr.v[2]).array() - tolerance;
    const Vec3 hi = tr.v[0].cwiseMax(tr.v[1]).cwiseMax(tr.v[2]).array() + tolerance;
    const Key a = key_of(lo), b = key_of(hi);
    for (int i = a[0]; i <= b[0]; ++i)
      for (int j = a[1]; j <= b[1]; ++j)
        for (int k = a[2]; k <= b[2]; ++k) grid[{i, j, k}].push_back(static_cast<int>(t));
  }
  std::vector<OpenSegment> out;
  for (const Segment& sg : borders) {
    const double len = (sg.b - sg.a).norm();
    if (len == 0) continue;
    // The segment's middle: its ends are shared with neighbouring segments.
    const Vec3 m = 0.5 * (sg.a + sg.b);
    double d = exact.distance_to_boundary_fast(m);
    if (d <= tolerance) continue;
    if (const auto it = grid.find(key_of(m)); it != grid.end())
      for (int t : it->second) {
        if (tris[t].strip == sg.strip) continue;
        d = std::min(d, (network::closest_on_triangle(m, tris[t].v[0], tris[t].v[1], tris[t].v[2]) - m).norm());
        if (d <= tolerance) break;
      }
    if (d <= tolerance) continue;
    OpenSegment o = sg.info;
    o.length = len;
    o.distance = d;
    o.a = sg.a;
    o.b = sg.b;
    o.middle = m;
    out.push_back(o);
  }
  return out;
}

}  // namespace

Partition::OpenBorder open_border(const std::vector<PartitionSurface>& surfaces, const geometry::ExactGeometry& exact,
                                  double tolerance, double cell) {
  Partition::OpenBorder out;
  out.tolerance = tolerance;
  for (const auto& o : open_segments(surfaces, exact, tolerance, cell)) {
    out.length += o.length;
    out.segments.push_back({o.a, o.b, o.surface, o.line});
    if (o.distance > out.worst) out.worst = o.distance, out.worst_at = o.middle, out.worst_surface = o.surface;
  }
  return out;
}

namespace {

/// Boundary lines and strips of every streamline piece and of the lines' own partition
/// surfaces; `piece_of_strip`: which piece each strip projects, (partition id, strip index).
struct Projected {
  Partition partition;
  std::map<std::pair<PartitionId, int>, PieceId> piece_of_strip;
};

class Projector {
 public:
  Projector(const medial::MedialObject& mo, const network::LineNetwork& net, const geometry::BoundaryModel& model,
            const geometry::ExactGeometry& exact, Projected& out)
      : mo_(mo), net_(net), model_(model), exact_(exact), out_(out),
        tiny_(1e-14 * model.diagonal * model.diagonal) {}

  /// The feet of `line` on `generator` into bl; returns the points that have one. With the
  /// line's ball radii, a nearest point farther than twice the radius (Partition::off_feet) is
  /// no touching vector's foot and is left out too.
  /// `seam`: feet to use instead at the line's first and last points (see seam_feet).
  std::vector<Vec3> project(const std::vector<Vec3>& line, GeneratorId generator, BoundaryLine& bl,
                            const std::vector<double>* radius = nullptr,
                            const std::array<std::optional<Vec3>, 2>& seam = {}) {
    std::vector<Vec3> kept;
    for (size_t k = 0; k < line.size(); ++k) {
      const Vec3& x = line[k];
      auto foot = network::closest_on_generator(mo_.generators[generator.index()], model_, exact_, x);
      if (k == 0 && seam[0]) foot = seam[0];
      if (k + 1 == line.size() && k > 0 && seam[1]) foot = seam[1];
      if (!foot) {
        ++out_.partition.missing_feet;
        continue;
      }
      if (radius && (*foot - x).norm() > 2 * (*radius)[k] + mo_.spacing) {
        ++out_.partition.off_feet;
        continue;
      }
      kept.push_back(x);
      bl.points.push_back(*foot);
      bl.index.push_back(static_cast<int>(k));
    }
    return kept;
  }

  /// Adds a strip to partition `id` (one with no boundary line of its own: a sheet partition's).
  void add(PartitionId id, SingularityId singularity, Strip st) {
    if (!id.valid() || id.value >= net_.partitions) return;
    auto& ps = out_.partition.surfaces[id.index()];
    if (!ps.singularity.valid()) ps.singularity = singularity;
    add_strip(ps, st.line, st.feet, tiny_);
    ps.strips.push_back(std::move(st));
  }

  void record(BoundaryLine bl, const std::vector<Vec3>& line_kept) {
    if (bl.points.size() < 2) return;
    if (bl.partition.valid() && bl.partition.value < net_.partitions) {
      const auto& ps = out_.partition.surfaces[bl.partition.index()];
      if (bl.streamline.valid()) out_.piece_of_strip[{ps.id, static_cast<int>(ps.strips.size())}] = bl.streamline;
      add(bl.partition, bl.singularity, {line_kept, bl.points});
    }
    out_.partition.boundary_lines.push_back(std::move(bl));
  }

 private:
  const medial::MedialObject& mo_;
  const network::LineNetwork& net_;
  const geometry::BoundaryModel& model_;
  const geometry::ExactGeometry& exact_;
  Projected& out_;
  double tiny_;
};

/// At a seam a piece and its continuation may run to different generators, one a face and the
/// other a concave edge (or corner) bounding it, whose feet from the seam point nearly agree:
/// the medial edge's sample lies a little off the true seam, where they would coincide. Their
/// strips' end segments there then leave a thin wedge open. The foot on the face moves to the
/// other's foot, which lies on the face's closure too, so that both end segments are one.
/// Returns those feet: (piece, generator, 0 first point / 1 last point) → foot.
std::map<std::array<int, 3>, Vec3> seam_feet(const medial::MedialObject& mo, const network::LineNetwork& net,
                                             const geometry::BoundaryModel& model,
                                             const geometry::ExactGeometry& exact) {
  std::map<std::array<int, 3>, Vec3> out;
  auto foot = [&](int g, const Vec3& x) { return network::closest_on_generator(mo.generators[g], model, exact, x); };
  const double on = 1e-9 * model.diagonal;
  for (size_t i = 0; i < net.streamlines.size(); ++i) {
    const auto& sl = net.streamlines[i];
    if (sl.end != network::LineEnd::MedialEdge || sl.polyline.size() < 2) continue;
    const Vec3 x = sl.polyline.back();
    const double r = sl.radius.back();
    for (const PieceId child : sl.children) {
      const int c = child.value;
      const auto& ch = net.streamlines[c];
      if (ch.polyline.size() < 2 || (ch.polyline.front() - x).norm() > on) continue;
      for (const GeneratorId g_id : sl.associated) {
        const int g = g_id.value;
        if (std::count(ch.associated.begin(), ch.associated.end(), GeneratorId(g))) continue;
        for (const GeneratorId g2_id : ch.associated) {
          const int g2 = g2_id.value;
          if (std::count(sl.associated.begin(), sl.associated.end(), GeneratorId(g2))) continue;
          const auto fp = foot(g, x), fc = foot(g2, x);
          if (!fp || !fc || (*fp - *fc).norm() >= 0.25 * r) continue;
          // The one that lies on the other's generator too is where both go.
          if (const auto back = foot(g, *fc); back && (*back - *fc).norm() <= on)
            out[{static_cast<int>(i), g, 1}] = *fc;
          else if (const auto fwd = foot(g2, *fp); fwd && (*fwd - *fp).norm() <= on)
            out[{c, g2, 0}] = *fp;
        }
      }
    }
    // With several continuations the piece's foot went where the last one's is: the others'
    // feet near it go there too, where it lies on their generator's closure: a foot moved to the
    // corner at an edge's end, with the face along that edge keeping its own foot up the edge,
    // would leave the wedge between the two end segments open.
    for (const GeneratorId g_id : sl.associated) {
      const int g = g_id.value;
      const auto moved = out.find({static_cast<int>(i), g, 1});
      if (moved == out.end()) continue;
      const Vec3 f = moved->second;
      for (const PieceId child : sl.children) {
        const int c = child.value;
        const auto& ch = net.streamlines[c];
        if (ch.polyline.size() < 2 || (ch.polyline.front() - x).norm() > on) continue;
        for (const GeneratorId g2_id : ch.associated) {
          const int g2 = g2_id.value;
          if (std::count(sl.associated.begin(), sl.associated.end(), GeneratorId(g2))) continue;
          const auto it = out.find({c, g2, 0});
          const auto fc = it != out.end() ? std::optional<Vec3>(it->second) : foot(g2, x);
          if (!fc || (*fc - f).norm() <= on || (*fc - f).norm() >= 0.25 * r) continue;
          if (const auto back = foot(g2, f); back && (*back - f).norm() <= on) out[{c, g2, 0}] = f;
        }
      }
    }
  }
  return out;
}

/// The piece tracing the same medial line as `piece` the other way (each ending on the other,
/// on one surface, the one's points the other's reversed: a piece the network let take the
/// line of one that ended on it before it was traced), or -1.
int retraced_twin(const network::LineNetwork& net, int piece) {
  const auto& a = net.streamlines[piece];
  if (a.end != network::LineEnd::Streamline || a.end_target < 0) return -1;
  const auto& b = net.streamlines[a.end_target];
  if (b.end != network::LineEnd::Streamline || b.end_target != piece || b.surface != a.surface ||
      a.polyline.size() != b.polyline.size() || a.polyline.size() < 2)
    return -1;
  return a.polyline.front() == b.polyline.back() && a.polyline.back() == b.polyline.front() ? a.end_target : -1;
}

/// An earlier piece that `piece` runs along all the way, or -1: on the same surface, both joined
/// to the same piece, every point of this one within a third of its ball radius of the other's
/// line (the network's join distance, paper r/3). Next to a seam, the separatrices of a singular
/// point may all run into the piece that entered its sheet there at once (several of one
/// point's separatrices, within 30° of each other): one line traced several times.
int traced_before(const network::LineNetwork& net, int piece) {
  const auto& a = net.streamlines[piece];
  if (a.end != network::LineEnd::Streamline || a.end_target < 0 || a.polyline.size() < 2) return -1;
  auto distance_to_line = [](const Vec3& x, const std::vector<Vec3>& line) {
    double d = 1e300;
    for (size_t k = 0; k + 1 < line.size(); ++k) d = std::min(d, (network::closest_on_segment(x, line[k], line[k + 1]) - x).norm());
    return d;
  };
  for (int j = 0; j < piece; ++j) {
    const auto& b = net.streamlines[j];
    if (b.surface != a.surface || b.end != network::LineEnd::Streamline || b.end_target != a.end_target ||
        b.polyline.size() < 2)
      continue;
    bool along = true;
    for (size_t k = 0; k < a.polyline.size() && along; ++k)
      along = distance_to_line(a.polyline[k], b.polyline) <= a.radius[k] / 3;
    if (along) return j;
  }
  return -1;
}

/// The earlier piece on the medial line of `piece` (its retraced twin, or one it runs along all
/// the way), or -1.
int earlier_on_its_line(const network::LineNetwork& net, int piece) {
  const int twin = retraced_twin(net, piece);
  return twin >= 0 && twin < piece ? twin : traced_before(net, piece);
}

/// The strip of a sheet partition (network::SheetPartition), or none when it is not bounded at
/// both ends of its line by a curve running to the boundary. The sheet between the line L and
/// the convex edge R it runs to is bounded at L's ends by curves C0 and C1, from L's ends to
/// points E0, E1 of R. It is taken as the ruled strip from the path E0 → C0 → L → C1 → E1 to
/// R, each point of the path joined to its nearest point of R (kept moving on from E0 towards
/// E1): on a flat sheet those segments lie in it, and the strip's border is the four curves
/// themselves, which the neighbouring partition surfaces share.
std::optional<Strip> sheet_strip(const medial::MedialObject& mo, const network::Singularities& sing,
                                const network::LineNetwork& net, const geometry::BoundaryModel& model,
                                const geometry::ExactGeometry& exact, int l, const network::SheetPartition& sp) {
  const auto& line = sing.lines[l].polyline;
  if (line.size() < 2) return std::nullopt;
  std::array<const std::vector<Vec3>*, 2> bound{};
  for (int side = 0; side < 2; ++side) {
    const Vec3& end = side == 0 ? line.front() : line.back();
    const std::vector<Vec3>* c = nullptr;
    if (sp.piece[side].valid() && net.streamlines[sp.piece[side].index()].end == network::LineEnd::Boundary)
      c = &net.streamlines[sp.piece[side].index()].polyline;
    else if (sp.line[side].valid())
      c = &sing.lines[sp.line[side].index()].polyline;
    if (!c || c->size() < 2 || (c->front() - end).norm() > 1e-9 * model.diagonal ||
        exact.distance_to_boundary_fast(c->back()) > 0.5 * mo.spacing)
      return std::nullopt;
    bound[side] = c;
  }
  // The convex edge between the sheet's two faces, if there is one.
  const auto gs = mo.surfaces[sp.surface.index()].generators;
  EdgeId convex;
  if (gs[0].valid() && gs[1].valid() && mo.generators[gs[0].index()].kind == EntityKind::Face &&
      mo.generators[gs[1].index()].kind == EntityKind::Face) {
    const auto& f0 = mo.generators[gs[0].index()].members;
    const auto& f1 = mo.generators[gs[1].index()].members;
    for (size_t e = 0; e < model.edges.size() && !convex.valid(); ++e) {
      const auto& fa = model.edges[e].faces;
      if (!fa[0].valid() || !fa[1].valid()) continue;
      const bool joins = (std::count(f0.begin(), f0.end(), fa[0].value) && std::count(f1.begin(), f1.end(), fa[1].value)) ||
                         (std::count(f0.begin(), f0.end(), fa[1].value) && std::count(f1.begin(), f1.end(), fa[0].value));
      if (joins) convex = EdgeId(static_cast<int>(e));
    }
  }
  const Vec3 e0 = bound[0]->back(), e1 = bound[1]->back();
  const Vec3 chord = e1 - e0;
  if (chord.squaredNorm() == 0) return std::nullopt;
  Strip st;
  for (auto it = bound[0]->rbegin(); it != bound[0]->rend(); ++it) st.line.push_back(*it);
  st.line.insert(st.line.end(), line.begin() + 1, line.end() - 1);
  st.line.insert(st.line.end(), bound[1]->begin(), bound[1]->end());
  double along = 0;  // how far along E0 → E1 the last foot is
  Vec3 last = e0;
  for (size_t i = 0; i < st.line.size(); ++i) {
    Vec3 x = last;
    if (i == 0) {
      x = e0;
    } else if (i + 1 == st.line.size()) {
      x = e1;
    } else if (convex.valid()) {
      if (const auto foot = exact.project_to_edge(convex, st.line[i])) {
        const double t = (foot->point - e0).dot(chord) / chord.squaredNorm();
        if (t >= along && t <= 1) x = foot->point, along = t;
      }
    }
    st.feet.push_back(last = x);
  }
  return st;
}

/// `earlier`: per piece, the earlier piece on its medial line (earlier_on_its_line), or -1.
void project_network(const medial::MedialObject& mo, const network::Singularities& sing,
                     const network::LineNetwork& net, const geometry::BoundaryModel& model,
                     const geometry::ExactGeometry& exact, const std::vector<int>& earlier, Projector& projector) {
  const auto seams = seam_feet(mo, net, model, exact);
  auto seam = [&](int piece, int g, int end) -> std::optional<Vec3> {
    const auto it = seams.find({piece, g, end});
    return it == seams.end() ? std::nullopt : std::optional<Vec3>(it->second);
  };
  for (size_t i = 0; i < net.streamlines.size(); ++i) {
    const auto& sl = net.streamlines[i];
    if (sl.polyline.size() < 2) continue;
    const int twin = earlier[i];
    for (const GeneratorId g : sl.associated) {
      // Of two pieces on one medial line, the later one's strips onto the generators the
      // earlier one has would lie on the earlier one's: two partition faces in one place.
      if (twin >= 0) {
        const auto& ta = net.streamlines[twin].associated;
        if (std::count(ta.begin(), ta.end(), g)) continue;
      }
      BoundaryLine bl;
      bl.streamline = PieceId(static_cast<int>(i));
      bl.singularity = sl.singularity;
      bl.generator = g;
      bl.partition = sl.partition;
      const int id = static_cast<int>(i);
      const auto kept =
          projector.project(sl.polyline, g, bl, &sl.radius, {seam(id, g.value, 0), seam(id, g.value, 1)});
      projector.record(std::move(bl), kept);
    }
  }
  for (size_t l = 0; l < sing.lines.size() && l < net.line_partitions.size(); ++l) {
    for (const auto& [g, pid] : net.line_partitions[l]) {
      BoundaryLine bl;
      bl.singularity = SingularityId(static_cast<int>(l));
      bl.generator = g;
      bl.partition = pid;
      const auto kept = projector.project(sing.lines[l].polyline, g, bl);
      projector.record(std::move(bl), kept);
    }
  }
  for (size_t l = 0; l < sing.lines.size() && l < net.sheet_partitions.size(); ++l)
    for (const auto& sp : net.sheet_partitions[l])
      if (auto st = sheet_strip(mo, sing, net, model, exact, static_cast<int>(l), sp))
        projector.add(sp.partition, SingularityId(static_cast<int>(l)), std::move(*st));
}

/// A piece projected onto one of its sheet's generators only (the other would put a dihedral
/// angle into the partition surface, paper §6) leaves the surface ending at its medial line.
/// Where no other partition surface goes on from that line (over half its length), the
/// surface cannot close a region: the piece is to be projected onto the sheet's other
/// generator too, dihedral and all. Only where that generator is touched all along (every
/// foot one ball radius away, else the strip would not be the sweep of touching vectors).
/// Returns those (piece, generator) pairs, with the feet.
struct Closing {
  PieceId piece;
  GeneratorId generator;
  std::vector<Vec3> feet;
};
std::vector<Closing> closings(const medial::MedialObject& mo, const network::LineNetwork& net,
                              const geometry::BoundaryModel& model, const geometry::ExactGeometry& exact,
                              const Projected& projected, double tolerance, double cell) {
  std::map<PieceId, double> open_line;  // piece → open length of its medial line
  for (const auto& o : open_segments(projected.partition.surfaces, exact, tolerance, cell))
    if (o.line)
      if (const auto it = projected.piece_of_strip.find({o.surface, o.strip}); it != projected.piece_of_strip.end())
        open_line[it->second] += o.length;
  std::vector<Closing> out;
  for (const auto& [i, open] : open_line) {
    const auto& sl = net.streamlines[i.index()];
    if (!sl.surface.valid() || open < 0.5 * sl.length()) continue;
    for (const GeneratorId g : mo.surfaces[sl.surface.index()].generators) {
      if (!g.valid() || std::count(sl.associated.begin(), sl.associated.end(), g)) continue;
      Closing c{i, g, {}};
      bool touched = true;
      for (size_t k = 0; k < sl.polyline.size() && touched; ++k) {
        const auto foot = network::closest_on_generator(mo.generators[g.index()], model, exact, sl.polyline[k]);
        touched = foot && std::abs((*foot - sl.polyline[k]).norm() - sl.radius[k]) <= 0.02 * sl.radius[k] + 0.1 * mo.spacing;
        if (touched) c.feet.push_back(*foot);
      }
      if (touched) out.push_back(std::move(c));
    }
  }
  return out;
}

Projected projected_network(const medial::MedialObject& mo, const network::Singularities& sing,
                            const network::LineNetwork& net, const geometry::BoundaryModel& model,
                            const geometry::ExactGeometry& exact) {
  Projected out;
  out.partition.surfaces.resize(net.partitions);
  for (int i = 0; i < net.partitions; ++i) out.partition.surfaces[i].id = PartitionId(i);
  std::vector<int> earlier(net.streamlines.size(), -1);
  for (size_t i = 0; i < net.streamlines.size(); ++i)
    if ((earlier[i] = earlier_on_its_line(net, static_cast<int>(i))) >= 0)
      out.partition.same_line.emplace_back(PieceId(static_cast<int>(i)), PieceId(earlier[i]));
  Projector projector(mo, net, model, exact, out);
  project_network(mo, sing, net, model, exact, earlier, projector);
  return out;
}

double closing_cell(const medial::MedialObject& mo, const geometry::BoundaryModel& model) {
  return std::max(mo.spacing, model.diagonal / 128);
}

}  // namespace

std::vector<std::pair<PieceId, GeneratorId>> closing_generators(const medial::MedialObject& mo,
                                                                const network::Singularities& sing,
                                                                const network::LineNetwork& net,
                                                                const geometry::BoundaryModel& model,
                                                                const geometry::ExactGeometry& exact) {
  const Projected projected = projected_network(mo, sing, net, model, exact);
  std::vector<std::pair<PieceId, GeneratorId>> out;
  for (const auto& c : closings(mo, net, model, exact, projected, 1e-3 * model.diagonal, closing_cell(mo, model)))
    out.emplace_back(c.piece, c.generator);
  return out;
}

Partition build_partition(const medial::MedialObject& mo, const network::Singularities& sing,
                          const network::LineNetwork& net, const geometry::BoundaryModel& model,
                          const geometry::ExactGeometry& exact) {
  Projected projected = projected_network(mo, sing, net, model, exact);
  Partition& out = projected.partition;
  const double cell = closing_cell(mo, model), tolerance = 1e-3 * model.diagonal;
  // The network closed some pieces itself (and carried them on across seams onto that
  // generator); the rest are closed here.
  out.closing_strips = static_cast<int>(net.closed.size());
  Projector projector(mo, net, model, exact, projected);
  for (auto& c : closings(mo, net, model, exact, projected, tolerance, cell)) {
    const auto& sl = net.streamlines[c.piece.index()];
    BoundaryLine bl;
    bl.streamline = c.piece;
    bl.singularity = sl.singularity;
    bl.generator = c.generator;
    bl.partition = sl.partition;
    bl.points = std::move(c.feet);
    for (size_t k = 0; k < bl.points.size(); ++k) bl.index.push_back(static_cast<int>(k));
    projector.record(std::move(bl), sl.polyline);
    ++out.closing_strips;
  }
  for (const auto& bl : out.boundary_lines)
    for (const Vec3& x : bl.points)
      out.max_boundary_gap = std::max(out.max_boundary_gap, exact.distance_to_boundary_fast(x) / model.diagonal);
  for (const auto& sheets : net.sheet_partitions)
    for (const auto& sp : sheets) out.sheet_surfaces += !out.surfaces[sp.partition.index()].strips.empty();
  out.crossings = find_crossings(out.surfaces, cell);
  out.open = open_border(out.surfaces, exact, tolerance, cell);
  return std::move(out);
}

}  // namespace mhx::partition

// The line network: seeds at singularities, traces along the cross fields, continuation
// across medial edges, joins within r/3, smoothing.
#include "network/streamlines.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <unordered_map>

#include "network/lookup.h"
#include "network/surface_mesh.h"

namespace mhx::network {

const char* to_string(LineEnd e) {
  switch (e) {
    case LineEnd::Open: return "open";
    case LineEnd::Boundary: return "boundary";
    case LineEnd::Singularity: return "singularity";
    case LineEnd::Streamline: return "streamline";
    case LineEnd::MedialEdge: return "medial_edge";
  }
  return "?";
}

double Streamline::length() const {
  double l = 0;
  for (size_t i = 1; i < polyline.size(); ++i) l += (polyline[i] - polyline[i - 1]).norm();
  return l;
}

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Adds g to the generator list v (in order); false if it was there already.
bool add_generator(std::vector<int>& v, int g) {
  if (std::count(v.begin(), v.end(), g)) return false;
  v.insert(std::upper_bound(v.begin(), v.end(), g), g);
  return true;
}

/// `to` takes `from`'s line in reverse (a piece that retraces another).
void take_reversed(Streamline& to, const Streamline& from) {
  to.polyline.assign(from.polyline.rbegin(), from.polyline.rend());
  to.radius.assign(from.radius.rbegin(), from.radius.rend());
}

/// Points of the traced pieces, per surface, in a uniform hash grid (for joins).
class PointGrid {
 public:
  explicit PointGrid(double cell) : cell_(cell) {}
  struct Entry {
    Vec3 x;
    int piece;
    double radius;
    size_t index;  ///< in the piece's polyline
  };
  void add(MedialSurfaceId s, const Vec3& x, int piece, double radius, size_t index) {
    cells_[key(s, cell_of(x))].push_back({x, piece, radius, index});
  }
  /// Nearest entry within `radius` of x on surface s for which `accept` holds.
  template <class Accept>
  const Entry* nearest(MedialSurfaceId s, const Vec3& x, double radius, Accept accept) const {
    const Eigen::Vector3i c = cell_of(x);
    const int reach = std::min(64, static_cast<int>(std::ceil(radius / cell_)));
    const Entry* best = nullptr;
    double best_d = radius;
    for (int i = -reach; i <= reach; ++i)
      for (int j = -reach; j <= reach; ++j)
        for (int k = -reach; k <= reach; ++k) {
          const auto it = cells_.find(key(s, c + Eigen::Vector3i(i, j, k)));
          if (it == cells_.end()) continue;
          for (const Entry& e : it->second) {
            const double d = (e.x - x).norm();
            if (d <= best_d && accept(e)) best_d = d, best = &e;
          }
        }
    return best;
  }

 private:
  Eigen::Vector3i cell_of(const Vec3& x) const {
    return Eigen::Vector3i(static_cast<int>(std::floor(x.x() / cell_)), static_cast<int>(std::floor(x.y() / cell_)),
                           static_cast<int>(std::floor(x.z() / cell_)));
  }
  static std::uint64_t key(MedialSurfaceId s, const Eigen::Vector3i& c) {
    auto h = static_cast<std::uint64_t>(s.value) * 0x9E3779B97F4A7C15ull;
    for (int i = 0; i < 3; ++i) h = (h ^ static_cast<std::uint64_t>(static_cast<std::uint32_t>(c[i]))) * 0x100000001B3ull;
    return h;
  }
  double cell_;
  std::unordered_map<std::uint64_t, std::vector<Entry>> cells_;
};

/// A piece waiting to be traced.
struct Seed {
  int piece = -1;
  SurfacePoint start;
  Vec3 direction = Vec3::Zero();
};

class Tracer {
 public:
  Tracer(const medial::MedialObject& mo, const crossfield::CrossField& field, const Singularities& sing,
         const geometry::BoundaryModel& model, const geometry::ExactGeometry& exact, const NetworkParams& params,
         const Closer& closer)
      : mo_(mo), field_(field), sing_(sing), model_(model), exact_(exact), params_(params), closer_(closer),
        grid_(std::max(mo.spacing, model.diagonal / 64)), line_grid_(std::max(mo.spacing, model.diagonal / 64)),
        meshes_(mo.surfaces.size()),
        gen_of_(generator_of_entity(mo)) {
    for (size_t l = 0; l < sing.lines.size(); ++l) {
      const auto& line = sing.lines[l];
      if (line.type == SingularityType::Type2 && line.surface.valid() && line.triangle >= 0)
        singular_triangle_[{line.surface.value, line.triangle}] = static_cast<int>(l);
      if (line.type == SingularityType::Type1 && line.surface.valid())
        for (size_t k = 0; k < line.polyline.size(); ++k)
          line_grid_.add(line.surface, line.polyline[k], static_cast<int>(l), 0, k);
    }
    // How far each Type-2 point is from the nearest other one on its surface.
    room_.assign(sing.lines.size(), std::numeric_limits<double>::infinity());
    for (const auto& [key, l] : singular_triangle_)
      for (const auto& [key2, l2] : singular_triangle_)
        if (l2 != l && key2.first == key.first)
          room_[l] = std::min(room_[l], (singular_point(l) - singular_point(l2)).norm());
  }

  LineNetwork run() {
    net_.roots.assign(sing_.lines.size(), {});
    net_.seeded_ends.assign(sing_.lines.size(), 0);
    net_.line_partitions.assign(sing_.lines.size(), {});
    net_.sheet_partitions.assign(sing_.lines.size(), {});
    for (size_t l = 0; l < sing_.lines.size(); ++l) {
      const auto& line = sing_.lines[l];
      if (line.type == SingularityType::Type2)
        seed_type2(static_cast<int>(l));
      else if (!line.surface.valid() && line.edge.valid())
        seed_carried_type1(static_cast<int>(l));
      else if (line.surface.valid())
        project_entering_type1(static_cast<int>(l));
    }
    cap_ = 200 * static_cast<int>(std::max<size_t>(1, net_.streamlines.size())) + 1000;
    trace_queue(0);
    // Pieces whose partition surface would end at their medial line get their sheet's other
    // generator, and go on across the seams they reach into the sheets holding it.
    for (int round = 0; closer_ && round < params_.closing_rounds; ++round) {
      const size_t first = net_.streamlines.size();
      // Pieces along a seam last: one that took a generator carried on along the seam this
      // round (see finish_on_border) is closed by it already.
      const auto closings = closer_(net_);
      given_.clear();
      for (const bool along : {false, true})
        for (const auto& [piece, g] : closings) {
          if (net_.streamlines[piece].along_seam != along || (along && given_.count(piece))) continue;
          if (!add_generator(net_.streamlines[piece].associated, g)) continue;
          net_.closed.emplace_back(piece, g);
          if (net_.streamlines[piece].end == LineEnd::MedialEdge) carry_on(piece, g);
        }
      if (net_.streamlines.size() == first) break;
      trace_queue(first);
    }
    snap_to_seams();
    pin_seam_crossings();
    for (const auto& p : net_.streamlines) net_.dangling += p.end == LineEnd::Open;
    return std::move(net_);
  }

 private:
  bool has_field(MedialSurfaceId s) const {
    const auto& f = field_.surfaces[s.index()];
    return f.failure.empty() && !f.normal.empty();
  }

  const SurfaceMesh& mesh(MedialSurfaceId s) {
    auto& m = meshes_[s.index()];
    if (!m) m = std::make_unique<SurfaceMesh>(build_surface_mesh(mo_, s));
    return *m;
  }

  std::array<int, 2> generators(MedialSurfaceId s) const { return mo_.surfaces[s.index()].generators; }

  /// The touching vector from x to generator g (exact foot; nullopt if it has none).
  std::optional<Vec3> touch_to(int g, const Vec3& x) const {
    const auto foot = closest_on_generator(mo_.generators[g], model_, exact_, x);
    if (!foot) return std::nullopt;
    return *foot - x;
  }

  /// Generators of surface s other than those in `have`, whose touching vector t at x keeps
  /// the partition surface of normal n smooth (t × d ∥ n).
  void add_smooth_generators(MedialSurfaceId s, const Vec3& x, const Vec3& d, const Vec3& n, std::vector<int>& have) {
    for (int g : generators(s)) {
      if (g < 0 || std::find(have.begin(), have.end(), g) != have.end()) continue;
      const auto t = touch_to(g, x);
      if (!t || t->norm() == 0) continue;
      const Vec3 c = t->cross(d);
      if (c.norm() > 1e-9 * t->norm() && std::abs(c.normalized().dot(n)) > std::cos(20 * kPi / 180)) have.push_back(g);
    }
    std::sort(have.begin(), have.end());
  }

  /// Whether generator e is a concave edge or corner of a face of generator f.
  bool bounds(int e, int f) const {
    const auto& ge = mo_.generators[e];
    const auto& gf = mo_.generators[f];
    if (ge.kind == EntityKind::Face || gf.kind != EntityKind::Face || ge.members.empty()) return false;
    const auto faces = faces_bounded_by(ge);
    for (int x : gf.members)
      if (std::count(faces.begin(), faces.end(), x)) return true;
    return false;
  }

  /// The faces a concave edge or corner generator bounds.
  std::vector<int> faces_bounded_by(const medial::Generator& gen) const {
    std::vector<int> faces;
    if (gen.kind == EntityKind::Edge) {
      for (FaceId f : model_.edges[gen.members.front()].faces)
        if (f.valid()) faces.push_back(f.value);
    } else if (gen.kind == EntityKind::Vertex) {
      for (FaceId f : model_.vertices[gen.members.front()].faces) faces.push_back(f.value);
    }
    return faces;
  }

  /// The generators of s2 that the piece's associated generators `assoc` hand on at the seam
  /// point x (x2: its nearest point on s2, where the seam is one the medial stage kept no edge
  /// for and the two meshes stop short of it): the same ones, or one touched at the same foot.
  /// At the end of a concave edge's sheet, the ball touches the edge and the face it bounds at
  /// one point: the partition surface goes on from the edge's strip to the face's. Two faces
  /// touched at one point meet there tangentially (a sphere on a cylinder): it goes on from
  /// one's strip to the other's.
  std::vector<int> shared_generators(MedialSurfaceId s2, const std::vector<int>& assoc, const Vec3& x, const Vec3& x2,
                                     double r) const {
    std::vector<int> shared;
    auto is_face = [&](int g) { return mo_.generators[g].kind == EntityKind::Face; };
    for (int g2 : generators(s2)) {
      if (g2 < 0) continue;
      if (std::find(assoc.begin(), assoc.end(), g2) != assoc.end()) {
        shared.push_back(g2);
        continue;
      }
      for (int g : assoc)
        if ((bounds(g, g2) || bounds(g2, g) || (is_face(g) && is_face(g2))) &&
            (same_foot(g, g2, x, r) || same_foot(g, g2, x2, r))) {
          shared.push_back(g2);
          break;
        }
    }
    return shared;
  }

  int new_piece(int singularity, int parent, MedialSurfaceId s) {
    Streamline p;
    p.singularity = singularity;
    p.parent = parent;
    p.surface = s;
    const int id = static_cast<int>(net_.streamlines.size());
    p.root = parent < 0 ? id : net_.streamlines[parent].root;
    p.partition = parent < 0 ? -1 : net_.streamlines[parent].partition;
    net_.streamlines.push_back(std::move(p));
    triangles_.emplace_back();
    return id;
  }

  void push_point(int piece, const SurfacePoint& p) {
    auto& sl = net_.streamlines[piece];
    sl.polyline.push_back(p.x);
    sl.radius.push_back(radius_at(mesh(sl.surface), p));
    triangles_[piece].push_back(p.triangle);
    grid_.add(sl.surface, p.x, piece, sl.radius.back(), sl.polyline.size() - 1);
  }

  /// Type-2: the separatrix directions around the singular triangle (where the cross has a
  /// branch pointing straight away from the singular point), 4 − index of them.
  void seed_type2(int l) {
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
      p.partition = net_.partitions++;
      for (int gi : gens)
        if (gi >= 0) p.associated.push_back(gi);
      std::sort(p.associated.begin(), p.associated.end());
      push_point(id, {line.triangle, c});
      push_point(id, start.end);
      net_.roots[l].push_back(id);
      if (start.border) {
        finish_on_border(id, start.end, start.direction);
        continue;
      }
      queue_.push_back({id, start.end, start.direction});
    }
  }

  /// The last Type-1 line with an end at x (within 1e-6 spacings): one entering a surface, or
  /// (entering false) one carried by a medial edge.
  const SingularityLine* type1_ending_at(const Vec3& x, bool entering) const {
    const double tol = 1e-6 * mo_.spacing;
    const SingularityLine* found = nullptr;
    for (const auto& o : sing_.lines)
      if (o.type == SingularityType::Type1 && o.surface.valid() == entering && !o.polyline.empty() &&
          ((o.polyline.front() - x).norm() <= tol || (o.polyline.back() - x).norm() <= tol))
        found = &o;
    return found;
  }

  /// Type-1 entering a surface: it is projected onto both of the surface's generators (paper
  /// §6: the boundary entities of the medial surface it lies on), one partition surface each.
  /// Where the carried line it comes from stops, those strips go on from that line's own.
  /// A line that ends on a medial edge of its surface (not on the boundary, and not where it
  /// meets another carried line) goes on across it as the streamlines do: from its end, one
  /// piece per partition surface (on its generator) continues into the surfaces there that
  /// share that generator, so that its strips do not stop inside the solid.
  void project_entering_type1(int l) {
    const auto& line = sing_.lines[l];
    for (int g : mo_.surfaces[line.surface.index()].generators)
      if (g >= 0) net_.line_partitions[l].emplace_back(g, net_.partitions++);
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

  /// Where a streamline seeded at x (a medial vertex, or a point of a medial edge) along d starts:
  /// a little way in, since at x itself the triangle holding it is ambiguous and a re-meshed
  /// sheet's corner may be a sliver there. The first of a few trial points from which a walk
  /// of two edges along d stays on the surface, with that walk.
  static std::pair<SurfacePoint, Walk> step_in(const SurfaceMesh& m, const Vec3& x, const Vec3& d) {
    SurfacePoint q;
    Walk probe;
    for (double k : {0.5, 1.0, 2.0, 3.0}) {
      q = closest_point(m, x + k * m.mean_edge * d);
      probe = walk(m, q, d, 2 * m.mean_edge);
      if (!probe.border) break;
    }
    return {q, probe};
  }

  /// Type-1 carried by a medial edge: at each end that is a medial vertex, one streamline per
  /// touching generator of the line, on a surface at the vertex holding that generator, in the
  /// plane through the line and the touching vector (the partition surface towards it).
  void seed_carried_type1(int l) {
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
    std::vector<std::pair<int, int>> parts;
    for (const auto& t : mo_.points[mid_point].touches) {
      const auto it = gen_of_.find({static_cast<int>(t.entity.kind), t.entity.index});
      if (it == gen_of_.end()) continue;
      if (std::none_of(parts.begin(), parts.end(), [&](const auto& q) { return q.first == it->second; }))
        parts.emplace_back(it->second, net_.partitions++);
    }
    net_.line_partitions[l] = parts;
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
          if (entering && entering->surface == sp.surface) sp.line[side] = static_cast<int>(entering - sing_.lines.data());
          for (size_t k = first; k < net_.streamlines.size(); ++k)
            if (net_.streamlines[k].surface == sp.surface) sp.piece[side] = static_cast<int>(k);
          if (sp.piece[side] >= 0)
            for (int g : generators(sp.surface))
              if (g >= 0) add_generator(net_.streamlines[sp.piece[side]].associated, g);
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
        piece.partition = partition;
        piece.associated = {g};
        add_smooth_generators(chosen_s, chosen.start.x, chosen.direction, chosen_n, piece.associated);
        net_.streamlines[id].polyline.push_back(vpos);
        net_.streamlines[id].radius.push_back(mo_.points[mo_.vertices[vid.index()].point].radius);
        triangles_[id].push_back(-1);
        push_point(id, chosen.start);
        net_.roots[l].push_back(id);
        chosen.piece = id;
        queue_.push_back(chosen);
      }
      for (auto& sp : sheets)
        if ((sp.piece[side] = seed_along_edge(l, sp, vid, line.edge)) >= 0) net_.roots[l].push_back(sp.piece[side]);
    }
  }

  /// The sheets of carried line `line`'s medial edge that are partition surfaces themselves
  /// (SheetPartition): as many as its valence (4 − index) exceeds its `touching` generators,
  /// those whose two touching vectors at x lie farthest apart (over 90°), each with a new
  /// partition id.
  std::vector<SheetPartition> sheet_partitions(const SingularityLine& line, const Vec3& x, int touching) {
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
      sp.partition = net_.partitions++;
      out.push_back(sp);
    }
    return out;
  }

  /// The root bounding sheet partition `sp` at medial vertex v: along the sheet's medial edge
  /// there other than the line's own (`own`) to where it meets the boundary (a convex corner of
  /// the solid), projected onto that edge's generators the sheet lacks (the face across the
  /// vertex). -1 if the sheet has no such edge, or it runs into another medial vertex.
  int seed_along_edge(int l, const SheetPartition& sp, MedialVertexId v, MedialEdgeId own) {
    const auto gs = generators(sp.surface);
    for (MedialEdgeId ve : mo_.vertices[v.index()].edges) {
      const auto& ed = mo_.edges[ve.index()];
      if (ve == own || std::find(ed.surfaces.begin(), ed.surfaces.end(), sp.surface) == ed.surfaces.end()) continue;
      const bool forward = ed.ends[0] == v;
      if ((!forward && ed.ends[1] != v) || ed.ends[forward ? 1 : 0].valid() || ed.polyline.size() < 2) continue;
      std::vector<int> across;
      for (int g : ed.generators)
        if (g != gs[0] && g != gs[1]) across.push_back(g);
      const auto far = mo_.points[forward ? ed.polyline.back() : ed.polyline.front()].position;
      const auto corner = vertex_on(ed.generators, far, std::numeric_limits<double>::infinity());
      if (across.empty() || !corner) continue;
      const int id = new_piece(l, -1, sp.surface);
      auto& piece = net_.streamlines[id];
      piece.partition = sp.partition;
      piece.associated = across;
      piece.edge = ve.value;
      const auto& vp = mo_.points[mo_.vertices[v.index()].point];
      push_point_raw(id, vp.position, vp.radius);
      for (size_t k = 0; k < ed.polyline.size(); ++k) {
        const auto& p = mo_.points[ed.polyline[forward ? k : ed.polyline.size() - 1 - k]];
        if ((p.position - vp.position).norm() > 1e-9 * model_.diagonal) push_point_raw(id, p.position, p.radius);
      }
      push_point_raw(id, *corner, 0);
      piece.end = LineEnd::Boundary;
      for (size_t k = 0; k < piece.polyline.size(); ++k)
        grid_.add(sp.surface, piece.polyline[k], id, piece.radius[k], k);
      return id;
    }
    return -1;
  }

  /// The vertex of the solid nearest x (within `within`) that lies on every generator of
  /// `gens` (its nearest point on each is the vertex itself), if any: where a medial edge
  /// ending on the boundary meets it (a convex corner), or where a sheet between a face and a
  /// concave edge ending on it runs into the edge's end.
  std::optional<Vec3> vertex_on(const std::vector<int>& gens, const Vec3& x, double within) const {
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

  /// Traces the queue, then smooths the pieces from `first` on (the earlier ones are smoothed
  /// already) and lets retraced pieces take their lines.
  void trace_queue(size_t first) {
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

  /// Pieces along a seam that project onto a generator their sheet does not have (one carried
  /// on along the seam) lie on the seam: each inner point within half a ball radius of its
  /// medial edge moves onto it (and stays there). Traced on the sheet, they drift into it,
  /// where the ball no longer touches that generator (i10o's feet on the slope face were
  /// 8.5–8.8 from points whose ball had shrunk to 7.6).
  /// Done once the network is complete (the generators come in closing rounds); a piece and
  /// its retraced twin keep one line.
  void snap_to_seams() {
    std::set<int> snapped;
    for (size_t i = 0; i < net_.streamlines.size(); ++i) {
      auto& sl = net_.streamlines[i];
      if (!sl.along_seam || sl.parent < 0) continue;
      const auto gs = generators(sl.surface);
      if (std::all_of(sl.associated.begin(), sl.associated.end(), [&](int g) { return g == gs[0] || g == gs[1]; }))
        continue;
      const int e = net_.streamlines[sl.parent].end_target;
      if (e < 0 || net_.streamlines[sl.parent].end != LineEnd::MedialEdge) continue;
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

  /// A piece running along a seam passes the points where other pieces crossed that seam (their
  /// ends there, where their continuations start): each within a mesh edge of its line, away
  /// from its ends, becomes a point of the line. Their partition surfaces then meet along the
  /// segments from that point to its feet, which both have, rather than across each other's
  /// triangles (s10o: the line along the arc z = 2.5 and the streamline crossing it there).
  /// A piece and its retraced twin keep one line.
  void pin_seam_crossings() {
    std::set<int> pinned;
    for (size_t i = 0; i < net_.streamlines.size(); ++i) {
      if (!net_.streamlines[i].along_seam || net_.streamlines[i].parent < 0) continue;
      const int seam = net_.streamlines[net_.streamlines[i].parent].end_target;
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
      if (pinned.count(a)) take_reversed(net_.streamlines[b], net_.streamlines[a]);
      else if (pinned.count(b)) take_reversed(net_.streamlines[a], net_.streamlines[b]);
    }
  }

  /// A piece ending on a seam, just given generator g: it goes on into the surfaces there that
  /// hold g and that none of its continuations is on yet.
  void carry_on(int piece, int g) {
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

  /// Where a carried line leaves its medial edge and enters one of the edge's surfaces (a
  /// Type-1 line on that surface starts at `end`, or ends there when it crosses the surface
  /// from another carried line: join_retraced_entering_lines), its partition surfaces towards that
  /// surface's two generators go on along the entering line's strips; each other one (towards
  /// generator g) stops at the segment from `end` to its foot on g. That segment is closed by a
  /// streamline from `end` on each other surface of the edge holding g, across the surface
  /// (towards the corner between its two generators), projected onto g: the cut where the
  /// blocks around the edge change their layout.
  void seed_transition(int l, const std::vector<std::pair<int, int>>& parts, const Vec3& end, const Vec3& inner) {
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
        piece.partition = partition;
        piece.associated = {g};
        add_smooth_generators(s, q.x, d, n.normalized(), piece.associated);
        piece.polyline.push_back(end);
        piece.radius.push_back(r_end);
        triangles_[id].push_back(-1);
        push_point(id, q);
        queue_.push_back({id, q, d});
      }
    }
  }

  /// Distance below which the piece joins a streamline or a singularity near x.
  double join_radius(const SurfaceMesh& m, const SurfacePoint& p) const {
    return std::max(params_.join_distance * radius_at(m, p), 0.5 * m.mean_edge);
  }

  /// Moves the last stretch of the polyline (10 gaps long, at most half of it, and not back
  /// past a point it shares with another line: `tris` −1) towards c, each point by the gap
  /// times how close it is to c along the line, so that it runs into c.
  static void bend_towards(Streamline& sl, const std::vector<int>& tris, const Vec3& c) {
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
    }
  }

  /// The index of the point of `hit`'s line where the tracing piece crosses it, if it meets
  /// that line at more than 45° away from the line's ends (else it joins the line there): the
  /// cross field's two branches meet at right angles, and a line met along its own branch is
  /// one to merge with, not to cross. Lines through the point stay conformal block boundaries
  /// (paper's network ending on other streamlines leaves T-junctions: a block face that a
  /// neighbour only partly covers, which no structured mesh of whole blocks can follow).
  std::optional<size_t> crossing_point(int piece, const PointGrid::Entry& hit, double guard) const {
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
    if (o.parent < 0 && o.end == LineEnd::Singularity) guard = std::min(guard, 0.25 * o.length());
    if ((o.polyline[k] - o.polyline.front()).norm() < guard ||
        (!goes_on && (o.polyline[k] - o.polyline.back()).norm() < guard))
      return std::nullopt;
    const Vec3 d = sl.polyline.back() - sl.polyline[sl.polyline.size() - 2];
    const Vec3 t = o.polyline[k + 1] - o.polyline[k - 1];
    if (d.norm() == 0 || t.norm() == 0) return std::nullopt;
    if (std::abs(d.normalized().dot(t.normalized())) > std::cos(kPi / 4)) return std::nullopt;
    return k;
  }

  /// Where a trace went through another streamline: that line's piece and point.
  struct Crossing {
    int other = -1;  ///< the piece gone through, or -1 for
    int line = -1;   ///< a Type-1 line entering the surface
    Vec3 x = Vec3::Zero();
    size_t index = 0;        ///< the crossing point's index in the tracing piece's polyline
    size_t other_index = 0;  ///< and in the other line's
    int other_triangle = -1;  ///< the other line's triangle there, before the point was pinned
  };

  enum class Join { None, Ended, Crossed };

  /// Ends the piece where it came near another streamline or a singular point (Ended), or
  /// takes it through a streamline it meets at a wide angle (Crossed: the point where they
  /// cross joins both polylines and p moves there; `crossed` lists the crossings so far, near
  /// which that line is not met again).
  Join try_join(int piece, const SurfaceMesh& m, SurfacePoint& p, double travelled, std::vector<Crossing>& crossed) {
    auto& sl = net_.streamlines[piece];
    const double r = join_radius(m, p);
    const Vec3 start = sl.polyline.front();
    const double guard = 2 * r + 3 * m.mean_edge;
    // Singular points of this surface (other than its own, until it has gone far).
    for (const auto& [key, l] : singular_triangle_) {
      if (key.first != sl.surface.value) continue;
      if (l == sl.singularity && travelled < 2 * guard) continue;
      const Vec3 c = singular_point(l);
      const double gap = (c - p.x).norm();
      const double capture = capture_radius(l, r);
      // Heading for another singular point: captured within a cone around the direction.
      const bool heading = l != sl.singularity && gap < params_.singular_capture * travelled && sl.polyline.size() >= 2 &&
                           (p.x - sl.polyline[sl.polyline.size() - 2]).normalized().dot((c - p.x) / gap) >
                               std::cos(kPi / 4);
      if ((gap < capture && (l != sl.singularity || (c - start).norm() > guard || travelled > 2 * guard)) || heading) {
        if (heading && gap >= capture) bend_towards(sl, triangles_[piece], c);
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
      const bool at_own = other.singularity == sl.singularity ||
                          (other.end == LineEnd::Singularity && other.end_target == sl.singularity);
      if (at_own && (e.x - start).norm() < guard) return false;
      if (other.parent == sl.parent && sl.parent >= 0 && (e.x - start).norm() < guard) return false;
      return true;
    });
    if (const Join j = meet_entering_line(piece, m, p, r, guard, crossed); j != Join::None) return j;
    if (!hit) return Join::None;
    // Reaching the first stretch of another singular point's streamline is reaching that point.
    const auto& other = net_.streamlines[hit->piece];
    if (other.parent < 0 && other.singularity >= 0 && other.singularity != sl.singularity &&
        sing_.lines[other.singularity].type == SingularityType::Type2 && other.polyline.size() >= 2 &&
        (hit->x - other.polyline.front()).norm() <= (other.polyline[1] - other.polyline.front()).norm() * 1.01) {
      // Not from farther than that point captures traces (see above): go on towards it.
      const double capture = capture_radius(other.singularity, r);
      if (capture < r && (other.polyline.front() - p.x).norm() > capture) return Join::None;
      sl.polyline.push_back(other.polyline.front());
      sl.radius.push_back(other.radius.front());
      triangles_[piece].push_back(-1);
      sl.end = LineEnd::Singularity;
      sl.end_target = other.singularity;
      return Join::Ended;
    }
    if (const auto c = crossing_point(piece, *hit, guard)) {
      auto& o = net_.streamlines[hit->piece];
      // Not yet: the trace goes on until it reaches the line, so that it crosses where the
      // two meet rather than jumping up to r sideways onto the line's nearest point.
      const double reach = params_.step * m.mean_edge;
      double gap = 1e300;
      for (size_t k : {*c - 1, *c}) gap = std::min(gap, (closest_on_segment(p.x, o.polyline[k], o.polyline[k + 1]) - p.x).norm());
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

  /// A Type-1 line entering the surface, met within r: gone through where it is met at more
  /// than 45° away from its ends (at a point of the line, which both then share), as another
  /// streamline would be; else the piece ends on it. Not near where the piece started: the
  /// streamlines seeded at a carried line's end start where its entering line does.
  Join meet_entering_line(int piece, const SurfaceMesh& m, SurfacePoint& p, double r, double guard,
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
    const bool inner = k > 0 && k + 1 < line.size() && (x - line.front()).norm() >= guard && (x - line.back()).norm() >= guard;
    const Vec3 d = sl.polyline.size() >= 2 ? Vec3(sl.polyline.back() - sl.polyline[sl.polyline.size() - 2]) : Vec3::Zero();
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

  /// A root whose direction is that of a line already arriving at its singularity is that
  /// line (the separatrix joining two singular points, traced from the other end).
  bool join_arrival(int piece) {
    auto& sl = net_.streamlines[piece];
    if (sl.parent >= 0 || sl.polyline.size() < 2) return false;
    const Vec3 c = sl.polyline.front();
    const Vec3 out = (sl.polyline[1] - c).normalized();
    for (size_t i = 0; i < net_.streamlines.size(); ++i) {
      const auto& other = net_.streamlines[i];
      if (static_cast<int>(i) == piece || other.end != LineEnd::Singularity || other.end_target != sl.singularity ||
          other.surface != sl.surface || other.polyline.size() < 3)
        continue;
      // The direction it arrives from, over its last few points (its last step may be a snap).
      const Vec3 from = other.polyline[other.polyline.size() - std::min<size_t>(5, other.polyline.size())] -
                        other.polyline.back();
      // The separatrix traced from the other end: within 45° of this root, and nearer to it
      // than to any sibling root (a capture bends the arriving line's last stretch).
      if (from.norm() <= 0) continue;
      const double cos_this = from.normalized().dot(out);
      bool nearest = true;
      for (int sib : net_.roots[sl.singularity]) {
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

  /// A piece not traced yet (a root's or a continuation's first points) that another piece
  /// ended on is that piece's line traced from its other end: two carried lines' transitions
  /// joined across a sheet, or two continuations that cross a sheet towards each other. It
  /// ends on it, and once smoothed takes its points in reverse (`retraced_`), so that both
  /// project along one medial line, each onto its own generators.
  bool retraces_arrival(int piece) {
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

  /// Traces the piece; one that went through streamlines and then got lost ends at the first
  /// of them instead (joined there, as it would have without crossing).
  void trace(const Seed& seed) {
    std::vector<Crossing> crossed;
    trace_piece(seed, crossed);
    if (!end_at_first_crossing(seed.piece, crossed))
      for (const auto& c : crossed) net_.crossings.push_back({seed.piece, c.other, c.line, c.x});
  }

  void trace_piece(const Seed& seed, std::vector<Crossing>& crossed) {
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
      if (st != singular_triangle_.end() && st->second != net_.streamlines[piece].singularity) {
        auto& sl = net_.streamlines[piece];
        const Vec3 c = sing_.lines[st->second].polyline.size() == 3 ? sing_.lines[st->second].polyline[1]
                                                                     : sl.polyline.back();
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

  /// Ends a lost piece at the first streamline it crossed (false if it is not lost, or crossed none).
  bool end_at_first_crossing(int piece, const std::vector<Crossing>& crossed) {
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

  /// The direction in which a trace reaching a seam at x along `dir` goes on into the sheet of
  /// `m2` (p2: x's nearest point there): along the line where the partition plane (touching
  /// vector to g × dir, returned in np) meets the sheet, the way that leads into it; else
  /// straight in from the border. Zero if there is none.
  Vec3 entry_direction(const SurfaceMesh& m2, const SurfacePoint& p2, int g, const Vec3& x, const Vec3& dir, Vec3& np) const {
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

  /// The piece reached its surface's border at p going along dir: the boundary (radius → 0),
  /// or a medial edge, where it continues into the other surfaces sharing a generator with it.
  void finish_on_border(int piece, const SurfacePoint& p, const Vec3& dir, int only_generator = -1) {
    const MedialSurfaceId s = net_.streamlines[piece].surface;
    const SurfaceMesh& m = mesh(s);
    const double r = radius_at(m, p);
    const bool once_more = only_generator >= 0;  // carried on once more, onto that generator only
    if (once_more && r < params_.boundary_radius * mo_.spacing) return;
    if (r < params_.boundary_radius * mo_.spacing) {
      end_on_boundary(piece, dir);
      return;
    }
    const double seam_distance = std::max(3 * mo_.spacing, 0.5 * r);
    // The nearest medial edge of this surface.
    MedialEdgeId best_e;
    double best_d = 1e300;
    Vec3 best_x = p.x, best_tangent = Vec3::Zero();
    for (MedialEdgeId eid : mo_.surfaces[s.index()].edges) {
      const auto q = foot_on_medial_edge(mo_, mo_.edges[eid.index()], p.x);
      if (q && (q->point - p.x).norm() < best_d)
        best_d = (q->point - p.x).norm(), best_e = eid, best_x = q->point, best_tangent = q->tangent;
    }
    // A medial edge more than twice as far as another surface that is not on it is not the seam
    // the piece reached: that one is a seam the medial stage kept no edge for (the sheets meet
    // tangentially there), and the edge's foot lies off to one side (s10o: the arc 0.9 away,
    // where the trace had reached the side y = 0 of the wedge's quarter).
    // Each other surface's point nearest the piece's end, found once (a brute-force search).
    std::vector<std::optional<SurfacePoint>> nearest_to_end(mo_.surfaces.size());
    auto nearest_to = [&](MedialSurfaceId s2, const Vec3& x) {
      if (x != p.x) return closest_point(mesh(s2), x);
      auto& q = nearest_to_end[s2.index()];
      if (!q) q = closest_point(mesh(s2), p.x);
      return *q;
    };
    if (best_e.valid() && best_d <= seam_distance && best_d > 2 * m.mean_edge) {
      const auto& on_edge = mo_.edges[best_e.index()].surfaces;
      for (size_t k = 0; k < mo_.surfaces.size() && best_e.valid(); ++k) {
        const MedialSurfaceId s2(static_cast<int>(k));
        if (s2 == s || std::find(on_edge.begin(), on_edge.end(), s2) != on_edge.end()) continue;
        const SurfacePoint q = nearest_to(s2, p.x);
        if (q.triangle >= 0 && (q.x - p.x).norm() < 0.5 * best_d) {
          best_e = MedialEdgeId(), best_d = 1e300, best_x = p.x, best_tangent = Vec3::Zero();
        }
      }
    }
    std::vector<MedialSurfaceId> next;
    if (best_e.valid() && best_d <= seam_distance) {
      next = mo_.edges[best_e.index()].surfaces;
      add_sheets_past_concave_feet(mo_.edges[best_e.index()].generators, best_x, r, next);
    } else if (once_more) {
      return;
    } else {
      // Near the boundary the surface's mesh stops short of it (its last ring of balls is
      // still a little away from the convex edge): the piece ends there, unless its radius
      // does not fall, or going on to zero radius would not reach where its two generators
      // meet (their feet there farther apart than the ball is large), and another surface
      // comes this close. That is a seam the medial stage did not keep as a medial edge, where
      // the nearest entity changes along one smooth sheet: i10o's plate, where the face
      // y = 0 ends at the half-disc's cylinder, or the top face z = 0 at its concave edge
      // under the rib.
      const bool near_boundary = r < params_.boundary_band * mo_.spacing;
      const auto end = near_boundary ? boundary_end(piece, dir) : std::nullopt;
      if (end && end->feet_gap <= std::max(mo_.spacing, r)) {
        end_on_boundary(piece, end);
        return;
      }
      // The surfaces that come nearest (within a mesh edge of the nearest): the sheet the
      // piece's own goes on into there, not others that merely come within reach.
      std::vector<std::pair<double, MedialSurfaceId>> near;
      for (size_t k = 0; k < mo_.surfaces.size(); ++k) {
        const MedialSurfaceId s2(static_cast<int>(k));
        if (s2 == s || !has_field(s2)) continue;
        const SurfacePoint q = nearest_to(s2, p.x);
        if (q.triangle < 0 || (q.x - p.x).norm() > seam_distance) continue;
        // Near the boundary, where the sheets meeting there all come close, only the one the
        // surface goes on smoothly into.
        if (near_boundary && p.triangle >= 0 && std::abs(m.normal[p.triangle].dot(mesh(s2).normal[q.triangle])) < 0.85)
          continue;
        near.push_back({(q.x - p.x).norm(), s2});
      }
      const double nearest = near.empty() ? 0 : std::min_element(near.begin(), near.end())->first;
      for (const auto& [d, s2] : near)
        if (d <= nearest + m.mean_edge) next.push_back(s2);
      best_x = p.x;
      if (next.empty() && near_boundary) {
        end_on_boundary(piece, end);
        return;
      }
      if (next.empty()) {
        net_.streamlines[piece].end = LineEnd::Open;
        net_.streamlines[piece].why = "a border away from every seam, far from the boundary";
        return;
      }
    }
    // A continuation that cannot get into its surface (it meets the border at once) stops
    // here rather than bouncing between the surfaces at a junction.
    if (!once_more && net_.streamlines[piece].parent >= 0 && net_.streamlines[piece].length() < 0.25 * m.mean_edge) {
      net_.streamlines[piece].end = LineEnd::Open;
      net_.streamlines[piece].why = "stuck at a seam (its continuation met the border at once)";
      return;
    }
    net_.streamlines[piece].end = LineEnd::MedialEdge;
    net_.streamlines[piece].end_target = best_d <= seam_distance ? best_e.value : -1;
    // The piece and its continuations meet exactly on the seam, so that their partition
    // strips share their end lines (a gap there leaves the cut open).
    const double seam_r = exact_.distance_to_boundary_fast(best_x);
    if (once_more) {
      best_x = p.x;  // the piece's end, on the seam already
    } else if ((best_x - p.x).norm() > 0) {
      push_point_raw(piece, best_x, seam_r);
    }
    const std::vector<int> assoc = once_more ? std::vector<int>{only_generator} : net_.streamlines[piece].associated;
    std::set<MedialSurfaceId> taken;
    for (int c : net_.streamlines[piece].children) taken.insert(net_.streamlines[c].surface);
    const bool on_seam = best_e.valid() && best_d <= seam_distance;
    int joined_to = -1;
    for (MedialSurfaceId s2 : next) {
      if (s2 == s || (once_more && taken.count(s2))) continue;
      const SurfaceMesh& m2 = mesh(s2);
      const SurfacePoint p2 = nearest_to(s2, best_x);
      const std::vector<int> shared = shared_generators(s2, assoc, best_x, p2.triangle >= 0 ? p2.x : best_x, r);
      if (shared.empty()) continue;
      if (!has_field(s2)) {
        // The trace has nowhere to go on: a dangling end of the network.
        const int id = new_piece(net_.streamlines[piece].singularity, piece, s2);
        net_.streamlines[piece].children.push_back(id);
        net_.streamlines[id].associated = shared;
        push_point_raw(id, best_x, r);
        net_.streamlines[id].end = LineEnd::Open;
        net_.streamlines[id].why = "continues into a surface without a cross field";
        continue;
      }
      if (p2.triangle < 0 || (p2.x - best_x).norm() > seam_distance) continue;
      // Crossing where a piece already crossed into s2 (a trace looping around a junction, or
      // two reaching the same seam point) joins that piece instead of tracing it again. Carried
      // on once more, only at the same point: another piece that entered a little way along
      // the seam has its own end segments there, not this one's. So too for a piece of another
      // partition surface that entered across another medial edge (s14o: two seams meet near
      // the cube's centre): joined to it, this piece's strips would stop at its seam.
      const double near = once_more ? m2.mean_edge : std::max(params_.join_distance * r, m2.mean_edge);
      const int seam = net_.streamlines[piece].end_target;
      int again = -1;
      for (const auto& c : crossings_[s2.value]) {
        const bool elsewhere = c.seam >= 0 && seam >= 0 && c.seam != seam &&
                               net_.streamlines[c.piece].partition != net_.streamlines[piece].partition;
        if ((c.x - p2.x).norm() < (elsewhere ? m2.mean_edge : near)) again = c.piece;
      }
      if (again >= 0) {
        joined_to = again;
        continue;
      }
      if (generation(piece) >= kMaxGenerations) {
        net_.streamlines[piece].end = LineEnd::Open;
        net_.streamlines[piece].why = "too many seam crossings";
        return;
      }
      Vec3 np = Vec3::Zero();
      const Vec3 d2 = entry_direction(m2, p2, shared.front(), best_x, dir, np);
      if (d2.norm() == 0) continue;
      // Setting off along the seam (within 25°): the partition surface follows the seam there.
      // Its strips go on with the generators shared across it, without the sheet's others:
      // the partition plane is no guide along the seam. A generator carried on once more
      // along a seam the piece already goes on along is taken by that continuation (i10o,
      // the two lines up the slope that turn along the seam over the hole: their strips onto
      // the slope face and onto the hole follow it together).
      const bool along = on_seam && std::abs(d2.dot(best_tangent)) > std::cos(25 * kPi / 180);
      if (along && once_more) {
        const auto& kids = net_.streamlines[piece].children;
        const auto c = std::find_if(kids.begin(), kids.end(), [&](int k) { return net_.streamlines[k].along_seam; });
        if (c != kids.end()) {
          add_generator(net_.streamlines[*c].associated, only_generator);
          given_.insert(*c);
          continue;
        }
      }
      const int id = new_piece(net_.streamlines[piece].singularity, piece, s2);
      net_.streamlines[piece].children.push_back(id);
      net_.streamlines[id].associated = shared;
      net_.streamlines[id].along_seam = along;
      if (!along && np.norm() > 0) add_smooth_generators(s2, p2.x, d2, np, net_.streamlines[id].associated);
      crossings_[s2.value].push_back({p2.x, id, seam});
      push_point_raw(id, best_x, seam_r);
      push_point(id, p2);
      // Go on from a little way in (on the border, and at corners, the triangle is ambiguous),
      // along the field's branch nearest d2 that leads into the surface.
      const auto& f2 = field_.surfaces[s2.index()];
      SurfacePoint in = p2;
      Vec3 go = d2;
      bool found = false;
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
          if (!probe.border || probe.length >= 0.5 * m2.mean_edge) {
            go = o;
            found = true;
            break;
          }
        }
        if (found) break;
      }
      push_point(id, in);
      queue_.push_back({id, in, go});
    }
    if (!once_more && net_.streamlines[piece].children.empty()) {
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
  }

  /// At a seam whose generators include a concave edge (or corner): the sheets of a face that
  /// edge bounds and of another generator of the seam, touched from x at the edge's foot, that
  /// start here too though the seam does not list them (the medial stage names the contact
  /// by the edge, not by the face whose closure it also is). A boss's side face and top have
  /// a sheet that starts where the plate's bottom, the boss's top and its foot circle meet.
  void add_sheets_past_concave_feet(const std::vector<int>& seam, const Vec3& x, double r,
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

  /// Whether the balls at x touch generators a and b at one point (up to same_foot × r).
  bool same_foot(int a, int b, const Vec3& x, double r) const {
    const auto ta = touch_to(a, x), tb = touch_to(b, x);
    return ta && tb && (*ta - *tb).norm() < params_.same_foot * std::max(r, mo_.spacing);
  }

  /// Number of medial-edge crossings from the piece's root to it.
  int generation(int piece) const {
    int g = 0;
    for (int p = piece; net_.streamlines[p].parent >= 0; p = net_.streamlines[p].parent) ++g;
    return g;
  }

  /// Where the piece would reach the boundary going on along dir: its last stretch
  /// extrapolated to zero radius (from the rate at which the radius falls along the trace),
  /// with the distance between the feet of that point on the surface's two generators (small
  /// on a convex edge; infinite when either is unknown). None when the radius does not fall.
  struct BoundaryEnd {
    Vec3 x, feet_mid;
    double feet_gap = std::numeric_limits<double>::infinity();
  };
  std::optional<BoundaryEnd> boundary_end(int piece, const Vec3& dir) const {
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

  /// Ends the piece on the boundary. The surface's mesh stops where its balls are still a
  /// little away from the boundary: the last stretch is extrapolated to zero radius (from
  /// the rate at which the radius falls along the trace), then put on the boundary where
  /// the feet on the surface's two generators meet there (a convex edge).
  void end_on_boundary(int piece, const Vec3& dir) { end_on_boundary(piece, boundary_end(piece, dir)); }

  /// The same with the piece's boundary_end found already.
  void end_on_boundary(int piece, const std::optional<BoundaryEnd>& end) {
    net_.streamlines[piece].end = LineEnd::Boundary;
    if (!end) return;
    // Where the two generators' feet do not meet along a convex edge, a sheet between a face
    // and a concave edge ending on it runs into the edge's end (s10o: the wedge's edge z = 5
    // where it meets the cylinder).
    const auto gs = generators(net_.streamlines[piece].surface);
    Vec3 x = end->x;
    if (end->feet_gap < 0.5 * mo_.spacing) x = end->feet_mid;
    else if (const auto v = vertex_on({gs[0], gs[1]}, end->x, 2 * mo_.spacing)) x = *v;
    push_point_raw(piece, x, exact_.distance_to_boundary_fast(x));
  }

  void push_point_raw(int piece, const Vec3& x, double r) {
    net_.streamlines[piece].polyline.push_back(x);
    net_.streamlines[piece].radius.push_back(r);
    triangles_[piece].push_back(-1);
  }

  /// A few Laplacian passes on every piece; the ends stay, the other points move by walking
  /// on the surface towards their smoothed position (so they stay on it), and take the
  /// radius found there.
  void smooth(size_t first) {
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
        const double t = ab.squaredNorm() > 0 ? std::clamp((sl.polyline.back() - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
        const Vec3 q = a + t * ab;
        if ((q - sl.polyline.back()).norm() < best_d)
          best_d = (q - sl.polyline.back()).norm(), best = q, best_r = (1 - t) * target.radius[k] + t * target.radius[k1];
      }
      sl.polyline.back() = best;
      sl.radius.back() = best_r;
    }
  }

  /// How near a trace must come to singular point l to end there (r: the join radius):
  /// within r, but never from halfway to another singular point: where they are closer
  /// together than the balls are large (a disc's four points under a small boss), a line
  /// running between them must reach the one it heads for.
  double capture_radius(int l, double r) const { return std::min(r, 0.25 * room_[l]); }

  /// A Type-2 line's singular point (the middle of its three points).
  Vec3 singular_point(int l) const {
    const auto& pl = sing_.lines[l].polyline;
    return pl.size() == 3 ? pl[1] : pl.front();
  }

  const medial::MedialObject& mo_;
  const crossfield::CrossField& field_;
  const Singularities& sing_;
  const geometry::BoundaryModel& model_;
  const geometry::ExactGeometry& exact_;
  const NetworkParams& params_;
  const Closer& closer_;
  int cap_ = 0;  ///< most pieces before giving up (a runaway network)
  PointGrid grid_;
  PointGrid line_grid_;  ///< points of the Type-1 lines entering surfaces (`piece`: the line)
  std::vector<std::unique_ptr<SurfaceMesh>> meshes_;
  std::map<std::pair<int, int>, int> gen_of_;
  std::map<std::pair<int, int>, int> singular_triangle_;  ///< (surface, triangle) → Type-2 line
  std::deque<Seed> queue_;
  std::vector<double> room_;  ///< per singularity line: distance to the nearest other Type-2 point of its surface
  std::vector<std::pair<int, int>> retraced_;  ///< (piece, the piece whose line it takes in reverse)
  std::set<int> given_;  ///< pieces along a seam given a generator carried on in this closing round
  struct Entry {
    Vec3 x;        ///< where the piece entered the surface
    int piece;     ///< the piece
    int seam;      ///< the medial edge it came across (-1: none)
  };
  std::map<int, std::vector<Entry>> crossings_;  ///< per surface: where pieces entered it
  static constexpr int kMaxGenerations = 64;
  std::vector<std::vector<int>> triangles_;                ///< per piece, per point: its triangle (-1 unknown)
  LineNetwork net_;
};

}  // namespace

LineNetwork trace_network(const medial::MedialObject& mo, const crossfield::CrossField& field,
                          const Singularities& sing, const geometry::BoundaryModel& model,
                          const geometry::ExactGeometry& exact, const NetworkParams& params,
                          const Closer& closer) {
  return Tracer(mo, field, sing, model, exact, params, closer).run();
}

}  // namespace mhx::network

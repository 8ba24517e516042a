// Singularity lines: Type-2 from the cross fields' singular triangles, Type-1 from the
// cross-sections of medial edges (carried lines and flips where lines enter a surface).
#include "network/singularities.h"

#include "frames/medial_frames.h"
#include "network/lookup.h"
#include "network/surface_mesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <set>

namespace mhx::network {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// The 24 rotations of the cube (signed permutation matrices with determinant 1).
const std::vector<Eigen::Matrix3d>& cube_group() {
  static const std::vector<Eigen::Matrix3d> group = [] {
    std::vector<Eigen::Matrix3d> g;
    const int perm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (const auto& pm : perm)
      for (int signs = 0; signs < 8; ++signs) {
        Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
        for (int r = 0; r < 3; ++r) m(r, pm[r]) = (signs >> r) & 1 ? -1.0 : 1.0;
        if (m.determinant() > 0) g.push_back(m);
      }
    return g;
  }();
  return group;
}

/// The smallest rotation taking frame `from` onto frame `to` (axes as columns, up to the cube
/// symmetries), as its component about `tau` (radians, right-handed).
double twist(const Eigen::Matrix3d& from, const Eigen::Matrix3d& to, const Vec3& tau) {
  Eigen::Matrix3d best = Eigen::Matrix3d::Identity();
  double best_trace = -1e300;
  for (const auto& sym : cube_group()) {
    const Eigen::Matrix3d rel = to * sym * from.transpose();
    if (rel.trace() > best_trace) best_trace = rel.trace(), best = rel;
  }
  const Eigen::AngleAxisd aa(best);
  return aa.angle() * aa.axis().dot(tau);
}

/// Walks along the cross field of one surface from the point nearest `start`, with Heun steps
/// on the surface (cross_field_step) along the branch nearest the previous direction; stops on the
/// border, at a singular triangle, or after `max_length`.
std::vector<Vec3> trace_cross_field(const SurfaceMesh& m, const crossfield::SurfaceCrossField& f, const Vec3& start,
                                    Vec3 dir, double step, double max_length) {
  SurfacePoint p = closest_point(m, start);
  if (p.triangle < 0) return {start};
  step = std::min(step, 0.5 * m.mean_edge);
  if (!(step > 0)) return {start};
  std::vector<Vec3> line{start};
  if ((p.x - start).norm() > 0) line.push_back(p.x);
  for (double length = 0; length < max_length;) {
    if (cross_direction(m, f, p, dir).squaredNorm() == 0) break;
    const Walk w = cross_field_step(m, f, p, dir, step);
    if (w.length < 1e-3 * step && !w.border) break;  // stuck
    p = w.end;
    dir = w.direction;
    length += w.length;
    line.push_back(p.x);
    if (w.border || f.index[p.triangle] != 0) break;  // left the surface, or reached a singularity
  }
  return line;
}


/// Two carried Type-1 lines ending on either side of a sheet may be one line crossing it: each
/// end then enters the sheet and traces the same path to the other. Where an entering line
/// ends within `tol` of where another on its surface starts (a carried line's end), it ends
/// exactly there; the other, if it ends back where the first starts, is the same line traced
/// the other way and is dropped (else its strips would lie over the first's).
void join_retraced_entering_lines(Singularities& out, double tol) {
  auto entering = [&](const SingularityLine& l) {
    return l.type == SingularityType::Type1 && l.surface.valid() && l.polyline.size() >= 2;
  };
  std::vector<char> dropped(out.lines.size(), 0);
  for (size_t a = 0; a < out.lines.size(); ++a) {
    if (dropped[a] || !entering(out.lines[a])) continue;
    for (size_t b = 0; b < out.lines.size(); ++b) {
      auto& la = out.lines[a];
      const auto& lb = out.lines[b];
      if (b == a || dropped[b] || !entering(lb) || lb.surface != la.surface) continue;
      if ((la.polyline.back() - lb.polyline.front()).norm() > tol) continue;
      la.polyline.back() = lb.polyline.front();
      if ((lb.polyline.back() - la.polyline.front()).norm() <= tol) dropped[b] = 1;
      break;
    }
  }
  size_t kept = 0;
  for (size_t l = 0; l < out.lines.size(); ++l) {
    if (dropped[l]) continue;
    if (kept != l) out.lines[kept] = std::move(out.lines[l]);
    ++kept;
  }
  out.lines.resize(kept);
}

/// Distance from x to the nearest medial edge (infinite if there is none). Any edge, not only
/// those a surface lists: sheets meet only along medial edges, so one this close to a point of
/// a sheet runs along that sheet's border.
double distance_to_edges(const medial::MedialObject& mo, const Vec3& x) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& e : mo.edges)
    if (const auto q = closest_on_medial_edge(mo, e, x)) best = std::min(best, (*q - x).norm());
  return best;
}

/// Distance from x to the border of surface s's mesh away from the solid's boundary (its edges
/// used by one triangle, whose ends' balls are larger than `min_radius`): where the sheet meets
/// another that goes on from it tangentially, a seam the medial stage keeps no medial edge for.
double distance_to_inner_border(const medial::MedialObject& mo, const medial::MedialSurface& s, const Vec3& x,
                                double min_radius) {
  std::map<std::pair<int, int>, int> uses;
  for (const auto& t : s.triangles)
    for (int k = 0; k < 3; ++k) ++uses[std::minmax(t[k], t[(k + 1) % 3])];
  double best = std::numeric_limits<double>::infinity();
  for (const auto& [e, n] : uses) {
    if (n != 1) continue;
    const auto& pa = mo.points[s.points[e.first]];
    const auto& pb = mo.points[s.points[e.second]];
    if (pa.radius <= min_radius || pb.radius <= min_radius) continue;
    best = std::min(best, (closest_on_segment(x, pa.position, pb.position) - x).norm());
  }
  return best;
}

/// Per surface: the positions of the medial vertices it meets (through the medial edges
/// bounding it).
std::vector<std::vector<Vec3>> junctions_of_surfaces(const medial::MedialObject& mo) {
  std::vector<std::vector<Vec3>> junctions_of(mo.surfaces.size());
  for (const auto& v : mo.vertices) {
    std::set<int> met;
    for (MedialEdgeId e : v.edges)
      for (MedialSurfaceId sj : mo.edges[e.index()].surfaces) met.insert(sj.value);
    for (int sj : met) junctions_of[sj].push_back(mo.points[v.point].position);
  }
  return junctions_of;
}

/// The centroid of triangle t of surface s.
Vec3 triangle_centroid(const medial::MedialObject& mo, const medial::MedialSurface& s, int t) {
  const auto& tri = s.triangles[t];
  return Vec3((mo.points[s.points[tri[0]]].position + mo.points[s.points[tri[1]]].position +
               mo.points[s.points[tri[2]]].position) /
              3);
}

/// The singular triangles of surface `sid` whose singular points are trusted; the others go to
/// out.unused_points.
std::vector<int> trusted_singular_triangles(Singularities& out, const medial::MedialObject& mo,
                                            const crossfield::SurfaceCrossField& f, MedialSurfaceId sid) {
  const auto& s = mo.surfaces[sid.index()];
  const bool face_face = s.generators[0].valid() && s.generators[1].valid() &&
                         mo.generators[s.generators[0].index()].kind == EntityKind::Face &&
                         mo.generators[s.generators[1].index()].kind == EntityKind::Face;
  std::vector<int> singular;
  for (size_t t = 0; t < s.triangles.size(); ++t) {
    if (f.index[t] == 0) continue;
    // A sheet that kept its Voronoi-facet fans is jagged: its curvature sits at the fan
    // vertices and shows up as singular triangles there. Its field is kept for the streamlines
    // that cross it, its singular points are not trusted.
    if (!face_face || !s.remeshed) {
      out.unused_points.emplace_back(sid, static_cast<int>(t));
      continue;
    }
    singular.push_back(static_cast<int>(t));
  }
  return singular;
}

/// The singular triangles in regions, by region root: chained through centroids closer than
/// the sample spacing.
std::map<int, std::vector<int>> singular_regions(const medial::MedialObject& mo, const medial::MedialSurface& s,
                                                 const std::vector<int>& singular) {
  std::vector<int> cluster(singular.size());
  for (size_t i = 0; i < singular.size(); ++i) cluster[i] = static_cast<int>(i);
  std::function<int(int)> find = [&](int i) { return cluster[i] == i ? i : cluster[i] = find(cluster[i]); };
  for (size_t i = 0; i < singular.size(); ++i)
    for (size_t j = i + 1; j < singular.size(); ++j)
      if ((triangle_centroid(mo, s, singular[i]) - triangle_centroid(mo, s, singular[j])).norm() < mo.spacing)
        cluster[find(static_cast<int>(i))] = find(static_cast<int>(j));
  std::map<int, std::vector<int>> regions;
  for (size_t i = 0; i < singular.size(); ++i) regions[find(static_cast<int>(i))].push_back(singular[i]);
  return regions;
}

/// Whether a triangle of the region has a corner at one of the surface's medial vertices
/// (within 1 % of the spacing).
bool cornered_at_junction(const medial::MedialObject& mo, const medial::MedialSurface& s,
                          const std::vector<int>& members, const std::vector<Vec3>& junctions) {
  bool corner = false;
  for (int u : members)
    for (int v : s.triangles[u])
      for (const Vec3& j : junctions)
        corner = corner || (mo.points[s.points[v]].position - j).norm() < 0.01 * mo.spacing;
  return corner;
}

/// Adds the Type-2 line of a singular region of surface `sid`, at its triangle nearest the
/// region's centre, extruded to both faces; none when its indices cancel, or when it is the
/// surface's corner or on its border (counted in `out`).
void add_region_line(Singularities& out, const medial::MedialObject& mo, const crossfield::SurfaceCrossField& f,
                     MedialSurfaceId sid, const std::vector<int>& members, const std::vector<Vec3>& junctions,
                     const geometry::ExactGeometry& exact, const SingularityParams& params) {
  const auto& s = mo.surfaces[sid.index()];
  auto centroid = [&](int t) { return triangle_centroid(mo, s, t); };
  int index = 0;
  Vec3 mean = Vec3::Zero();
  for (int t : members) index += f.index[t], mean += centroid(t) / static_cast<double>(members.size());
  if (members.size() > 1) out.merged_triangles += static_cast<int>(members.size());
  if (index == 0) return;
  // A region with a triangle cornered at a medial vertex of the surface (within 1 % of the
  // spacing) is the surface's corner, not a singular point inside it. At a junction (four
  // or more touches) the frame is that of a cross-section that is singular or nearly so:
  // three faces at 120° around a long prism's axis leave its rotation about the axis free,
  // and a Type-1 line ends at such a point. Whether the crosses of the triangles there wind
  // about the corner then follows the last digits of the touching vectors (and re-meshed
  // sheets often have slivers there). It is the corner's turning, or the end of the Type-1
  // line, which has its own streamlines and reaches the boundary along a touching vector
  // (paper §6).
  if (cornered_at_junction(mo, s, members, junctions)) {
    ++out.corner_points;
    return;
  }
  int t = members.front();
  double extent = 0;
  for (int u : members) {
    if ((centroid(u) - mean).norm() < (centroid(t) - mean).norm()) t = u;
    extent = std::max(extent, (centroid(u) - mean).norm());
  }
  const Vec3 c = centroid(t);
  if (std::min(distance_to_edges(mo, c), distance_to_inner_border(mo, s, c, mo.spacing)) <
      params.border_distance * mo.spacing) {
    ++out.border_points;
    return;
  }
  const auto fa = foot_on_generator(mo.generators[s.generators[0].index()], exact, c);
  const auto fb = foot_on_generator(mo.generators[s.generators[1].index()], exact, c);
  SingularityLine line;
  line.type = SingularityType::Type2;
  line.index = index;
  line.surface = sid;
  line.triangle = t;
  line.extent = extent;
  if (fa) line.polyline.push_back(*fa);
  line.polyline.push_back(c);
  if (fb) line.polyline.push_back(*fb);
  out.lines.push_back(std::move(line));
}

/// Type-2 lines of surface `sid`. Singular triangles closer than the sample spacing are one
/// singular region (a field that turns within a few triangles, e.g. next to a curved face):
/// its net index is one singularity, at its triangle nearest the region's centre; a region
/// whose indices cancel has none. The indices' sum, so Poincaré–Hopf, is unchanged.
void add_type2_lines(Singularities& out, const medial::MedialObject& mo, const crossfield::SurfaceCrossField& f,
                     MedialSurfaceId sid, const std::vector<Vec3>& junctions, const geometry::ExactGeometry& exact,
                     const SingularityParams& params) {
  const std::vector<int> singular = trusted_singular_triangles(out, mo, f, sid);
  for (const auto& [root, members] : singular_regions(mo, mo.surfaces[sid.index()], singular))
    add_region_line(out, mo, f, sid, members, junctions, exact, params);
}

/// The cross-section index at each point of a medial edge, and its gaps, where it is usable
/// (a ball of nonzero radius and a tangent).
struct CrossSections {
  std::vector<int> q;
  std::vector<std::vector<Gap>> gaps;
  std::vector<char> usable;
};

/// The cross-sections of medial edge e.
CrossSections cross_sections(const medial::MedialObject& mo, const medial::MedialEdge& e,
                             const geometry::BoundaryModel& model, const geometry::ExactGeometry& exact) {
  const int n = static_cast<int>(e.polyline.size());
  CrossSections cs{std::vector<int>(n, 0), std::vector<std::vector<Gap>>(n), std::vector<char>(n, 0)};
  for (int k = 0; k < n; ++k) {
    const auto& p = mo.points[e.polyline[k]];
    if (p.radius <= 0) continue;
    const Vec3 tangent =
        mo.points[e.polyline[std::min(k + 1, n - 1)]].position - mo.points[e.polyline[std::max(k - 1, 0)]].position;
    if (tangent.norm() == 0) continue;
    cs.q[k] = frame_turning_index(p, frames::touch_directions(p, model, exact), tangent, &cs.gaps[k]);
    cs.usable[k] = 1;
  }
  return cs;
}

/// Length of the edge's polyline from point k to point j.
double run_length(const medial::MedialObject& mo, const medial::MedialEdge& e, int k, int j) {
  double length = 0;
  for (int m = k; m < j; ++m)
    length += (mo.points[e.polyline[m + 1]].position - mo.points[e.polyline[m]].position).norm();
  return length;
}

/// The Type-1 line of index q carried by edge ei along its run of points k to j.
SingularityLine carried_line(const medial::MedialObject& mo, size_t ei, int q, int k, int j) {
  const auto& e = mo.edges[ei];
  const int n = static_cast<int>(e.polyline.size());
  SingularityLine line;
  line.type = SingularityType::Type1;
  line.index = q;
  line.edge = MedialEdgeId(static_cast<int>(ei));
  // A run that stops a point or two short of a medial vertex (whose own cross-section
  // has more touches) goes on to it: the line ends there, and so do the partition strips
  // of the line and of the streamlines seeded at that end, on one shared segment.
  const int first = k <= 2 && e.ends[0].valid() ? 0 : k, last = j >= n - 3 && e.ends[1].valid() ? n - 1 : j;
  for (int m = first; m <= last; ++m) line.polyline.push_back(mo.points[e.polyline[m]].position);
  return line;
}

/// A change of index along a medial edge: from the run ending at point a (index qa) to the run
/// starting at point b (index qb).
struct IndexChange {
  int a = -1, qa = 0, b = -1, qb = 0;
};

/// Adds the Type-1 line entering surface sid where edge ei's index changes (`change`), across
/// gap `gb` of point b's cross-section, traced along the surface's cross field (at least
/// three points), if it has a direction into the surface.
void add_entering_line(Singularities& out, const medial::MedialObject& mo, const crossfield::CrossField& field,
                       const geometry::BoundaryModel& model, const SingularityParams& params, size_t ei,
                       MedialSurfaceId sid, const IndexChange& change, const Gap& gb) {
  const auto& e = mo.edges[ei];
  const auto& pa = mo.points[e.polyline[change.a]];
  const auto& pb = mo.points[e.polyline[change.b]];
  const int prev_q = change.qa, q = change.qb;
  const Vec3 start = 0.5 * (pa.position + pb.position);
  const Vec3 tangent = pb.position - pa.position;
  // Into the surface: it runs from the edge towards the corner between its two faces,
  // along the bisector of their touching vectors.
  const Vec3 bis = pb.touches[gb.a].vector.normalized() + pb.touches[gb.b].vector.normalized();
  Vec3 dir = bis - bis.dot(tangent.normalized()) * tangent.normalized();
  if (dir.norm() == 0) return;
  SingularityLine line;
  line.type = SingularityType::Type1;
  // It carries on the index that the edge loses here: that of the run with the
  // larger one (the same whichever way the edge's polyline runs).
  line.index = std::abs(prev_q) >= std::abs(q) ? prev_q - q : q - prev_q;
  line.edge = MedialEdgeId(static_cast<int>(ei));
  line.surface = sid;
  line.polyline = trace_cross_field(build_surface_mesh(mo, sid), field.surfaces[sid.index()], start, dir.normalized(),
                                    params.trace_step * mo.spacing, params.max_trace_length * model.diagonal);
  // It starts where the carried line stops (the end of the run with the larger
  // index), so that their partition strips share their end segments there.
  line.polyline.insert(line.polyline.begin(), std::abs(prev_q) >= std::abs(q) ? pa.position : pb.position);
  if (line.polyline.size() >= 3) out.lines.push_back(std::move(line));
}

/// A change of index between runs: a line enters the surface whose gap flipped (the same pair
/// of touches on both sides of the change, their frames turned by π/4 or more between them).
void add_entering_lines(Singularities& out, const medial::MedialObject& mo, const crossfield::CrossField& field,
                        const geometry::BoundaryModel& model, const SingularityParams& params,
                        const std::map<std::pair<int, int>, int>& gen_of, size_t ei, const CrossSections& cs,
                        const IndexChange& change) {
  const auto& e = mo.edges[ei];
  const auto& pa = mo.points[e.polyline[change.a]];
  const auto& pb = mo.points[e.polyline[change.b]];
  for (const Gap& gb : cs.gaps[change.b]) {
    for (const Gap& ga : cs.gaps[change.a]) {
      if (!(pa.touches[ga.a].entity == pb.touches[gb.a].entity && pa.touches[ga.b].entity == pb.touches[gb.b].entity))
        continue;
      if (std::abs(ga.turn - gb.turn) < kPi / 4) continue;  // this pair's frames did not flip
      // The surface between those two generators along this edge.
      const auto g1 = gen_of.find({static_cast<int>(pb.touches[gb.a].entity.kind), pb.touches[gb.a].entity.index});
      const auto g2 = gen_of.find({static_cast<int>(pb.touches[gb.b].entity.kind), pb.touches[gb.b].entity.index});
      if (g1 == gen_of.end() || g2 == gen_of.end()) continue;
      for (MedialSurfaceId sid : e.surfaces) {
        const auto& s = mo.surfaces[sid.index()];
        const std::set<int> want{g1->second, g2->second}, have{s.generators[0].value, s.generators[1].value};
        if (want != have || !field.surfaces[sid.index()].failure.empty()) continue;
        add_entering_line(out, mo, field, model, params, ei, sid, change, gb);
      }
    }
  }
}

/// Type-1 lines of medial edge ei: runs of constant cross-section index; a nonzero run is a
/// line carried by the edge, and a change of index between runs a line entering a surface.
void add_type1_lines(Singularities& out, const medial::MedialObject& mo, const crossfield::CrossField& field,
                     const geometry::BoundaryModel& model, const geometry::ExactGeometry& exact,
                     const SingularityParams& params, const std::map<std::pair<int, int>, int>& gen_of, size_t ei) {
  const auto& e = mo.edges[ei];
  const int n = static_cast<int>(e.polyline.size());
  if (n < 3) return;
  const CrossSections cs = cross_sections(mo, e, model, exact);
  const std::vector<int>& q = cs.q;
  // Runs of constant index; a nonzero run is a line carried by the edge.
  int k = 0;
  int prev_run_end = -1, prev_q = 0;
  bool prev_carried = false;
  while (k < n) {
    if (!cs.usable[k]) {
      ++k;
      continue;
    }
    int j = k;
    while (j + 1 < n && cs.usable[j + 1] && q[j + 1] == q[k]) ++j;
    // A carried line spans a few samples at least; a run of two points next to a junction
    // is the cross-section's noise there.
    const double length = run_length(mo, e, k, j);
    const bool carried = j > k + 1 && length >= 1.5 * mo.spacing && q[k] != 0;
    if (carried) out.lines.push_back(carried_line(mo, ei, q[k], k, j));
    // A change of index between runs: a line enters the surface whose gap flipped.
    // Only from a carried line: the end of a short run (noise next to a junction) is not one.
    const bool from_carried = std::abs(prev_q) >= std::abs(q[k]) ? prev_carried : carried;
    if (prev_run_end >= 0 && j > k && prev_q != q[k] && from_carried)
      add_entering_lines(out, mo, field, model, params, gen_of, ei, cs, {prev_run_end, prev_q, k, q[k]});
    if (j > k) prev_run_end = j, prev_q = q[k], prev_carried = carried;
    k = j + 1;
  }
}

/// Counts the lines by sign and type.
void count_lines(Singularities& out) {
  for (const auto& l : out.lines) {
    out.positive += l.index < 0;
    out.negative += l.index > 0;
    out.type1 += l.type == SingularityType::Type1;
    out.type2 += l.type == SingularityType::Type2;
  }
}
}  // namespace

int frame_turning_index(const medial::MedialPoint& p, const std::vector<std::vector<Vec3>>& directions,
                        const Vec3& tangent, std::vector<Gap>* gaps) {
  const Vec3 tau = tangent.normalized();
  const Vec3 b1 = (std::abs(tau.x()) < 0.6 ? Vec3::UnitX() : Vec3::UnitY()).cross(tau).normalized();
  const Vec3 b2 = tau.cross(b1);
  // Touches around the line, by the angle of their touching vectors across it.
  std::vector<std::pair<double, int>> around;
  std::vector<Vec3> face_dirs;
  for (size_t i = 0; i < p.touches.size(); ++i)
    if (directions[i].size() == 1) face_dirs.push_back(directions[i][0]);
  std::vector<Eigen::Matrix3d> rot(p.touches.size(), Eigen::Matrix3d::Identity());
  for (size_t i = 0; i < p.touches.size(); ++i) {
    const Vec3 t = p.touches[i].vector;
    const Vec3 d = t - t.dot(tau) * tau;
    if (directions[i].empty() || t.norm() == 0 || d.norm() <= 1e-6 * t.norm()) continue;
    frames::SH9 a;
    if (directions[i].size() == 1 && p.touches[i].entity.kind == EntityKind::Face) {
      std::vector<Vec3> others;
      for (const Vec3& o : face_dirs)
        if ((o - directions[i][0]).norm() > 1e-12) others.push_back(o);
      a = frames::fit_frame_per_vector(directions[i][0], others);
    } else {
      a = frames::fit_frame_to_vectors(directions[i]);
    }
    rot[i] = frames::rotation_from_sh(a);
    around.emplace_back(std::atan2(d.dot(b2), d.dot(b1)), static_cast<int>(i));
  }
  if (gaps) gaps->clear();
  if (around.size() < 2) return 0;
  std::sort(around.begin(), around.end());
  double total = 0;
  for (size_t k = 0; k < around.size(); ++k) {
    const int i = around[k].second, j = around[(k + 1) % around.size()].second;
    const double turn = twist(rot[i], rot[j], tau);
    total += turn;
    if (gaps) gaps->push_back({i, j, turn});
  }
  return static_cast<int>(std::lround(total / (kPi / 2)));
}

Singularities find_singularities(const medial::MedialObject& mo, const crossfield::CrossField& field,
                                 const geometry::BoundaryModel& model, const geometry::ExactGeometry& exact,
                                 const SingularityParams& params) {
  Singularities out;
  // The medial vertices each surface meets (through the medial edges bounding it).
  const std::vector<std::vector<Vec3>> junctions_of = junctions_of_surfaces(mo);
  // Type-2: singular triangles of surfaces between two faces, extruded to both faces.
  for (size_t si = 0; si < mo.surfaces.size(); ++si) {
    const auto& f = field.surfaces[si];
    if (!f.failure.empty()) continue;
    add_type2_lines(out, mo, f, MedialSurfaceId(static_cast<int>(si)), junctions_of[si], exact, params);
  }
  // Type-1: along every medial edge, the cross-section index at each point.
  const auto gen_of = generator_of_entity(mo);
  for (size_t ei = 0; ei < mo.edges.size(); ++ei) add_type1_lines(out, mo, field, model, exact, params, gen_of, ei);
  join_retraced_entering_lines(out, 2 * mo.spacing);
  count_lines(out);
  return out;
}

}  // namespace mhx::network

// Clean meshes of medial sheets from footprint maps. For a planar face A, grow at every point
// q of A the ball tangent to A at q until it touches another generator G(q): this labels A
// by which sheet its points belong to (each boundary point has exactly one maximal ball), and
// the sheet (A, B) is the graph of the radius over {q : G(q) = B}. A quality 2D Delaunay mesh
// of A is labelled, triangles straddling two labels are cut at the exact switch points found
// by bisection (marching triangles), and every vertex is lifted onto the exact sheet.
#include <algorithm>
#include <exception>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <map>
#include <set>

#include "medial/footprint.h"
#include "medial/medial_internal.h"

namespace mhx::medial::detail {

namespace {

Plane plane_of(const geometry::BoundaryFace& f) {
  Plane P;
  P.o = f.plane_point;
  P.n = f.plane_normal.normalized();
  const Vec3 a = std::abs(P.n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  P.u = P.n.cross(a).normalized();
  P.v = P.n.cross(P.u);
  return P;
}

/// Which generator meshes the sheet between two: a planar face before a curved one, a face
/// before an edge or a vertex, then the lower index.
std::pair<int, int> mesh_priority(const MedialObject& mo, const geometry::BoundaryModel& model, int g) {
  const Generator& gen = mo.generators[g];
  if (gen.kind != EntityKind::Face) return {2, g};
  return {model.faces[gen.members[0]].type == geometry::SurfaceType::Plane ? 0 : 1, g};
}

/// The face's boundary wires as closed 2D polylines, chained from its edges' polylines.
std::vector<std::vector<Eigen::Vector2d>> face_loops(const geometry::BoundaryModel& model, int f, const Plane& P) {
  std::vector<int> edges;
  for (EdgeId e : model.faces[f].edges)
    if (!model.edges[e.index()].degenerate) edges.push_back(e.value);
  std::vector<char> used(edges.size(), 0);
  std::vector<std::vector<Eigen::Vector2d>> loops;
  for (size_t s = 0; s < edges.size(); ++s) {
    if (used[s]) continue;
    used[s] = 1;
    const auto& first = model.edges[edges[s]];
    std::vector<Vec3> pts(first.polyline.begin(), first.polyline.end());
    VertexId start = first.vertices[0], cur = first.vertices[1];
    while (cur != start) {
      bool found = false;
      for (size_t k = 0; k < edges.size() && !found; ++k) {
        if (used[k]) continue;
        const auto& be = model.edges[edges[k]];
        if (be.vertices[0] != cur && be.vertices[1] != cur) continue;
        used[k] = found = true;
        if (be.vertices[0] == cur) {
          pts.insert(pts.end(), be.polyline.begin() + 1, be.polyline.end());
          cur = be.vertices[1];
        } else {
          pts.insert(pts.end(), be.polyline.rbegin() + 1, be.polyline.rend());
          cur = be.vertices[0];
        }
      }
      if (!found) return {};  // not a closed wire
    }
    if (pts.size() > 1 && (pts.front() - pts.back()).norm() < 1e-12 * model.diagonal) pts.pop_back();
    std::vector<Eigen::Vector2d> loop;
    for (const auto& p : pts) loop.push_back(P.to2d(p));
    loops.push_back(std::move(loop));
  }
  return loops;
}

/// The point of triangle `t` (2D) nearest to x: x itself if inside.
Eigen::Vector2d closest_in_triangle(const std::array<Eigen::Vector2d, 3>& t, const Eigen::Vector2d& x) {
  auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); };
  const double sense = cross(t[1] - t[0], t[2] - t[0]) > 0 ? 1 : -1;
  bool inside = true;
  for (int k = 0; k < 3; ++k) inside = inside && sense * cross(t[(k + 1) % 3] - t[k], x - t[k]) >= 0;
  if (inside) return x;
  Eigen::Vector2d best = t[0];
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d a = t[k], e = t[(k + 1) % 3] - a;
    const double u = std::clamp((x - a).dot(e) / std::max(e.squaredNorm(), 1e-300), 0.0, 1.0);
    if ((a + u * e - x).squaredNorm() < (best - x).squaredNorm()) best = a + u * e;
  }
  return best;
}

/// Sheets the Voronoi pass found, by generator pair: their indices in mo.surfaces.
using SheetsByPair = std::map<std::pair<int, int>, std::vector<int>>;
using Triangle = std::array<int, 3>;
using Polygon2d = std::vector<Eigen::Vector2d>;

/// A face that meshes some sheet of its own (see mesh_priority): its chart and its quality 2D mesh.
struct FaceJob {
  int ga = -1;
  Chart chart;
  std::vector<std::vector<Eigen::Vector2d>> loops;
  Mesh2d mesh;
  Footprint outcome = Footprint::Degenerate;
};

/// The faces that mesh some sheet of their own, each with its chart and its boundary loops in
/// it (the charts need OpenCASCADE: one thread, through `first`).
std::vector<FaceJob> face_jobs(const MedialObject& mo, const geometry::BoundaryModel& model, const Refiner& first,
                               const SheetsByPair& by_pair) {
  std::vector<FaceJob> jobs;
  for (size_t ga = 0; ga < mo.generators.size(); ++ga) {
    const Generator& gen = mo.generators[ga];
    if (gen.kind != EntityKind::Face) continue;
    const int fa = gen.members[0];
    const auto mine = mesh_priority(mo, model, static_cast<int>(ga));
    bool wanted = false;
    for (const auto& [pair, list] : by_pair) {
      const int other = pair.first == static_cast<int>(ga) ? pair.second : pair.second == static_cast<int>(ga) ? pair.first : -1;
      wanted = wanted || (other >= 0 && mine < mesh_priority(mo, model, other));
    }
    if (!wanted) continue;
    FaceJob job;
    job.ga = static_cast<int>(ga);
    job.chart.face = FaceId(fa);
    job.chart.planar = model.faces[fa].type == geometry::SurfaceType::Plane;
    if (job.chart.planar) {
      job.chart.P = plane_of(model.faces[fa]);
      job.loops = face_loops(model, fa, job.chart.P);
    } else {
      job.chart.fc = first.exact().face_chart(FaceId(fa));
      job.loops = job.chart.fc.wires;
    }
    if (!job.loops.empty()) jobs.push_back(std::move(job));
  }
  return jobs;
}

/// Meshes every job's loops at edge length h, in parallel (CGAL alone).
void mesh_footprints(std::vector<FaceJob>& jobs, size_t workers, double h) {
  parallel_for(
      jobs.size(), workers, [&](size_t, size_t j) { jobs[j].outcome = triangulate_loops_2d(jobs[j].loops, h, jobs[j].mesh); },
      2);
}

/// What the steps re-meshing one face A's sheets share.
struct FaceWork {
  const MedialObject& mo;
  const geometry::BoundaryModel& model;
  const std::vector<const Refiner*>& refiners;
  int ga;              ///< A's generator
  int fa;              ///< A
  const Chart& chart;  ///< A's chart
  Mesh2d& m;           ///< A's 2D mesh (vertices move onto seams)
  double h;
};

/// Where the label switches along a mesh edge.
struct Cut {
  Eigen::Vector2d q = Eigen::Vector2d::Zero();
  double t = 0.5;  ///< where along the edge (min index → max index)
};
using Cuts = std::map<std::pair<int, int>, Cut>;

/// Every mesh vertex's label and radius (in parallel): a border vertex on a convex edge of A
/// takes the face across it at radius 0; the others grow their ball.
std::vector<Growth> label_vertices(const FaceWork& fw, const std::vector<FootprintMap>& maps) {
  const Mesh2d& m = fw.m;
  std::vector<Growth> vg(m.points.size());
  parallel_for(m.points.size(), maps.size(), [&](size_t w, size_t i) {
    if (m.on_constraint[i])
      if (const int g =
              convex_rim_generator(*fw.refiners[w], fw.fa, fw.chart.to3d(fw.refiners[w]->exact(), m.points[i]));
          g >= 0) {
        vg[i] = {g, 0.0};
        return;
      }
    vg[i] = maps[w].grow(m.points[i]);
  });
  return vg;
}

/// The switch along mesh edge i -> j, by bisection (between two labels only their two radii
/// matter: the smaller one wins).
Cut bisect(const FaceWork& fw, const std::vector<Growth>& vg, const Refiner& rf, int i, int j) {
  const Mesh2d& m = fw.m;
  const Chart& chart = fw.chart;
  Eigen::Vector2d a = m.points[i], b = m.points[j];
  const int la = vg[i].label, lb = vg[j].label;
  for (int k = 0; k < 24; ++k) {
    const Eigen::Vector2d mid = 0.5 * (a + b);
    const Vec3 q = chart.to3d(rf.exact(), mid), dir = chart.inward(rf.exact(), mid);
    const auto ra = grow_to(rf, la, q, dir, vg[i].r);
    const auto rb = grow_to(rf, lb, q, dir, vg[j].r);
    (ra && (!rb || *ra <= *rb) ? a : b) = mid;
  }
  Cut c;
  c.q = 0.5 * (a + b);
  const double len = (m.points[j] - m.points[i]).norm();
  c.t = (c.q - m.points[i]).norm() / std::max(len, 1e-300);
  // A switch at an end (a vertex moved onto the seam) is that vertex, exactly.
  if (c.t < 1e-5) c.q = m.points[i], c.t = 0;
  if (c.t > 1 - 1e-5) c.q = m.points[j], c.t = 1;
  return c;
}

/// Cuts the given edges (in parallel) into `cuts`.
void compute_cuts(const FaceWork& fw, const std::vector<Growth>& vg, const std::vector<std::pair<int, int>>& edges,
                  Cuts& cuts) {
  std::vector<Cut> out(edges.size());
  parallel_for(edges.size(), fw.refiners.size(),
               [&](size_t w, size_t n) { out[n] = bisect(fw, vg, *fw.refiners[w], edges[n].first, edges[n].second); });
  for (size_t n = 0; n < edges.size(); ++n) cuts[edges[n]] = out[n];
}

/// The mesh edges (min index, max index) whose ends carry two labels; only those with an end
/// marked in `only`, if given.
std::vector<std::pair<int, int>> edges_to_cut(const Mesh2d& m, const std::vector<Growth>& vg,
                                              const std::vector<char>* only) {
  std::set<std::pair<int, int>> e;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      const int i = std::min(t[k], t[(k + 1) % 3]), j = std::max(t[k], t[(k + 1) % 3]);
      if (vg[i].label == vg[j].label || vg[i].label < 0 || vg[j].label < 0) continue;
      if (only && !(*only)[i] && !(*only)[j]) continue;
      e.emplace(i, j);
    }
  return std::vector<std::pair<int, int>>(e.begin(), e.end());
}

/// Per mesh vertex: the triangles around it.
std::vector<std::vector<int>> triangles_around(const Mesh2d& m) {
  std::vector<std::vector<int>> around(m.points.size());
  for (size_t t = 0; t < m.triangles.size(); ++t)
    for (int k : m.triangles[t]) around[k].push_back(static_cast<int>(t));
  return around;
}

/// Per mesh vertex: 1 where it must not move. Junction triangles (three labels) keep their
/// vertices, and so do their neighbours.
std::vector<char> frozen_at_junctions(const Mesh2d& m, const std::vector<Growth>& vg,
                                      const std::vector<std::vector<int>>& around) {
  std::vector<char> frozen(m.points.size(), 0);
  for (const auto& t : m.triangles)
    if (vg[t[0]].label != vg[t[1]].label && vg[t[1]].label != vg[t[2]].label && vg[t[0]].label != vg[t[2]].label)
      for (int k : t)
        for (int n : around[k])
          for (int x : m.triangles[n]) frozen[x] = 1;
  return frozen;
}

/// A switch close to an inner vertex would leave a sliver: moves the vertex onto the seam (it
/// keeps its label; the cuts next to it then fall on it), when no triangle flips, and freezes
/// its triangles' vertices. Per vertex: 1 if it moved.
std::vector<char> move_onto_seams(Mesh2d& m, const Cuts& cuts, const std::vector<std::vector<int>>& around,
                                  std::vector<char>& frozen, double h) {
  std::vector<char> moved(m.points.size(), 0);
  for (const auto& [e, c] : cuts) {
    const int v = c.t < 0.2 ? e.first : (c.t > 0.8 ? e.second : -1);
    if (v < 0 || m.on_constraint[v] || frozen[v]) continue;
    bool ok = true;
    for (int t : around[v]) {
      std::array<Eigen::Vector2d, 3> q;
      for (int k = 0; k < 3; ++k) q[k] = m.triangles[t][k] == v ? c.q : m.points[m.triangles[t][k]];
      const double area2 = (q[1] - q[0]).x() * (q[2] - q[0]).y() - (q[1] - q[0]).y() * (q[2] - q[0]).x();
      ok = ok && area2 > 1e-6 * h * h;
    }
    if (!ok) continue;
    m.points[v] = c.q;
    moved[v] = 1;
    for (int t : around[v])
      for (int k : m.triangles[t]) frozen[k] = 1;
  }
  return moved;
}

/// Moves vertices onto the seams next to them, grows their balls again from where they are
/// and cuts again the edges at them.
void snap_to_seams(FaceWork& fw, std::vector<Growth>& vg, Cuts& cuts) {
  Mesh2d& m = fw.m;
  const std::vector<std::vector<int>> around = triangles_around(m);
  std::vector<char> frozen = frozen_at_junctions(m, vg, around);
  const std::vector<char> moved = move_onto_seams(m, cuts, around, frozen, fw.h);
  const Refiner& rf = *fw.refiners.front();
  for (size_t v = 0; v < m.points.size(); ++v)
    if (moved[v])
      if (const auto r = grow_to(rf, vg[v].label, fw.chart.to3d(rf.exact(), m.points[v]),
                                 fw.chart.inward(rf.exact(), m.points[v]), vg[v].r))
        vg[v].r = *r;
  compute_cuts(fw, vg, edges_to_cut(m, vg, &moved), cuts);
}

/// The cut of the mesh edge between i and j, either way.
const Cut& cut_of(const Cuts& cuts, int i, int j) { return cuts.at(std::make_pair(std::min(i, j), std::max(i, j))); }

/// The junction inside a triangle with three labels `l` (vertices `v`, cuts c01, c12, c20).
Eigen::Vector2d junction_centre(const FaceWork& fw, const std::array<int, 3>& v, const std::array<int, 3>& l,
                                const Eigen::Vector2d& c01, const Eigen::Vector2d& c12, const Eigen::Vector2d& c20) {
  const Mesh2d& m = fw.m;
  // The junction inside: the footprint of the medial vertex touching all four, if any.
  Eigen::Vector2d centre = (c01 + c12 + c20) / 3;
  const Eigen::Vector2d centroid = centre;
  double best = 1e300;
  for (const auto& mv : fw.mo.vertices) {
    if (!std::binary_search(mv.generators.begin(), mv.generators.end(), GeneratorId(fw.ga))) continue;
    bool all = true;
    for (int lab : l) all = all && std::binary_search(mv.generators.begin(), mv.generators.end(), GeneratorId(lab));
    if (!all) continue;
    const auto f = fw.chart.to2d(fw.refiners.front()->exact(), fw.mo.points[mv.point].position);
    if (!f) continue;
    const double d = (*f - centre).norm();
    if (d < best && d < 2 * fw.h) best = d, centre = *f;
  }
  // The three pieces' fans around the junction cover the triangle once only while it lies
  // inside. A footprint over half an edge outside lies in a neighbouring triangle, and the
  // fans would cover part of that one's pieces again, one turned over (where the label
  // switches fall on one line, the fans then turn by more than 360° and the sheets fail
  // Poincaré–Hopf): take the triangle's nearest point, a little way in. A footprint nearer
  // stays: the sliver turned over is thin, and the sheet still reaches the medial vertex,
  // where streamlines start (pulled in, it would move those streamlines and worsen the mesh).
  const std::array<Eigen::Vector2d, 3> corner{m.points[v[0]], m.points[v[1]], m.points[v[2]]};
  if (const auto in = closest_in_triangle(corner, centre); (in - centre).norm() > 0.5 * fw.h)
    centre = in + 0.1 * (centroid - in);
  return centre;
}

/// Pieces per label: polygons in 2D, the mesh's triangles cut at the label switches, those with
/// three labels about their junction.
std::map<int, std::vector<Polygon2d>> label_pieces(const FaceWork& fw, const std::vector<Growth>& vg,
                                                   const Cuts& cuts) {
  const Mesh2d& m = fw.m;
  std::map<int, std::vector<Polygon2d>> pieces;
  for (const auto& t : m.triangles) {
    const int l0 = vg[t[0]].label, l1 = vg[t[1]].label, l2 = vg[t[2]].label;
    if (l0 < 0 || l1 < 0 || l2 < 0) continue;
    const Eigen::Vector2d &p0 = m.points[t[0]], &p1 = m.points[t[1]], &p2 = m.points[t[2]];
    if (l0 == l1 && l1 == l2) {
      pieces[l0].push_back({p0, p1, p2});
      continue;
    }
    std::array<int, 3> v{t[0], t[1], t[2]};
    std::array<int, 3> l{l0, l1, l2};
    if (l0 != l1 && l1 != l2 && l0 != l2) {
      const auto c01 = cut_of(cuts, v[0], v[1]).q, c12 = cut_of(cuts, v[1], v[2]).q, c20 = cut_of(cuts, v[2], v[0]).q;
      const Eigen::Vector2d centre = junction_centre(fw, v, l, c01, c12, c20);
      pieces[l[0]].push_back({m.points[v[0]], c01, centre, c20});
      pieces[l[1]].push_back({m.points[v[1]], c12, centre, c01});
      pieces[l[2]].push_back({m.points[v[2]], c20, centre, c12});
      continue;
    }
    // Two labels: rotate so that vertex 0 is the odd one out.
    int odd = l0 == l1 ? 2 : (l0 == l2 ? 1 : 0);
    std::rotate(v.begin(), v.begin() + odd, v.end());
    std::rotate(l.begin(), l.begin() + odd, l.end());
    const auto c01 = cut_of(cuts, v[0], v[1]).q, c20 = cut_of(cuts, v[2], v[0]).q;
    pieces[l[0]].push_back({m.points[v[0]], c01, c20});
    pieces[l[1]].push_back({c01, m.points[v[1]], m.points[v[2]], c20});
  }
  return pieces;
}

/// The polygons fan-split into triangles over their welded points (equal 2D points are one,
/// listed in `pts`), without degenerate ones, turned over if `flip`.
std::vector<Triangle> weld_and_fan(const std::vector<Polygon2d>& polys, bool flip, std::vector<Eigen::Vector2d>& pts) {
  std::vector<Triangle> triangles;
  std::map<std::pair<double, double>, int> index;
  auto id_of = [&](const Eigen::Vector2d& q) {
    auto [it, is_new] = index.emplace(std::make_pair(q.x(), q.y()), static_cast<int>(pts.size()));
    if (is_new) pts.push_back(q);
    return it->second;
  };
  for (const auto& poly : polys)
    for (size_t k = 1; k + 1 < poly.size(); ++k) {
      std::array<int, 3> tri{id_of(poly[0]), id_of(poly[k]), id_of(poly[k + 1])};
      if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) continue;
      if (flip) std::swap(tri[1], tri[2]);
      triangles.push_back(tri);
    }
  return triangles;
}

/// The points of a sheet lifted onto it, and whether each lift succeeded.
struct Lifted {
  std::vector<MedialPoint> points;
  std::vector<char> valid;
};

/// Lift (in parallel): the ball tangent to A at each point meeting `label`; all its contacts,
/// exactly. On a convex edge of A it is a ball of radius 0.
Lifted lift_points(const FaceWork& fw, int label, const std::vector<Eigen::Vector2d>& pts) {
  const MedialObject& mo = fw.mo;
  Lifted out;
  out.points.resize(pts.size());
  out.valid.assign(pts.size(), 0);
  parallel_for(pts.size(), fw.refiners.size(), [&](size_t w, size_t n) {
    const Refiner& rf = *fw.refiners[w];
    const Vec3 q = fw.chart.to3d(rf.exact(), pts[n]), dir = fw.chart.inward(rf.exact(), pts[n]);
    auto r = grow_to(rf, label, q, dir, 0.0);
    MedialPoint mp;
    bool good = r.has_value();
    if (!good && convex_rim_generator(rf, fw.fa, q) == label) good = true, r = 0.0;
    if (good && *r <= 1e-7 * fw.model.diagonal) {  // on a convex edge of A: a ball of radius 0
      mp.position = q;
      mp.touches = {{EntityRef{mo.generators[fw.ga].kind, fw.fa}, Vec3::Zero()},
                    {EntityRef{mo.generators[label].kind, mo.generators[label].members[0]}, Vec3::Zero()}};
    } else if (good) {
      const Refined b = rf.ball_at(q + *r * dir);
      good = b.valid && b.r > *r - 1e-6 * fw.model.diagonal;
      mp.position = b.c;
      mp.radius = b.r;
      for (const auto& c : b.contacts) mp.touches.push_back({c.entity, c.foot - b.c});
    }
    std::sort(mp.touches.begin(), mp.touches.end(), [](const Touch& a, const Touch& b) { return a.entity < b.entity; });
    out.points[n] = std::move(mp);
    out.valid[n] = good;
  });
  return out;
}

/// The triangles (over `n` points) by connected component, keyed by the component's root.
std::map<int, std::vector<Triangle>> triangle_components(size_t n, const std::vector<Triangle>& triangles) {
  std::vector<int> comp(n);
  std::iota(comp.begin(), comp.end(), 0);
  std::function<int(int)> find = [&](int x) { return comp[x] == x ? x : comp[x] = find(comp[x]); };
  for (const auto& t : triangles) comp[find(t[1])] = find(t[0]), comp[find(t[2])] = find(t[0]);
  std::map<int, std::vector<Triangle>> parts;
  for (const auto& t : triangles) parts[find(t[0])].push_back(t);
  return parts;
}

/// One re-meshed sheet per component of area at least h²/2, bordered by `edges`, its points
/// the lifted ones it uses, appended to `new_points` (numbered from `base` in mo.points).
std::vector<MedialSurface> sheet_parts(const std::map<int, std::vector<Triangle>>& parts,
                                       const std::vector<MedialPoint>& lifted, const std::array<GeneratorId, 2>& generators,
                                       const std::set<MedialEdgeId>& edges, int base, double h,
                                       std::vector<MedialPoint>& new_points) {
  std::vector<MedialSurface> made;
  for (auto& [root, tris] : parts) {
    MedialSurface part;
    part.generators = generators;
    std::map<int, int> local;
    std::set<EntityRef> ents;
    for (auto t : tris) {
      for (int& k : t) {
        auto [it, is_new] = local.emplace(k, static_cast<int>(part.points.size()));
        if (is_new) {
          part.points.push_back(base + static_cast<int>(new_points.size()));
          for (const auto& tv : lifted[k].touches) ents.insert(tv.entity);
          new_points.push_back(lifted[k]);
        }
        k = it->second;
      }
      auto pos = [&](int local_index) -> const Vec3& { return new_points[part.points[local_index] - base].position; };
      const Vec3 &a = pos(t[0]), &b = pos(t[1]), &c = pos(t[2]);
      part.area += 0.5 * (b - a).cross(c - a).norm();
      part.triangles.push_back(t);
    }
    if (part.area < 0.5 * h * h) continue;
    part.boundary_entities.assign(ents.begin(), ents.end());
    part.edges.assign(edges.begin(), edges.end());
    part.remeshed = true;
    made.push_back(std::move(part));
  }
  return made;
}

/// What re-meshing gives: the sheets made, and which Voronoi sheets they replace.
struct Remeshed {
  std::vector<char> drop;  ///< per sheet of mo.surfaces
  std::vector<MedialSurface> fresh;
};

/// Re-meshes the sheet between A and `label` from its pieces, when A meshes it and the
/// Voronoi analysis found it: weld, fan-split, lift every vertex exactly; adopted (its points
/// appended to mo.points) when it has as many components as the Voronoi sheets it replaces.
void remesh_sheet(MedialObject& mo, const FaceWork& fw, int label, const std::vector<Polygon2d>& polys,
                  const SheetsByPair& by_pair, std::pair<int, int> mine, Remeshed& out) {
  const std::pair<int, int> pair{std::min<int>(fw.ga, label), std::max<int>(fw.ga, label)};
  auto known = by_pair.find(pair);
  if (known == by_pair.end()) return;                     // only sheets the Voronoi analysis confirmed
  if (mesh_priority(mo, fw.model, label) < mine) return;  // meshed from the other face
  // Assemble: weld equal 2D points, fan-split polygons, lift every vertex exactly.
  MedialSurface s;
  s.generators = {GeneratorId(pair.first), GeneratorId(pair.second)};
  // Orient from generators[0] towards [1].
  const bool flip = (pair.first == fw.ga) != fw.chart.reversed();
  std::vector<Eigen::Vector2d> pts;
  s.triangles = weld_and_fan(polys, flip, pts);
  const Lifted lifted = lift_points(fw, label, pts);
  const std::vector<char>& valid = lifted.valid;
  const int failed = static_cast<int>(std::count(valid.begin(), valid.end(), 0));
  {
    std::vector<std::array<int, 3>> kept;
    for (const auto& t : s.triangles)
      if (valid[t[0]] && valid[t[1]] && valid[t[2]]) kept.push_back(t);
    s.triangles = std::move(kept);
  }
  if (s.triangles.empty()) return;
  std::set<MedialEdgeId> edges;
  for (int old : known->second) edges.insert(mo.surfaces[old].edges.begin(), mo.surfaces[old].edges.end());
  // One sheet per connected component.
  const auto parts = triangle_components(pts.size(), s.triangles);
  std::vector<MedialPoint> new_points;
  const int base = static_cast<int>(mo.points.size());
  std::vector<MedialSurface> made = sheet_parts(parts, lifted.points, s.generators, edges, base, fw.h, new_points);
  // Keep the topology the Voronoi analysis found: same number of pieces, else keep the fans.
  if (made.size() != known->second.size()) return;
  mo.failed_lifts += failed;
  mo.lifted_points += static_cast<int>(pts.size());
  for (int old : known->second) out.drop[old] = 1;
  for (auto& mp : new_points) mo.points.push_back(std::move(mp));
  for (auto& part : made) out.fresh.push_back(std::move(part));
}

/// Re-meshes the sheets that face A (job.ga) meshes: labels its mesh's vertices by the
/// generator their ball meets, cuts every edge whose ends differ where the label switches,
/// and makes each label's sheet from the pieces of triangles on its side.
void remesh_face(MedialObject& mo, const geometry::BoundaryModel& model, const std::vector<const Refiner*>& refiners,
                 FaceJob& job, const SheetsByPair& by_pair, double h, Remeshed& out) {
  const int fa = mo.generators[job.ga].members[0];
  const auto mine = mesh_priority(mo, model, job.ga);
  FaceWork fw{mo, model, refiners, job.ga, fa, job.chart, job.mesh, h};
  std::vector<FootprintMap> maps;
  for (const Refiner* r : refiners) maps.emplace_back(mo, model, *r, job.ga, job.chart);
  // Label every vertex (in parallel); cut every edge whose ends differ.
  std::vector<Growth> vg = label_vertices(fw, maps);
  // Every mesh edge whose ends carry two labels is cut where the label switches, by bisection
  // (between two labels only their two radii matter: the smaller one wins); in parallel.
  Cuts cuts;
  compute_cuts(fw, vg, edges_to_cut(job.mesh, vg, nullptr), cuts);
  snap_to_seams(fw, vg, cuts);
  // Pieces per label: polygons in 2D, as lists of point keys (mesh vertex, cut, centre).
  for (auto& [label, polys] : label_pieces(fw, vg, cuts)) remesh_sheet(mo, fw, label, polys, by_pair, mine, out);
}

/// Replaces the fan-meshed sheets that were re-meshed, sorted by generators and area.
void replace_sheets(MedialObject& mo, Remeshed& re) {
  std::vector<MedialSurface> surfaces;
  for (size_t s = 0; s < mo.surfaces.size(); ++s)
    if (!re.drop[s]) surfaces.push_back(std::move(mo.surfaces[s]));
  for (auto& s : re.fresh) surfaces.push_back(std::move(s));
  std::sort(surfaces.begin(), surfaces.end(), [](const MedialSurface& a, const MedialSurface& b) {
    return std::tie(a.generators[0], a.generators[1], a.area) < std::tie(b.generators[0], b.generators[1], b.area);
  });
  mo.surfaces = std::move(surfaces);
}

/// Links every sheet to the seams bordering it, and each seam to its sheets. A seam borders a
/// sheet when the sheet's two generators are among the seam's and the sheet comes within two
/// spacings of it. Shared points alone miss some links: a re-meshed sheet has its own points,
/// and a fan sheet may touch a seam only between its points. A point shared with a seam whose
/// generators do not include the sheet's (at a junction) is no link.
void link_seams_to_sheets(MedialObject& mo) {
  for (auto& s : mo.surfaces) {
    std::set<MedialEdgeId> linked;
    for (size_t e = 0; e < mo.edges.size(); ++e) {
      const auto& g = mo.edges[e].generators;
      if (!std::binary_search(g.begin(), g.end(), s.generators[0]) ||
          !std::binary_search(g.begin(), g.end(), s.generators[1]))
        continue;
      if (std::find(s.edges.begin(), s.edges.end(), MedialEdgeId(static_cast<int>(e))) != s.edges.end()) {
        linked.insert(MedialEdgeId(static_cast<int>(e)));
        continue;
      }
      const auto& pl = mo.edges[e].polyline;
      const size_t stride = std::max<size_t>(1, pl.size() / 16);
      double nearest = 1e300;
      for (size_t k = 0; k < pl.size(); k += stride)
        for (int p : s.points) nearest = std::min(nearest, (mo.points[p].position - mo.points[pl[k]].position).squaredNorm());
      if (nearest <= 4 * mo.spacing * mo.spacing) linked.insert(MedialEdgeId(static_cast<int>(e)));
    }
    s.edges.assign(linked.begin(), linked.end());
  }
  for (auto& e : mo.edges) e.surfaces.clear();
  for (size_t s = 0; s < mo.surfaces.size(); ++s)
    for (auto e : mo.surfaces[s].edges) mo.edges[e.index()].surfaces.push_back(MedialSurfaceId(static_cast<int>(s)));
}

/// Drops points no sheet, edge or vertex refers to any more, renumbering the rest.
void drop_unused_points(MedialObject& mo) {
  std::vector<int> remap(mo.points.size(), -1);
  auto use = [&](int p) { remap[p] = 0; };
  for (const auto& s : mo.surfaces) std::for_each(s.points.begin(), s.points.end(), use);
  for (const auto& e : mo.edges) std::for_each(e.polyline.begin(), e.polyline.end(), use);
  for (const auto& v : mo.vertices) use(v.point);
  std::vector<MedialPoint> kept;
  for (size_t p = 0; p < mo.points.size(); ++p)
    if (remap[p] == 0) remap[p] = static_cast<int>(kept.size()), kept.push_back(std::move(mo.points[p]));
  mo.points = std::move(kept);
  for (auto& s : mo.surfaces)
    for (int& p : s.points) p = remap[p];
  for (auto& e : mo.edges)
    for (int& p : e.polyline) p = remap[p];
  for (auto& v : mo.vertices) v.point = remap[v.point];
}
}  // namespace

void remesh_sheets(MedialObject& mo, const geometry::BoundaryModel& model, const std::vector<const Refiner*>& refiners,
                   double h, const Context& ctx) {
  // Sheets the Voronoi pass found, by generator pair.
  SheetsByPair by_pair;
  for (size_t s = 0; s < mo.surfaces.size(); ++s)
    by_pair[{mo.surfaces[s].generators[0].value, mo.surfaces[s].generators[1].value}].push_back(static_cast<int>(s));
  Remeshed re;
  re.drop.assign(mo.surfaces.size(), 0);
  // Each face that meshes some sheet of its own (see mesh_priority): its chart and its quality
  // 2D mesh, the meshes in parallel (CGAL alone; the charts need OpenCASCADE, one thread).
  std::vector<FaceJob> jobs = face_jobs(mo, model, *refiners.front(), by_pair);
  ctx.report("medial: meshing footprints", 0);
  mesh_footprints(jobs, refiners.size(), h);
  for (size_t job_index = 0; job_index < jobs.size(); ++job_index) {
    ctx.report("medial: re-meshing sheets", static_cast<double>(job_index) / jobs.size());
    if (jobs[job_index].outcome == Footprint::Meshed)
      remesh_face(mo, model, refiners, jobs[job_index], by_pair, h, re);
    else
      mo.unmeshed_footprints.push_back({FaceId(mo.generators[jobs[job_index].ga].members[0]),
                                        to_string(jobs[job_index].outcome)});
  }
  // Replace the fan-meshed sheets that were re-meshed; renumber the edge ↔ sheet links.
  replace_sheets(mo, re);
  link_seams_to_sheets(mo);
  drop_unused_points(mo);
}

}  // namespace mhx::medial::detail

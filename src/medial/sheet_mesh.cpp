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

}  // namespace

void remesh_sheets(MedialObject& mo, const geometry::BoundaryModel& model, const std::vector<const Refiner*>& refiners,
                   double h, const Context& ctx) {
  // Sheets the Voronoi pass found, by generator pair.
  std::map<std::pair<int, int>, std::vector<int>> by_pair;
  for (size_t s = 0; s < mo.surfaces.size(); ++s)
    by_pair[{mo.surfaces[s].generators[0], mo.surfaces[s].generators[1]}].push_back(static_cast<int>(s));
  std::vector<char> drop(mo.surfaces.size(), 0);
  std::vector<MedialSurface> fresh;

  // Each face that meshes some sheet of its own (see mesh_priority): its chart and its quality
  // 2D mesh, the meshes in parallel (CGAL alone; the charts need OpenCASCADE, one thread).
  struct FaceJob {
    int ga = -1;
    Chart chart;
    std::vector<std::vector<Eigen::Vector2d>> loops;
    Mesh2d mesh;
    bool meshed = false;
  };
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
      job.chart.fc = refiners.front()->exact().face_chart(FaceId(fa));
      job.loops = job.chart.fc.wires;
    }
    if (!job.loops.empty()) jobs.push_back(std::move(job));
  }
  ctx.report("medial: meshing footprints", 0);
  std::vector<std::exception_ptr> failed(jobs.size());  // parallel_for's work must not throw
  parallel_for(jobs.size(), refiners.size(), [&](size_t, size_t j) {
    try {
      jobs[j].meshed = triangulate_loops_2d(jobs[j].loops, h, jobs[j].mesh);
    } catch (...) {
      failed[j] = std::current_exception();
    }
  }, 2);
  for (const auto& f : failed)
    if (f) std::rethrow_exception(f);

  for (size_t job_index = 0; job_index < jobs.size(); ++job_index) {
    FaceJob& job = jobs[job_index];
    ctx.report("medial: re-meshing sheets", static_cast<double>(job_index) / jobs.size());
    if (!job.meshed) continue;
    const size_t ga = static_cast<size_t>(job.ga);
    const int fa = mo.generators[ga].members[0];
    const auto mine = mesh_priority(mo, model, static_cast<int>(ga));
    const Chart& chart = job.chart;
    Mesh2d& m = job.mesh;
    std::vector<FootprintMap> maps;
    for (const Refiner* r : refiners) maps.emplace_back(mo, model, *r, static_cast<int>(ga), chart);

    // Label every vertex (in parallel); cut every edge whose ends differ.
    std::vector<Growth> vg(m.points.size());
    parallel_for(m.points.size(), maps.size(), [&](size_t w, size_t i) {
      if (m.on_constraint[i])
        if (const int g = convex_rim_generator(*refiners[w], fa, chart.to3d(refiners[w]->exact(), m.points[i])); g >= 0) {
          vg[i] = {g, 0.0};
          return;
        }
      vg[i] = maps[w].grow(m.points[i]);
    });
    struct Cut {
      Eigen::Vector2d q = Eigen::Vector2d::Zero();
      double t = 0.5;  ///< where along the edge (min index → max index)
    };
    // Every mesh edge whose ends carry two labels is cut where the label switches, by bisection
    // (between two labels only their two radii matter: the smaller one wins); in parallel.
    auto bisect = [&](const Refiner& rf, int i, int j) {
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
    };
    std::map<std::pair<int, int>, Cut> cuts;
    auto compute_cuts = [&](const std::vector<std::pair<int, int>>& edges) {
      std::vector<Cut> out(edges.size());
      parallel_for(edges.size(), refiners.size(),
                   [&](size_t w, size_t n) { out[n] = bisect(*refiners[w], edges[n].first, edges[n].second); });
      for (size_t n = 0; n < edges.size(); ++n) cuts[edges[n]] = out[n];
    };
    auto edges_to_cut = [&](const std::vector<char>* only) {
      std::set<std::pair<int, int>> e;
      for (const auto& t : m.triangles)
        for (int k = 0; k < 3; ++k) {
          const int i = std::min(t[k], t[(k + 1) % 3]), j = std::max(t[k], t[(k + 1) % 3]);
          if (vg[i].label == vg[j].label || vg[i].label < 0 || vg[j].label < 0) continue;
          if (only && !(*only)[i] && !(*only)[j]) continue;
          e.emplace(i, j);
        }
      return std::vector<std::pair<int, int>>(e.begin(), e.end());
    };
    compute_cuts(edges_to_cut(nullptr));
    // A switch close to an inner vertex would leave a sliver: move the vertex onto the seam
    // (it keeps its label; the cuts next to it then fall on it), when no triangle flips.
    {
      std::vector<std::vector<int>> around(m.points.size());
      for (size_t t = 0; t < m.triangles.size(); ++t)
        for (int k : m.triangles[t]) around[k].push_back(static_cast<int>(t));
      std::vector<char> moved(m.points.size(), 0), frozen(m.points.size(), 0);
      // Junction triangles (three labels) keep their vertices, and so do their neighbours.
      for (const auto& t : m.triangles)
        if (vg[t[0]].label != vg[t[1]].label && vg[t[1]].label != vg[t[2]].label && vg[t[0]].label != vg[t[2]].label)
          for (int k : t)
            for (int n : around[k])
              for (int x : m.triangles[n]) frozen[x] = 1;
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
      for (size_t v = 0; v < m.points.size(); ++v)
        if (moved[v])
          if (const auto r = grow_to(*refiners.front(), vg[v].label, chart.to3d(refiners.front()->exact(), m.points[v]),
                                     chart.inward(refiners.front()->exact(), m.points[v]), vg[v].r))
            vg[v].r = *r;
      compute_cuts(edges_to_cut(&moved));
    }
    auto cut = [&](int i, int j) -> const Cut& { return cuts.at(std::make_pair(std::min(i, j), std::max(i, j))); };

    // Pieces per label: polygons in 2D, as lists of point keys (mesh vertex, cut, centre).
    std::map<int, std::vector<std::vector<Eigen::Vector2d>>> pieces;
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
        const auto c01 = cut(v[0], v[1]).q, c12 = cut(v[1], v[2]).q, c20 = cut(v[2], v[0]).q;
        // The junction inside: the footprint of the medial vertex touching all four, if any.
        Eigen::Vector2d centre = (c01 + c12 + c20) / 3;
        const Eigen::Vector2d centroid = centre;
        double best = 1e300;
        for (const auto& mv : mo.vertices) {
          if (!std::binary_search(mv.generators.begin(), mv.generators.end(), static_cast<int>(ga))) continue;
          bool all = true;
          for (int lab : l) all = all && std::binary_search(mv.generators.begin(), mv.generators.end(), lab);
          if (!all) continue;
          const auto f = chart.to2d(refiners.front()->exact(), mo.points[mv.point].position);
          if (!f) continue;
          const double d = (*f - centre).norm();
          if (d < best && d < 2 * h) best = d, centre = *f;
        }
        // The three pieces' fans around the junction cover the triangle once only while it lies
        // inside. A footprint over half an edge outside lies in a neighbouring triangle, and the
        // fans would cover part of that one's pieces again, one turned over (the hexagonal
        // prism's axis end, where the label switches fall on one line: fans of 421° and two
        // sheets failing Poincaré–Hopf): take the triangle's nearest point, a little way in.
        // Nearer, the sliver turned over is thin and the sheet still reaches the medial vertex,
        // where streamlines start (pulling those in too moved the triangular prism's end
        // streamline by 0.05 and cost its mesh 0.2 in minimum scaled Jacobian).
        const std::array<Eigen::Vector2d, 3> corner{m.points[v[0]], m.points[v[1]], m.points[v[2]]};
        if (const auto in = closest_in_triangle(corner, centre); (in - centre).norm() > 0.5 * h)
          centre = in + 0.1 * (centroid - in);
        pieces[l[0]].push_back({m.points[v[0]], c01, centre, c20});
        pieces[l[1]].push_back({m.points[v[1]], c12, centre, c01});
        pieces[l[2]].push_back({m.points[v[2]], c20, centre, c12});
        continue;
      }
      // Two labels: rotate so that vertex 0 is the odd one out.
      int odd = l0 == l1 ? 2 : (l0 == l2 ? 1 : 0);
      std::rotate(v.begin(), v.begin() + odd, v.end());
      std::rotate(l.begin(), l.begin() + odd, l.end());
      const auto c01 = cut(v[0], v[1]).q, c20 = cut(v[2], v[0]).q;
      pieces[l[0]].push_back({m.points[v[0]], c01, c20});
      pieces[l[1]].push_back({c01, m.points[v[1]], m.points[v[2]], c20});
    }

    for (auto& [label, polys] : pieces) {
      const std::pair<int, int> pair{std::min<int>(static_cast<int>(ga), label), std::max<int>(static_cast<int>(ga), label)};
      auto known = by_pair.find(pair);
      if (known == by_pair.end()) continue;  // only sheets the Voronoi analysis confirmed
      if (mesh_priority(mo, model, label) < mine) continue;  // meshed from the other face
      // Assemble: weld equal 2D points, fan-split polygons, lift every vertex exactly.
      MedialSurface s;
      s.generators = {pair.first, pair.second};
      // Orient from generators[0] towards [1].
      const bool flip = (pair.first == static_cast<int>(ga)) != chart.reversed();
      std::map<std::pair<double, double>, int> index;
      std::vector<Eigen::Vector2d> pts;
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
          s.triangles.push_back(tri);
        }
      // Lift: the ball tangent to A at q meeting `label`; all its contacts, exactly.
      std::vector<MedialPoint> lifted;
      std::vector<char> valid;
      lifted.resize(pts.size());
      valid.assign(pts.size(), 0);
      parallel_for(pts.size(), refiners.size(), [&](size_t w, size_t n) {
        const Refiner& rf = *refiners[w];
        const Vec3 q = chart.to3d(rf.exact(), pts[n]), dir = chart.inward(rf.exact(), pts[n]);
        auto r = grow_to(rf, label, q, dir, 0.0);
        MedialPoint mp;
        bool good = r.has_value();
        if (!good && convex_rim_generator(rf, fa, q) == label) good = true, r = 0.0;
        if (good && *r <= 1e-7 * model.diagonal) {  // on a convex edge of A: a ball of radius 0
          mp.position = q;
          mp.touches = {{EntityRef{mo.generators[ga].kind, fa}, Vec3::Zero()},
                        {EntityRef{mo.generators[label].kind, mo.generators[label].members[0]}, Vec3::Zero()}};
        } else if (good) {
          const Refined b = rf.ball_at(q + *r * dir);
          good = b.valid && b.r > *r - 1e-6 * model.diagonal;
          mp.position = b.c;
          mp.radius = b.r;
          for (const auto& c : b.contacts) mp.touches.push_back({c.entity, c.foot - b.c});
        }
        std::sort(mp.touches.begin(), mp.touches.end(), [](const Touch& a, const Touch& b) { return a.entity < b.entity; });
        lifted[n] = std::move(mp);
        valid[n] = good;
      });
      const int failed = static_cast<int>(std::count(valid.begin(), valid.end(), 0));
      {
        std::vector<std::array<int, 3>> kept;
        for (const auto& t : s.triangles)
          if (valid[t[0]] && valid[t[1]] && valid[t[2]]) kept.push_back(t);
        s.triangles = std::move(kept);
      }
      if (s.triangles.empty()) continue;
      std::set<MedialEdgeId> edges;
      for (int old : known->second) edges.insert(mo.surfaces[old].edges.begin(), mo.surfaces[old].edges.end());
      // One sheet per connected component.
      std::vector<int> comp(pts.size());
      std::iota(comp.begin(), comp.end(), 0);
      std::function<int(int)> find = [&](int x) { return comp[x] == x ? x : comp[x] = find(comp[x]); };
      for (const auto& t : s.triangles) comp[find(t[1])] = find(t[0]), comp[find(t[2])] = find(t[0]);
      std::map<int, std::vector<std::array<int, 3>>> parts;
      for (const auto& t : s.triangles) parts[find(t[0])].push_back(t);
      std::vector<MedialSurface> made;
      std::vector<MedialPoint> new_points;
      const int base = static_cast<int>(mo.points.size());
      for (auto& [root, tris] : parts) {
        MedialSurface part;
        part.generators = s.generators;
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
      // Keep the topology the Voronoi analysis found: same number of pieces, else keep the fans.
      if (made.size() != known->second.size()) continue;
      mo.failed_lifts += failed;
      mo.lifted_points += static_cast<int>(pts.size());
      for (int old : known->second) drop[old] = 1;
      for (auto& mp : new_points) mo.points.push_back(std::move(mp));
      for (auto& part : made) fresh.push_back(std::move(part));
    }
  }

  // Replace the fan-meshed sheets that were re-meshed; renumber the edge ↔ sheet links.
  std::vector<MedialSurface> surfaces;
  for (size_t s = 0; s < mo.surfaces.size(); ++s)
    if (!drop[s]) surfaces.push_back(std::move(mo.surfaces[s]));
  for (auto& s : fresh) surfaces.push_back(std::move(s));
  std::sort(surfaces.begin(), surfaces.end(), [](const MedialSurface& a, const MedialSurface& b) {
    return std::tie(a.generators[0], a.generators[1], a.area) < std::tie(b.generators[0], b.generators[1], b.area);
  });
  mo.surfaces = std::move(surfaces);
  // A seam borders a sheet when the sheet's two generators are among the seam's and the
  // sheet comes within two spacings of it. Shared points alone miss some links: a re-meshed
  // sheet has its own points, and a fan sheet may touch a seam only between its points.
  // A point shared with a seam whose generators do not include the sheet's (at a junction)
  // is no link.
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

  // Drop points no sheet, edge or vertex refers to any more.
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

}  // namespace mhx::medial::detail

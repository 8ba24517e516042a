// Stage 2 entry: samples → labelled Voronoi → exact balls → medial vertices (junction clusters),
// medial edges (seam polylines) and medial surfaces (sheet meshes from Voronoi facets).
#include "medial/medial.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <limits>
#include <numeric>
#include <set>

#include "core/error.h"
#include "medial/medial_internal.h"
#include "medial/point_grid.h"

namespace mhx::medial {

using namespace detail;

namespace {

struct UnionFind {
  std::vector<int> p;
  explicit UnionFind(size_t n) : p(n) { std::iota(p.begin(), p.end(), 0); }
  int find(int x) {
    while (p[x] != x) x = p[x] = p[p[x]];
    return x;
  }
  void unite(int a, int b) {
    a = find(a), b = find(b);
    if (a != b) p[std::max(a, b)] = std::min(a, b);
  }
};

/// One refiner per worker thread, each over its own exact-geometry instance (OpenCASCADE's
/// projectors keep state); the first uses the caller's.
class RefinerPool {
 public:
  RefinerPool(const geometry::BoundaryModel& model, const geometry::ExactGeometry& exact, const GeneratorSet& gens,
              const MedialParams& params) {
    const double tol = params.contact_tolerance * model.diagonal;
    for (int t = 0; t < std::max(1, params.threads); ++t) {
      if (t > 0) clones_.push_back(exact.clone());
      owned_.push_back(std::make_unique<Refiner>(model, t == 0 ? exact : *clones_.back(), gens, tol));
      all_.push_back(owned_.back().get());
    }
  }
  const Refiner& first() const { return *all_.front(); }
  const std::vector<const Refiner*>& all() const { return all_; }

 private:
  std::vector<std::unique_ptr<geometry::ExactGeometry>> clones_;
  std::vector<std::unique_ptr<Refiner>> owned_;
  std::vector<const Refiner*> all_;
};

std::vector<int> generators_of(const Refined& b) {
  std::vector<int> g;
  for (const auto& c : b.contacts) g.push_back(c.generator);
  return g;
}

bool contains(const std::vector<int>& sorted, int g) { return std::binary_search(sorted.begin(), sorted.end(), g); }

/// Whether ball b touches generators ga and gb at one foot: one of them merged into the other's
/// contact (Refiner::ball_at merges contacts of incident entities whose feet coincide).
bool one_contact(const Refined& b, int ga, int gb, const GeneratorSet& gens, const Refiner& refiner) {
  for (int pass = 0; pass < 2; ++pass, std::swap(ga, gb)) {
    if (!std::count(b.merged.begin(), b.merged.end(), ga)) continue;
    const auto ct = std::find_if(b.contacts.begin(), b.contacts.end(), [&](const Contact& c) { return c.generator == gb; });
    if (ct == b.contacts.end()) continue;
    const auto& g = gens.generators[ga];
    for (int m : g.members)
      if (refiner.incident({g.kind, m}, ct->entity)) return true;
  }
  return false;
}
template <class T>
bool includes(const std::vector<T>& big, const std::vector<T>& small) {
  return std::includes(big.begin(), big.end(), small.begin(), small.end());
}

MedialPoint to_point(const Refined& b) {
  MedialPoint p;
  p.position = b.c;
  p.radius = b.r;
  for (const auto& c : b.contacts) p.touches.push_back({c.entity, c.foot - b.c});
  std::sort(p.touches.begin(), p.touches.end(), [](const Touch& a, const Touch& b) { return a.entity < b.entity; });
  return p;
}

/// Orders points lying along one curve: start at an extreme point, walk to nearest unvisited.
std::vector<int> order_along_curve(const std::vector<int>& ids, const std::vector<MedialPoint>& pts) {
  if (ids.size() <= 2) return ids;
  const Vec3 c0 = pts[ids[0]].position;
  size_t start = 0;
  double far = -1;
  for (size_t i = 0; i < ids.size(); ++i) {
    const double d = (pts[ids[i]].position - c0).squaredNorm();
    if (d > far) far = d, start = i;
  }
  std::vector<char> used(ids.size(), 0);
  std::vector<int> out{ids[start]};
  used[start] = 1;
  for (size_t n = 1; n < ids.size(); ++n) {
    const Vec3& last = pts[out.back()].position;
    size_t best = 0;
    double bd = 1e300;
    for (size_t i = 0; i < ids.size(); ++i)
      if (!used[i]) {
        const double d = (pts[ids[i]].position - last).squaredNorm();
        if (d < bd) bd = d, best = i;
      }
    used[best] = 1;
    out.push_back(ids[best]);
  }
  return out;
}

}  // namespace

namespace {

using Balls = std::vector<Refined>;
using SheetTriangles = std::map<std::pair<int, int>, std::vector<std::array<int, 3>>>;

/// Inserts generator g into the sorted list unless it is there.
void insert_sorted(std::vector<GeneratorId>& sorted, int g) {
  const GeneratorId id(g);
  if (std::find(sorted.begin(), sorted.end(), id) == sorted.end())
    sorted.insert(std::upper_bound(sorted.begin(), sorted.end(), id), id);
}

/// Per Voronoi ball: the medial point it became, and the medial vertex of its cluster (-1: none).
struct BallPoints {
  std::vector<int> point, vertex;
};

/// Medial vertices: junction balls (rank 3) converge to the same points; clusters them (within
/// `merge`), each cluster a medial vertex touching every generator its balls touch.
BallPoints cluster_junctions(MedialObject& mo, const Balls& balls, double merge) {
  BallPoints bp{std::vector<int>(balls.size(), -1), std::vector<int>(balls.size(), -1)};
  for (size_t i = 0; i < balls.size(); ++i) {
    const auto& b = balls[i];
    if (b.rank < 3 || b.contacts.size() < 4) continue;
    int found = -1;
    for (size_t v = 0; v < mo.vertices.size() && found < 0; ++v)
      if ((mo.points[mo.vertices[v].point].position - b.c).norm() < merge) found = static_cast<int>(v);
    if (found < 0) {
      found = static_cast<int>(mo.vertices.size());
      mo.vertices.push_back({static_cast<int>(mo.points.size()), {}, {}});
      mo.points.push_back(to_point(b));
    }
    auto& mv = mo.vertices[found];
    for (int g : generators_of(b)) insert_sorted(mv.generators, g);
    bp.vertex[i] = found;
    bp.point[i] = mv.point;
  }
  return bp;
}

/// A cluster's balls may disagree on which near-coincident contacts merged: re-solves each
/// medial vertex once with all the generators its balls touched.
void resolve_junctions(MedialObject& mo, const Refiner& refiner) {
  for (auto& mv : mo.vertices) {
    const Refined b = refiner.refine(mo.points[mv.point].position, values(mv.generators));
    if (!b.valid || b.rank < 3) continue;
    mo.points[mv.point] = to_point(b);
    mv.generators = ids_of<GeneratorId>(generators_of(b));
    for (int g : b.merged) insert_sorted(mv.generators, g);
  }
}

/// A medial point for every ball not in a junction cluster.
void add_ball_points(MedialObject& mo, const Balls& balls, BallPoints& bp) {
  for (size_t i = 0; i < balls.size(); ++i)
    if (bp.point[i] < 0) {
      bp.point[i] = static_cast<int>(mo.points.size());
      mo.points.push_back(to_point(balls[i]));
    }
}

/// The components of one generator set's seam balls `ids`, linked within `link`: per
/// component root, its balls' points.
std::map<int, std::vector<int>> seam_components(const Balls& balls, const std::vector<int>& ids, const BallPoints& bp,
                                                double link) {
  UnionFind uf(ids.size());
  std::vector<int> order(ids.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return balls[ids[a]].c.x() < balls[ids[b]].c.x(); });
  for (size_t a = 0; a < order.size(); ++a)
    for (size_t b = a + 1; b < order.size(); ++b) {
      const Vec3& pa = balls[ids[order[a]]].c;
      const Vec3& pb = balls[ids[order[b]]].c;
      if (pb.x() - pa.x() > link) break;
      if ((pa - pb).norm() < link) uf.unite(order[a], order[b]);
    }
  std::map<int, std::vector<int>> comps;
  for (size_t k = 0; k < ids.size(); ++k) comps[uf.find(static_cast<int>(k))].push_back(bp.point[ids[k]]);
  return comps;
}

/// Attaches the edge's ends to the nearest medial vertices (within `link`) that touch all of
/// its generators.
void attach_edge_ends(const MedialObject& mo, MedialEdge& me, double link) {
  for (int end = 0; end < 2; ++end) {
    const int tip = end == 0 ? me.polyline.front() : me.polyline.back();
    double best = link;
    int bv = -1;
    for (size_t v = 0; v < mo.vertices.size(); ++v) {
      if (!includes(mo.vertices[v].generators, me.generators)) continue;
      const double d = (mo.points[mo.vertices[v].point].position - mo.points[tip].position).norm();
      if (d < best) best = d, bv = static_cast<int>(v);
    }
    if (bv < 0) continue;
    me.ends[end] = MedialVertexId(bv);
    if (end == 0)
      me.polyline.insert(me.polyline.begin(), mo.vertices[bv].point);
    else
      me.polyline.push_back(mo.vertices[bv].point);
  }
}

/// Medial edges: seam balls grouped by their generator set and by proximity (3 h), each group
/// a polyline along its points at least h/3 apart, its ends at junctions.
void build_seams(MedialObject& mo, const Balls& balls, const BallPoints& bp, double h) {
  std::map<std::vector<int>, std::vector<int>> seam_groups;
  for (size_t i = 0; i < balls.size(); ++i)
    if (bp.vertex[i] < 0 && balls[i].contacts.size() >= 3)
      seam_groups[generators_of(balls[i])].push_back(static_cast<int>(i));
  const double link = 3.0 * h;
  for (auto& [gset, ids] : seam_groups) {
    for (auto& [root, pts] : seam_components(balls, ids, bp, link)) {
      MedialEdge me;
      me.generators = ids_of<GeneratorId>(gset);
      std::vector<int> ordered = order_along_curve(pts, mo.points);
      // Keep points at least h/3 apart along the curve.
      for (int p : ordered)
        if (me.polyline.empty() || (mo.points[p].position - mo.points[me.polyline.back()].position).norm() > h / 3)
          me.polyline.push_back(p);
      // Attach ends to medial vertices that touch all of this edge's generators.
      attach_edge_ends(mo, me, link);
      if (me.ends[0].valid() && me.ends[0] == me.ends[1] && me.polyline.size() <= 3) continue;
      for (size_t k = 1; k < me.polyline.size(); ++k)
        me.length += (mo.points[me.polyline[k]].position - mo.points[me.polyline[k - 1]].position).norm();
      mo.edges.push_back(std::move(me));
    }
  }
}

/// Drops seam fragments shorter than the sample spacing h that reach no junction.
void drop_seam_fragments(MedialObject& mo, double h) {
  std::vector<MedialEdge> kept;
  for (auto& e : mo.edges)
    if (e.length >= h || e.ends[0].valid() || e.ends[1].valid()) kept.push_back(std::move(e));
  mo.edges = std::move(kept);
}

/// Links each medial vertex to the edges ending at it; per point, the first edge it lies on
/// (-1: none). Seam points dropped by decimation still belong to their edge.
std::vector<int> link_seams(MedialObject& mo, const Balls& balls, const BallPoints& bp) {
  std::vector<int> point_edge(mo.points.size(), -1);
  for (size_t e = 0; e < mo.edges.size(); ++e) {
    for (int p : mo.edges[e].polyline)
      if (point_edge[p] < 0) point_edge[p] = static_cast<int>(e);
    for (auto v : mo.edges[e].ends)
      if (v.valid()) mo.vertices[v.index()].edges.push_back(MedialEdgeId(static_cast<int>(e)));
  }
  for (size_t i = 0; i < balls.size(); ++i)  // seam points dropped by decimation still belong to their edge
    if (point_edge[bp.point[i]] < 0 && balls[i].contacts.size() >= 3) {
      const auto g = ids_of<GeneratorId>(generators_of(balls[i]));
      for (size_t e = 0; e < mo.edges.size(); ++e)
        if (mo.edges[e].generators == g) point_edge[bp.point[i]] = static_cast<int>(e);
    }
  return point_edge;
}

/// Medial surfaces' triangles: the Voronoi facets between two generators, fan-triangulated
/// over their balls' points, by generator pair (counting in mo.same_contact_facets those
/// left out as no sheet of their own).
SheetTriangles facet_triangles(MedialObject& mo, const VoronoiResult& vor, const BallPoints& bp,
                               const GeneratorSet& gens, const Refiner& refiner, double diag) {
  const auto& balls = vor.balls;
  SheetTriangles sheet_tris;
  std::vector<std::vector<int>> touched(balls.size());  // every generator a ball touches, merged ones too
  for (size_t i = 0; i < balls.size(); ++i) {
    touched[i] = generators_of(balls[i]);
    touched[i].insert(touched[i].end(), balls[i].merged.begin(), balls[i].merged.end());
    std::sort(touched[i].begin(), touched[i].end());
  }
  for (const auto& f : vor.facets) {
    bool ok = true;
    for (int b : f.ring) ok = ok && contains(touched[b], f.ga) && contains(touched[b], f.gb);
    if (!ok) continue;
    // Between a generator and one in its closure (a concave edge and the corner at its end, a
    // face and its concave edge), the facet's balls touch both at one foot, merged into one
    // contact: the facet is where the nearest point passes from one to the other along a
    // smooth sheet of other generators, no sheet of its own.
    if (std::any_of(f.ring.begin(), f.ring.end(), [&](int b) { return one_contact(balls[b], f.ga, f.gb, gens, refiner); })) {
      ++mo.same_contact_facets;
      continue;
    }
    std::vector<int> ring;
    for (int b : f.ring)
      if (ring.empty() || bp.point[b] != ring.back()) ring.push_back(bp.point[b]);
    while (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
    for (size_t k = 1; k + 1 < ring.size(); ++k) {
      const std::array<int, 3> t{ring[0], ring[k], ring[k + 1]};
      const Vec3 &a = mo.points[t[0]].position, &b = mo.points[t[1]].position, &c = mo.points[t[2]].position;
      if ((b - a).cross(c - a).norm() < 1e-12 * diag * diag) continue;
      const bool seam_only = mo.points[t[0]].touches.size() > 2 && mo.points[t[1]].touches.size() > 2 &&
                             mo.points[t[2]].touches.size() > 2;
      if (seam_only) continue;
      sheet_tris[{f.ga, f.gb}].push_back(t);
    }
  }
  return sheet_tris;
}

/// Connected components of one pair's triangles through shared points, and through points
/// closer than 1.5 h: a sheet narrower than a few sample spacings comes out of the Voronoi
/// diagram in strips. Per component root, its triangles. `first_tri` (per point, -1) is
/// scratch space, left as it was.
std::map<int, std::vector<int>> sheet_components(const MedialObject& mo, const std::vector<std::array<int, 3>>& tris,
                                                 double h, std::vector<int>& first_tri) {
  UnionFind uf(tris.size());
  std::vector<int> sheet_points;  // in point order, each with the first triangle using it
  for (size_t t = 0; t < tris.size(); ++t)
    for (int p : tris[t]) {
      if (first_tri[p] < 0)
        first_tri[p] = static_cast<int>(t), sheet_points.push_back(p);
      else
        uf.unite(first_tri[p], static_cast<int>(t));
    }
  std::sort(sheet_points.begin(), sheet_points.end());
  {
    std::vector<Vec3> where;
    for (int p : sheet_points) where.push_back(mo.points[p].position);
    PointGrid(where, 1.5 * h).for_each_close_pair([&](int a, int b) {
      uf.unite(first_tri[sheet_points[a]], first_tri[sheet_points[b]]);
    });
  }
  for (int p : sheet_points) first_tri[p] = -1;
  std::map<int, std::vector<int>> comps;
  for (size_t t = 0; t < tris.size(); ++t) comps[uf.find(static_cast<int>(t))].push_back(static_cast<int>(t));
  return comps;
}

/// The sheet of generator pair `pair` made of triangles `list` of `tris`: its own numbering of
/// the points, its area, the entities its points touch and the edges they lie on. `local`
/// (per point, -1) is scratch space, left as it was.
MedialSurface make_sheet(const MedialObject& mo, std::pair<int, int> pair, const std::vector<std::array<int, 3>>& tris,
                         const std::vector<int>& list, const std::vector<int>& point_edge, std::vector<int>& local) {
  MedialSurface s;
  s.generators = {GeneratorId(pair.first), GeneratorId(pair.second)};
  std::set<EntityRef> ents;
  std::set<int> edges;
  for (int t : list) {
    std::array<int, 3> lt;
    for (int k = 0; k < 3; ++k) {
      const int p = tris[t][k];
      if (local[p] < 0) {
        local[p] = static_cast<int>(s.points.size());
        s.points.push_back(p);
        for (const auto& tv : mo.points[p].touches) ents.insert(tv.entity);
        if (point_edge[p] >= 0) edges.insert(point_edge[p]);
      }
      lt[k] = local[p];
    }
    const Vec3 &a = mo.points[tris[t][0]].position, &b = mo.points[tris[t][1]].position,
               &c = mo.points[tris[t][2]].position;
    s.area += 0.5 * (b - a).cross(c - a).norm();
    s.triangles.push_back(lt);
  }
  for (int p : s.points) local[p] = -1;
  s.boundary_entities.assign(ents.begin(), ents.end());
  for (int e : edges) s.edges.emplace_back(e);
  return s;
}

/// Medial surfaces: one per connected component of each pair's triangles with at least
/// `min_triangles` of them.
void build_sheets(MedialObject& mo, const SheetTriangles& sheet_tris, const std::vector<int>& point_edge, double h,
                  int min_triangles) {
  std::vector<int> first_tri(mo.points.size(), -1);  // per point: first triangle of the sheet using it
  std::vector<int> local(mo.points.size(), -1);      // per point: its index in the sheet being built
  for (auto& [pair, tris] : sheet_tris) {
    for (auto& [root, list] : sheet_components(mo, tris, h, first_tri)) {
      if (static_cast<int>(list.size()) < min_triangles) continue;
      mo.surfaces.push_back(make_sheet(mo, pair, tris, list, point_edge, local));
    }
  }
}

/// Drops the sheets of area under h²/2; then links each edge to its sheets.
void drop_sheet_fragments(MedialObject& mo, double h) {
  {
    const double min_area = 0.5 * h * h;
    std::vector<MedialSurface> kept;
    for (auto& s : mo.surfaces)
      if (s.area >= min_area) kept.push_back(std::move(s));
    mo.surfaces = std::move(kept);
  }
  for (size_t s = 0; s < mo.surfaces.size(); ++s)
    for (auto e : mo.surfaces[s].edges) mo.edges[e.index()].surfaces.push_back(MedialSurfaceId(static_cast<int>(s)));
}

/// One pass of the labelled-Voronoi construction at sample spacing h (model units).
MedialObject medial_pass(const geometry::BoundaryModel& model, const geometry::ExactGeometry& exact,
                         const GeneratorSet& gens, double h, const MedialParams& params, const Context& ctx) {
  MedialObject mo;
  const double diag = model.diagonal;
  mo.generators = gens.generators;
  mo.spacing = h;
  auto clock = std::chrono::steady_clock::now();
  const std::vector<Sample> samples = sample_boundary(model, exact, gens, h, params.seed);
  mo.times.sampling = seconds_since(clock);
  mo.samples = static_cast<int>(samples.size());
  if (samples.size() < 8) throw StageError("medial", "too few boundary samples; decrease the spacing");
  ctx.info("medial: " + std::to_string(samples.size()) + " boundary samples at spacing " + std::to_string(h));
  const RefinerPool pool(model, exact, gens, params);
  const Refiner& refiner = pool.first();
  VoronoiResult vor = voronoi_medial(samples, gens, pool.all(), model, ctx);
  clock = std::chrono::steady_clock::now();
  mo.degeneracies = vor.degeneracies;
  const auto& balls = vor.balls;

  // --- medial vertices: junction balls (rank 3) converge to the same points; cluster them.
  const double merge = std::max(1e-6 * diag, 50 * params.contact_tolerance * diag);
  BallPoints bp = cluster_junctions(mo, balls, merge);
  resolve_junctions(mo, refiner);
  add_ball_points(mo, balls, bp);
  // --- medial edges: seam balls grouped by their generator set and by proximity.
  build_seams(mo, balls, bp, h);
  drop_seam_fragments(mo, h);
  const std::vector<int> point_edge = link_seams(mo, balls, bp);
  // --- medial surfaces: Voronoi facets between two generators, fan-triangulated.
  const SheetTriangles sheet_tris = facet_triangles(mo, vor, bp, gens, refiner, diag);
  build_sheets(mo, sheet_tris, point_edge, h, params.min_surface_triangles);
  // Drop sheet fragments: tiny area compared with the largest sheet of the same pair is noise.
  drop_sheet_fragments(mo, h);
  mo.times.delaunay = vor.delaunay_s;
  mo.times.refine = vor.refine_s;
  mo.times.topology = vor.facets_s + seconds_since(clock);
  return mo;
}

/// Thinnest wall seen by a pass: twice the largest radius along the narrowest medial edge.
double thinnest_wall(const MedialObject& mo) {
  double t = std::numeric_limits<double>::infinity();
  for (const auto& e : mo.edges) {
    double rmax = 0;
    for (int p : e.polyline) rmax = std::max(rmax, mo.points[p].radius);
    if (rmax > 0) t = std::min(t, 2 * rmax);
  }
  return t;
}

}  // namespace

MedialObject compute_medial_object(const geometry::BoundaryModel& model, const geometry::ExactGeometry& exact,
                                   const MedialParams& params, const Context& ctx) {
  if (!(params.spacing > 0) || params.spacing > 0.5) throw StageError("medial", "spacing must be in (0, 0.5]");
  const GeneratorSet gens = make_generators(model);
  const double h = params.spacing * model.diagonal;
  MedialObject mo = medial_pass(model, exact, gens, h, params, ctx);
  // Thin walls need finer samples: a second pass at a fraction of the thinnest wall.
  const double wall = thinnest_wall(mo);
  const double h2 = std::max(params.thickness_fraction * wall, params.min_spacing * model.diagonal);
  if (std::isfinite(wall) && h2 < 0.8 * h) {
    ctx.info("medial: thinnest wall " + std::to_string(wall) + ", resampling at spacing " + std::to_string(h2));
    const MedialTimes first = mo.times;
    mo = medial_pass(model, exact, gens, h2, params, ctx);
    mo.times.sampling += first.sampling, mo.times.delaunay += first.delaunay, mo.times.refine += first.refine;
    mo.times.topology += first.topology;
  }
  if (mo.degeneracies.empty() && mo.surfaces.empty())
    throw StageError("medial", "found no medial surface (" + std::to_string(mo.samples) + " samples); try a smaller --spacing");
  if (params.remesh && mo.degeneracies.empty()) {
    const auto clock = std::chrono::steady_clock::now();
    const RefinerPool pool(model, exact, gens, params);
    remesh_sheets(mo, model, pool.all(), mo.spacing, ctx);
    mo.times.remesh = seconds_since(clock);
  }
  const auto clock = std::chrono::steady_clock::now();
  const int dropped = make_sheets_oriented_manifold(mo);
  mo.times.manifold = seconds_since(clock);
  if (dropped > 0) ctx.info("medial: left out " + std::to_string(dropped) + " triangles to make the sheets oriented manifolds");
  return mo;
}

}  // namespace mhx::medial

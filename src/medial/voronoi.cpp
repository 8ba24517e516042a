// One of the two CGAL translation units (with triangulate_2d.cpp): 3D Delaunay of the labelled
// boundary samples; candidate Voronoi vertices (cell circumcentres inside the solid) are refined
// onto the exact medial object.
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <CGAL/version_macros.h>

#include <algorithm>
#include <map>

#include "medial/medial_internal.h"

namespace mhx::medial::detail {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<int, K>;
using Cb = CGAL::Triangulation_cell_base_with_info_3<int, K, CGAL::Delaunay_triangulation_cell_base_3<K>>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
using Delaunay = CGAL::Delaunay_triangulation_3<K, Tds>;
using Point = K::Point_3;

Vec3 vec(const Point& p) { return {p.x(), p.y(), p.z()}; }

/// Votes of the four samples: is the circumcentre on the inner side of their faces?
bool inside_vote(const Vec3& c, double R, const std::array<const Sample*, 4>& s) {
  double score = 0;
  for (const Sample* x : s) {
    const Vec3 d = (c - x->p) / std::max(R, 1e-300);
    double v = d.dot(x->n0);
    if (x->n1.squaredNorm() > 0) v = std::max(v, d.dot(x->n1));
    score += v;
  }
  return score < 0;
}

}  // namespace

std::size_t delaunay_cells(const std::vector<Sample>& samples) {
  std::vector<std::pair<Point, int>> pts;
  pts.reserve(samples.size());
  for (size_t i = 0; i < samples.size(); ++i)
    pts.emplace_back(Point(samples[i].p.x(), samples[i].p.y(), samples[i].p.z()), static_cast<int>(i));
  Delaunay dt(pts.begin(), pts.end());
  return dt.number_of_finite_cells();
}

VoronoiResult voronoi_medial(const std::vector<Sample>& samples, const GeneratorSet& gens,
                             const std::vector<const Refiner*>& refiners, const geometry::BoundaryModel& model,
                             const Context& ctx) {
  const Refiner& refiner = *refiners.front();
  VoronoiResult out;
  std::vector<std::pair<Point, int>> pts;
  pts.reserve(samples.size());
  for (size_t i = 0; i < samples.size(); ++i)
    pts.emplace_back(Point(samples[i].p.x(), samples[i].p.y(), samples[i].p.z()), static_cast<int>(i));
  ctx.report("medial: Delaunay", 0);
  auto clock = std::chrono::steady_clock::now();
  Delaunay dt(pts.begin(), pts.end());
  out.delaunay_s = seconds_since(clock);
  clock = std::chrono::steady_clock::now();
  out.cells = static_cast<int>(dt.number_of_finite_cells());

  // Deterministic cell order: sort handles by their sorted vertex sample indices.
  std::vector<std::pair<std::array<int, 4>, Delaunay::Cell_handle>> keyed;
  keyed.reserve(dt.number_of_finite_cells());
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) {
    c->info() = -1;
    std::array<int, 4> k{c->vertex(0)->info(), c->vertex(1)->info(), c->vertex(2)->info(), c->vertex(3)->info()};
    std::sort(k.begin(), k.end());
    keyed.emplace_back(k, c);
  }
  std::sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Delaunay::Cell_handle> cells;
  cells.reserve(keyed.size());
  for (const auto& [k, c] : keyed) cells.push_back(c);

  std::map<int, Degeneracy> degenerate;  // by face
  const double diag = model.diagonal;
  struct Job {
    size_t cell;
    Vec3 c;
    std::vector<int> gset;
  };
  std::vector<Job> jobs;
  for (size_t ci = 0; ci < cells.size(); ++ci) {
    auto cell = cells[ci];
    std::array<const Sample*, 4> s;
    std::vector<int> gset;
    for (int k = 0; k < 4; ++k) {
      s[k] = &samples[cell->vertex(k)->info()];
      gset.push_back(s[k]->generator);
    }
    std::sort(gset.begin(), gset.end());
    gset.erase(std::unique(gset.begin(), gset.end()), gset.end());
    const Vec3 c = vec(CGAL::circumcenter(cell->vertex(0)->point(), cell->vertex(1)->point(), cell->vertex(2)->point(),
                                          cell->vertex(3)->point()));
    const double R = (c - s[0]->p).norm();
    if (!(R < diag) || !inside_vote(c, R, s)) continue;
    if (gset.size() == 1) {
      // Balls touching one curved face at points far apart: finite contact (axis, centre, circle).
      const Generator& g = gens.generators[gset[0]];
      if (g.kind != EntityKind::Face) continue;
      double min_cos = 1;
      for (int a = 0; a < 4; ++a)
        for (int b = a + 1; b < 4; ++b) min_cos = std::min(min_cos, (s[a]->p - c).normalized().dot((s[b]->p - c).normalized()));
      if (min_cos > 0.5) continue;  // spread under 60 degrees: an ordinary flat cell
      const auto own = refiner.contact(gset[0], c);
      // No foot at all: the projection has infinitely many (the centre of a sphere).
      if (own && (own->behind || std::abs(own->distance - R) > 0.1 * R)) continue;
      const double own_d = own ? own->distance : R;
      bool closer = false;
      for (int o = 0; o < static_cast<int>(gens.generators.size()) && !closer; ++o) {
        if (o == gset[0]) continue;
        const auto ct = refiner.contact(o, c);
        closer = ct && ct->distance < own_d * (1 - 1e-3);
      }
      if (closer) continue;
      const int face = own ? own->entity.index : g.members[0];
      auto& d = degenerate[face];
      d.face = FaceId(face);
      if (d.count++ == 0) d.example = c;
      continue;
    }
    jobs.push_back({ci, c, std::move(gset)});
  }
  // The exact refinement, in parallel; results kept in cell order.
  std::vector<Refined> refined(jobs.size());
  parallel_for(jobs.size(), refiners.size(), [&](size_t w, size_t j) {
    if (w == 0 && j % 4096 == 0) ctx.report("medial: refining Voronoi vertices", static_cast<double>(j) / jobs.size());
    refined[j] = refiners[w]->refine(jobs[j].c, jobs[j].gset);
  });
  out.refine_s = seconds_since(clock);
  clock = std::chrono::steady_clock::now();
  for (size_t j = 0; j < jobs.size(); ++j) {
    if (!refined[j].valid) continue;
    cells[jobs[j].cell]->info() = static_cast<int>(out.balls.size());
    out.balls.push_back(std::move(refined[j]));
  }
  for (auto& [f, d] : degenerate)
    if (d.count >= 3) out.degeneracies.push_back(d);

  // Voronoi facets dual to Delaunay edges joining two generators, with every ring cell refined.
  ctx.report("medial: Voronoi facets", 1);
  for (auto e = dt.finite_edges_begin(); e != dt.finite_edges_end(); ++e) {
    const auto va = e->first->vertex(e->second), vb = e->first->vertex(e->third);
    int ga = samples[va->info()].generator, gb = samples[vb->info()].generator;
    if (ga == gb) continue;
    if (ga > gb) std::swap(ga, gb);
    VoronoiResult::Facet facet{ga, gb, {}};
    auto cc = dt.incident_cells(*e), done = cc;
    bool ok = true;
    do {
      if (dt.is_infinite(cc) || cc->info() < 0) {
        ok = false;
        break;
      }
      facet.ring.push_back(cc->info());
    } while (++cc != done);
    if (!ok || facet.ring.size() < 3) continue;
    // Canonical ring: smallest index first, turning right-handed about the sample a->b axis.
    Vec3 pa = samples[va->info()].p, pb = samples[vb->info()].p;
    if (samples[va->info()].generator != ga) std::swap(pa, pb);
    Vec3 normal = Vec3::Zero();
    const Vec3 o = out.balls[facet.ring[0]].c;
    for (size_t k = 1; k + 1 < facet.ring.size(); ++k)
      normal += (out.balls[facet.ring[k]].c - o).cross(out.balls[facet.ring[k + 1]].c - o);
    if (normal.dot(pb - pa) < 0) std::reverse(facet.ring.begin(), facet.ring.end());
    std::rotate(facet.ring.begin(), std::min_element(facet.ring.begin(), facet.ring.end()), facet.ring.end());
    out.facets.push_back(std::move(facet));
  }
  // Facet order independent of CGAL's internal storage.
  std::sort(out.facets.begin(), out.facets.end(), [](const auto& a, const auto& b) {
    return std::tie(a.ga, a.gb, a.ring) < std::tie(b.ga, b.gb, b.ring);
  });
  out.facets_s = seconds_since(clock);
  return out;
}

}  // namespace mhx::medial::detail

namespace mhx::medial {

std::string cgal_version() { return CGAL_VERSION_STR; }

}  // namespace mhx::medial

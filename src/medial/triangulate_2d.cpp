// CGAL's 2D constrained Delaunay triangulation and Delaunay refinement (Shewchuk/Ruppert
// style), used to re-mesh medial sheets in a plane. Only CGAL 2D here.
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <map>
#include <queue>

#include "medial/medial_internal.h"

namespace mhx::medial::detail {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Delaunay_mesh_vertex_base_2<K>;
using Fb = CGAL::Delaunay_mesh_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
using Criteria = CGAL::Delaunay_mesh_size_criteria_2<CDT>;
using Mesher = CGAL::Delaunay_mesher_2<CDT, Criteria>;

/// In-domain faces: odd nesting level, counting constrained edges crossed from outside.
void mark_domain(CDT& cdt) {
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->set_in_domain(false);
  std::queue<std::pair<CDT::Face_handle, int>> q;
  std::queue<CDT::Face_handle> next;
  next.push(cdt.infinite_face());
  int level = 0;
  std::map<CDT::Face*, int> seen;
  while (!next.empty()) {
    std::queue<CDT::Face_handle> border;
    while (!next.empty()) {
      auto f = next.front();
      next.pop();
      if (seen.count(&*f)) continue;
      q.push({f, level});
      while (!q.empty()) {
        auto [g, l] = q.front();
        q.pop();
        if (seen.count(&*g)) continue;
        seen[&*g] = l;
        g->set_in_domain(l % 2 == 1);
        for (int i = 0; i < 3; ++i) {
          auto n = g->neighbor(i);
          if (seen.count(&*n)) continue;
          if (cdt.is_constrained({g, i})) border.push(n);
          else q.push({n, l});
        }
      }
    }
    next = std::move(border);
    ++level;
  }
}

}  // namespace

bool triangulate_loops_2d(const std::vector<std::vector<Eigen::Vector2d>>& loops, double h, Mesh2d& out) {
  CDT cdt;
  for (const auto& loop : loops) {
    if (loop.size() < 3) return false;
    std::vector<CDT::Vertex_handle> vh;
    for (const auto& p : loop) {
      auto v = cdt.insert(CDT::Point(p.x(), p.y()));
      vh.push_back(v);
    }
    for (size_t k = 0; k < vh.size(); ++k)
      if (vh[k] != vh[(k + 1) % vh.size()]) cdt.insert_constraint(vh[k], vh[(k + 1) % vh.size()]);
  }
  mark_domain(cdt);
  // Refinement step by step with a cap: tiny input features (a loop folding back on itself)
  // could otherwise make it run on and on; past the cap the caller keeps its old mesh.
  double area = 0;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    if (f->is_in_domain()) area += std::abs(CGAL::area(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point()));
  const long cap = 1000 + static_cast<long>(20 * area / (h * h));
  Mesher mesher(cdt);
  mesher.set_criteria(Criteria(0.125, h));
  mesher.init(true);
  long steps = 0;
  while (!mesher.is_refinement_done())
    if (!mesher.try_one_step_refine_mesh() || ++steps > cap) break;
  if (!mesher.is_refinement_done()) return false;
  mark_domain(cdt);
  std::map<CDT::Vertex*, int> index;
  out = {};
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    std::array<int, 3> t;
    for (int k = 0; k < 3; ++k) {
      auto v = f->vertex(k);
      auto [it, fresh] = index.emplace(&*v, static_cast<int>(out.points.size()));
      if (fresh) {
        out.points.emplace_back(v->point().x(), v->point().y());
        out.on_constraint.push_back(false);
      }
      t[k] = it->second;
    }
    out.triangles.push_back(t);
  }
  // Vertices on constrained edges (loop points and Steiner points on the loops).
  for (auto e = cdt.constrained_edges_begin(); e != cdt.constrained_edges_end(); ++e)
    for (int k : {1, 2}) {
      auto it = index.find(&*e->first->vertex((e->second + k) % 3));
      if (it != index.end()) out.on_constraint[it->second] = true;
    }
  return !out.triangles.empty();
}

}  // namespace mhx::medial::detail

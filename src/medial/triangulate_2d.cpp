// CGAL's 2D constrained Delaunay triangulation and Delaunay refinement (Shewchuk/Ruppert
// style), used to re-mesh medial sheets in a plane, behind a repair and a check of its input
// loops: CGAL's mesher walks off its data structure on loops that cross or touch. Only CGAL 2D
// here.
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <CGAL/squared_distance_2.h>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <queue>

#include "medial/medial_internal.h"

namespace mhx::medial::detail {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Delaunay_mesh_vertex_base_2<K>;
using Fb = CGAL::Delaunay_mesh_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// Constraints that would cross need a constructed intersection point: this tag makes CGAL throw
// instead (the loops are checked before, so it is a last line of defence).
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_requiring_constructions_tag>;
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


using Loop = std::vector<Eigen::Vector2d>;

double signed_area(const Loop& loop) {
  double a = 0;
  for (size_t i = 0; i < loop.size(); ++i) {
    const auto& p = loop[i];
    const auto& q = loop[(i + 1) % loop.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return a / 2;
}

/// The loop without points within `tol` of the one before, and without back-and-forth spikes
/// (a point whose neighbours are one point), repeated until none is left.
Loop cleaned(const Loop& loop, double tol) {
  Loop out = loop;
  for (bool changed = true; changed && out.size() >= 3;) {
    changed = false;
    Loop next;
    for (const auto& p : out)
      if (next.empty() || (p - next.back()).norm() > tol) next.push_back(p);
    while (next.size() > 1 && (next.front() - next.back()).norm() <= tol) next.pop_back();
    for (size_t i = 0; next.size() >= 3 && i < next.size(); ++i) {
      const size_t a = (i + next.size() - 1) % next.size(), b = (i + 1) % next.size();
      if ((next[a] - next[b]).norm() <= tol) {
        next.erase(next.begin() + static_cast<long>(std::max(i, b)));
        next.erase(next.begin() + static_cast<long>(std::min(i, b)));
        changed = true;
        break;
      }
    }
    changed = changed || next.size() != out.size();
    out = std::move(next);
  }
  return out;
}

/// Every segment of every loop: loop, index of its first point, and the segment.
struct Segment {
  int loop, index;
  K::Segment_2 s;
};

/// Crossing or Touching when two segments that are not neighbours in one loop meet or come
/// within `tol` (a grid of cells `cell` wide finds the candidate pairs); Meshed when none do.
Footprint check_segments(const std::vector<Loop>& loops, double tol) {
  std::vector<Segment> segs;
  Eigen::AlignedBox2d box;
  for (size_t l = 0; l < loops.size(); ++l)
    for (size_t i = 0; i < loops[l].size(); ++i) {
      const auto& p = loops[l][i];
      const auto& q = loops[l][(i + 1) % loops[l].size()];
      segs.push_back({static_cast<int>(l), static_cast<int>(i), K::Segment_2({p.x(), p.y()}, {q.x(), q.y()})});
      box.extend(p);
    }
  const double cell = std::max(box.sizes().maxCoeff() / std::sqrt(static_cast<double>(segs.size())), 4 * tol);
  std::map<std::pair<long, long>, std::vector<int>> grid;
  auto key = [&](double v, double lo) { return static_cast<long>(std::floor((v - lo) / cell)); };
  for (size_t k = 0; k < segs.size(); ++k) {
    const auto b = segs[k].s.bbox();
    for (long x = key(b.xmin() - tol, box.min().x()); x <= key(b.xmax() + tol, box.min().x()); ++x)
      for (long y = key(b.ymin() - tol, box.min().y()); y <= key(b.ymax() + tol, box.min().y()); ++y)
        grid[{x, y}].push_back(static_cast<int>(k));
  }
  auto neighbours = [&](const Segment& a, const Segment& b) {
    if (a.loop != b.loop) return false;
    const int n = static_cast<int>(loops[a.loop].size());
    return (a.index + 1) % n == b.index || (b.index + 1) % n == a.index;
  };
  for (const auto& [c, list] : grid)
    for (size_t i = 0; i < list.size(); ++i)
      for (size_t j = i + 1; j < list.size(); ++j) {
        const Segment &a = segs[list[i]], &b = segs[list[j]];
        if (neighbours(a, b)) {
          // Neighbours share a point q; they may not run back along each other from it (the far
          // end of either within `tol` of the other, at an acute angle).
          const bool a_first = a.s.target() == b.s.source();
          const auto& q = a_first ? a.s.target() : a.s.source();
          const auto& p = a_first ? a.s.source() : a.s.target();
          const auto& r = a_first ? b.s.target() : b.s.source();
          if (CGAL::angle(p, q, r) == CGAL::ACUTE &&
              (CGAL::squared_distance(r, a.s) <= tol * tol || CGAL::squared_distance(p, b.s) <= tol * tol))
            return Footprint::Touching;
          continue;
        }
        if (CGAL::do_intersect(a.s, b.s)) {
          const bool touch = a.s.has_on(b.s.source()) || a.s.has_on(b.s.target()) || b.s.has_on(a.s.source()) ||
                             b.s.has_on(a.s.target());
          return touch ? Footprint::Touching : Footprint::Crossing;
        }
        if (CGAL::squared_distance(a.s, b.s) <= tol * tol) return Footprint::Touching;
      }
  return Footprint::Meshed;
}

/// The loops repaired (cleaned, without loops thinner than `tol` all over: area below `tol` ×
/// perimeter) and checked, at tolerance `tol`.
Footprint prepared(const std::vector<Loop>& loops, double tol, std::vector<Loop>& out) {
  for (const auto& loop : loops) {
    for (const auto& p : loop)
      if (!p.allFinite()) return Footprint::NotFinite;
    Loop c = cleaned(loop, tol);
    double perimeter = 0;
    for (size_t i = 0; i < c.size(); ++i) perimeter += (c[(i + 1) % c.size()] - c[i]).norm();
    if (c.size() >= 3 && std::abs(signed_area(c)) > tol * perimeter) out.push_back(std::move(c));
  }
  if (out.empty()) return Footprint::Degenerate;
  return check_segments(out, tol);
}

/// Area of the region inside `loops` at odd nesting: each loop's area, signed by the parity of
/// the number of other loops around it.
double domain_area(const std::vector<Loop>& loops) {
  auto inside = [](const Loop& loop, const Eigen::Vector2d& p) {
    bool in = false;
    for (size_t i = 0, j = loop.size() - 1; i < loop.size(); j = i++)
      if ((loop[i].y() > p.y()) != (loop[j].y() > p.y()) &&
          p.x() < (loop[j].x() - loop[i].x()) * (p.y() - loop[i].y()) / (loop[j].y() - loop[i].y()) + loop[i].x())
        in = !in;
    return in;
  };
  double area = 0;
  for (size_t l = 0; l < loops.size(); ++l) {
    // A point just inside loop l, next to the middle of its first edge, stands for it.
    int depth = 0;
    const Eigen::Vector2d mid = 0.5 * (loops[l][0] + loops[l][1]);
    for (size_t o = 0; o < loops.size(); ++o) depth += o != l && inside(loops[o], mid);
    area += (depth % 2 == 0 ? 1 : -1) * std::abs(signed_area(loops[l]));
  }
  return area;
}

/// The constrained triangulation of the loops, refined: Refinement when it hits its step cap.
Footprint refine(const std::vector<Loop>& loops, double h, CDT& cdt) {
  for (const auto& loop : loops) {
    std::vector<CDT::Vertex_handle> vh;
    for (const auto& p : loop) vh.push_back(cdt.insert(CDT::Point(p.x(), p.y())));
    for (size_t k = 0; k < vh.size(); ++k) cdt.insert_constraint(vh[k], vh[(k + 1) % vh.size()]);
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
  if (!mesher.is_refinement_done()) return Footprint::Refinement;
  mark_domain(cdt);
  return Footprint::Meshed;
}

/// The in-domain faces of `cdt` as a Mesh2d.
Mesh2d domain_mesh(const CDT& cdt) {
  Mesh2d out;
  std::map<const CDT::Vertex*, int> index;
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
  return out;
}

}  // namespace

const char* to_string(Footprint f) {
  switch (f) {
    case Footprint::Meshed: return "meshed";
    case Footprint::Degenerate: return "degenerate loops";
    case Footprint::NotFinite: return "a point that is not finite";
    case Footprint::Crossing: return "crossing loops";
    case Footprint::Touching: return "touching loops";
    case Footprint::Refinement: return "refinement cap reached";
    case Footprint::Lost: return "triangles not covering the loops";
  }
  return "?";
}

Footprint triangulate_loops_2d(const std::vector<std::vector<Eigen::Vector2d>>& loops, double h, Mesh2d& out) {
  out = {};
  if (!(h > 0) || !std::isfinite(h)) return Footprint::Degenerate;
  // Features finer than this are not resolved but refused (points within it are one point): the
  // mesher's constructions are rounded, and below some ten million roundings of the coordinates
  // (their size, wherever the loops lie, not only their extent) it can build a broken
  // triangulation and walk off it.
  Eigen::AlignedBox2d box;
  for (const auto& loop : loops)
    for (const auto& p : loop)
      if (p.allFinite()) box.extend(p);
  const double tol =
      box.isEmpty() ? 0 : 1e-9 * (box.diagonal().norm() + box.min().cwiseAbs().cwiseMax(box.max().cwiseAbs()).norm());
  std::vector<Loop> clean;
  if (const Footprint f = prepared(loops, tol, clean); f != Footprint::Meshed) return f;
  CDT cdt;
  try {
    if (const Footprint f = refine(clean, h, cdt); f != Footprint::Meshed) return f;
  } catch (const CDT::Intersection_of_constraints_exception&) {
    return Footprint::Crossing;
  }
  Mesh2d mesh = domain_mesh(cdt);
  double area = 0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector2d a = mesh.points[t[0]], b = mesh.points[t[1]], c = mesh.points[t[2]];
    const double twice = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    if (!(twice > 0)) return Footprint::Lost;
    area += twice / 2;
  }
  const double expected = domain_area(clean);
  if (mesh.triangles.empty() || !(std::abs(area - expected) <= 1e-6 * std::abs(expected))) return Footprint::Lost;
  out = std::move(mesh);
  return Footprint::Meshed;
}

}  // namespace mhx::medial::detail

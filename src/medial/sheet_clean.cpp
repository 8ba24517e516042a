// Sheet meshes as oriented manifolds. A sheet that kept its Voronoi-facet fans (or a re-meshed
// one stitched from pieces) can hold an edge shared by three triangles, or two triangles using
// an edge the same way; the later stages need every edge in at most two triangles, used in
// opposite directions. The triangles are grown region by region from the largest one, each
// oriented to agree with those already kept; one that cannot agree, or would be a third on an
// edge, is left out.
#include <algorithm>
#include <deque>
#include <map>
#include <set>

#include "medial/medial_internal.h"

namespace mhx::medial::detail {

namespace {

using Edge = std::pair<int, int>;
Edge undirected(int a, int b) { return {std::min(a, b), std::max(a, b)}; }

/// Triangles whose normal points against the area-weighted normal of their edge neighbours.
std::vector<int> folds(const MedialSurface& s, const std::vector<MedialPoint>& points) {
  const int nt = static_cast<int>(s.triangles.size());
  std::vector<Vec3> n(nt);
  std::map<Edge, std::vector<int>> edge_tris;
  for (int t = 0; t < nt; ++t) {
    const auto& tri = s.triangles[t];
    const Vec3& a = points[s.points[tri[0]]].position;
    n[t] = (points[s.points[tri[1]]].position - a).cross(points[s.points[tri[2]]].position - a);
    for (int k = 0; k < 3; ++k) edge_tris[undirected(tri[k], tri[(k + 1) % 3])].push_back(t);
  }
  std::vector<int> out;
  for (int t = 0; t < nt; ++t) {
    if (n[t].squaredNorm() == 0) continue;
    Vec3 around = Vec3::Zero();
    const auto& tri = s.triangles[t];
    for (int k = 0; k < 3; ++k)
      for (int u : edge_tris[undirected(tri[k], tri[(k + 1) % 3])])
        if (u != t) around += n[u];
    if (around.squaredNorm() > 0 && n[t].dot(around) < 0) out.push_back(t);
  }
  return out;
}

/// Keeps the largest consistently oriented manifold part of one sheet's triangles.
int clean_sheet(MedialSurface& s, const std::vector<MedialPoint>& points) {
  const int nt = static_cast<int>(s.triangles.size());
  auto area = [&](const std::array<int, 3>& t) {
    const Vec3& a = points[s.points[t[0]]].position;
    return 0.5 * (points[s.points[t[1]]].position - a).cross(points[s.points[t[2]]].position - a).norm();
  };
  std::map<Edge, std::vector<int>> edge_tris;
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) edge_tris[undirected(s.triangles[t][k], s.triangles[t][(k + 1) % 3])].push_back(t);
  // Quick exit: already an oriented manifold without folds.
  {
    std::set<Edge> directed;
    bool clean = true;
    for (const auto& t : s.triangles)
      for (int k = 0; k < 3 && clean; ++k) clean = directed.insert({t[k], t[(k + 1) % 3]}).second;
    if (clean && (s.remeshed || folds(s, points).empty())) return 0;
  }
  std::vector<int> order(nt);
  for (int t = 0; t < nt; ++t) order[t] = t;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return area(s.triangles[a]) > area(s.triangles[b]); });
  std::vector<char> state(nt, 0);  // 0 unseen, 1 kept, 2 left out
  std::vector<std::array<int, 3>> oriented = s.triangles;
  std::set<Edge> used;              // directed edges of kept triangles
  std::map<Edge, int> count;        // kept triangles per undirected edge
  auto fits = [&](const std::array<int, 3>& t) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (used.count({a, b}) || count[undirected(a, b)] >= 2) return false;
    }
    return true;
  };
  auto keep = [&](int t, const std::array<int, 3>& tri) {
    oriented[t] = tri;
    state[t] = 1;
    for (int k = 0; k < 3; ++k) {
      used.insert({tri[k], tri[(k + 1) % 3]});
      ++count[undirected(tri[k], tri[(k + 1) % 3])];
    }
  };
  for (int seed : order) {
    if (state[seed] != 0) continue;
    if (!fits(s.triangles[seed])) {
      const std::array<int, 3> flipped{s.triangles[seed][0], s.triangles[seed][2], s.triangles[seed][1]};
      if (!fits(flipped)) {
        state[seed] = 2;
        continue;
      }
      keep(seed, flipped);
    } else {
      keep(seed, s.triangles[seed]);
    }
    std::deque<int> queue{seed};
    while (!queue.empty()) {
      const int t = queue.front();
      queue.pop_front();
      const auto& tri = oriented[t];
      for (int k = 0; k < 3; ++k) {
        const int a = tri[k], b = tri[(k + 1) % 3];
        for (int u : edge_tris[undirected(a, b)]) {
          if (state[u] != 0) continue;
          // u must run along this edge from b to a.
          std::array<int, 3> cand = s.triangles[u];
          bool forward = false;
          for (int j = 0; j < 3; ++j) forward = forward || (cand[j] == a && cand[(j + 1) % 3] == b);
          if (forward) std::swap(cand[1], cand[2]);
          if (!fits(cand)) continue;  // may still fit from another side later, or as a seed
          keep(u, cand);
          queue.push_back(u);
        }
      }
    }
  }
  std::vector<std::array<int, 3>> kept;
  for (int t = 0; t < nt; ++t)
    if (state[t] == 1) kept.push_back(oriented[t]);
  s.triangles = std::move(kept);
  // Folds: a triangle of a Voronoi fan turned over against its neighbours (the fan doubles
  // back) is consistent in its edges but not in its normal; leave those out too, a few rounds.
  // (Re-meshed sheets have none; their sharp bends are real.)
  for (int round = 0; round < 8 && !s.remeshed; ++round) {
    const std::vector<int> bad = folds(s, points);
    if (bad.empty()) break;
    std::vector<char> drop(s.triangles.size(), 0);
    for (int t : bad) drop[t] = 1;
    std::vector<std::array<int, 3>> rest;
    for (size_t t = 0; t < s.triangles.size(); ++t)
      if (!drop[t]) rest.push_back(s.triangles[t]);
    s.triangles = std::move(rest);
  }
  const int dropped = nt - static_cast<int>(s.triangles.size());
  s.area = 0;
  for (const auto& t : s.triangles) s.area += area(t);
  return dropped;
}

}  // namespace

int make_sheets_oriented_manifold(MedialObject& mo) {
  int dropped = 0;
  for (auto& s : mo.surfaces) dropped += clean_sheet(s, mo.points);
  return dropped;
}

}  // namespace mhx::medial::detail

// Quality-guarded Laplacian smoothing (see smooth.h).
#include "hexmesh/smooth.h"

#include <algorithm>
#include <set>
#include <stdexcept>

namespace mhx::hexmesh {

namespace {

/// The 12 edges of a hex, as pairs of its local node indices.
constexpr int kHexEdges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                  {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};

std::array<Vec3, 8> corners(const HexMesh& m, int h) {
  std::array<Vec3, 8> x;
  for (int k = 0; k < 8; ++k) x[k] = m.nodes[m.hexes[h][k]];
  return x;
}

}  // namespace

SmoothStats smooth_mesh(HexMesh& mesh, const NodeFreedom& freedom, const SmoothParams& params) {
  const size_t nn = mesh.nodes.size(), nh = mesh.hexes.size();
  if (freedom.kind.size() != nn) throw std::invalid_argument("smooth_mesh: one freedom per node");
  std::vector<double> sj(nh);
  for (size_t h = 0; h < nh; ++h) sj[h] = scaled_jacobian(corners(mesh, static_cast<int>(h)));
  SmoothStats st;
  auto summarise = [&](double& avg, double& mn) {
    avg = 0, mn = nh ? 1e300 : 0;
    for (double q : sj) avg += q, mn = std::min(mn, q);
    if (nh) avg /= static_cast<double>(nh);
  };
  summarise(st.avg_before, st.min_before);
  // Hexes around each node and its edge neighbours.
  std::vector<std::vector<int>> hexes_of(nn);
  std::vector<std::set<int>> neighbours(nn);
  for (size_t h = 0; h < nh; ++h)
    for (int k = 0; k < 8; ++k) hexes_of[mesh.hexes[h][k]].push_back(static_cast<int>(h));
  for (size_t h = 0; h < nh; ++h)
    for (const auto& e : kHexEdges) {
      const int a = mesh.hexes[h][e[0]], b = mesh.hexes[h][e[1]];
      neighbours[a].insert(b), neighbours[b].insert(a);
    }
  std::vector<double> trial;
  double last_total = 0;
  for (double q : sj) last_total += q;
  for (int pass = 0; pass < params.passes; ++pass) {
    int moved = 0;
    for (size_t n = 0; n < nn; ++n) {
      const int kind = freedom.kind[n];
      if (kind == NodeFreedom::kFixed || neighbours[n].empty() || hexes_of[n].empty()) continue;
      Vec3 mean = Vec3::Zero();
      for (int b : neighbours[n]) mean += mesh.nodes[b];
      mean /= static_cast<double>(neighbours[n].size());
      const Vec3 old = mesh.nodes[n];
      double old_sum = 0, old_min = 1e300;
      for (int h : hexes_of[n]) old_sum += sj[h], old_min = std::min(old_min, sj[h]);
      // Candidates: towards the mean of the neighbours, then small steps along the axes (the
      // mean is not where the scaled Jacobian is best next to a corner that is not square).
      double reach = 0;
      for (int b : neighbours[n]) reach += (mesh.nodes[b] - old).norm();
      reach *= 0.1 / static_cast<double>(neighbours[n].size());
      std::vector<Vec3> candidates;
      for (double step : {1.0, 0.5, 0.25}) candidates.push_back(old + step * (mean - old));
      for (int axis = 0; axis < 3; ++axis)
        for (double sign : {1.0, -1.0}) candidates.push_back(old + sign * reach * Vec3::Unit(axis));
      for (Vec3 p : candidates) {
        if (kind >= 0) {
          const auto q = freedom.project ? freedom.project(kind, p) : std::nullopt;
          if (!q) continue;
          p = *q;
        }
        mesh.nodes[n] = p;
        double sum = 0, mn = 1e300;
        trial.clear();
        for (int h : hexes_of[n]) {
          trial.push_back(scaled_jacobian(corners(mesh, h)));
          sum += trial.back(), mn = std::min(mn, trial.back());
        }
        if (mn >= old_min && sum > old_sum + 1e-9 * static_cast<double>(hexes_of[n].size())) {
          for (size_t i = 0; i < hexes_of[n].size(); ++i) sj[hexes_of[n][i]] = trial[i];
          ++moved;
          break;
        }
        mesh.nodes[n] = old;
      }
    }
    st.moves += moved;
    // Done when a pass raises the mean scaled Jacobian by less than 1e-4.
    double total = 0;
    for (double q : sj) total += q;
    if (moved == 0 || total - last_total < 1e-4 * static_cast<double>(nh)) break;
    last_total = total;
  }
  summarise(st.avg_after, st.min_after);
  return st;
}

}  // namespace mhx::hexmesh

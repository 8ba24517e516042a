// Hex quality as Verdict defines it (scaled Jacobian at the corners and the centre), exact
// trilinear volumes, and the conformity of the mesh's faces.
#include <algorithm>
#include <cmath>
#include <map>

#include "hexmesh/hex_mesh.h"

namespace mhx::hexmesh {

namespace {

/// det(a, b, c) of unit vectors; 0 when one of them has no length.
double unit_det(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  if (la <= 0 || lb <= 0 || lc <= 0) return 0;
  return a.dot(b.cross(c)) / (la * lb * lc);
}

/// The hex's six faces, each counter-clockwise seen from outside.
constexpr int kFaces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};

}  // namespace

double scaled_jacobian(const std::array<Vec3, 8>& x) {
  // Each corner with its three neighbours in right-handed order.
  static constexpr int kCorner[8][3] = {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7},
                                        {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}};
  double sj = 1e300;
  for (int i = 0; i < 8; ++i) {
    const auto& n = kCorner[i];
    sj = std::min(sj, unit_det(x[n[0]] - x[i], x[n[1]] - x[i], x[n[2]] - x[i]));
  }
  const Vec3 a1 = (x[1] - x[0]) + (x[2] - x[3]) + (x[5] - x[4]) + (x[6] - x[7]);
  const Vec3 a2 = (x[3] - x[0]) + (x[2] - x[1]) + (x[7] - x[4]) + (x[6] - x[5]);
  const Vec3 a3 = (x[4] - x[0]) + (x[5] - x[1]) + (x[6] - x[2]) + (x[7] - x[3]);
  return std::min(sj, unit_det(a1, a2, a3));
}

double hex_volume(const std::array<Vec3, 8>& x) {
  const double g[2] = {0.5 - 0.5 / std::sqrt(3.0), 0.5 + 0.5 / std::sqrt(3.0)};
  double vol = 0;
  for (double u : g)
    for (double v : g)
      for (double w : g) {
        const Vec3 du = (1 - v) * (1 - w) * (x[1] - x[0]) + v * (1 - w) * (x[2] - x[3]) + (1 - v) * w * (x[5] - x[4]) +
                        v * w * (x[6] - x[7]);
        const Vec3 dv = (1 - u) * (1 - w) * (x[3] - x[0]) + u * (1 - w) * (x[2] - x[1]) + (1 - u) * w * (x[7] - x[4]) +
                        u * w * (x[6] - x[5]);
        const Vec3 dw = (1 - u) * (1 - v) * (x[4] - x[0]) + u * (1 - v) * (x[5] - x[1]) + u * v * (x[6] - x[2]) +
                        (1 - u) * v * (x[7] - x[3]);
        vol += du.dot(dv.cross(dw)) / 8;  // each Gauss weight is 1/2 per direction
      }
  return vol;
}

MeshQuality assess_quality(const HexMesh& mesh, const std::function<double(const Vec3&)>& distance_to_boundary,
                           double boundary_tol) {
  MeshQuality q;
  if (mesh.hexes.empty()) return q;
  q.min_scaled_jacobian = 1e300;
  double sum = 0;
  std::map<std::array<int, 4>, std::pair<int, std::array<int, 4>>> uses;  // sorted nodes -> (uses, cyclic nodes)
  for (const auto& h : mesh.hexes) {
    std::array<Vec3, 8> x;
    for (int i = 0; i < 8; ++i) x[i] = mesh.nodes[h[i]];
    const double sj = scaled_jacobian(x);
    q.min_scaled_jacobian = std::min(q.min_scaled_jacobian, sj);
    sum += sj;
    q.inverted += sj <= 0;
    q.volume += hex_volume(x);
    for (const auto& f : kFaces) {
      const std::array<int, 4> cyclic = {h[f[0]], h[f[1]], h[f[2]], h[f[3]]};
      std::array<int, 4> key = cyclic;
      std::sort(key.begin(), key.end());
      auto& u = uses[key];
      if (u.first++ == 0) u.second = cyclic;
    }
  }
  q.avg_scaled_jacobian = sum / static_cast<double>(mesh.hexes.size());
  std::vector<char> on_boundary(mesh.nodes.size(), 0);
  for (const auto& [key, use] : uses) {
    const int n = use.first;
    if (n == 2) continue;
    if (n > 2) {
      ++q.nonconformal_faces;
      continue;
    }
    Vec3 c = Vec3::Zero();
    for (int i : key) c += mesh.nodes[i] / 4;
    if (distance_to_boundary(c) > boundary_tol) {
      ++q.nonconformal_faces;
      continue;
    }
    ++q.boundary_quads;
    for (int i : key) on_boundary[i] = 1;
    // Its area as the two triangles on either side of the diagonal 0–2.
    const auto& c4 = use.second;
    const Vec3 d02 = mesh.nodes[c4[2]] - mesh.nodes[c4[0]];
    q.boundary_area += 0.5 * (d02.cross(mesh.nodes[c4[1]] - mesh.nodes[c4[0]]).norm() +
                              d02.cross(mesh.nodes[c4[3]] - mesh.nodes[c4[0]]).norm());
  }
  for (size_t i = 0; i < mesh.nodes.size(); ++i)
    if (on_boundary[i]) q.max_boundary_distance = std::max(q.max_boundary_distance, distance_to_boundary(mesh.nodes[i]));
  return q;
}

}  // namespace mhx::hexmesh

// Walking on a medial surface's triangle mesh.
#include "network/surface_mesh.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace mhx::network {

Vec3 closest_on_triangle(const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, aq = q - a;
  const double d1 = ab.dot(aq), d2 = ac.dot(aq);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bq = q - b;
  const double d3 = ab.dot(bq), d4 = ac.dot(bq);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Vec3 cq = q - c;
  const double d5 = ab.dot(cq), d6 = ac.dot(cq);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double den = va + vb + vc;
  if (!(den > 0)) return a;
  return a + ab * (vb / den) + ac * (vc / den);
}

Vec3 closest_on_segment(const Vec3& q, const Vec3& a, const Vec3& b) {
  const Vec3 e = b - a;
  const double t = std::clamp((q - a).dot(e) / std::max(e.squaredNorm(), 1e-300), 0.0, 1.0);
  return a + t * e;
}

SurfaceMesh build_surface_mesh(const medial::MedialObject& mo, MedialSurfaceId sid) {
  const auto& s = mo.surfaces[sid.index()];
  SurfaceMesh m;
  for (int p : s.points) {
    m.positions.push_back(mo.points[p].position);
    m.radius.push_back(mo.points[p].radius);
  }
  m.triangles = s.triangles;
  const int nt = static_cast<int>(m.triangles.size());
  m.neighbour.assign(nt, {-1, -1, -1});
  m.normal.assign(nt, Vec3::Zero());
  std::map<std::pair<int, int>, std::vector<std::pair<int, int>>> edge_tris;  // edge → (triangle, k)
  for (int t = 0; t < nt; ++t) {
    const auto& tri = m.triangles[t];
    const Vec3 n = (m.positions[tri[1]] - m.positions[tri[0]]).cross(m.positions[tri[2]] - m.positions[tri[0]]);
    if (n.norm() > 0) m.normal[t] = n.normalized();
    for (int k = 0; k < 3; ++k) {
      const int a = tri[k], b = tri[(k + 1) % 3];
      edge_tris[{std::min(a, b), std::max(a, b)}].push_back({t, k});
    }
  }
  double total = 0;
  for (const auto& [e, ts] : edge_tris) {
    total += (m.positions[e.first] - m.positions[e.second]).norm();
    // Pair each triangle with the next one around the edge (two on a manifold edge).
    if (ts.size() < 2) continue;
    for (size_t i = 0; i < ts.size(); ++i) {
      const auto [t, k] = ts[i];
      m.neighbour[t][k] = ts[(i + 1) % ts.size()].first;
    }
  }
  m.mean_edge = edge_tris.empty() ? 0 : total / static_cast<double>(edge_tris.size());
  return m;
}

Eigen::Vector3d barycentric(const SurfaceMesh& m, int t, const Vec3& x) {
  const auto& tri = m.triangles[t];
  const Vec3& a = m.positions[tri[0]];
  const Vec3& b = m.positions[tri[1]];
  const Vec3& c = m.positions[tri[2]];
  const Vec3 n = (b - a).cross(c - a);
  const double area = n.squaredNorm();
  if (!(area > 0)) return Eigen::Vector3d(-1e300, -1e300, -1e300);
  Eigen::Vector3d w;
  w[0] = (c - b).cross(x - b).dot(n) / area;
  w[1] = (a - c).cross(x - c).dot(n) / area;
  w[2] = 1 - w[0] - w[1];
  return w;
}

SurfacePoint closest_point(const SurfaceMesh& m, const Vec3& q) {
  SurfacePoint best;
  double best_d = 1e300;
  for (int t = 0; t < static_cast<int>(m.triangles.size()); ++t) {
    if (m.normal[t].squaredNorm() == 0) continue;
    const auto& tri = m.triangles[t];
    const Vec3 c = closest_on_triangle(q, m.positions[tri[0]], m.positions[tri[1]], m.positions[tri[2]]);
    const double d = (c - q).squaredNorm();
    if (d < best_d) best_d = d, best = {t, c};
  }
  return best;
}

double radius_at(const SurfaceMesh& m, const SurfacePoint& p) {
  const Eigen::Vector3d w = barycentric(m, p.triangle, p.x).cwiseMax(0.0);
  const double sum = w.sum();
  if (!(sum > 0)) return 0;
  const auto& tri = m.triangles[p.triangle];
  return (w[0] * m.radius[tri[0]] + w[1] * m.radius[tri[1]] + w[2] * m.radius[tri[2]]) / sum;
}

Walk walk(const SurfaceMesh& m, const SurfacePoint& p, Vec3 dir, double length) {
  Walk out;
  out.end = p;
  int t = p.triangle;
  Vec3 x = p.x;
  double left = length;
  int previous = -1;
  int idle = 0;  // crossings in a row that moved nowhere (circling a vertex)
  for (int guard = 0; guard < 100000 && left > 0 && idle < 16; ++guard) {
    const Vec3& n = m.normal[t];
    dir -= dir.dot(n) * n;
    if (!(dir.norm() > 1e-14)) break;
    dir.normalize();
    const Eigen::Vector3d w = barycentric(m, t, x);
    const Eigen::Vector3d dw = barycentric(m, t, x + dir) - w;
    // Leave through the edge whose opposite coordinate reaches zero first.
    double s_exit = 1e300;
    int j_exit = -1;
    for (int j = 0; j < 3; ++j)
      if (dw[j] < -1e-14) {
        const double s = std::max(0.0, w[j]) / -dw[j];
        if (s < s_exit) s_exit = s, j_exit = j;
      }
    if (j_exit < 0 || s_exit >= left) {
      x += left * dir;
      out.length += left;
      left = 0;
      break;
    }
    x += s_exit * dir;
    out.length += s_exit;
    left -= s_exit;
    idle = s_exit < 1e-12 * std::max(1.0, m.mean_edge) ? idle + 1 : 0;
    const int k = (j_exit + 1) % 3;  // the edge opposite corner j_exit runs from corner j+1 to j+2
    const int next = m.neighbour[t][k];
    if (next < 0 || m.normal[next].squaredNorm() == 0) {
      out.border = true;
      break;
    }
    // Stepping back and forth across one edge (direction along it): stop moving.
    if (next == previous && s_exit < 1e-12 * std::max(1.0, m.mean_edge)) {
      x += 1e-9 * m.mean_edge * dir;
    }
    previous = t;
    t = next;
    // Keep x inside the new triangle despite round-off.
    Eigen::Vector3d wn = barycentric(m, t, x).cwiseMax(0.0);
    wn /= wn.sum();
    const auto& tri = m.triangles[t];
    x = wn[0] * m.positions[tri[0]] + wn[1] * m.positions[tri[1]] + wn[2] * m.positions[tri[2]];
  }
  out.end = {t, x};
  out.direction = dir;
  return out;
}

Vec3 cross_direction(const SurfaceMesh& m, const crossfield::SurfaceCrossField& f, const SurfacePoint& p,
                     const Vec3& ref) {
  if (p.triangle < 0 || f.normal.empty()) return Vec3::Zero();
  const auto& tri = m.triangles[p.triangle];
  const Eigen::Vector3d w = barycentric(m, p.triangle, p.x).cwiseMax(0.0);
  Vec3 d = Vec3::Zero();
  for (int k = 0; k < 3; ++k) {
    const auto c = f.cross(tri[k]);
    Vec3 best = c[0];
    for (const Vec3& v : {c[0], Vec3(-c[0]), c[1], Vec3(-c[1])})
      if (v.dot(ref) > best.dot(ref)) best = v;
    d += w[k] * best;
  }
  const Vec3& n = m.normal[p.triangle];
  d -= d.dot(n) * n;
  return d.norm() > 1e-12 ? Vec3(d.normalized()) : Vec3::Zero();
}

Walk cross_field_step(const SurfaceMesh& m, const crossfield::SurfaceCrossField& f, const SurfacePoint& p,
                      const Vec3& dir, double h) {
  Vec3 d1 = cross_direction(m, f, p, dir);
  if (d1.squaredNorm() == 0) d1 = dir;
  const Walk euler = walk(m, p, d1, h);
  Vec3 d = d1;
  if (!euler.border) {
    const Vec3 d2 = cross_direction(m, f, euler.end, d1);
    if (d2.squaredNorm() > 0 && d2.dot(d1) > 0) d = (d1 + d2).normalized();
  }
  return walk(m, p, d, h);
}

}  // namespace mhx::network

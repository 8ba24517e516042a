// Boundary lines by exact projection; partition surfaces as ruled strips.
#include "partition/partition.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <unordered_map>

#include "network/lookup.h"

namespace mhx::partition {

namespace {

/// Adds the strip between `line` and its feet `feet` (same length) to surface `ps`.
void add_strip(PartitionSurface& ps, const std::vector<Vec3>& line, const std::vector<Vec3>& feet, double tiny) {
  const int base = static_cast<int>(ps.points.size());
  const int n = static_cast<int>(line.size());
  for (int i = 0; i < n; ++i) ps.points.push_back(line[i]);
  for (int i = 0; i < n; ++i) ps.points.push_back(feet[i]);
  auto add = [&](int a, int b, int c) {
    const double area = 0.5 * (ps.points[b] - ps.points[a]).cross(ps.points[c] - ps.points[a]).norm();
    if (area <= tiny) return;
    ps.triangles.push_back({a, b, c});
    ps.area += area;
  };
  for (int i = 0; i + 1 < n; ++i) {
    const int m0 = base + i, m1 = base + i + 1, b0 = base + n + i, b1 = base + n + i + 1;
    // Split each quad along its shorter diagonal.
    if ((ps.points[m0] - ps.points[b1]).squaredNorm() < (ps.points[m1] - ps.points[b0]).squaredNorm()) {
      add(m0, m1, b1);
      add(m0, b1, b0);
    } else {
      add(m0, m1, b0);
      add(m1, b1, b0);
    }
  }
}

/// Whether segment pq pierces triangle abc: p and q strictly on opposite sides of its plane
/// and the crossing point strictly inside it (margins relative to the sizes involved).
bool pierces(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  const double area2 = n.norm();
  if (!(area2 > 0)) return false;
  const Vec3 u = n / area2;
  const double dp = (p - a).dot(u), dq = (q - a).dot(u);
  const double margin = 1e-6 * std::max((q - p).norm(), std::sqrt(area2));
  if (!((dp > margin && dq < -margin) || (dp < -margin && dq > margin))) return false;
  const Vec3 x = p + (dp / (dp - dq)) * (q - p);
  const double w0 = (c - b).cross(x - b).dot(n) / (area2 * area2);
  const double w1 = (a - c).cross(x - c).dot(n) / (area2 * area2);
  const double w2 = 1 - w0 - w1;
  const double inside = 1e-3;  // keep off the edges: surfaces meet along shared lines
  return w0 > inside && w1 > inside && w2 > inside;
}

}  // namespace

std::vector<std::pair<int, int>> find_crossings(const std::vector<PartitionSurface>& surfaces, double cell) {
  struct Tri {
    int surface;
    Vec3 v[3];
  };
  std::vector<Tri> tris;
  for (const auto& ps : surfaces)
    for (const auto& t : ps.triangles) tris.push_back({ps.id, {ps.points[t[0]], ps.points[t[1]], ps.points[t[2]]}});
  auto key = [](int i, int j, int k) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(i)) * 73856093u) ^
           (static_cast<std::uint64_t>(static_cast<std::uint32_t>(j)) * 19349663u) ^
           (static_cast<std::uint64_t>(static_cast<std::uint32_t>(k)) * 83492791u);
  };
  std::unordered_map<std::uint64_t, std::vector<int>> grid;
  auto cells_of = [&](const Tri& t, auto fn) {
    Vec3 lo = t.v[0].cwiseMin(t.v[1]).cwiseMin(t.v[2]), hi = t.v[0].cwiseMax(t.v[1]).cwiseMax(t.v[2]);
    const Eigen::Vector3i a = (lo / cell).array().floor().cast<int>(), b = (hi / cell).array().floor().cast<int>();
    for (int i = a.x(); i <= b.x(); ++i)
      for (int j = a.y(); j <= b.y(); ++j)
        for (int k = a.z(); k <= b.z(); ++k) fn(key(i, j, k));
  };
  for (size_t t = 0; t < tris.size(); ++t) cells_of(tris[t], [&](std::uint64_t k) { grid[k].push_back(static_cast<int>(t)); });
  std::set<std::pair<int, int>> out;
  for (size_t t = 0; t < tris.size(); ++t) {
    std::set<int> near;
    cells_of(tris[t], [&](std::uint64_t k) {
      for (int u : grid[k])
        if (tris[u].surface != tris[t].surface) near.insert(u);
    });
    for (int u : near) {
      const auto key2 = std::minmax(tris[t].surface, tris[u].surface);
      if (out.count(key2)) continue;
      for (int e = 0; e < 3; ++e)
        if (pierces(tris[t].v[e], tris[t].v[(e + 1) % 3], tris[u].v[0], tris[u].v[1], tris[u].v[2])) {
          out.insert(key2);
          break;
        }
    }
  }
  return {out.begin(), out.end()};
}

Partition build_partition(const medial::MedialObject& mo, const network::Singularities& sing,
                          const network::LineNetwork& net, const geometry::BoundaryModel& model,
                          const geometry::ExactGeometry& exact) {
  Partition out;
  out.surfaces.resize(net.partitions);
  for (int i = 0; i < net.partitions; ++i) out.surfaces[i].id = i;
  const double tiny = 1e-14 * model.diagonal * model.diagonal;

  auto project = [&](const std::vector<Vec3>& line, int generator, BoundaryLine& bl) {
    std::vector<Vec3> line_kept;
    for (const Vec3& x : line) {
      const auto foot = network::closest_on_generator(mo.generators[generator], model, exact, x);
      if (!foot) {
        ++out.missing_feet;
        continue;
      }
      line_kept.push_back(x);
      bl.points.push_back(*foot);
    }
    return line_kept;
  };
  auto record = [&](BoundaryLine bl, const std::vector<Vec3>& line_kept) {
    if (bl.points.size() < 2) return;
    if (bl.partition >= 0 && bl.partition < net.partitions) {
      auto& ps = out.surfaces[bl.partition];
      if (ps.singularity < 0) ps.singularity = bl.singularity;
      add_strip(ps, line_kept, bl.points, tiny);
      ps.strips.push_back({line_kept, bl.points});
    }
    out.boundary_lines.push_back(std::move(bl));
  };

  for (size_t i = 0; i < net.streamlines.size(); ++i) {
    const auto& sl = net.streamlines[i];
    if (sl.polyline.size() < 2) continue;
    for (int g : sl.associated) {
      BoundaryLine bl;
      bl.streamline = static_cast<int>(i);
      bl.singularity = sl.singularity;
      bl.generator = g;
      bl.partition = sl.partition;
      const auto kept = project(sl.polyline, g, bl);
      record(std::move(bl), kept);
    }
  }
  for (size_t l = 0; l < sing.lines.size() && l < net.line_partitions.size(); ++l) {
    for (const auto& [g, pid] : net.line_partitions[l]) {
      BoundaryLine bl;
      bl.singularity = static_cast<int>(l);
      bl.generator = g;
      bl.partition = pid;
      const auto kept = project(sing.lines[l].polyline, g, bl);
      record(std::move(bl), kept);
    }
  }
  for (const auto& bl : out.boundary_lines)
    for (const Vec3& x : bl.points)
      out.max_boundary_gap = std::max(out.max_boundary_gap, exact.distance_to_boundary_fast(x) / model.diagonal);
  out.crossings = find_crossings(out.surfaces, std::max(mo.spacing, model.diagonal / 128));
  return out;
}

}  // namespace mhx::partition

// Boundary lines by exact projection; partition surfaces as ruled strips.
#include "partition/partition.h"

#include <algorithm>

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

}  // namespace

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
  return out;
}

}  // namespace mhx::partition

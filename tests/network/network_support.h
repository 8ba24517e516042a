// Shared by the network and partition tests: a cached stages 1–6 run with its exact geometry,
// and checks over the line network.
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "network/lookup.h"
#include "network/surface_mesh.h"
#include "partition/partition.h"
#include "pipeline_cache.h"
#include "test_support.h"

namespace mhx::test {

/// A cached stages 1–6 run and the exact geometry of its solid.
struct Cached {
  const app::Run& run;
  const geometry::ExactGeometry* exact;
};

inline Cached network_case(const std::string& input) { return {network_run(input), &exact_of(input)}; }

/// The leaves of a root's tree of pieces (pieces without children).
inline std::vector<int> leaves(const network::LineNetwork& net, int root) {
  std::vector<int> out, stack{root};
  while (!stack.empty()) {
    const int p = stack.back();
    stack.pop_back();
    if (net.streamlines[p].children.empty()) out.push_back(p);
    for (const PieceId c : net.streamlines[p].children) stack.push_back(c.value);
  }
  return out;
}

/// The point where a singularity line crosses its surface (Type-2) or its first point.
inline Eigen::Vector3d singular_point(const network::SingularityLine& l) {
  return l.type == network::SingularityType::Type2 && l.polyline.size() == 3 ? l.polyline[1] : l.polyline.front();
}

/// Pairs of strips lying in one place: most of one's medial points and feet within `tol` of
/// the other's (two pieces tracing one medial line, both projected onto one generator). The
/// splitter would get two faces there, and the regions between them slivers. Each pair as
/// "partition a / partition b at x".
inline std::vector<std::string> coincident_strips(const partition::Partition& part, double tol) {
  std::vector<std::pair<PartitionId, const partition::Strip*>> strips;
  for (const auto& ps : part.surfaces)
    for (const auto& st : ps.strips)
      if (st.line.size() >= 4) strips.emplace_back(ps.id, &st);
  auto near_all = [&](const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
    size_t hits = 0;
    for (const auto& x : a)
      hits += std::any_of(b.begin(), b.end(), [&](const auto& y) { return (x - y).norm() < tol; });
    return hits >= 0.8 * a.size();
  };
  std::vector<std::string> out;
  for (size_t i = 0; i < strips.size(); ++i)
    for (size_t j = i + 1; j < strips.size(); ++j) {
      const auto& a = *strips[i].second;
      const auto& b = *strips[j].second;
      if (!near_all(a.line, b.line) || !near_all(a.feet, b.feet)) continue;
      std::ostringstream os;
      os << "partition " << strips[i].first << " / " << strips[j].first << " at " << a.line.front().transpose();
      out.push_back(os.str());
    }
  return out;
}

/// Each Type-2 point has as many streamlines as its valence (3 or 5 by its sign); each carried
/// Type-1 line that many at each end seeded on a medial vertex.
inline void expect_streamlines_by_valence(const Cached& c, const std::string& model) {
  const auto& net = c.run.network;
  const auto& sing = c.run.singularities;
  ASSERT_EQ(net.roots.size(), sing.lines.size()) << model;
  for (size_t l = 0; l < sing.lines.size(); ++l) {
    const auto& line = sing.lines[l];
    const int valence = 4 - line.index;
    if (line.type == network::SingularityType::Type2) {
      EXPECT_EQ(static_cast<int>(net.roots[l].size()), valence) << model << ": line " << l;
    } else if (!line.surface.valid() && line.edge.valid()) {
      // Ends at a medial vertex are seeded (an end inside a medial edge, where the line
      // enters a surface, or on the boundary is not).
      EXPECT_EQ(static_cast<int>(net.roots[l].size()), net.seeded_ends[l] * valence) << model << ": line " << l;
    }
  }
}

}  // namespace mhx::test

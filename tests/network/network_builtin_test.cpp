// The line network on the paper's cases (built-in models): the half-disc's separatrix, the boss's
// streamlines across the concave circle and the hole, the plates' and prisms' partition surfaces,
// shared crossing points, no crossing partition surfaces.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>

#include "network_support.h"

using namespace mhx;
using network::LineEnd;
using test::leaves;

// Paper Fig. 26: the thin half-disc plate's two negative singularities, 3 streamlines each; one
// separatrix joins them, the other four reach the boundary: the mid-surface is cut into three
// quadrilateral regions.
TEST(NetworkPaperCases, HalfDiscTwoNegativesJoinedByOneSeparatrix) {
  const auto& c = test::network_case("builtin:half_disc");
  const auto& net = c.run.network;
  const auto& sing = c.run.singularities;
  ASSERT_EQ(sing.lines.size(), 2u);
  EXPECT_EQ(net.fallback_seeds, 0);
  int joining = 0, to_boundary = 0;
  for (size_t l = 0; l < 2; ++l) {
    ASSERT_EQ(net.roots[l].size(), 3u);
    for (const PieceId root : net.roots[l]) {
      const int r = root.value;
      const auto& s = net.streamlines[r];
      const bool joins_other = (s.end == LineEnd::Singularity && s.end_target == 1 - static_cast<int>(l)) ||
                               (s.end == LineEnd::Streamline && net.streamlines[s.end_target].singularity.value == 1 - static_cast<int>(l));
      if (joins_other) {
        ++joining;
        continue;
      }
      bool all_boundary = true;
      for (int leaf : leaves(net, r)) all_boundary = all_boundary && net.streamlines[leaf].end == LineEnd::Boundary;
      to_boundary += all_boundary;
    }
  }
  EXPECT_EQ(joining, 2);  // the same separatrix, seen from both ends
  EXPECT_EQ(to_boundary, 4);
}

// Paper Figs. 31–34 in small: a square plate with a round boss. The plate's mid-surface has a
// hole under the boss; its cross field turns from the plate's sides to the concave circle at
// the boss's foot through four positive singularities, and the boss's own mid-surface has four
// negative ones. From each positive point one streamline heads for the boss: it crosses the
// concave circle's sheet, and where that sheet meets the boss's mid-surface it breaks in two,
// one piece going on across the hole, the other running up the sheet of the boss's side and
// top to the boundary. Across the hole it goes through the square of the boss's four negative
// points (its two sides crossed, not ended on: no T-junction in the middle of a block face)
// and meets the line from the opposite positive point. The partition surfaces close.
TEST(NetworkPaperCases, BossStreamlinesCrossTheConcaveCircleAndTheHole) {
  const auto& c = test::network_case("builtin:plate_cyl_boss");
  const auto& net = c.run.network;
  const auto& mo = c.run.medial;
  const auto& sing = c.run.singularities;
  std::set<int> plate, boss;
  for (const auto& l : sing.lines) {
    ASSERT_EQ(l.type, network::SingularityType::Type2);
    (l.positive() ? plate : boss).insert(l.surface.value);
  }
  ASSERT_EQ(sing.positive, 4);
  ASSERT_EQ(sing.negative, 4);
  ASSERT_EQ(plate.size(), 1u);
  ASSERT_EQ(boss.size(), 1u);
  const int boss_sheet = *boss.begin();
  auto has_concave_generator = [&](int surface) {
    for (const GeneratorId g : mo.surfaces[surface].generators)
      if (mo.generators[g.index()].kind == EntityKind::Edge) return true;
    return false;
  };
  for (size_t l = 0; l < sing.lines.size(); ++l) {
    if (!sing.lines[l].positive()) continue;
    int across = 0;
    for (const PieceId root : net.roots[l]) {
      const int r = root.value;
      // Follow the root's pieces to the one on the boss's mid-surface, if any.
      std::vector<int> path{r};
      std::function<bool(int)> reach = [&](int p) {
        if (net.streamlines[p].surface.value == boss_sheet) return true;
        for (const PieceId child : net.streamlines[p].children) {
          const int ch = child.value;
          path.push_back(ch);
          if (reach(ch)) return true;
          path.pop_back();
        }
        return false;
      };
      if (!reach(r)) continue;
      ++across;
      ASSERT_GE(path.size(), 3u) << "line " << l;
      EXPECT_TRUE(has_concave_generator(net.streamlines[path[path.size() - 2]].surface.value)) << "line " << l;
      // Across the hole: it meets the line from the opposite positive point, the two lines
      // one traced from each end (the later takes the earlier's points).
      const int last_piece = path.back();
      const auto& last = net.streamlines[last_piece];
      ASSERT_EQ(last.end, LineEnd::Streamline) << "line " << l;
      const int target = net.streamlines[last.end_target].singularity.value;
      ASSERT_TRUE(sing.lines.at(target).positive()) << "line " << l;
      const Eigen::Vector3d here = test::in_model(c.run, sing.lines[l].polyline[1]),
                            there = test::in_model(c.run, sing.lines[target].polyline[1]);
      EXPECT_LT((here.head<2>() + there.head<2>()).norm(), 0.05 * here.head<2>().norm())
          << "line " << l << ": the opposite point";
      // On the way, it crossed two sides of the negative points' square.
      int sides = 0;
      for (const auto& x : net.crossings) {
        if (x.piece.value != last_piece && x.piece.value != last.end_target) continue;
        if (!x.other.valid() || net.streamlines[x.other.index()].surface.value != boss_sheet) continue;
        const auto& side = net.streamlines[x.other.index()];
        if (!side.parent.valid() && !sing.lines[side.singularity.index()].positive() && side.end == LineEnd::Singularity) ++sides;
      }
      EXPECT_EQ(sides, 2) << "line " << l;
      // The break: the other piece from the same seam ends on the boundary.
      const auto& split = net.streamlines[path[path.size() - 2]];
      ASSERT_EQ(split.children.size(), 2u) << "line " << l;
      for (const PieceId child : split.children) {
        const int ch = child.value;
        if (ch == path.back()) continue;
        for (int leaf : leaves(net, ch)) EXPECT_EQ(net.streamlines[leaf].end, LineEnd::Boundary) << "line " << l;
      }
    }
    EXPECT_EQ(across, 1) << "line " << l;
  }
  EXPECT_EQ(c.run.partition.open.length, 0);
  EXPECT_TRUE(c.run.partition.crossings.empty());
}

// Short prisms (plates): the partition surface of each streamline is the rectangle from the
// singular point to a side face across the thickness: inradius × thickness.
TEST(NetworkPaperCases, PlatePartitionSurfacesAreInradiusByThickness) {
  for (int n : {3, 5}) {
    const std::string spec = "builtin:short_prism:n=" + std::to_string(n);
    const auto& c = test::network_case(spec);
    const auto& net = c.run.network;
    EXPECT_EQ(net.fallback_seeds, 0) << spec;
    ASSERT_EQ(static_cast<int>(net.roots.at(0).size()), n == 3 ? 3 : 5) << spec;
    const double inradius = 2 * std::cos(M_PI / n), thickness = 0.4;  // builtin defaults: radius 2, length 0.4
    for (const PieceId root : net.roots[0]) {
      const int r = root.value;
      const auto& ps = c.run.partition.surfaces.at(net.streamlines[r].partition.index());
      EXPECT_NEAR(test::in_model(c.run, ps.area, 2), inradius * thickness, 0.03 * inradius * thickness) << spec;
      for (int leaf : leaves(net, r)) EXPECT_EQ(net.streamlines[leaf].end, LineEnd::Boundary) << spec;
    }
  }
}

// Long prisms: the Type-1 line on the axis has 3 (5) streamlines at each end, and the partition
// surface towards each side face is the rectangle axis → side face over the whole length.
TEST(NetworkPaperCases, LongPrismPartitionSurfacesSpanTheLength) {
  for (int n : {3, 5}) {
    const std::string spec = "builtin:long_prism:n=" + std::to_string(n);
    const auto& c = test::network_case(spec);
    const auto& net = c.run.network;
    const auto& sing = c.run.singularities;
    ASSERT_EQ(sing.lines.size(), 1u) << spec;
    EXPECT_EQ(net.seeded_ends[0], 2) << spec;
    EXPECT_EQ(static_cast<int>(net.roots[0].size()), 2 * n) << spec;
    ASSERT_EQ(static_cast<int>(net.line_partitions[0].size()), n) << spec;
    const double inradius = std::cos(M_PI / n), length = 6;  // builtin defaults: radius 1, length 6
    for (const auto& [g, pid] : net.line_partitions[0]) {
      const auto& ps = c.run.partition.surfaces.at(pid.index());
      EXPECT_NEAR(test::in_model(c.run, ps.area, 2), inradius * length, 0.03 * inradius * length)
          << spec << " generator " << g;
    }
  }
}

// Streamlines that meet across go through each other: the crossing point is a point of both
// polylines (so their partition strips share the ruling there), the two meet at more than 45°
// there, and the plate with holes, whose separatrices run into each other, has such points.
TEST(NetworkPaperCases, CrossingStreamlinesShareTheirCrossingPoint) {
  for (const char* spec : {"builtin:plate_holes", "builtin:half_disc", "builtin:disc"}) {
    const auto& net = test::network_case(spec).run.network;
    if (std::string(spec) == "builtin:plate_holes") {
      EXPECT_FALSE(net.crossings.empty()) << spec;
    }
    for (const auto& c : net.crossings) {
      std::array<Eigen::Vector3d, 2> tangent;
      for (int side = 0; side < 2; ++side) {
        const auto& pl = net.streamlines.at((side == 0 ? c.piece : c.other).index()).polyline;
        const auto it = std::find(pl.begin(), pl.end(), c.x);
        ASSERT_NE(it, pl.end()) << spec << ": the crossing is not a point of piece " << (side ? c.other : c.piece);
        const size_t k = it - pl.begin();
        ASSERT_TRUE(k > 0 && k + 1 < pl.size()) << spec << ": a crossing at the end of a piece";
        tangent[side] = (pl[k + 1] - pl[k - 1]).normalized();
      }
      EXPECT_LT(std::abs(tangent[0].dot(tangent[1])), std::cos(M_PI / 6)) << spec << " at " << c.x.transpose();
    }
  }
}

// On the paper's cases the partition surfaces meet only along shared lines.
TEST(NetworkPaperCases, PartitionSurfacesDoNotCross) {
  for (const char* spec : {"builtin:short_prism", "builtin:short_prism:n=5", "builtin:long_prism",
                           "builtin:long_prism:n=5", "builtin:half_disc", "builtin:disc", "builtin:plate_holes"}) {
    const auto& c = test::network_case(spec);
    EXPECT_TRUE(c.run.partition.crossings.empty()) << spec << ": " << c.run.partition.crossings.size() << " pairs";
  }
}

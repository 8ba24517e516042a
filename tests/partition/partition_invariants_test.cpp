// Stage 6 invariants on every model of the binary's set: pieces counted on an earlier line run
// along it, and partition surfaces end on the boundary or on each other.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "network_support.h"

using namespace mhx;

class PartitionOnEveryModel : public ::testing::TestWithParam<std::string> {};

// A piece counted on an earlier piece's medial line (Partition::same_line: no strips of its own
// onto the generators that one has) runs along it, not into it. A piece shorter than the join
// distance that runs straight into another line (a T-junction) lies within a third of its ball
// radius of that line all the way too: counted on it, it would lose its strips and leave the
// other partition surfaces' ends there open.
TEST_P(PartitionOnEveryModel, PiecesOnAnEarlierLineRunAlongIt) {
  {
    const std::string& in = GetParam();
    const auto& run = test::network_case(in).run;
    for (const auto& [piece, earlier] : run.partition.same_line) {
      const auto& a = run.network.streamlines[piece.index()].polyline;
      const auto& b = run.network.streamlines[earlier.index()].polyline;
      ASSERT_GE(a.size(), 2u);
      // The direction of b where it passes nearest a's middle.
      const Eigen::Vector3d mid = a[a.size() / 2];
      double best = 1e300;
      Eigen::Vector3d tangent = Eigen::Vector3d::Zero();
      for (size_t k = 0; k + 1 < b.size(); ++k) {
        const Eigen::Vector3d e = b[k + 1] - b[k];
        const double t = std::clamp((mid - b[k]).dot(e) / std::max(e.squaredNorm(), 1e-300), 0.0, 1.0);
        if ((b[k] + t * e - mid).norm() < best) best = (b[k] + t * e - mid).norm(), tangent = e.normalized();
      }
      const Eigen::Vector3d chord = (a.back() - a.front()).normalized();
      EXPECT_GT(std::abs(chord.dot(tangent)), std::cos(std::acos(-1.0) / 4))
          << in << ": piece " << piece << " counted on piece " << earlier << "'s line";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Models, PartitionOnEveryModel, ::testing::ValuesIn(test::models()),
                         [](const auto& info) { return test::model_name(info.param); });

// The models whose partition surfaces close without any piece along a seam (the HexMe models
// with curved faces, whose pieces do run along seams, are tested on their own).
class PartitionClosedModels : public ::testing::TestWithParam<std::string> {};

// Partition surfaces end on the boundary or on each other; no continuation sets off along the
// seam it crosses (on these models), and none of them needs a closing strip but the flip prism.
TEST_P(PartitionClosedModels, PartitionSurfacesEndOnTheBoundaryOrEachOther) {
  const std::string& in = GetParam();
  const auto& part = test::network_case(in).run.partition;
  const auto& open = part.open;
  EXPECT_EQ(open.length, 0) << in << ": surface " << open.worst_surface << " ends " << open.worst << " inside at "
                            << open.worst_at.transpose();
  EXPECT_TRUE(open.segments.empty()) << in;
  const auto& pieces = test::network_case(in).run.network.streamlines;
  EXPECT_EQ(std::count_if(pieces.begin(), pieces.end(), [](const auto& p) { return p.along_seam; }), 0) << in;
  if (in != "builtin:flip_prism") {
    EXPECT_EQ(part.closing_strips, 0) << in;
  }
}

INSTANTIATE_TEST_SUITE_P(Models, PartitionClosedModels,
                         ::testing::ValuesIn(test::models_except({"s05o", "s07o", "s09o", "s10o", "s14o", "i10o"})),
                         [](const auto& info) { return test::model_name(info.param); });

// The closure does not hang on one sampling: other sampling seeds close the paper's plates, the
// bosses and the bracket too, and give the hexagonal prism the same blocks and hexes.
#include <gtest/gtest.h>

#include <optional>

#include "network_support.h"

using namespace mhx;

class PartitionSeeds : public ::testing::TestWithParam<std::string> {};

// The closure must not hang on one sampling: with other seeds (other boundary samples, so a
// different medial object to the last digits and beyond) the paper's plates, the bosses and
// the bracket still give networks with no dangling end whose partition surfaces close and do
// not cross.
TEST_P(PartitionSeeds, ClosesForOtherSamplingSeeds) {
  const std::string model = GetParam();
  for (unsigned seed : {2u, 3u}) {
      app::Options opt;
      opt.check_stride = 50;
      opt.medial.seed = seed;
      const auto run = app::run_network(model, opt, {});
      EXPECT_EQ(run.network.dangling, 0) << model << " seed " << seed;
      EXPECT_EQ(run.partition.open.length, 0) << model << " seed " << seed << ": surface " << run.partition.open.worst_surface
                                               << " ends " << run.partition.open.worst << " inside";
      EXPECT_TRUE(run.partition.crossings.empty()) << model << " seed " << seed;
    }
}

INSTANTIATE_TEST_SUITE_P(Models, PartitionSeeds,
                         ::testing::Values("builtin:plate_holes", "builtin:half_disc", "builtin:plate_boss",
                                           "builtin:disc_boss", "builtin:plate_cyl_boss", "builtin:block_hole",
                                           "builtin:l_bracket"),
                         [](const auto& info) { return test::model_name(info.param); });

// The blocks must not follow the samples either. In the hexagonal prism six partition surfaces
// end on its axis, a little apart at some samplings (cuts that nearly meet); at every seed it
// gives the same route, blocks and hexes, conformal, the least scaled Jacobian within 0.02.
TEST(MeshSeeds, HexagonalPrismKeepsItsBlocksAndHexes) {
  const geometry::Solid solid = geometry::load_solid("builtin:long_prism:n=6");
  std::optional<app::Run> first;
  for (unsigned seed = 1; seed <= 8; ++seed) {
    app::Options options;
    options.medial.seed = seed;
    app::Run run = app::run_pipeline(solid, options, Context());
    ASSERT_FALSE(run.failure) << "seed " << seed << ": " << run.failure->what();
    ASSERT_TRUE(run.mesh) << "seed " << seed;
    EXPECT_EQ(run.quality.nonconformal_faces, 0) << "seed " << seed;
    EXPECT_EQ(run.quality.inverted, 0) << "seed " << seed;
    if (!first) {
      first = std::move(run);
      continue;
    }
    EXPECT_EQ(run.report.at("route"), first->report.at("route")) << "seed " << seed;
    EXPECT_EQ(run.blocks.blocks.size(), first->blocks.blocks.size()) << "seed " << seed;
    EXPECT_EQ(run.mesh->mesh.hexes.size(), first->mesh->mesh.hexes.size()) << "seed " << seed;
    EXPECT_NEAR(run.quality.min_scaled_jacobian, first->quality.min_scaled_jacobian, 0.02) << "seed " << seed;
  }
}

// The closure does not hang on one sampling: other sampling seeds close the paper's plates, the
// bosses and the bracket too.
#include <gtest/gtest.h>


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

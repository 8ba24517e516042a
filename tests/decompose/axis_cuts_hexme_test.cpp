// The axis O-grid route on solids whose medial object is degenerate at cylinders: the blocks' known
// volumes.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <set>

#include "core/error.h"
#include "decompose/corner_cuts.h"
#include "geometry/geometry.h"
#include "geometry/ruled_faces.h"
#include "hexmesh/block_mesher.h"
#include "hexmesh/sweep_mesher.h"
#include "pipeline_cache.h"
#include "test_support.h"

using namespace mhx;
using test::pipeline_run;

namespace {

// The block volumes of `run`, sorted, against `expected` (sorted here), each to `rel`. The
// blocks' volumes are of their triangulations, made to 2e-3 of the diagonal: a block on a
// cylinder of radius r comes out short by about that over r (1.2 % on s11o's boss).
void expect_block_volumes(const app::Run& run, std::vector<double> expected, double rel) {
  std::vector<double> got;
  for (const auto& b : run.blocks.blocks) got.push_back(test::in_model(run, b.volume, 3));
  std::sort(got.begin(), got.end());
  std::sort(expected.begin(), expected.end());
  ASSERT_EQ(got.size(), expected.size());
  for (size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], expected[i], rel * expected[i]) << "block " << i;
}

}  // namespace

// HexMe s11o, a 15³ cube with a boss of radius 5 and height 10 on the middle of its top: the
// boss's axis is a degenerate medial object, so the pipeline skips the direction fields and
// cuts an O-grid around it. The blocks are then known: the inner column (a square of half the
// radius' half-width, so side 5) in the boss and in the cube, four ring sectors in each, and
// four pieces between the extended cylinder and the cube's sides, split at its vertical edges.
TEST(HexMeshAxisOGrid, CubeWithBossIsFourteenBlocksOfKnownVolumes) {
  const auto& run = pipeline_run(test::model_path("hexme/s11o_cube_cyl.step"));
  ASSERT_FALSE(run.failure) << run.failure->what();
  EXPECT_FALSE(run.medial_route);
  EXPECT_TRUE(run.network.streamlines.empty()) << "stages 3-6 did not run";
  EXPECT_EQ(run.blocks.count(decompose::BlockKind::Mappable), 14);
  const double pi = std::numbers::pi, r = 5, side = 5, boss = 10, cube = 15;
  const double ring = (pi * r * r - side * side) / 4, outer = (cube * cube - pi * r * r) / 4;
  expect_block_volumes(run, {side * side * boss, side * side * cube, ring * boss, ring * boss, ring * boss,
                             ring * boss, ring * cube, ring * cube, ring * cube, ring * cube, outer * cube,
                             outer * cube, outer * cube, outer * cube},
                       0.02);
}

// A stepped shaft (radius 5 then 3 on one axis): one column and one set of half-planes for
// both cylinders, sized by the smaller, so that every block is mappable: the column and four
// ring sectors in the thin part, the column and two rings of four in the thick one.
TEST(HexMeshAxisOGrid, SteppedShaftSharesOneColumn) {
  const auto& run = pipeline_run(test::model_path("extra/stepped_shaft.brep"));
  ASSERT_FALSE(run.failure) << run.failure->what();
  EXPECT_FALSE(run.medial_route);
  EXPECT_EQ(run.blocks.count(decompose::BlockKind::Mappable), 14);
  const double pi = std::numbers::pi, side = 3;  // the column's side: half the smaller radius, twice
  const double inner = (pi * 9 - side * side) / 4, outer = pi * (25 - 9) / 4;
  expect_block_volumes(run, {side * side * 8, side * side * 10, inner * 8, inner * 8, inner * 8, inner * 8,
                             inner * 10, inner * 10, inner * 10, inner * 10, outer * 10, outer * 10, outer * 10,
                             outer * 10},
                       0.02);
}

// HexMe s15o, a cylinder of radius 10 and length 30: the classic five-block O-grid.
TEST(HexMeshAxisOGrid, CylinderIsTheFiveBlockOGrid) {
  const auto& run = pipeline_run(test::model_path("hexme/s15o_cylinder.step"));
  ASSERT_FALSE(run.failure) << run.failure->what();
  EXPECT_FALSE(run.medial_route);
  const double pi = std::numbers::pi, r = 10, side = 10, h = 30;
  const double ring = (pi * r * r - side * side) / 4 * h;
  expect_block_volumes(run, {side * side * h, ring, ring, ring, ring}, 0.02);
}

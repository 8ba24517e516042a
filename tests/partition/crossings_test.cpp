// Crossing partition surfaces on hand-made strips (partition/partition.h).
#include <gtest/gtest.h>

#include <Eigen/Core>

#include "partition/partition.h"

using namespace mhx;

// The crossing check itself: two perpendicular strips through each other cross; two that meet
// along a shared line, or touch at an edge, do not.
TEST(PartitionCrossings, PiercingCountsSharedLinesDoNot) {
  auto strip = [](int id, Eigen::Vector3d a0, Eigen::Vector3d a1, Eigen::Vector3d b0, Eigen::Vector3d b1) {
    partition::PartitionSurface ps;
    ps.id = PartitionId(id);
    ps.points = {a0, a1, b1, b0};
    ps.triangles = {{0, 1, 2}, {0, 2, 3}};
    return ps;
  };
  using V = Eigen::Vector3d;
  const auto xz = strip(0, V(-1, 0, -1), V(1, 0, -1), V(-1, 0, 1), V(1, 0, 1));    // the plane y = 0
  const auto yz = strip(1, V(0.1, -1, -0.7), V(0.1, 1.5, -0.7), V(0.1, -1, 0.6), V(0.1, 1.5, 0.6));  // through it
  const auto half = strip(2, V(0, 0, -1), V(0, 1, -1), V(0, 0, 1), V(0, 1, 1));   // x = 0, from y = 0 on
  const auto beside = strip(3, V(2, 0, -1), V(3, 0, -1), V(2, 0, 1), V(3, 0, 1));  // apart
  EXPECT_EQ(partition::find_crossings({xz, yz}, 0.5).size(), 1u);
  EXPECT_EQ(partition::find_crossings({xz, half}, 0.5).size(), 0u);   // meets y = 0 along its edge
  EXPECT_EQ(partition::find_crossings({yz, beside}, 0.5).size(), 0u);
  EXPECT_EQ(partition::find_crossings({xz, beside}, 0.5).size(), 0u);
}

// The index of a singular point from the frames around it (network/singularities.h).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "network/singularities.h"

using namespace mhx;

// The frame-turning index about a line on hand-made touching vectors.
TEST(Singularities, FrameTurningIndex) {
  const double pi = std::acos(-1.0);
  auto point_with = [&](const std::vector<Eigen::Vector3d>& dirs) {
    medial::MedialPoint p;
    p.radius = 1;
    for (size_t i = 0; i < dirs.size(); ++i)
      p.touches.push_back({EntityRef::face(FaceId(static_cast<int>(i))), dirs[i].normalized()});
    return p;
  };
  auto directions = [](const medial::MedialPoint& p) {
    std::vector<std::vector<Eigen::Vector3d>> d;
    for (const auto& t : p.touches) d.push_back({t.vector.normalized()});
    return d;
  };
  for (const auto& [n, expected] : {std::pair{3, +1}, std::pair{4, 0}, std::pair{5, -1}, std::pair{6, -2}}) {
    std::vector<Eigen::Vector3d> dirs;
    for (int k = 0; k < n; ++k) dirs.emplace_back(std::cos(2 * pi * k / n + 0.3), std::sin(2 * pi * k / n + 0.3), 0);
    const auto p = point_with(dirs);
    EXPECT_EQ(network::frame_turning_index(p, directions(p), Eigen::Vector3d::UnitZ()), expected) << n << " faces";
  }
  // A cube corner seen along its diagonal: three faces at 120° around the line, but no turn.
  const auto corner = point_with({-Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitZ()});
  EXPECT_EQ(network::frame_turning_index(corner, directions(corner), Eigen::Vector3d(1, 1, 1)), 0);
  // Three faces seen across a seam of a box (up, down, side): no turn.
  const auto seam = point_with({Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX()});
  EXPECT_EQ(network::frame_turning_index(seam, directions(seam), Eigen::Vector3d::UnitY()), 0);
}

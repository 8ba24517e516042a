// The point grid that joins sheet strips (medial/point_grid.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <vector>

#include "medial/medial_object.h"
#include "medial/point_grid.h"

using namespace mhx;
using namespace mhx::medial;

// The grid that joins sheet strips must report exactly the pairs closer than its cell size,
// each once: checked against all pairs, on clustered points (many per cell, as on a thin
// plate's mid-surface) and on points straddling cell borders at negative coordinates.
TEST(PointGrid, FindsExactlyTheClosePairs) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::vector<Vec3> pts;
  for (int i = 0; i < 600; ++i) pts.emplace_back(unit(rng), unit(rng), 0.05 * unit(rng));
  for (int i = 0; i < 200; ++i) pts.emplace_back(0.3 + 0.01 * unit(rng), -0.2 + 0.01 * unit(rng), 0.0);
  for (double r : {0.02, 0.1, 0.35}) {
    std::set<std::pair<int, int>> found, expected;
    int calls = 0;
    medial::detail::PointGrid(pts, r).for_each_close_pair([&](int i, int j) {
      ++calls;
      EXPECT_LT(i, j);
      found.emplace(i, j);
    });
    for (size_t i = 0; i < pts.size(); ++i)
      for (size_t j = i + 1; j < pts.size(); ++j)
        if ((pts[i] - pts[j]).norm() < r) expected.emplace(static_cast<int>(i), static_cast<int>(j));
    EXPECT_EQ(found, expected) << "r = " << r;
    EXPECT_EQ(calls, static_cast<int>(found.size())) << "a pair reported twice, r = " << r;
    EXPECT_GT(expected.size(), 100u);
  }
}

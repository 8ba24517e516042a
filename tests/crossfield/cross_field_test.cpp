// The cross field of one surface on a hand-made medial object (crossfield/cross_field.h).
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "crossfield/cross_field.h"
#include "frames/medial_frames.h"
#include "medial/medial_object.h"

using namespace mhx;

// A disk whose border passes twice through one vertex (a 3×3 grid of squares without the
// middle one, cut open along one edge from the hole to the outside), with that vertex first:
// the border is one loop, χ = 1, and Poincaré–Hopf holds. Without frames, one vertex is
// fixed (the field is defined up to a rotation).
TEST(CrossField, BorderThroughOneVertexTwice) {
  medial::MedialObject mo;
  // Vertex ids: the pinch vertex (grid point (1,1)) is 0; the cut duplicates grid point (0,1).
  std::map<std::pair<int, int>, int> id;
  auto add = [&](int i, int j) {
    id[{i, j}] = static_cast<int>(mo.points.size());
    medial::MedialPoint p;
    p.position = Eigen::Vector3d(i, j, 0);
    p.radius = 1;
    mo.points.push_back(p);
  };
  add(1, 1);
  for (int i = 0; i <= 3; ++i)
    for (int j = 0; j <= 3; ++j)
      if (!(i == 1 && j == 1)) add(i, j);
  const int cut_copy = static_cast<int>(mo.points.size());  // (0,1) as seen from square (0,1)
  {
    medial::MedialPoint p = mo.points[id[{0, 1}]];
    mo.points.push_back(p);
  }
  medial::MedialSurface s;
  for (size_t p = 0; p < mo.points.size(); ++p) s.points.push_back(static_cast<int>(p));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      if (i == 1 && j == 1) continue;
      auto v = [&](int a, int b) {
        // Square (0,1) (above the cut edge (0,1)-(1,1)) uses the copy of (0,1).
        if (a == 0 && b == 1 && i == 0 && j == 1) return cut_copy;
        return id[{a, b}];
      };
      s.triangles.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
      s.triangles.push_back({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
    }
  s.remeshed = true;
  mo.surfaces.push_back(s);
  frames::FrameSet fs;
  fs.frame_of_point.assign(mo.points.size(), -1);
  const auto f = crossfield::compute_surface_cross_field(mo, MedialSurfaceId(0), fs);
  ASSERT_EQ(f.failure, "");
  EXPECT_EQ(f.loops, 1);
  EXPECT_EQ(f.euler, 1);
  EXPECT_LT(f.index_defect, 1e-9);
  int fixed = 0;
  for (char c : f.fixed) fixed += c;
  EXPECT_EQ(fixed, 1);
}

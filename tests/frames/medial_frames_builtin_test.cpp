// Frames on the medial object of built-in models, fitted to their touching vectors (paper eq. 1–2).
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "network/singularities.h"
#include "pipeline_cache.h"
#include "test_support.h"

using namespace mhx;
using test::fields_run;

// Paper Fig. 5 (left): frames fit the touching vectors and are not turned to follow medial
// edges. On a box, every frame is the box's own (axes along x, y, z), also on the diagonal
// medial edges towards the corners; the crosses on the mid-surface's border are therefore at
// 45° to those diagonal edges, and no singularity appears.
TEST(Frames, BoxFramesFollowTheFacesNotTheMedialEdges) {
  const auto& run = fields_run("builtin:box");
  for (const auto& f : run.frames.frames) {
    if (!f.determined) continue;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d a = f.axes.col(k).cwiseAbs();
      EXPECT_NEAR(a.maxCoeff(), 1.0, 1e-6) << "frame at point " << f.point;
    }
  }
  // Some medial edges of the box are diagonal: not along any axis.
  const auto& mo = run.medial;
  int diagonal = 0;
  for (const auto& e : mo.edges) {
    const Eigen::Vector3d d =
        (mo.points[e.polyline.back()].position - mo.points[e.polyline.front()].position).normalized().cwiseAbs();
    diagonal += d.maxCoeff() < 0.99;
  }
  EXPECT_GT(diagonal, 0);
}

// At a box's medial vertex the ball touches four faces; its frame is the box's.
TEST(Frames, FitToTouchingVectors) {
  const auto& run = fields_run("builtin:box");
  const auto& mo = run.medial;
  ASSERT_FALSE(mo.vertices.empty());
  for (const auto& v : mo.vertices) {
    const int fi = run.frames.frame_of_point[v.point];
    ASSERT_GE(fi, 0);
    EXPECT_TRUE(run.frames.frames[fi].determined);
    EXPECT_LT(frames::frame_distance(run.frames.frames[fi].sh, frames::sh_reference_frame()), 1e-6);
  }
  // On the long triangular prism's axis, one frame axis is along the axis (z).
  const auto& lp = fields_run("builtin:long_prism");
  for (const auto& l : lp.singularities.lines) {
    const auto& e = lp.medial.edges[l.edge.index()];
    for (size_t k = 1; k + 1 < e.polyline.size(); ++k) {
      const auto& f = lp.frames.frames[lp.frames.frame_of_point[e.polyline[k]]];
      EXPECT_NEAR(f.axes.cwiseAbs().row(2).maxCoeff(), 1.0, 1e-6);
    }
  }
}
